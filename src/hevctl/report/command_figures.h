// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The commands' figures written under --out: the builders are study's
// (study/command_figures.h, data from the results); report only renders and writes them.

#include <filesystem>
#include <string>
#include <vector>

#include "hevctl/study/command_figures.h"
#include "hevctl/study/figure.h"

namespace hevctl::report {

/// Renders `figures` into `dir` (render_figures) and writes dir/figures.html (figures_html with
/// the render check), headed by `command`. Throws as render_figures.
std::vector<std::filesystem::path> write_command_figures(const std::vector<study::Figure>& figures,
                                                         const std::filesystem::path& dir,
                                                         const std::string& command);

}  // namespace hevctl::report
