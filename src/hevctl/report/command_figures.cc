// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/command_figures.h"

#include "hevctl/report/atomic_file.h"
#include "hevctl/report/figures.h"

namespace hevctl::report {

std::vector<std::filesystem::path> write_command_figures(const std::vector<study::Figure>& figures,
                                                         const std::filesystem::path& dir,
                                                         const std::string& command) {
  std::vector<std::filesystem::path> written = render_figures(figures, dir);
  const std::filesystem::path page = dir / "figures.html";
  write_file_atomic(page, figures_html(command + ": figures", figures, command));
  written.push_back(page);
  return written;
}

}  // namespace hevctl::report
