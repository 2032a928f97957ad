// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl codegen`: a controller as C99 for an ECU (docs/codegen.md): NAME.h, NAME.c and
// NAME_vectors.csv under --out, written together or not at all.
#include "hevctl/codegen/codegen.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/codegen_output.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {
namespace {

struct CodegenOptions {
  std::string controller;
  std::string sample_period;
  std::string method;  // empty: not given
  std::string prewarp;
  std::string precision = "double";
  std::string realization = "auto";
  std::string limits;
  std::string anti_windup;
  std::string name = "hevctl_controller";
  std::string out;
  double max_samples = core::kMaxCodegenVectorSamples;
  bool json = false;
};

double number_of(const std::string& text, const std::string& flag) {
  const std::optional<double> x = study::finite_number(text);
  if (!x) throw std::invalid_argument(flag + " '" + text + "': expected a finite number");
  return *x;
}

codegen::CodegenRequest request_of(const CodegenOptions& o) {
  codegen::CodegenRequest r;
  r.controller = o.controller;
  r.sample_period = number_of(o.sample_period, "--sample-period");
  if (!o.method.empty()) {
    lti::parse_c2d_method(o.method);  // the one error message for a bad name
    r.method = o.method;
  }
  if (!o.prewarp.empty()) {
    const double w = number_of(o.prewarp, "--prewarp");
    const double nyquist = std::numbers::pi / r.sample_period;
    if (!(w > 0.0) || !(w < nyquist)) {
      throw std::invalid_argument("--prewarp '" + o.prewarp + "': must be in (0, pi/T) = (0, " +
                                  core::format_number(nyquist, 9) + ") rad/s");
    }
    if (r.method.value_or("tustin") != "tustin") {
      throw std::invalid_argument("--prewarp " + o.prewarp +
                                  ": prewarping needs --discretization tustin, not " + *r.method);
    }
    r.prewarp = w;
  }
  r.precision = codegen::parse_precision(o.precision);
  if (o.realization != "auto") r.realization = codegen::parse_realization_kind(o.realization);
  if (!o.limits.empty()) {
    const std::size_t comma = o.limits.find(',');
    if (comma == std::string::npos) {
      throw std::invalid_argument("--limits '" + o.limits + "': expected LO,HI");
    }
    r.limits = std::make_pair(number_of(o.limits.substr(0, comma), "--limits LO"),
                              number_of(o.limits.substr(comma + 1), "--limits HI"));
  }
  if (!o.anti_windup.empty()) r.anti_windup = o.anti_windup;
  r.name = o.name;
  r.version = HEVCTL_VERSION;
  r.max_vector_samples = o.max_samples;
  return r;
}

int run_codegen(const CodegenOptions& o) {
  const codegen::CodegenRequest req = request_of(o);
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
  auto o = std::make_shared<CodegenOptions>();
  CLI::App* cmd = app.add_subcommand(
      "codegen",
      "The controller as C99 for an ECU (NAME.h, NAME.c, NAME_vectors.csv): LTI controllers, the "
      "paper's PID, the throttle PI or the whole cascade, with test vectors from the paper's "
      "scenario");
  cmd->add_option("--controller", o->controller,
                  "gain:K | paper:NAME | a transfer function | FILE.json from hinf/reduce --out | "
                  "pid | throttle-pi | cascade")
      ->required();
  cmd->add_option("--sample-period", o->sample_period, "T, s, in (0, 0.1]")->required();
  add_discretization_option(*cmd, o->method, "LTI controllers; default tustin");
  add_renamed_flag(*cmd, "--method", "--discretization");
  cmd->add_option("--prewarp", o->prewarp, "tustin: prewarp frequency W, rad/s, 0 < W < pi/T");
  cmd->add_option("--precision", o->precision, "double | float")->capture_default_str();
  cmd->add_option(
         "--realization", o->realization,
         "LTI controllers: auto (the least coefficient-sensitive) | state-space | modal | sos")
      ->capture_default_str();
  cmd->add_option("--limits", o->limits,
                  "LO,HI output limits in place of the loop's (not for cascade)");
  cmd->add_option("--anti-windup", o->anti_windup,
                  "LTI: auto | none | hanus | clamping; pid, throttle-pi: none | clamping | "
                  "back-calculation (not for cascade)");
  cmd->add_option("--name", o->name, "C prefix of the files, the type and the functions")
      ->capture_default_str();
  add_out_option(*cmd, o->out, "NAME.h, NAME.c and NAME_vectors.csv")->required();
  cmd->add_option("--max-samples", o->max_samples,
                  "the most test-vector samples (20 s / T + 1, about 50 bytes each; docs/cli.md, "
                  "Limits)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_json_flag(*cmd, o->json);
  cmd->callback([o, &run] {
    run = [o] {
      try {
        return run_codegen(*o);
      } catch (const study::NumericalSetupError& e) {
        throw NumericalFailure(e.what());
      }
    };
  });
}

}  // namespace hevctl::cli
