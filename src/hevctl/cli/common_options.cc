// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/cli/common_options.h"

#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/core/format.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/study/scenario.h"

namespace hevctl::cli {

CLI::App* add_command(CLI::App& app, std::function<int()>& run, const std::string& name,
                      const std::string& description, std::function<int(const CLI::App&)> action) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->callback([cmd, &run, action = std::move(action)] {
    run = [cmd, action] {
      try {
        return action(*cmd);
      } catch (const study::NumericalSetupError& e) {
        throw NumericalFailure(e.what());
      }
    };
  });
  return cmd;
}

CLI::Option* add_output_options(CLI::App& cmd, OutputOptions& output, const std::string& files,
                                Figures figures) {
  add_json_flag(cmd, output.json);
  CLI::Option* out = add_out_option(cmd, output.out, files);
  if (figures == Figures::kUnlessNoFigures) add_no_figures_flag(cmd, output.no_figures);
  return out;
}

void add_json_flag(CLI::App& cmd, bool& json) {
  cmd.add_flag("--json", json, "machine-readable JSON on stdout");
}

CLI::Option* add_out_option(CLI::App& cmd, std::string& out, const std::string& files) {
  return cmd.add_option("--out", out,
                        "write " + files +
                            " under this directory (created if needed), atomically: all of them "
                            "or none, and nothing on bad input");
}

void write_out_files(const std::string& out,
                     const std::vector<std::pair<std::string, std::string>>& files) {
  if (out.empty()) return;
  report::prepare_output_directory(out);
  report::FileBatch batch;
  for (const auto& [name, contents] : files) batch.add(std::filesystem::path(out) / name, contents);
  batch.commit();
}

CLI::Option* add_threads_option(CLI::App& cmd, unsigned& threads) {
  return cmd
      .add_option("--threads", threads,
                  "worker threads (0 = all cores; the results do not depend on it)")
      ->capture_default_str();
}

CLI::Option* add_seed_option(CLI::App& cmd, std::uint64_t& seed) {
  return cmd
      .add_option("--seed", seed,
                  "seed of every random draw (non-negative integer; the same seed gives the same "
                  "bytes)")
      ->capture_default_str();
}

double checked_prewarp(double prewarp, std::optional<lti::C2dMethod> method, double sample_period) {
  const lti::C2dMethod m = method.value_or(lti::C2dMethod::kTustin);
  if (m != lti::C2dMethod::kTustin) {
    throw std::invalid_argument("--prewarp " + core::format_value(prewarp) +
                                ": prewarping needs --discretization tustin, not " +
                                std::string(lti::to_string(m)));
  }
  const double nyquist = std::numbers::pi / sample_period;
  if (!(prewarp > 0.0) || !(prewarp < nyquist)) {
    throw std::invalid_argument("--prewarp '" + core::format_value(prewarp) +
                                "': must be in (0, pi/T) = (0, " + core::format_number(nyquist, 9) +
                                ") rad/s for --sample-period " + core::format_value(sample_period));
  }
  return prewarp;
}

CLI::Option* add_config_option(CLI::App& cmd, std::string& config) {
  return cmd.add_option("--config", config,
                        "TOML file of the command's options (docs/cli.md); flags given beside it "
                        "override its keys");
}

void add_renamed_flag(CLI::App& cmd, const std::string& old_name, const std::string& new_name) {
  cmd.add_option(old_name)
      ->description("renamed to " + new_name)
      ->group("Renamed flags")
      ->check(CLI::Validator(
          [old_name, new_name](std::string&) {
            return "renamed: use " + new_name + " (" + old_name + " is not taken any more)";
          },
          ""));
}

}  // namespace hevctl::cli
