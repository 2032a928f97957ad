// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl reduce`: controller order reduction (Routh table / Hutton-Friedland / balanced
// truncation) and closed-loop re-verification of the reduced controller (docs/reduction.md).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/lti/reduction.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/json_util.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/kharitonov_cases.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

using report::complex_list;
using report::number;
using report::number_list;
using report::realization_json;

namespace {

struct ReduceOptions {
  std::string controller = "paper:C_hinf";
  std::string plant = "paper:G_N";
  std::string method = "routh";
  std::string order;
  bool json = false;
  std::string out;
  bool no_figures = false;
};

enum class Method { kRouth, kHuttonFriedland, kBalanced };

Method parse_method(const std::string& text) {
  if (text == "routh") return Method::kRouth;
  if (text == "hutton-friedland") return Method::kHuttonFriedland;
  if (text == "balanced") return Method::kBalanced;
  throw std::invalid_argument("--method '" + text +
                              "': unknown reduction method; expected routh, hutton-friedland or "
                              "balanced");
}

const char* method_title(Method m) {
  switch (m) {
    case Method::kRouth:
      return "Routh table (Krishnamurthy & Seshadri 1978, the paper's Appendix)";
    case Method::kHuttonFriedland:
      return "Routh approximation (Hutton & Friedland 1975, alpha-beta expansion)";
    case Method::kBalanced:
      return "balanced truncation (SLICOT AB09AD, stable part; unstable part kept)";
  }
  return "";
}

int parse_order(const std::string& text, int controller_order) {
  int k = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), k);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    throw std::invalid_argument("--order '" + text + "': not an integer");
  }
  if (k < 0) throw std::invalid_argument("--order " + text + ": the order must be >= 0");
  if (k >= controller_order) {
    throw std::invalid_argument("--order " + text + ": must be below the controller's order " +
                                std::to_string(controller_order));
  }
  return k;
}

nlohmann::json rows_json(const std::vector<std::vector<double>>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows) out.push_back(number_list(r));
  return out;
}

struct Reduced {
  lti::TransferFunction tf;
  /// The reduced controller's state space: the method's own (balanced truncation) or
  /// lti::balanced_realization of tf; `form` says which.
  lti::StateSpace realization;
  const char* form = "balanced";
  nlohmann::json details = nlohmann::json::object();
  std::ostringstream text;
};

void print_rows(std::ostream& os, const std::vector<std::vector<double>>& rows, int degree) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    os << "    s^" << degree - static_cast<int>(i);
    for (double x : rows[i]) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " %12s", core::format_number(x).c_str());
      os << buf;
    }
    os << "\n";
  }
}

// The Appendix's printed arrays and reduced controllers, when the input is eq (56).
nlohmann::json paper_appendix(int order) {
  nlohmann::json p;
  p["source"] = "paper Appendix (Routh tables of eq 56, reduced controllers)";
  p["routh_table"] = {{"numerator", rows_json(plant::paper_rows("routh_tables.numerator"))},
                      {"denominator", rows_json(plant::paper_rows("routh_tables.denominator"))}};
  if (order <= 2) {
    const lti::TransferFunction c =
        plant::paper_transfer_function("C_hinf_r" + std::to_string(order));
    p["num"] = number_list(c.num().coefficients());
    p["den"] = number_list(c.den().coefficients());
    p["dcgain"] = number(c.dcgain());
  }
  p["reduced_gain"] = plant::paper_value("routh_tables.reduced_gain");
  return p;
}

Reduced reduce(const lti::TransferFunction& c, Method method, int order) {
  Reduced r;
  switch (method) {
    case Method::kRouth: {
      const lti::RouthReduction k = lti::routh_table_reduction(c, order);
      r.tf = k.reduced;
      r.details["routh_table"] = {{"numerator", rows_json(k.numerator_table.rows)},
                                  {"denominator", rows_json(k.denominator_table.rows)}};
      r.text << "  Routh table of the numerator:\n";
      print_rows(r.text, k.numerator_table.rows, c.num().degree());
      r.text << "  Routh table of the denominator:\n";
      print_rows(r.text, k.denominator_table.rows, c.den().degree());
      break;
    }
    case Method::kHuttonFriedland: {
      const lti::HuttonFriedlandReduction h = lti::hutton_friedland_reduction(c, order);
      r.tf = h.reduced.normalized();
      r.details["alpha"] = number_list(h.alpha);
      r.details["beta"] = number_list(h.beta);
      r.details["feedthrough"] = number(h.feedthrough);
      r.text << "  alpha:";
      for (double a : h.alpha) r.text << " " << core::format_number(a);
      r.text << "\n  beta: ";
      for (double b : h.beta) r.text << " " << core::format_number(b);
      r.text << "\n  feedthrough " << core::format_number(h.feedthrough) << "\n";
      break;
    }
    case Method::kBalanced: {
      const lti::BalancedTruncation b = lti::balanced_truncation(c, order);
      r.tf = b.reduced_tf.normalized();
      r.realization = b.reduced;
      r.form = "as-synthesized";
      r.details["hankel_singular_values"] = number_list(b.hankel_singular_values);
      r.details["error_bound"] = number(b.error_bound);
      r.details["unstable_states"] = b.unstable_states;
      r.details["stable_order"] = b.stable_order;
      if (!b.message.empty()) r.details["message"] = b.message;
      r.text << "  Hankel singular values:";
      for (double s : b.hankel_singular_values) r.text << " " << core::format_number(s);
      r.text << "\n  ||C - C_r||inf <= " << core::format_number(b.error_bound)
             << " (2 x discarded HSV); " << b.unstable_states << " unstable state(s) kept\n";
      if (!b.message.empty()) r.text << "  note: " << b.message << "\n";
      break;
    }
  }
  if (method != Method::kBalanced) r.realization = lti::balanced_realization(r.tf);
  return r;
}

nlohmann::json closed_loop_json(const lti::LoopAnalysis& a) {
  return {{"stable", a.stable},
          {"gain_margin_db", number(a.margins.gain_margin_db)},
          {"phase_margin_deg", number(a.margins.phase_margin_deg)},
          {"overshoot_pct", number(a.step.overshoot)},
          {"rise_time_s", number(a.step.rise_time)},
          {"settling_time_s", number(a.step.settling_time)},
          {"closed_loop_poles", complex_list(a.closed_loop_poles)}};
}

std::string closed_loop_text(const lti::LoopAnalysis& a) {
  std::ostringstream os;
  os << (a.stable ? "stable" : "UNSTABLE") << "; GM "
     << core::format_number(a.margins.gain_margin_db, 6, " dB") << ", PM "
     << core::format_number(a.margins.phase_margin_deg, 6, " deg");
  if (a.stable) {
    os << "; overshoot " << core::format_number(a.step.overshoot, 6, " %") << ", rise "
       << core::format_number(a.step.rise_time, 6, " s") << ", settling (2 %) "
       << core::format_number(a.step.settling_time, 6, " s");
  }
  return os.str();
}

int run_reduce(const ReduceOptions& o) {
  const Method method = parse_method(o.method);
  const lti::TransferFunction controller = study::controller_transfer_function(
      study::parse_controller_spec(o.controller, "--controller"), "--controller");
  const lti::TransferFunction plant = study::resolve_system(o.plant, "--plant");
  const int n = controller.den().degree();
  if (n < 1) {
    throw std::invalid_argument("--controller '" + o.controller +
                                "': a static gain has no order to reduce");
  }
  const int order = parse_order(o.order, n);
  Reduced r = reduce(controller, method, order);
  const lti::LoopAnalysis full = lti::analyze_loop(plant, controller);
  const lti::LoopAnalysis loop = lti::analyze_loop(plant, r.tf);
  const study::IntervalPlantVerdict kharitonov = study::verdict_on_paper_interval_plant(r.tf);
  // Every input is validated (an ill-posed loop throws above): only now the directory.
  const bool draw = figures_wanted(o.out, o.no_figures);
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  const bool paper_case = o.controller == "paper:C_hinf" && method == Method::kRouth;

  nlohmann::json j;
  j["controller"] = {{"spec", o.controller},
                     {"num", number_list(controller.num().coefficients())},
                     {"den", number_list(controller.den().coefficients())},
                     {"order", n},
                     {"dcgain", number(controller.dcgain())}};
  j["method"] = o.method;
  j["order"] = order;
  j["num"] = number_list(r.tf.num().coefficients());
  j["den"] = number_list(r.tf.den().coefficients());
  j["dcgain"] = number(r.tf.dcgain());
  j.update(r.details);
  j["plant"] = o.plant;
  j["closed_loop"] = closed_loop_json(loop);
  j["closed_loop_full_controller"] = closed_loop_json(full);
  j["kharitonov"] = {{"robustly_stable", kharitonov.robustly_stable},
                     {"vertices_stable", kharitonov.vertices_stable},
                     {"method", kharitonov.method}};
  if (paper_case) j["paper"] = paper_appendix(order);
  j["conventions"] =
      "null = infinite or undefined; num/den highest power first (routh: as read off the "
      "arrays, unnormalised, like the Appendix; other methods: monic denominator); closed "
      "loop = unity negative feedback of C_r P, margins as MATLAB margin, step as stepinfo; "
      "realization (in --out DIR/controller.json) = the reduced controller's state space: "
      "form as-synthesized for balanced truncation's own, balanced for "
      "lti::balanced_realization of num/den";
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "controller  C(s) = " << controller.to_string() << " (order " << n << ")\n"
              << "method      " << method_title(method) << ", order " << order << "\n"
              << r.text.str() << "reduced     C_r(s) = " << r.tf.to_string() << "\n"
              << "dcgain      " << core::format_number(r.tf.dcgain()) << " (full controller "
              << core::format_number(controller.dcgain()) << ")\n";
    if (paper_case && order <= 2) {
      const lti::TransferFunction p =
          plant::paper_transfer_function("C_hinf_r" + std::to_string(order));
      std::cout << "paper       C_r(s) = " << p.to_string() << " (Appendix, dcgain "
                << core::format_number(p.dcgain()) << ")\n";
    }
    std::cout << "closed loop with P = " << o.plant << ":\n"
              << "  reduced   " << closed_loop_text(loop) << "\n"
              << "  full      " << closed_loop_text(full) << "\n"
              << "Kharitonov (reduced controller on eq 61's interval plant): "
              << (kharitonov.robustly_stable ? "robustly stable" : "not robustly stable") << "\n";
  }
  if (!loop.stable) {
    throw NumericalFailure("the closed loop with the reduced controller is unstable");
  }
  if (!o.out.empty()) {
    nlohmann::json file = j;
    file["realization"] = realization_json(r.realization, r.form);
    report::FileBatch batch;
    batch.add(std::filesystem::path(o.out) / "controller.json", file.dump(2) + "\n");
    if (draw) {
      write_figures(report::reduce_figures(full, loop, o.method, order), o.out, "hevctl reduce");
    }
    batch.commit();
  }
  return kExitOk;
}

}  // namespace

void register_reduce(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<ReduceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reduce",
      "Controller order reduction (Routh table, Hutton-Friedland, balanced truncation) and "
      "closed-loop re-verification with the plant; exit 1 if that closed loop is unstable");
  cmd->add_option("--controller", options->controller,
                  "controller to reduce: paper:C_hinf, or a transfer function string")
      ->capture_default_str();
  cmd->add_option("--method", options->method, "routh | hutton-friedland | balanced")
      ->capture_default_str();
  cmd->add_option("--order", options->order, "order of the reduced controller (0 <= K < n)")
      ->required();
  cmd->add_option("--plant", options->plant, "plant for the closed-loop check")
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "machine-readable JSON on stdout");
  cmd->add_option("--out", options->out,
                  "write controller.json (the --json document plus the reduced controller's "
                  "state-space realization) and the figures (fig-reduce-bode, fig-reduce-step, "
                  "figures.html) here");
  add_no_figures_flag(*cmd, options->no_figures);
  cmd->callback([options, &run] { run = [options] { return run_reduce(*options); }; });
}

}  // namespace hevctl::cli
