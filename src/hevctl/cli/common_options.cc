// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/cli/common_options.h"

#include <filesystem>

#include "hevctl/report/atomic_file.h"

namespace hevctl::cli {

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

CLI::Option* add_discretization_option(CLI::App& cmd, std::string& method,
                                       const std::string& note) {
  return cmd.add_option("--discretization", method,
                        "c2d method: zoh | foh | tustin | matched | backward-euler (" + note + ")");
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
