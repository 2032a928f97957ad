// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Figures as files: each study::Figure as CSV data (figure_csv), as a gnuplot script
// (gnuplot_script: SVG and PNG through gnuplot's svg and pngcairo terminals), and rendered
// into a directory by one gnuplot process (render_figures), every file atomically.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/study/figure.h"

namespace hevctl::report {

/// gnuplot is missing or failed (not bad user input: the CLI reports it as a failure, exit 1).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The figure's data, long form: header `panel,series,x,y`, one row per point; panel is
/// 1-based, series its label (or "series K" when unlabelled); numbers in the shortest form
/// that reads back to the same double; non-finite values as nan/inf/-inf.
std::string figure_csv(const study::Figure& figure);

struct RenderOptions {
  std::string gnuplot = "gnuplot";  ///< program name (looked up on PATH) or path
  bool png = true;                  ///< also a PNG beside each SVG
  int width = 800;                  ///< pixels
  int panel_height = 330;           ///< pixels per panel
};

/// A self-contained gnuplot script (the data inline as datablocks) that writes the figure to
/// `svg` and, when options.png, to `png`. Non-finite points are left out of the plot (they
/// stay in the CSV). Throws std::invalid_argument for a figure without panels or a series
/// whose x and y differ in length.
std::string gnuplot_script(const study::Figure& figure, const std::filesystem::path& svg,
                           const std::filesystem::path& png, const RenderOptions& options = {});

/// Throws RenderError naming `options.gnuplot` when it cannot be run: neither an executable
/// file (a name with a '/') nor found as one in a directory of PATH. A command that draws
/// calls this before it creates --out, so that a missing gnuplot leaves nothing behind.
void check_gnuplot(const RenderOptions& options = {});

/// `s` with &, <, > and " escaped for HTML text and attribute values.
std::string html_escape(std::string_view s);

/// The script of the render check: once the page has loaded, the element #render-check gets
/// data-loaded (images that loaded) and data-total (images on the page), and a line of text
/// that names `rerun` when some are missing. Headless Chromium reads it (the CLI tests).
std::string render_check_script(const std::string& rerun);

/// A self-contained HTML page showing `figures` (each as `image_prefix` + id + ".svg", with its
/// title, caption and links to its CSV and PNG) under the heading `title`, with the render
/// check; `rerun` is the command that regenerates them.
std::string figures_html(const std::string& title, const std::vector<study::Figure>& figures,
                         const std::string& rerun, const std::string& image_prefix = "");

/// Writes DIR/<id>.svg, DIR/<id>.png (options.png) and DIR/<id>.csv for every figure. All
/// images are first rendered by one gnuplot run into a private temporary directory inside DIR;
/// only when every one of them exists are they renamed into place and the CSVs written (each
/// atomically). Throws RenderError (gnuplot not found, its exit status and last message, a
/// missing output) leaving DIR as it was, OutputError when DIR cannot be written.
/// Returns the paths written.
std::vector<std::filesystem::path> render_figures(const std::vector<study::Figure>& figures,
                                                  const std::filesystem::path& dir,
                                                  const RenderOptions& options = {});

}  // namespace hevctl::report
