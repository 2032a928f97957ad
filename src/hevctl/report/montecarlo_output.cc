// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/montecarlo_output.h"

#include <cmath>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "hevctl/core/name_table.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/report/json_util.h"
#include "hevctl/report/montecarlo_shard.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::report {

namespace {

nlohmann::json parameters_json(const robust::ParameterBox& box, const robust::ParameterVector& x) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < x.size(); ++i) j[box.names()[i]] = number(x[i]);
  return j;
}

nlohmann::json figures_json(const study::LoopFigures& f) {
  nlohmann::json j = {{"stable", f.stable}};
  for (const auto& [key, member] : kLoopFigureFields) j[key] = number(f.*member);
  return j;
}

nlohmann::json tf_json(const lti::TransferFunction& tf) {
  return {{"num", tf.num().coefficients()}, {"den", tf.den().coefficients()}};
}

// What opens both modes' monte_carlo.json: the mode, the controller and the sampling.
nlohmann::json campaign_json(const char* mode, const std::string& controller, std::size_t samples,
                             const study::MonteCarloOptions& options) {
  return {{"mode", mode},
          {"controller", controller},
          {"samples", samples},
          {"seed", options.seed},
          {"sampling", std::string(robust::to_string(options.scheme))}};
}

/// Table 7's printed rows for the two controllers it reports, else null.
nlohmann::json paper_table7(const std::optional<study::Table7Controller>& controller) {
  if (!controller) return nullptr;
  const std::string key = *controller == study::Table7Controller::kP ? "P" : "Hinf";
  nlohmann::json j;
  for (const char* m : {"OS", "RT", "ST", "GM", "PM"}) {
    const std::string base = "table7." + key;
    j["nominal"][m] = plant::paper_value(base + ".nominal." + m);
    j["uncertain"][m] = plant::paper_array(base + ".uncertain." + m);
  }
  j["source"] = "Table 7 (20 random samples, Figs 13-16)";
  return j;
}

// samples.csv: the index, the sample's point (a column per parameter of the box), then the
// figures `write_figures` appends (each after a comma), one row a sample.
template <class Sample, class WriteFigures>
std::string samples_csv(const robust::ParameterBox& box, const std::vector<Sample>& samples,
                        const char* figure_columns, WriteFigures write_figures) {
  std::ostringstream os;
  os.precision(17);
  os << "index";
  for (const std::string& n : box.names()) os << "," << n;
  os << "," << figure_columns << "\n";
  for (const Sample& s : samples) {
    os << s.index;
    for (double x : s.x) os << "," << x;
    write_figures(os, s);
    os << "\n";
  }
  return os.str();
}

}  // namespace

nlohmann::json statistics_json(const robust::Statistics& s) {
  return {{"min", number(s.min)}, {"max", number(s.max)},      {"median", number(s.median)},
          {"p05", number(s.p05)}, {"p95", number(s.p95)},      {"mean", number(s.mean)},
          {"count", s.count},     {"non_finite", s.non_finite}};
}

nlohmann::json lti_monte_carlo_json(const std::string& controller,
                                    const study::MonteCarloOptions& options,
                                    const study::LtiMonteCarloResult& result) {
  const study::LtiSample& worst = result.samples[result.worst_index];
  nlohmann::json j = campaign_json("lti", controller, result.samples.size(), options);
  j["stable_count"] = result.stable_count;
  j["stable_fraction"] = result.stable_fraction;
  j["stats"] = {{"overshoot_pct", statistics_json(result.overshoot_pct)},
                {"rise_time_s", statistics_json(result.rise_time_s)},
                {"settling_time_s", statistics_json(result.settling_time_s)},
                {"gain_margin_db", statistics_json(result.gain_margin_db)},
                {"phase_margin_deg", statistics_json(result.phase_margin_deg)},
                {"spectral_abscissa", statistics_json(result.spectral_abscissa)}};
  j["worst"] = {{"criterion", "largest closed-loop spectral abscissa"},
                {"index", worst.index},
                {"parameters", parameters_json(result.box, worst.x)},
                {"figures", figures_json(worst.figures)}};
  j["nominal"] = figures_json(result.nominal);
  nlohmann::json columns = nlohmann::json::array();
  for (const study::ColumnFigures& c : result.columns) {
    columns.push_back(
        {{"column", c.column}, {"plant", tf_json(c.plant)}, {"figures", figures_json(c.figures)}});
  }
  j["table1_columns"] = columns;
  j["paper"] = paper_table7(result.paper_rows);
  j["assumptions"] = result.assumptions;
  return j;
}

nlohmann::json nonlinear_monte_carlo_json(const std::string& controller, const std::string& grade,
                                          const study::MonteCarloOptions& options,
                                          const study::PreparedScenario& scenario,
                                          const study::NonlinearMonteCarloResult& result) {
  nlohmann::json j = campaign_json("nonlinear", controller, result.samples.size(), options);
  j["ok_count"] = result.ok_count;
  j["ok_fraction"] = result.ok_fraction;
  j["loop"] = std::string(sim::to_string(scenario.topology()));
  j["realization"] =
      std::string(core::name_of(study::kRealizationNames, scenario.scenario().realization));
  j["grade"] = grade;
  j["stats"] = {{"iae", statistics_json(result.iae)},
                {"ise", statistics_json(result.ise)},
                {"rmsse_mps", statistics_json(result.rmsse)},
                {"dr_pct", statistics_json(result.dr)},
                {"ascr_pct", statistics_json(result.ascr)},
                {"trace_violations", statistics_json(result.trace_violations)}};
  if (result.ok_count > 0) {
    const study::NonlinearSample& w = result.samples[result.worst_index];
    j["worst"] = {{"criterion", "largest IAE"},
                  {"index", w.index},
                  {"parameters", parameters_json(result.box, w.x)},
                  {"iae", number(w.iae)},
                  {"ise", number(w.ise)}};
  } else {
    j["worst"] = nullptr;
  }
  j["nominal"] = {{"status", result.nominal.status},
                  {"iae", number(result.nominal.iae)},
                  {"ise", number(result.nominal.ise)}};
  j["assumptions"] = result.assumptions;
  return j;
}

nlohmann::json worst_case_json(const study::PhysicalBoxResult& r,
                               const study::IntervalPlantVerdict& kharitonov,
                               robust::SamplingScheme scheme) {
  nlohmann::json j;
  j["mode"] = "worst-case";
  j["controller"] = r.controller_label;
  j["box"] = std::string(study::to_string(r.mode));
  j["dimension"] = r.box.dimension();
  j["worst"] = {{"parameters", parameters_json(r.box, r.search.worst)},
                {"J", number(r.worst_lumped.J)},
                {"B", number(r.worst_lumped.B)},
                {"spectral_abscissa", number(r.worst_spectral_abscissa)},
                {"found_by", std::string(robust::to_string(r.search.stage))},
                {"plant", tf_json(r.worst_plant)},
                {"closed_loop_poles", complex_list(r.worst_closed_loop_poles)}};
  j["no_unstable_point_found"] = r.no_unstable_point_found;
  j["kharitonov"] = {{"robustly_stable", kharitonov.robustly_stable},
                     {"vertices_stable", kharitonov.vertices_stable},
                     {"method", kharitonov.method},
                     {"conservative", !kharitonov.robustly_stable && r.no_unstable_point_found}};
  j["nominal_spectral_abscissa"] = number(r.nominal_spectral_abscissa);
  j["search"] = {{"vertices_evaluated", r.search.vertices_evaluated},
                 {"samples_evaluated", r.search.samples_evaluated},
                 {"sampling", std::string(robust::to_string(scheme))},
                 {"local_evaluations", r.search.local_evaluations},
                 {"best_vertex_value", number(r.search.best_vertex_value)},
                 {"best_sample_value", number(r.search.best_sample_value)}};
  j["assumptions"] = {
      "physical box: Table 1 intervals of the parameters entering eq (16) x eq (27); J, B " +
          std::string(r.mode == study::LumpedMode::kDerived
                          ? "from eq (6) at each point"
                          : "independent in Table 1's printed intervals"),
      "worst = largest max Re(closed-loop pole) found by all vertices, Sobol' samples and "
      "compass searches: a search, not a proof"};
  return j;
}

std::string lti_samples_csv(const study::LtiMonteCarloResult& r) {
  return samples_csv(r.box, r.samples,
                     "stable,spectral_abscissa,overshoot_pct,rise_time_s,settling_time_s,"
                     "gain_margin_db,phase_margin_deg",
                     [](std::ostream& os, const study::LtiSample& s) {
                       const study::LoopFigures& f = s.figures;
                       os << "," << (f.stable ? 1 : 0) << "," << f.spectral_abscissa << ","
                          << f.overshoot_pct << "," << f.rise_time_s << "," << f.settling_time_s
                          << "," << f.gain_margin_db << "," << f.phase_margin_deg;
                     });
}

std::string nonlinear_samples_csv(const study::NonlinearMonteCarloResult& r) {
  return samples_csv(r.box, r.samples, "status,iae,ise,rmsse_mps,dr_pct,ascr_pct,trace_violations",
                     [](std::ostream& os, const study::NonlinearSample& s) {
                       os << "," << s.status << "," << s.iae << "," << s.ise << "," << s.rmsse_mps
                          << "," << s.dr_pct << "," << s.ascr_pct << "," << s.trace_violations;
                     });
}

std::string worst_case_csv(const study::PhysicalBoxResult& r) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "parameter,value\n";
  for (std::size_t i = 0; i < r.box.dimension(); ++i)
    csv << r.box.names()[i] << "," << r.search.worst[i] << "\n";
  csv << "spectral_abscissa," << r.worst_spectral_abscissa << "\n";
  return csv.str();
}

std::string run_options_text(const study::MonteCarloRun& run) {
  // "integrator" (the removed --integrator) stays, empty, so that shard files keep their bytes.
  const nlohmann::json j = {{"controller", run.controller},
                            {"mode", std::string(study::to_string(run.mode))},
                            {"grade", run.grade},
                            {"samples", std::to_string(run.samples)},
                            {"seed", std::to_string(run.seed)},
                            {"sampling", std::string(robust::to_string(run.scheme))},
                            {"integrator", ""},
                            {"scenario", study::scenario_toml(run.scenario)}};
  return j.dump();
}

study::MonteCarloRun run_from_options(const std::string& options, const std::string& source) {
  const auto not_ours = [&source](const std::string& why) {
    return std::invalid_argument("merge: " + source + ": its options are not montecarlo's (" +
                                 clipped(why) + ")");
  };
  study::MonteCarloRun run;
  std::string mode, samples, seed, sampling, integrator, scenario;
  try {
    const nlohmann::json j = nlohmann::json::parse(options);
    run.controller = j.at("controller").get<std::string>();
    mode = j.at("mode").get<std::string>();
    run.grade = j.at("grade").get<std::string>();
    samples = j.at("samples").get<std::string>();
    seed = j.at("seed").get<std::string>();
    sampling = j.at("sampling").get<std::string>();
    integrator = j.at("integrator").get<std::string>();
    scenario = j.at("scenario").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw not_ours(e.what());
  }
  const std::optional<std::uint64_t> n = study::unsigned_number(samples);
  const std::optional<std::uint64_t> s = study::unsigned_number(seed);
  if (!core::is_name(study::kMonteCarloModeNames, mode) || !n || !s) {
    throw not_ours("mode '" + mode + "', samples '" + samples + "', seed '" + seed + "'");
  }
  // A shard of a version that had --integrator (since removed: --solver is its spelling).
  if (!integrator.empty()) throw not_ours("--integrator " + integrator + ": removed, use --solver");
  run.mode = core::parse_name(study::kMonteCarloModeNames, mode, "mode");
  run.samples = static_cast<std::size_t>(*n);
  run.seed = *s;
  run.scheme = robust::sampling_scheme_from_string(sampling);
  study::apply_scenario_toml(run.scenario, scenario, "shard header", {});
  return run;
}

std::string run_command_line(const study::MonteCarloRun& run) {
  std::string c = "hevctl montecarlo --controller '" + run.controller + "' --mode " +
                  std::string(study::to_string(run.mode)) + " -n " + std::to_string(run.samples) +
                  " --seed " + std::to_string(run.seed) + " --sampling " +
                  std::string(robust::to_string(run.scheme));
  if (run.mode == study::MonteCarloMode::kNonlinear) {
    c += " --grade '" + run.grade + "'";
    c += " (scenario: " + std::to_string(study::scenario_keys().size()) + " keys in options)";
  }
  return c;
}

study::ShardHeader shard_header(const study::MonteCarloRun& run, study::ShardIndex index,
                                std::map<std::string, std::string> inputs, std::string version) {
  study::ShardHeader h;
  h.version = std::move(version);
  h.options = run_options_text(run);
  h.command = run_command_line(run);
  h.mode = run.mode;
  h.seed = run.seed;
  h.samples = run.samples;
  h.shards = index.shards;
  h.shard = index.shard;
  std::tie(h.first, h.last) = study::shard_range(run.samples, index.shard, index.shards);
  h.inputs = std::move(inputs);
  h.numerics = numerical_libraries();
  h.digest = shard_digest(h);
  return h;
}

nlohmann::json streaming_merge_json(const study::StreamingMergeResult& r) {
  const auto num = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["mode"] = std::string(study::to_string(r.mode));
  j["samples"] = r.samples;
  j["of_samples"] = r.of_samples;
  j["shards"] = r.shards;
  j["of_shards"] = r.of_shards;
  j[r.mode == study::MonteCarloMode::kLti ? "stable_count" : "ok_count"] = r.good;
  j["streaming"] = {{"alpha", r.alpha},
                    {"method",
                     "DDSketch per figure: count, min, max and mean exact; median, p05, p95 the "
                     "order statistic of rank floor(q (n - 1)) within relative error alpha"}};
  nlohmann::json stats;
  for (const auto& [name, st] : r.figures) {
    stats[name] = {{"count", st.count},  {"non_finite", st.non_finite}, {"min", num(st.min)},
                   {"max", num(st.max)}, {"mean", num(st.mean)},        {"median", num(st.median)},
                   {"p05", num(st.p05)}, {"p95", num(st.p95)}};
  }
  j["stats"] = stats;
  return j;
}

}  // namespace hevctl::report
