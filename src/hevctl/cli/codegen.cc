// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl codegen`: a controller as C99 for an ECU (docs/codegen.md): NAME.h, NAME.c and
// NAME_vectors.csv under --out, written together or not at all.
#include "hevctl/codegen/codegen.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/field_options.h"
#include "hevctl/cli/query_command.h"
#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/codegen_output.h"

namespace hevctl::cli {
namespace {

// What to generate, by the table below: the flags, the --config FILE keys.
struct CodegenOptions {
  std::string controller;                // required
  std::optional<double> sample_period;   // required
  std::optional<lti::C2dMethod> method;  // LTI controllers; default tustin
  std::optional<double> prewarp;
  codegen::Precision precision = codegen::Precision::kDouble;
  std::optional<codegen::RealizationKind> realization;  // auto: the least sensitive
  std::optional<std::pair<double, double>> limits;      // the loop's
  std::string anti_windup;                              // "": the controller's own
  std::string name = "hevctl_controller";
  double max_samples = core::kMaxCodegenVectorSamples;
};

constexpr std::string_view kFiniteNumber = "expected a finite number";

// --limits LO,HI: two finite numbers.
core::Field<CodegenOptions> limits_field() {
  return core::text_field<CodegenOptions>(
      "limits", "LO,HI", "LO,HI output limits in place of the loop's (not for cascade)",
      [](CodegenOptions& o, std::string_view text) {
        const std::size_t comma = text.find(',');
        if (comma == std::string_view::npos) {
          throw core::OptionError("limits", "'" + core::excerpt(text) + "': expected LO,HI");
        }
        auto bound = [&text](std::string_view part, const char* which) {
          const std::optional<double> x = core::parse_double(part);
          if (!x || !std::isfinite(*x)) {
            throw core::OptionError("limits", std::string(which) + " '" + core::excerpt(part) +
                                                  "': " + std::string(kFiniteNumber));
          }
          return *x;
        };
        o.limits =
            std::make_pair(bound(text.substr(0, comma), "LO"), bound(text.substr(comma + 1), "HI"));
      },
      [](const CodegenOptions& o) {
        return o.limits ? core::format_value(o.limits->first) + "," +
                              core::format_value(o.limits->second)
                        : std::string();
      });
}

const core::FieldTable<CodegenOptions>& codegen_fields() {
  static const core::FieldTable<CodegenOptions> kTable({
      string_field("controller", &CodegenOptions::controller, "a controller spec",
                   "gain:K | paper:NAME | a transfer function | FILE.json from hinf/reduce --out "
                   "| pid | throttle-pi | cascade (required)"),
      optional_number_field<CodegenOptions>("sample-period", &CodegenOptions::sample_period, "s",
                                            "(0, 0.1]", "T, s, in (0, 0.1] (required)",
                                            std::string(kFiniteNumber)),
      discretization_field(&CodegenOptions::method,
                           "c2d method: zoh | foh | tustin | matched | backward-euler (LTI "
                           "controllers; default tustin)"),
      optional_number_field<CodegenOptions>(
          "prewarp", &CodegenOptions::prewarp, "rad/s", "0 < W < pi/T",
          "tustin: prewarp frequency W, rad/s, 0 < W < pi/T", std::string(kFiniteNumber)),
      core::name_field("precision", &CodegenOptions::precision, codegen::kPrecisionNames,
                       "double | float"),
      core::optional_name_field(
          "realization", &CodegenOptions::realization, codegen::kRealizationKindNames, "auto",
          "LTI controllers: auto (the least coefficient-sensitive) | state-space | modal | sos"),
      limits_field(),
      string_field("anti-windup", &CodegenOptions::anti_windup, "a law's anti-windup",
                   "LTI: auto | none | hanus | clamping; pid, throttle-pi: none | clamping | "
                   "back-calculation (not for cascade)"),
      string_field("name", &CodegenOptions::name, "a C identifier",
                   "C prefix of the files, the type and the functions"),
      core::number_field<CodegenOptions>(
          "max-samples", &CodegenOptions::max_samples, "", "> 0",
          "the most test-vector samples (20 s / T + 1, about 50 bytes each; docs/cli.md, Limits)",
          [](double n) { return n > 0.0 ? std::string() : std::string("expected a number > 0"); }),
  });
  return kTable;
}

codegen::CodegenRequest request_of(const CodegenOptions& o) {
  require_option(!o.controller.empty(), "controller");
  require_option(o.sample_period.has_value(), "sample-period");
  codegen_fields().check(o);
  codegen::CodegenRequest r;
  r.controller = o.controller;
  r.sample_period = *o.sample_period;
  if (o.method) r.method = std::string(lti::to_string(*o.method));
  if (o.prewarp) r.prewarp = checked_prewarp(*o.prewarp, o.method, r.sample_period);
  r.precision = o.precision;
  r.realization = o.realization;
  r.limits = o.limits;
  if (!o.anti_windup.empty()) r.anti_windup = o.anti_windup;
  r.name = o.name;
  r.version = HEVCTL_VERSION;
  r.max_vector_samples = o.max_samples;
  return r;
}

int run_codegen(const CodegenOptions& query, const OutputOptions& o) {
  const codegen::CodegenRequest req = request_of(query);
  const codegen::CodegenResult res = codegen::generate(req);
  report::prepare_output_directory(o.out);
  const std::filesystem::path dir(o.out);
  const std::vector<std::string> files = {req.name + ".h", req.name + ".c",
                                          req.name + "_vectors.csv"};
  report::FileBatch batch;
  batch.add(dir / files[0], res.code.header);
  batch.add(dir / files[1], res.code.source);
  batch.add(dir / files[2], res.vectors_csv);
  batch.commit();

  const codegen::PrecisionReport& p = res.precision;
  const double scale = p.max_abs_output > 0.0 ? p.max_abs_output : 1.0;
  if (o.json) {
    std::cout << report::codegen_json(req, res, files).dump(2) << "\n";
  } else {
    std::cout << "wrote        " << (dir / files[0]).string() << ", " << files[1] << ", "
              << files[2] << "\n"
              << "controller   " << req.controller << " (" << codegen::to_string(res.kind) << ", "
              << res.loop << " loop), " << codegen::to_string(req.precision)
              << ", T = " << core::format_number(req.sample_period) << " s\n";
    if (res.choice) {
      std::cout << "realization  " << codegen::to_string(res.choice->chosen.kind) << " ("
                << res.choice->chosen.nstates() << " states); coefficient sensitivity in float:";
      for (const codegen::Sensitivity& s : res.float_sensitivity) {
        std::cout << " " << codegen::to_string(s.kind) << " "
                  << (s.available ? core::format_number(s.relative_error, 3)
                                  : std::string(core::kUndefinedText));
      }
      std::cout << "\n             float error over the vectors:";
      for (std::size_t i = 0; i < res.float_sensitivity.size(); ++i) {
        std::cout << " " << codegen::to_string(res.float_sensitivity[i].kind) << " "
                  << core::format_number(res.candidate_float_error[i], 3);
      }
      std::cout << "\n";
    }
    std::cout << "vectors      " << res.vectors.output.size()
              << " samples of the paper scenario (IAE " << core::format_number(res.iae) << ")\n"
              << "float error  max |u_float - u| " << core::format_number(p.float_max_abs_error, 3)
              << " (" << core::format_number(p.float_max_abs_error / scale, 3)
              << " of max |u|), bound "
              << (std::isfinite(p.float_bound) ? core::format_number(p.float_bound, 3)
                                               : std::string("not derived"))
              << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_codegen(CLI::App& app, std::function<int()>& run) {
  CLI::App* cmd = add_query_command<CodegenOptions>(
      app, run,
      {.name = "codegen",
       .description = "The controller as C99 for an ECU (NAME.h, NAME.c, NAME_vectors.csv): LTI "
                      "controllers, the paper's PID, the throttle PI or the whole cascade, with "
                      "test vectors from the paper's scenario",
       .files = "NAME.h, NAME.c and NAME_vectors.csv"},
      codegen_fields(), run_codegen);
  cmd->get_option("--out")->required();
  add_renamed_flag(*cmd, "--method", "--discretization");
}

}  // namespace hevctl::cli
