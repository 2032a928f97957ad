// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// What `hevctl reproduce --out DIR` writes (and the Python hevctl.reproduce): results.json,
// timings.json, report.md, report.html, tables/<section>.csv and, with figures, figures/.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "hevctl/study/reproduce.h"

namespace hevctl::report {

/// A stage of the reproduction or the figures' rendering failed (a numerical outcome for the
/// CLI: exit 1). The message names it.
class ReproduceFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What was written: the result (results.json is reproduce_results_json of it) and the
/// rendering's wall time.
struct ReproduceOutput {
  study::ReproduceResult result;
  double figures_s = 0.0;  ///< wall time of the rendering (gnuplot), s
};

/// Validates options.only (std::invalid_argument "--only: ..."), prepares `dir` (and tables/,
/// figures/ when options.figures), runs study::reproduce, renders the figures, and writes
/// every file atomically. Throws ReproduceFailure when a stage or the rendering fails.
/// `version` is the hevctl version results.json records; `rendering`, when given, is called
/// with the number of figures before gnuplot renders them (the CLI's progress line).
ReproduceOutput write_reproduce_output(const std::filesystem::path& dir,
                                       const study::ReproduceOptions& options,
                                       const std::string& version,
                                       const study::ReproduceProgress& progress = {},
                                       const std::function<void(std::size_t)>& rendering = {});

}  // namespace hevctl::report
