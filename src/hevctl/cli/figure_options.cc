// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/cli/figure_options.h"

#include "hevctl/cli/commands.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/figures.h"

namespace hevctl::cli {

void add_no_figures_flag(CLI::App& cmd, bool& no_figures) {
  cmd.add_flag("--no-figures", no_figures,
               "with --out: skip the figures (fig-*.svg, .png, .csv and figures.html; no gnuplot "
               "needed)");
}

bool figures_wanted(const std::string& out, bool no_figures) {
  if (out.empty() || no_figures) return false;
  try {
    report::check_gnuplot();
  } catch (const report::RenderError& e) {
    throw NumericalFailure(std::string("figures: ") + e.what());
  }
  return true;
}

void write_figures(const std::vector<study::Figure>& figures, const std::string& out,
                   const std::string& command) {
  try {
    report::write_command_figures(figures, out, command);
  } catch (const report::RenderError& e) {
    throw NumericalFailure(std::string("figures: ") + e.what());
  }
}

}  // namespace hevctl::cli
