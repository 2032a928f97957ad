// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The figures of the commands that make data (report/command_figures.h), as every such command
// offers them: drawn under --out unless --no-figures; a missing gnuplot is a failure (exit 1)
// found before --out is created, so that it leaves nothing behind.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hevctl/study/figure.h"

namespace hevctl::cli {

/// Adds --no-figures to `cmd`.
void add_no_figures_flag(CLI::App& cmd, bool& no_figures);

/// True when the command draws (an --out and no --no-figures); then gnuplot must be there:
/// throws NumericalFailure naming the program otherwise. Call it before --out is created.
bool figures_wanted(const std::string& out, bool no_figures);

/// Renders `figures` into `out` with figures.html (report::write_command_figures), before the
/// command's other files are written; a gnuplot failure becomes a NumericalFailure.
void write_figures(const std::vector<study::Figure>& figures, const std::string& out,
                   const std::string& command);

}  // namespace hevctl::cli
