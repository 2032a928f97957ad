// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl reduce`: controller order reduction (Routh table / Hutton-Friedland / balanced
// truncation) and closed-loop re-verification of the reduced controller (docs/reduction.md):
// study::reduction_study, serialized by report/reduce_output.h.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/query_command.h"
#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/reduce_output.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/reduction_study.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

// What to reduce, by the table below: the flags, the --config FILE keys.
struct ReduceOptions {
  std::string controller = "paper:C_hinf";
  std::string plant = "paper:G_N";
  study::ReductionMethod method = study::ReductionMethod::kRouth;
  std::optional<int> order;  // required
};

// --order K: an integer >= 0 (below the controller's order: checked once it is resolved).
core::Field<ReduceOptions> order_field() {
  core::Field<ReduceOptions> f;
  f.key = "order";
  f.type = core::FieldType::kNumber;
  f.values = "0 <= K < n";
  f.help = "order of the reduced controller (0 <= K < n; required)";
  f.parse = [](ReduceOptions& o, std::string_view text) {
    int k = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), k);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
      throw core::OptionError("order", "'" + core::excerpt(text) + "': not an integer");
    }
    if (k < 0) throw core::OptionError("order", std::string(text) + ": the order must be >= 0");
    o.order = k;
  };
  f.assign = [parse = f.parse](ReduceOptions& o, double x) { parse(o, core::format_value(x)); };
  f.print = [](const ReduceOptions& o) { return o.order ? std::to_string(*o.order) : ""; };
  f.number = [](const ReduceOptions& o) { return o.order ? *o.order : std::nan(""); };
  return f;
}

// --method M: study::reduction_method_from_string's error, word for word (Python's reductions
// say the same).
core::Field<ReduceOptions> method_field() {
  return core::text_field<ReduceOptions>(
      "method", core::joined_names(study::kReductionMethodNames),
      "routh | hutton-friedland | balanced",
      [](ReduceOptions& o, std::string_view text) {
        try {
          o.method = study::reduction_method_from_string(text);
        } catch (const std::invalid_argument& e) {
          throw core::OptionError("method", "--method: " + std::string(e.what()),
                                  core::OptionError::Verbatim{});
        }
      },
      [](const ReduceOptions& o) { return std::string(study::to_string(o.method)); });
}

const core::FieldTable<ReduceOptions>& reduce_fields() {
  static const core::FieldTable<ReduceOptions> kTable({
      string_field("controller", &ReduceOptions::controller, "a controller spec",
                   "controller to reduce: paper:C_hinf, or a transfer function string"),
      method_field(),
      order_field(),
      string_field("plant", &ReduceOptions::plant, "a system spec",
                   "plant for the closed-loop check"),
  });
  return kTable;
}

study::ReductionQuery parse_query(const ReduceOptions& o) {
  require_option(o.order.has_value(), "order");
  study::ReductionQuery q;
  q.method = o.method;
  q.controller_spec = o.controller;
  q.plant_spec = o.plant;
  q.controller = study::controller_transfer_function(
      study::parse_controller_spec(o.controller, "--controller"), "--controller");
  q.plant = study::resolve_system(o.plant, "--plant");
  const int n = q.controller.den().degree();
  if (n < 1) {
    throw std::invalid_argument("--controller '" + o.controller +
                                "': a static gain has no order to reduce");
  }
  if (*o.order >= n) {
    throw std::invalid_argument("--order " + std::to_string(*o.order) +
                                ": must be below the controller's order " + std::to_string(n));
  }
  q.order = *o.order;
  q.paper_controller = o.controller == "paper:C_hinf";
  return q;
}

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

// The method's own working, as the summary shows it.
void print_working(std::ostream& os, const study::ReductionStudy& s) {
  const lti::TransferFunction& c = s.query.controller;
  if (s.routh) {
    os << "  Routh table of the numerator:\n";
    print_rows(os, s.routh->numerator_table.rows, c.num().degree());
    os << "  Routh table of the denominator:\n";
    print_rows(os, s.routh->denominator_table.rows, c.den().degree());
  }
  if (s.hutton_friedland) {
    os << "  alpha:";
    for (double a : s.hutton_friedland->alpha) os << " " << core::format_number(a);
    os << "\n  beta: ";
    for (double b : s.hutton_friedland->beta) os << " " << core::format_number(b);
    os << "\n  feedthrough " << core::format_number(s.hutton_friedland->feedthrough) << "\n";
  }
  if (s.balanced) {
    const lti::BalancedTruncation& b = *s.balanced;
    os << "  Hankel singular values:";
    for (double x : b.hankel_singular_values) os << " " << core::format_number(x);
    os << "\n  ||C - C_r||inf <= " << core::format_number(b.error_bound) << " (2 x discarded HSV); "
       << b.unstable_states << " unstable state(s) kept\n";
    if (!b.message.empty()) os << "  note: " << b.message << "\n";
  }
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

void print_summary(std::ostream& os, const study::ReductionStudy& s) {
  const study::ReductionQuery& q = s.query;
  os << "controller  C(s) = " << q.controller.to_string() << " (order " << s.controller_order
     << ")\n"
     << "method      " << study::reduction_method_title(q.method) << ", order " << q.order << "\n";
  print_working(os, s);
  os << "reduced     C_r(s) = " << s.reduced.to_string() << "\n"
     << "dcgain      " << core::format_number(s.reduced.dcgain()) << " (full controller "
     << core::format_number(q.controller.dcgain()) << ")\n";
  if (s.paper && s.paper->reduced) {
    os << "paper       C_r(s) = " << s.paper->reduced->to_string() << " (Appendix, dcgain "
       << core::format_number(s.paper->reduced->dcgain()) << ")\n";
  }
  os << "closed loop with P = " << q.plant_spec << ":\n"
     << "  reduced   " << closed_loop_text(s.loop) << "\n"
     << "  full      " << closed_loop_text(s.full_loop) << "\n"
     << "Kharitonov (reduced controller on eq 61's interval plant): "
     << (s.kharitonov.robustly_stable ? "robustly stable" : "not robustly stable") << "\n";
}

int run_reduce(const ReduceOptions& query, const OutputOptions& o) {
  const study::ReductionStudy s = study::reduction_study(parse_query(query));
  // Every input is validated (an ill-posed loop throws above): only now the directory.
  const bool draw = figures_wanted(o.out, o.no_figures);
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  if (o.json) {
    std::cout << report::reduce_json(s).dump(2) << "\n";
  } else {
    print_summary(std::cout, s);
  }
  if (!s.loop.stable) {
    throw NumericalFailure("the closed loop with the reduced controller is unstable");
  }
  if (!o.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(o.out) / "controller.json",
              report::reduce_controller_file_json(s).dump(2) + "\n");
    if (draw) {
      write_figures(
          study::reduce_figures(s.full_loop, s.loop, std::string(study::to_string(query.method)),
                                s.query.order),
          o.out, "hevctl reduce");
    }
    batch.commit();
  }
  return kExitOk;
}

}  // namespace

void register_reduce(CLI::App& app, std::function<int()>& run) {
  add_query_command<ReduceOptions>(
      app, run,
      {.name = "reduce",
       .description = "Controller order reduction (Routh table, Hutton-Friedland, balanced "
                      "truncation) and closed-loop re-verification with the plant; exit 1 if "
                      "that closed loop is unstable",
       .files = "controller.json (the --json document plus the reduced controller's state-space "
                "realization) and the figures (fig-reduce-bode, fig-reduce-step, figures.html)",
       .figures = Figures::kUnlessNoFigures},
      reduce_fields(), run_reduce);
}

}  // namespace hevctl::cli
