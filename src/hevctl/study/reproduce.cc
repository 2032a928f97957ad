// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/reproduce.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hevctl/control/reference_model.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/lti/reduction.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/linearize.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/robust/hinf.h"
#include "hevctl/study/fuzzy_tables.h"
#include "hevctl/study/kharitonov_cases.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/mras_tables.h"
#include "hevctl/study/nonlinear_table7.h"
#include "hevctl/study/paper_figures.h"
#include "hevctl/study/physical_box.h"
#include "hevctl/study/standard_cycles.h"
#include "hevctl/study/uncertain_figures.h"

namespace hevctl::study {

namespace {

using Entries = std::vector<ReproduceEntry>;

// What a stage produces.
struct StageOutput {
  Entries entries;
  std::vector<Figure> figures;
};

// "1.82e+04" -> "1.82e4", "6.82e-05" -> "6.82e-5".
std::string clean_exponent(std::string s) {
  const std::size_t e = s.find_first_of("eE");
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e);
  std::string exponent = s.substr(e + 1);
  bool negative = false;
  if (!exponent.empty() && (exponent.front() == '+' || exponent.front() == '-')) {
    negative = exponent.front() == '-';
    exponent.erase(0, 1);
  }
  while (exponent.size() > 1 && exponent.front() == '0') exponent.erase(0, 1);
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

std::string format_g(double x, int significant) {
  if (!std::isfinite(x)) return core::format_number(x);
  return clean_exponent(core::format_number(x, significant));
}

std::string join(const std::vector<std::string>& parts) {
  std::string s = "[";
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i == 0 ? "" : ", ") + parts[i];
  return s + "]";
}

std::string power_name(std::size_t index, std::size_t size) {
  const std::size_t power = size - 1 - index;
  if (power == 0) return "s^0";
  return "s^" + std::to_string(power);
}

// The entry of a coefficient vector: the printed coefficients with their significant figures
// (data/paper.toml num_sig / den_sig) against ours; reproduced when every coefficient agrees
// to its printed digits, else differs naming the coefficients that do not.
ReproduceEntry coefficient_entry(std::string id, const std::string& tf_key, const std::string& part,
                                 const std::vector<double>& ours, const std::string& what,
                                 const std::string& why_differs) {
  const std::vector<double> paper = plant::paper_array("tf." + tf_key + "." + part);
  const std::vector<double> sig = plant::paper_array("tf." + tf_key + "." + part + "_sig");
  ReproduceEntry e;
  e.id = std::move(id);
  e.ours = ours;
  e.unit = "1";
  std::vector<std::string> printed;
  for (std::size_t i = 0; i < paper.size(); ++i)
    printed.push_back(printed_number(paper[i], static_cast<int>(sig.at(i))));
  e.paper = join(printed);
  if (ours.size() != paper.size()) {
    e.status = ComparisonStatus::kDiffers;
    e.note = what + "; degree differs from the paper's (" + std::to_string(ours.size()) +
             " coefficients, paper " + std::to_string(paper.size()) + "). " + why_differs;
    return e;
  }
  std::string differing;
  for (std::size_t i = 0; i < paper.size(); ++i) {
    // An exact printed coefficient (sig 0, e.g. the implicit monic 1) must match to rounding.
    const ComparisonStatus s =
        sig[i] == 0.0 ? (std::abs(ours[i] - paper[i]) <= 1e-9 * std::max(1.0, std::abs(paper[i]))
                             ? ComparisonStatus::kReproduced
                             : ComparisonStatus::kDiffers)
                      : compare_to_printed(printed[i], ours[i]);
    if (s != ComparisonStatus::kReproduced) {
      differing += (differing.empty() ? "" : ", ") + power_name(i, paper.size()) + " " +
                   printed[i] + " vs " + format_g(ours[i], 6);
    }
  }
  e.status = differing.empty() ? ComparisonStatus::kReproduced : ComparisonStatus::kDiffers;
  e.note = what + ".";
  if (!differing.empty()) e.note += " Differs at " + differing + ". " + why_differs;
  return e;
}

// The entries ID_PREFIX"num" and ID_PREFIX"den" of one transfer function, against tf.TF_KEY.
void add_coefficient_entries(Entries& out, const std::string& id_prefix, const std::string& tf_key,
                             const std::vector<double>& num, const std::vector<double>& den,
                             const std::string& what, const std::string& why_differs) {
  out.push_back(coefficient_entry(id_prefix + "num", tf_key, "num", num, what, why_differs));
  out.push_back(coefficient_entry(id_prefix + "den", tf_key, "den", den, what, why_differs));
}

std::vector<double> monic(const lti::Polynomial& p, double leading) {
  std::vector<double> c = p.coefficients();
  for (double& x : c) x /= leading;
  return c;
}

ReproduceEntry number_entry(std::string id, const std::string& paper, double ours, std::string unit,
                            std::string note) {
  ReproduceEntry e;
  e.id = std::move(id);
  e.paper = paper;
  e.ours = ours;
  e.unit = std::move(unit);
  e.status = paper.empty() ? ComparisonStatus::kNotComparable : compare_to_printed(paper, ours);
  e.note = std::move(note);
  return e;
}

ReproduceEntry bool_entry(std::string id, bool paper, bool ours, std::string note) {
  ReproduceEntry e;
  e.id = std::move(id);
  e.paper = paper ? "true" : "false";
  e.ours = ours;
  e.unit = "1";
  e.status = paper == ours ? ComparisonStatus::kReproduced : ComparisonStatus::kDiffers;
  e.note = std::move(note);
  return e;
}

void out_range(Entries& out, std::string id, const robust::Statistics& s, std::string unit,
               std::string note) {
  ReproduceEntry e;
  e.id = std::move(id);
  e.ours = ValueRange{s.min, s.max};
  e.unit = std::move(unit);
  e.status = ComparisonStatus::kNotComparable;
  e.note = std::move(note);
  if (s.non_finite > 0) e.note += " " + std::to_string(s.non_finite) + " non-finite left out.";
  out.push_back(std::move(e));
}

// --- eqs (17), (27), (28) ----------------------------------------------------------------

void transfer_functions(Entries& out) {
  const plant::Parameters p = plant::nominal_parameters();
  const lti::TransferFunction etcs = plant::etcs_transfer_function(p);
  const double d17 = etcs.den().leading();
  const std::string etcs_what =
      "Eq (16) at Table 1 nominal (J = N^2 J_m + J_g, B = N^2 B_m + B_t), monic denominator";
  const std::string etcs_why =
      "Eq (16)'s formulas at the printed Table 1 values give these digits; the paper's "
      "s^2 coefficient 689.7 rounds 689.619 up and its s^1 coefficient 1.82e4 is 0.37 % above "
      "(R_a B + N^2 K_t K_b + 2 K_sp L_a)/(L_a J) = 1.8133e4 (docs/paper-notes.md)";
  add_coefficient_entries(out, "eq17.etcs.", "G_ETCS", monic(etcs.num(), d17),
                          monic(etcs.den(), d17), etcs_what, etcs_why);

  const lti::TransferFunction vehicle = plant::paper_vehicle_transfer_function(p);
  const double d27 = vehicle.den().leading();
  const std::string vehicle_what =
      "linmod of the nonlinear vehicle model (26) at the origin with delta = 1e-5: "
      "gamma/(sqrt(delta) m tau_e) / ((s + 1/tau_e)(s + b_w/(r_tire m)))";
  const std::string vehicle_why =
      "The paper does not print linmod's operating point; the origin is the one that gives its "
      "digits (docs/paper-notes.md)";
  add_coefficient_entries(out, "eq27.vehicle.", "G_vehicle", monic(vehicle.num(), d27),
                          monic(vehicle.den(), d27), vehicle_what, vehicle_why);

  const lti::TransferFunction g =
      plant::paper_plant_transfer_function(plant::TableColumn::kNominal);
  const double d28 = g.den().leading();
  const std::string plant_what = "Eq (16) x eq (27) at Table 1 nominal, monic denominator";
  const std::string plant_why =
      "Our s^4 coefficient is eq (16)'s 689.62 plus eq (27)'s 2.0005 (eq 17 prints 689.7, see "
      "eq17.etcs.den). Eq (28) is not even the product of the printed (17) and (27), which "
      "gives s^3: 19579 and s^2: 61801 where eq (28) prints 1.95e4 and 6.17e4 "
      "(docs/paper-notes.md)";
  add_coefficient_entries(out, "eq28.plant.", "G_N", monic(g.num(), d28), monic(g.den(), d28),
                          plant_what, plant_why);
}

// --- Table 3 -------------------------------------------------------------------------------

void table3(Entries& out) {
  for (const Table3Row& row : table3_reference_models()) {
    if (row.quantity != "OS" && row.quantity != "ST" && row.quantity != "RT") continue;
    const std::string model(control::paper_reference_model_names(row.model).key);
    std::string note =
        "Exact step metrics of the continuous reference model (lti::step_info, "
        "MATLAB stepinfo definitions); textbook estimate " +
        format_g(row.textbook, 4) + " " + row.unit + ". Agrees with: " + row.matches + ".";
    if (!row.note.empty()) note += " " + row.note;
    out.push_back(number_entry("table3." + model + "." + row.quantity, printed_number(row.paper),
                               row.exact, row.unit, note));
  }
}

// --- Table 7 nominal -----------------------------------------------------------------------

struct Table7Loop {
  const char* name;  // "P", "Hinf"
  lti::TransferFunction controller;
};

std::vector<Table7Loop> table7_loops() {
  return {{"P", lti::TransferFunction(lti::Polynomial::constant(
                                          plant::paper_value("kharitonov.case2.controller_gain")),
                                      lti::Polynomial::constant(1.0))},
          {"Hinf", plant::paper_transfer_function("C_hinf")}};
}

std::string table7_unit(const std::string& q) { return plant::paper_string("table7.units." + q); }

void table7_nominal(Entries& out) {
  const lti::TransferFunction g = plant::paper_transfer_function("G_N");
  for (const Table7Loop& loop : table7_loops()) {
    const lti::LoopAnalysis a = lti::analyze_loop(g, loop.controller);
    const std::string base = std::string("table7.") + loop.name + ".nominal.";
    const bool p_loop = std::string(loop.name) == "P";
    const std::string what = std::string("lti::analyze_loop of eq (28) G_N under ") +
                             (p_loop ? "C = 1e-4 (Sec. 5.3 Case 2)" : "eq (56) C_hinf") +
                             "; RT 10-90 %, ST 2 % (MATLAB stepinfo).";
    const std::string hinf_why =
        " Eq (56) is printed to 1-4 significant digits, which moves the loop's figures by "
        "about 1 % (docs/paper-notes.md).";
    const struct {
      const char* q;
      double v;
    } values[] = {{"OS", a.step.overshoot},
                  {"ST", a.step.settling_time},
                  {"RT", a.step.rise_time},
                  {"GM", a.margins.gain_margin_db},
                  {"PM", a.margins.phase_margin_deg}};
    for (const auto& [q, v] : values) {
      const std::string key = base + q;
      ReproduceEntry e =
          number_entry(key, printed_number(plant::paper_value(key)), v, table7_unit(q), what);
      if (e.status == ComparisonStatus::kDiffers) {
        if (p_loop && std::string(q) == "OS") {
          e.note +=
              " The closed loop has five real poles and no zeros, so its step response is "
              "monotone (OS 0); no single gain gives 2.37 % with RT 19.4 s (docs/paper-notes.md).";
        } else if (!p_loop) {
          e.note += hinf_why;
        }
      }
      out.push_back(std::move(e));
    }
  }
}

// --- Table 7 uncertain ---------------------------------------------------------------------

void table7_uncertain(StageOutput& stage, const ReproduceOptions& options) {
  Entries& out = stage.entries;
  MonteCarloOptions mc;
  mc.samples = options.monte_carlo_samples;
  mc.seed = options.monte_carlo_seed;
  mc.threads = options.threads;
  if (options.figures) {
    // Figs 13-16: the same samples (same seed, same uniform draws) as the statistics below.
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(801, 0.0, 200.0);
    const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(401, -4.0, 4.0).unaryExpr([](double e) {
      return std::pow(10.0, e);
    });
    const UncertainLoopCurves p =
        uncertain_loop_curves(table7_loops()[0].controller, mc.samples, mc.seed, t, w);
    const Eigen::VectorXd th = Eigen::VectorXd::LinSpaced(801, 0.0, 20.0);
    const UncertainLoopCurves h =
        uncertain_loop_curves(table7_loops()[1].controller, mc.samples, mc.seed, th, w);
    stage.figures.push_back(
        uncertain_step_figure(p, "13", "fig13-uncertain-step-p", "the P controller C = 1e-4"));
    stage.figures.push_back(
        uncertain_bode_figure(p, "14", "fig14-uncertain-bode-p", "the P controller C = 1e-4"));
    stage.figures.push_back(uncertain_step_figure(h, "15", "fig15-uncertain-step-hinf",
                                                  "the H-infinity controller of eq (56)"));
    stage.figures.push_back(uncertain_bode_figure(h, "16", "fig16-uncertain-bode-hinf",
                                                  "the H-infinity controller of eq (56)"));
  }
  for (const Table7Loop& loop : table7_loops()) {
    const LtiMonteCarloResult r = lti_monte_carlo(loop.controller, mc);
    const std::string base = std::string("table7.") + loop.name + ".uncertain.";
    const struct {
      const char* q;
      const robust::Statistics* s;
    } values[] = {{"OS", &r.overshoot_pct},
                  {"ST", &r.settling_time_s},
                  {"RT", &r.rise_time_s},
                  {"GM", &r.gain_margin_db},
                  {"PM", &r.phase_margin_deg}};
    for (const auto& [q, s] : values) {
      const std::string key = base + q;
      const std::vector<double> paper = plant::paper_array(key);
      const std::string lo = printed_number(paper.at(0));
      const std::string hi = printed_number(paper.at(1));
      ReproduceEntry e;
      e.id = key;
      e.paper = "[";
      e.paper += lo;
      e.paper += ", ";
      e.paper += hi;
      e.paper += "]";
      e.ours = ValueRange{s->min, s->max};
      e.unit = table7_unit(q);
      const ComparisonStatus smin = compare_to_printed(lo, s->min);
      const ComparisonStatus smax = compare_to_printed(hi, s->max);
      if (smin == ComparisonStatus::kNotComparable || smax == ComparisonStatus::kNotComparable) {
        e.status = ComparisonStatus::kNotComparable;
      } else if (smin == ComparisonStatus::kReproduced && smax == ComparisonStatus::kReproduced) {
        e.status = ComparisonStatus::kReproduced;
      } else {
        e.status = ComparisonStatus::kDiffers;
      }
      e.note = "Range over the stable ones of " + std::to_string(r.samples.size()) +
               " uniform samples of Table 1's box (seed " +
               std::to_string(options.monte_carlo_seed) + "; " + std::to_string(r.stable_count) +
               " stable" +
               (s->non_finite > 0 ? ", " + std::to_string(s->non_finite) + " non-finite left out"
                                  : std::string()) +
               "), plant eq (16) x eq (27) with J, B from eq (6).";
      if (e.status == ComparisonStatus::kDiffers) {
        e.note +=
            " The paper does not say how its 20 samples were drawn; a random sample of 20 "
            "cannot reproduce another's extremes (its P-loop OS 34.7 % and PM 26.1 deg are not "
            "reached from Table 1's box even with 10,000 samples; docs/montecarlo.md).";
      }
      out.push_back(std::move(e));
    }
  }
}

// --- Kharitonov ----------------------------------------------------------------------------

void kharitonov(Entries& out) {
  for (const KharitonovCase& c : kharitonov_cases()) {
    const std::string base = "kharitonov.case" + std::to_string(c.number) + ".";
    out.push_back(
        bool_entry(base + "robustly_stable", c.paper_robustly_stable, c.kharitonov.robustly_stable,
                   "Kharitonov's four polynomials of eq (" + c.equation +
                       ") as printed (C = " + format_g(c.gain, 4) + "); from eq (61) recomputed: " +
                       (c.from_plant_robustly_stable ? "robustly stable" : "not robustly stable") +
                       ". " + c.note));
    if (!c.paper_lambda) continue;
    const PaperLambda& pl = *c.paper_lambda;
    const std::string formula =
        " (the printed formula: lambda_r3,4 divided by 2 alpha_4; with the corrected 2 beta_4: ";
    const std::string why =
        " The printed formula divides lambda_r3,4 by 2 alpha_4 where the theory has 2 beta_4 "
        "(docs/kharitonov.md).";
    {
      ReproduceEntry e =
          number_entry(base + "margin", printed_number(pl.margin), c.printed.margin, "rad^2/s^2",
                       "Eq (60) min(lambda1, lambda2, lambda3)" + formula +
                           format_g(c.corrected.margin, 6) + ").");
      if (e.status == ComparisonStatus::kDiffers) {
        e.note += " The paper subtracts its own rounded lambdas (ours " +
                  format_g(c.printed.margin, 5) + " would print " +
                  format_g(c.printed.margin, static_cast<int>(e.paper.size()) - 2) + ")." + why;
      }
      out.push_back(std::move(e));
    }
    const struct {
      const char* name;
      double paper, printed, corrected;
    } lambdas[] = {{"lambda1", pl.lambda1, c.printed.lambda1, c.corrected.lambda1},
                   {"lambda2", pl.lambda2, c.printed.lambda2, c.corrected.lambda2},
                   {"lambda3", pl.lambda3, c.printed.lambda3, c.corrected.lambda3}};
    for (const auto& l : lambdas) {
      ReproduceEntry e =
          number_entry(base + l.name, printed_number(l.paper), l.printed, "rad^2/s^2",
                       std::string("Eq (60)") + formula + format_g(l.corrected, 6) + ").");
      if (e.status == ComparisonStatus::kDiffers) {
        e.note +=
            " The paper computes the lambdas from its rounded lambda_r, lambda_q values." + why;
      }
      out.push_back(std::move(e));
    }
  }
}

// --- H-infinity ----------------------------------------------------------------------------

void hinf(StageOutput& stage, const ReproduceOptions& options) {
  Entries& out = stage.entries;
  const lti::TransferFunction g = plant::paper_transfer_function("G_N");
  const robust::MixsynWeights w{plant::paper_transfer_function("W1"),
                                plant::paper_transfer_function("W2"),
                                plant::paper_transfer_function("W3")};
  robust::HinfoptOptions ho;
  ho.tol = plant::paper_value("hinf.tolerance");
  const robust::HinfoptResult r = robust::hinfopt(g, w, ho);
  if (r.status != robust::HinfStatus::kOk) {
    throw std::runtime_error("hinfopt: " + std::string(robust::to_string(r.status)) + ": " +
                             r.message);
  }
  const std::string trace =
      "hinfopt emulation on eq (28) with the weights of eq (55), tol " + format_g(ho.tol, 3) +
      ": best iteration " + std::to_string(r.best_iteration) + " of " +
      std::to_string(r.iterations.size()) +
      ", certificate ||M||inf = " + format_g(r.certificate.closed_loop_norm, 7) + " <= 1/vartheta.";
  out.push_back(number_entry("hinf.vartheta", printed_number(plant::paper_value("hinf.vartheta")),
                             r.vartheta, "1", trace));
  if (options.figures) {
    stage.figures.push_back(hinfopt_trace_figure(r));
    stage.figures.push_back(fig17_figure(fig17_singular_values()));
  }
  out.push_back(number_entry("hinf.iteration", printed_number(plant::paper_value("hinf.iteration")),
                             static_cast<double>(r.best_iteration), "1", trace));
  robust::HinfOptions bo;
  bo.tol = 1e-4;
  const robust::HinfResult b = robust::mixsyn(g, w, bo);
  if (b.status != robust::HinfStatus::kOk) {
    throw std::runtime_error("mixsyn: " + std::string(robust::to_string(b.status)) + ": " +
                             b.message);
  }
  out.push_back(number_entry(
      "hinf.gamma_opt", "", b.gamma, "1",
      "Gamma bisection (SB10FD, tol 1e-4) on the same problem; the paper prints only "
      "1/vartheta = " +
          format_g(1.0 / plant::paper_value("hinf.vartheta"), 5) +
          " (hinfopt's tolerance 0.01). Eq (56) itself reaches ||M||inf = 1.49 in this loop, "
          "14 % above its own bound (docs/hinf.md)."));
}

// --- Routh reduction -----------------------------------------------------------------------

void routh(Entries& out) {
  const lti::TransferFunction c = plant::paper_transfer_function("C_hinf");
  const std::string why =
      "The Appendix rounds each Routh row before computing the next (replaying its rounded rows "
      "gives its numbers; docs/reduction.md).";
  for (int order : {2, 1, 0}) {
    const lti::RouthReduction r = lti::routh_table_reduction(c, order);
    const std::string key = "C_hinf_r" + std::to_string(order);
    const std::string base = "routh.order" + std::to_string(order) + ".";
    const std::string what = "Routh-table reduction (Krishnamurthy-Seshadri) of eq (56) to order " +
                             std::to_string(order) + ", unnormalized as in the Appendix";
    add_coefficient_entries(out, base, key, r.reduced.num().coefficients(),
                            r.reduced.den().coefficients(), what, why);
    if (order == 0) {
      out.push_back(number_entry(
          "routh.order0.gain", printed_number(plant::paper_value("routh_tables.reduced_gain"), 3),
          r.reduced.dcgain(), "V/(m/s)",
          "The zeroth-order reduction is the dc gain of eq (56), 770.2/1.13e7."));
    }
  }
}

// --- root locus ----------------------------------------------------------------------------

void root_locus(Entries& out) {
  const lti::StableGainRanges r = lti::stable_gain_ranges(plant::paper_transfer_function("G_N"));
  ReproduceEntry e = number_entry(
      "rootlocus.marginal_gain", printed_number(plant::paper_value("root_locus.marginal_gain")),
      r.max_stable_gain, "V/(m/s)",
      "Largest K with K G_N stable for all gains in (0, K), exact (jw-axis crossings, Routh).");
  if (e.status == ComparisonStatus::kDiffers) {
    e.note +=
        " The paper reads 'nearly 0.002' off a root locus; its own Table 7 GM of 29.9 dB at "
        "C = 1e-4 implies 1e-4 x 10^(29.9/20) = 0.0031 (docs/paper-notes.md).";
  }
  out.push_back(std::move(e));
}

// --- Tables 4, 5 (STF-PID) and 6 (SM-MRAS) ---------------------------------------------------

constexpr const char* kScenarioWhy =
    " Not expected to reproduce: the inner PI gains, the manifold-pressure map, the start "
    "condition, the grade signal and the Simulink diagrams are not given, and the printed engine "
    "map cannot hold the profile (docs/paper-notes.md).";

void fuzzy_rows(Entries& out, const std::vector<FuzzyTableRow>& rows, bool with_column) {
  for (const FuzzyTableRow& row : rows) {
    const std::string table = row.table == "Table 4" ? "table4" : "table5";
    std::string id = table + "." + row.controller + "." + row.index;
    if (with_column) id += "." + row.parameters;
    ReproduceEntry e;
    e.id = id;
    e.paper = printed_number(row.paper);
    e.ours = row.ours;
    e.unit = row.unit;
    e.status = row.status;
    e.note =
        "Nonlinear cascade (study::fuzzy_tables: paper drive profile, constant 10 deg "
        "grade, steady start, tuned inner PI, 1-ms sampling, CVODE) at Table 1's " +
        row.parameters + " column.";
    if (!row.note.empty()) e.note += " " + row.note + ".";
    if (e.status == ComparisonStatus::kDiffers) {
      e.note += std::string(kScenarioWhy) +
                " The STF-PID scaling gains are not given either "
                "(docs/fuzzy_pid.md).";
    }
    out.push_back(std::move(e));
  }
}

void fuzzy_stage(StageOutput& stage, const ReproduceOptions& options) {
  const FuzzyColumnRuns runs = fuzzy_column_runs({}, options.threads);
  fuzzy_rows(stage.entries, fuzzy_table4(runs), true);
  fuzzy_rows(stage.entries, fuzzy_table5(runs), false);
  if (options.figures) {
    stage.figures.push_back(fig8_figure(runs));
    stage.figures.push_back(fig9_figure(runs));
    stage.figures.push_back(fig10_figure(runs));
  }
}

void table6(StageOutput& stage, const ReproduceOptions& options) {
  Entries& out = stage.entries;
  const std::vector<MrasFigureRun> runs = sm_mras_column_runs({}, options.threads);
  if (options.figures) {
    stage.figures.push_back(fig11_figure(runs));
    stage.figures.push_back(fig12_figure(runs, fig12_random_grade_runs(1, options.threads)));
  }
  for (const Table6Row& row : table6_sm_mras(runs)) {
    const std::string base =
        "table6." + std::string(control::paper_reference_model_names(row.model).key) + ".";
    const bool ok = row.status == sim::RunStatus::kOk;
    std::string note =
        "SM-MRAS run (study::table6_sm_mras: paper options k = 2e10, M = 0.01, paper drive "
        "profile, 10 deg grade) at Table 1's " +
        row.column + " column; throttle reference saturated in " +
        format_g(100.0 * row.saturated_fraction, 3) + " % of the samples.";
    if (!ok) note += " Run failed: " + row.message + ".";
    const struct {
      const char* index;
      double paper, ours;
      const char* unit;
    } values[] = {{"IAAE", row.iaae_paper, row.iaae, "m"},
                  {"ISAE", row.isae_paper, row.isae, "m^2/s"}};
    for (const auto& v : values) {
      ReproduceEntry e = number_entry(base + v.index + "." + row.column, printed_number(v.paper),
                                      ok ? v.ours : std::nan(""), v.unit, note);
      if (e.status == ComparisonStatus::kDiffers) {
        e.note +=
            " With k/f2 = 400 rad per m/s the outer law is a relay and the cascade settles into "
            "a limit cycle of about +-2 m/s around y_m (docs/sm_mras.md)." +
            std::string(kScenarioWhy);
      }
      out.push_back(std::move(e));
    }
  }
}

// --- beyond the paper: Monte Carlo at scale, the physical box --------------------------------

void monte_carlo_at_scale(StageOutput& stage, const ReproduceOptions& options) {
  MonteCarloOptions mc;
  mc.samples = options.large_monte_carlo_samples;
  mc.seed = options.monte_carlo_seed;
  mc.threads = options.threads;
  for (const Table7Loop& loop : table7_loops()) {
    const LtiMonteCarloResult r = lti_monte_carlo(loop.controller, mc);
    const std::string base = std::string("montecarlo.") + loop.name + ".";
    const std::string what = std::to_string(r.samples.size()) +
                             " uniform samples of Table 1's box (seed " + std::to_string(mc.seed) +
                             "), " + std::to_string(r.stable_count) +
                             " stable; range over the stable ones. Beyond the paper (Table 7 "
                             "draws 20); `hevctl reproduce --full` draws 10,000.";
    out_range(stage.entries, base + "OS", r.overshoot_pct, "%", what);
    out_range(stage.entries, base + "ST", r.settling_time_s, "s", what);
    out_range(stage.entries, base + "RT", r.rise_time_s, "s", what);
    out_range(stage.entries, base + "GM", r.gain_margin_db, "dB", what);
    out_range(stage.entries, base + "PM", r.phase_margin_deg, "deg", what);
    stage.entries.push_back(
        number_entry(base + "stable_fraction", "", r.stable_fraction, "1", what));
    if (options.figures) {
      const bool p = std::string(loop.name) == "P";
      stage.figures.push_back(monte_carlo_histogram_figure(
          r, p ? "mc-histograms-p" : "mc-histograms-hinf",
          p ? "the P controller C = 1e-4" : "the H-infinity controller of eq (56)"));
    }
  }
}

void physical_box_stage(StageOutput& stage, const ReproduceOptions& options) {
  PhysicalBoxOptions o;
  o.search.threads = options.threads;
  const std::vector<PhysicalBoxResult> cases = paper_physical_box_cases(o);
  for (const PhysicalBoxResult& c : cases) {
    std::string key = c.controller_label;
    for (char& ch : key)
      if (ch == ':' || ch == '.' || ch == '-') ch = '_';
    stage.entries.push_back(number_entry(
        "physical_box." + key + ".worst_abscissa", "", c.worst_spectral_abscissa, "1/s",
        "Largest closed-loop spectral abscissa of " + c.controller_label +
            " over Table 1's physical box (J, B from eq 6): every vertex, Sobol' samples, "
            "compass searches; nominal " +
            format_g(c.nominal_spectral_abscissa, 5) + " 1/s. " +
            (c.no_unstable_point_found ? "No unstable point found (a search, not a proof)."
                                       : "An unstable point exists.")));
  }
  if (options.figures) stage.figures.push_back(physical_box_figure(cases));
}

// --- beyond the paper: Table 7's controllers on the nonlinear plant ---------------------------

void nonlinear_table7_stage(StageOutput& stage, const ReproduceOptions& options) {
  NonlinearTable7Options o;
  o.monte_carlo_samples = options.nonlinear_monte_carlo_samples;
  o.seed = options.monte_carlo_seed;
  o.threads = options.threads;
  const NonlinearTable7Result r = nonlinear_table7(o);
  const TrimHinfDesign& trim = r.trim;
  const std::string why =
      " Table 7's controllers were designed on G_N = eq (28), the linmod linearization at the "
      "origin (V = 0, theta = 0), where d(gamma sqrt(theta))/dtheta is infinite and linmod's "
      "one-sided step makes it 7906: at the real operating point (20 m/s, 10 deg) the plant's "
      "gain at the loop's crossover " +
      format_g(trim.crossover_rad_s, 3) + " rad/s is " + format_g(trim.trim_gain_at_crossover, 3) +
      " (m/s)/V against G_N's " + format_g(trim.origin_gain_at_crossover, 3) + ", " +
      format_g(trim.origin_gain_at_crossover / trim.trim_gain_at_crossover, 3) +
      " times smaller, so the designed gains barely act and the speed falls away from the "
      "reference; the same weights on the trim linearization give the hinf_trim controller.";
  for (const NonlinearControllerStudy& c : r.controllers) {
    const std::string base =
        "nonlinear." + (c.id == kTrimHinfId ? std::string(kTrimHinfId) : "table7." + c.id) + ".";
    for (const NonlinearColumnRun& run : c.columns) {
      const sim::ClosedLoopResult& res = run.result;
      const std::string what =
          c.label + " (" + c.spec + ") in the single loop (speed error -> e_a = e_a* + u, " +
          "+-12 V) of the nonlinear model at Table 1 " + run.column +
          ", paper profile, 10 deg grade, steady start, sampled at 1 ms (Bogacki-Shampine rtol " +
          "1e-3); status " + std::string(sim::to_string(res.status)) +
          (res.message.empty() ? "" : ": " + res.message) + ".";
      const bool ok = res.status == sim::RunStatus::kOk;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const std::string step_note =
          res.step.status == sim::StepMetricsStatus::kOk
              ? std::string()
              : " First step: " + std::string(sim::to_string(res.step.status)) + " (" +
                    res.step.message + ").";
      const std::string prefix = base + run.column + ".";
      stage.entries.push_back(
          number_entry(prefix + "IAE", "", ok ? res.integral.iae : nan, "m", what + why));
      stage.entries.push_back(
          number_entry(prefix + "ISE", "", ok ? res.integral.ise : nan, "m^2/s", what));
      const bool step = ok && res.step.status == sim::StepMetricsStatus::kOk;
      stage.entries.push_back(number_entry(prefix + "OS", "", step ? res.step.overshoot_pct : nan,
                                           "%", what + step_note));
      stage.entries.push_back(
          number_entry(prefix + "RT", "", step ? res.step.rise_time : nan, "s", what + step_note));
      stage.entries.push_back(number_entry(prefix + "ST", "", step ? res.step.settling_time : nan,
                                           "s", what + step_note));
    }
    const NonlinearMonteCarloResult& mc = c.monte_carlo;
    const std::string mc_what =
        std::to_string(mc.samples.size()) + " uniform samples of Table 1's box (seed " +
        std::to_string(options.monte_carlo_seed) + "), each on the nonlinear plant with " +
        c.label + " in the single loop (continuous realization, CVODE), paper profile, 10 deg; " +
        std::to_string(mc.ok_count) +
        " finished; range over those. `hevctl reproduce --full` "
        "draws 1,000.";
    out_range(stage.entries, base + "mc.IAE", mc.iae, "m", mc_what);
    out_range(stage.entries, base + "mc.ISE", mc.ise, "m^2/s", mc_what);
    stage.entries.push_back(
        number_entry(base + "mc.ok_fraction", "", mc.ok_fraction, "1", mc_what));
  }
  stage.entries.push_back(number_entry(
      "nonlinear.hinf_trim.plant_gain_at_crossover", "", trim.trim_gain_at_crossover, "(m/s)/V",
      "|G(jw_c)| of the plant linearized at the trim (20 m/s, 10 deg, central differences) at "
      "w_c = " +
          format_g(trim.crossover_rad_s, 4) +
          " rad/s, the gain crossover of C_hinf G_N; "
          "G_N's is " +
          format_g(trim.origin_gain_at_crossover, 4) + "." + why));
  stage.entries.push_back(number_entry("nonlinear.hinf_trim.plant_dcgain", "", trim.trim_dcgain,
                                       "(m/s)/V",
                                       "DC gain of the trim linearization; G_N's (eq 28) is " +
                                           format_g(trim.origin_dcgain, 4) + "."));
  stage.entries.push_back(number_entry(
      "nonlinear.hinf_trim.gamma", "",
      trim.ok ? trim.gamma : std::numeric_limits<double>::quiet_NaN(), "1",
      trim.ok ? "1/vartheta of the hinfopt emulation (Section 5.1's method and weights W1, W2, W3 "
                "of eq 55) on the trim linearization; the paper's design on G_N reached "
                "1/0.765625 = 1.306."
              : "the synthesis on the trim linearization failed: " + trim.message));
  if (options.figures) {
    stage.figures.push_back(nonlinear_table7_figure(r));
    stage.figures.push_back(nonlinear_table7_monte_carlo_figure(r));
  }
}

// --- beyond the paper: the standard drive cycles ----------------------------------------------

void standard_cycles_stage(StageOutput& stage, const ReproduceOptions& options) {
  StandardCyclesOptions o;
  o.threads = options.threads;
  o.t_final = options.cycle_seconds;
  const StandardCyclesResult r = standard_cycles(o);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const StandardCycleStudy& c : r.cycles) {
    for (const StandardCycleRun& run : c.runs) {
      std::string label = run.controller;
      for (const auto& [id, text] : r.controllers)
        if (id == run.controller) label = text;
      const sim::ClosedLoopResult& res = run.result;
      const std::string what =
          label + " on " + sim::cycle_info(c.cycle).name + " at Table 1 " + run.column +
          ", from standstill on a level road, friction brake and standstill hold, sampled at "
          "1 ms; status " +
          std::string(sim::to_string(res.status)) +
          (res.message.empty() ? "" : ": " + res.message) + "; brake applied for " +
          format_g(res.braking_time_s, 4) + " s, " + std::to_string(res.brake_holds) +
          " standstill holds" +
          (run.controller == kTrimHinfId ? ". " + r.lti_note +
                                               " (the single loop commands "
                                               "no brake: only the hold brakes)"
                                         : std::string()) +
          ".";
      const std::string prefix = "cycles." + c.name + "." + run.controller + "." + run.column + ".";
      const bool ok = run.metrics.has_value();
      ReproduceEntry j2951;
      j2951.id = prefix + "j2951";
      j2951.unit = "%, m/s";
      if (ok) {
        const sim::DriveQualityRatings& q = run.metrics->quality.ratings;
        j2951.ours =
            std::vector<double>{q.er_pct, q.dr_pct, q.eer_pct, q.ascr_pct, q.iwr_pct, q.rmsse_mps};
      }
      j2951.note =
          "SAE J2951's ER, DR, EER, ASCR, IWR (%) and RMSSE (m/s) of the driven speed "
          "against the cycle, with the road load of the parameters (F0 = mu m g, "
          "F1 = b_w/r_tire, F2 = alpha). " +
          what;
      stage.entries.push_back(std::move(j2951));
      const sim::TraceTolerance* tol = ok ? &run.metrics->quality.tolerance : nullptr;
      stage.entries.push_back(number_entry(
          prefix + "trace_violations", "", tol != nullptr ? tol->violations : nan, "1",
          "EPA's speed-trace tolerance (2 mph within +/-1 s): excursions of 2 s or more" +
              (tol != nullptr
                   ? ", " + format_g(tol->violation_time_s, 4) + " s in all; " +
                         std::to_string(tol->short_excursions) + " shorter excursions (allowed), " +
                         format_g(tol->short_excursion_time_s, 4) + " s"
                   : std::string()) +
              ". " + what));
      ReproduceEntry energy;
      energy.id = prefix + "energy";
      energy.unit = "J/km";
      if (ok) {
        const sim::TraceEnergy& e = run.metrics->quality.energy;
        energy.ours = std::vector<double>{e.tractive_j_per_km, e.closed_throttle_j_per_km};
      }
      energy.note =
          "Positive tractive work at the wheels per km, and the work the closed "
          "throttle and the brake absorb per km (J2951's pre-processing). " +
          what;
      stage.entries.push_back(std::move(energy));
    }
  }
  if (options.figures) {
    for (const StandardCycleStudy& c : r.cycles) {
      stage.figures.push_back(standard_cycle_figure(r, c));
    }
  }
}

void fig6c(StageOutput& stage, const ReproduceOptions&) {
  stage.figures.push_back(fig6c_figure(fig6c_singular_values()));
}

void fig7(StageOutput& stage, const ReproduceOptions&) {
  stage.figures.push_back(fig7_figure(fig7_throttle_tracking_run()));
}

// --- stages --------------------------------------------------------------------------------

struct Stage {
  const char* name;
  std::vector<std::string> prefixes;  // the entry and figure ids it produces start with one
  bool figures_only;                  // skipped when ReproduceOptions::figures is false
  std::function<void(StageOutput&, const ReproduceOptions&)> run;
};

// A stage that produces only entries.
std::function<void(StageOutput&, const ReproduceOptions&)> entries_only(void (*f)(Entries&)) {
  return [f](StageOutput& s, const ReproduceOptions&) { f(s.entries); };
}

std::vector<Stage> stages() {
  return {
      {"eq17-28 transfer functions",
       {"eq17.", "eq27.", "eq28."},
       false,
       entries_only(transfer_functions)},
      {"table3 reference models", {"table3."}, false, entries_only(table3)},
      {"fig6c singular values", {"fig06c"}, true, fig6c},
      {"fig7 throttle tracking", {"fig07"}, true, fig7},
      {"table7 nominal",
       {"table7.P.nominal.", "table7.Hinf.nominal."},
       false,
       entries_only(table7_nominal)},
      {"table7 uncertain, figs 13-16",
       {"table7.P.uncertain.", "table7.Hinf.uncertain.", "fig13", "fig14", "fig15", "fig16"},
       false,
       table7_uncertain},
      {"monte carlo at scale", {"montecarlo.", "mc-"}, false, monte_carlo_at_scale},
      {"physical box worst case", {"physical_box.", "physical-box"}, false, physical_box_stage},
      {"kharitonov cases", {"kharitonov."}, false, entries_only(kharitonov)},
      {"hinf synthesis, fig 17", {"hinf.", "hinfopt", "fig17"}, false, hinf},
      {"routh reduction", {"routh."}, false, entries_only(routh)},
      {"root locus gain", {"rootlocus."}, false, entries_only(root_locus)},
      {"tables 4-5, figs 8-10 (PID, STF-PID)",
       {"table4.", "table5.", "fig08", "fig09", "fig10"},
       false,
       fuzzy_stage},
      {"table6, figs 11-12 (SM-MRAS)", {"table6.", "fig11", "fig12"}, false, table6},
      {"table7 controllers on the nonlinear plant",
       {"nonlinear.", "nonlinear-table7"},
       false,
       nonlinear_table7_stage},
      {"standard cycles (NEDC, WLTC class 3b, FTP-75)",
       {"cycles.", "cycles-"},
       false,
       standard_cycles_stage},
  };
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

bool selected(const Stage& stage, std::string_view only) {
  if (only.empty()) return true;
  return std::any_of(stage.prefixes.begin(), stage.prefixes.end(), [&](const std::string& p) {
    return starts_with(p, only) || starts_with(only, p);
  });
}

}  // namespace

std::string printed_number(double value, int significant) {
  if (!std::isfinite(value)) return format_g(value, 6);
  if (significant > 0) return format_g(value, significant);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return clean_exponent(std::string(buf, r.ptr));
}

std::string format_value(const ReproduceValue& value, int significant) {
  struct Visitor {
    int sig;
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(double x) const { return format_g(x, sig); }
    std::string operator()(const ValueRange& r) const {
      return "[" + format_g(r.min, sig) + ", " + format_g(r.max, sig) + "]";
    }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::vector<double>& v) const {
      std::vector<std::string> parts;
      parts.reserve(v.size());
      for (double x : v) parts.push_back(format_g(x, sig));
      return join(parts);
    }
  };
  return std::visit(Visitor{significant}, value);
}

std::vector<std::string> reproduce_stage_names() {
  std::vector<std::string> names;
  for (const Stage& s : stages()) names.emplace_back(s.name);
  return names;
}

void check_reproduce_selection(std::string_view only) {
  const std::vector<Stage> all = stages();
  if (std::any_of(all.begin(), all.end(), [&](const Stage& s) { return selected(s, only); })) {
    return;
  }
  std::vector<std::string> prefixes;
  for (const Stage& s : all) prefixes.insert(prefixes.end(), s.prefixes.begin(), s.prefixes.end());
  throw std::invalid_argument("no entry id starts with '" + std::string(only) +
                              "'; the ids start with " + join(prefixes));
}

ReproduceResult reproduce(const ReproduceOptions& options, const ReproduceProgress& progress) {
  check_reproduce_selection(options.only);
  std::vector<Stage> run;
  for (Stage& s : stages())
    if (selected(s, options.only) && (options.figures || !s.figures_only))
      run.push_back(std::move(s));
  ReproduceResult result;
  for (std::size_t i = 0; i < run.size(); ++i) {
    if (progress) progress(i + 1, run.size(), run[i].name);
    const auto start = std::chrono::steady_clock::now();
    StageOutput output;
    try {
      run[i].run(output, options);
    } catch (const std::exception& e) {
      throw std::runtime_error("reproduce stage '" + std::string(run[i].name) + "': " + e.what());
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    result.timings.push_back({run[i].name, elapsed.count()});
    for (ReproduceEntry& e : output.entries)
      if (starts_with(e.id, options.only)) result.entries.push_back(std::move(e));
    for (Figure& f : output.figures)
      if (starts_with(f.id, options.only)) result.figures.push_back(std::move(f));
  }
  result.assumptions = {
      {"parameters",
       "Table 1 as printed, in SI units (r_tire in m); J and B of the lower column "
       "as Table 1 prints them (0.009, 0.082) for eq (29)"},
      {"engine_map",
       "idle-as-braking: F_e1 = -F_i tanh^3(V/0.25) + gamma sqrt(theta) (the printed map cannot "
       "hold the drive profile); linearizations (eqs 27-30) unchanged"},
      {"vehicle_linearization", "eq (27) is linmod of the vehicle at the origin, delta = 1e-5"},
      {"inner_pi", "inner throttle PI tuned on the nominal eq (16) (PM 70 deg), applied unchanged"},
      {"scenario",
       "paper drive profile over 20 s, constant 10 deg grade, steady start at the "
       "trim of 20 m/s, 1-ms sampling, Bogacki-Shampine rtol 1e-3"},
      {"step_metrics", "MATLAB stepinfo definitions: RT 10-90 %, ST 2 % band"},
      {"table7_P_controller", "Table 7's P controller is C = 1e-4 (Sec. 5.3 Case 2)"},
      {"monte_carlo", std::to_string(options.monte_carlo_samples) +
                          " uniform samples of Table 1's box, seed " +
                          std::to_string(options.monte_carlo_seed) +
                          ", plant eq (16) x eq (27) with J, B from eq (6)"},
      {"status",
       "reproduced: |ours - paper| <= half a unit in the paper's last printed digit; "
       "differs: outside it (see note); not_comparable: no printed value or ours is "
       "not finite"},
  };
  return result;
}

std::vector<ReproduceEntry> reproduce_entries(const ReproduceOptions& options,
                                              const ReproduceProgress& progress) {
  return reproduce(options, progress).entries;
}

}  // namespace hevctl::study
