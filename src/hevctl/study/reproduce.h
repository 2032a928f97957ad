// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// `hevctl reproduce`: every number of the paper that the existing studies compute, the paper's
// printed value beside ours, with a status (study::compare_to_printed) and, where they differ,
// the reason (docs/paper-notes.md and the docs of each study). Data in, data out: nothing here
// prints or writes files.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "hevctl/study/comparison.h"
#include "hevctl/study/figure.h"

namespace hevctl::study {

/// A closed range of our values, e.g. over the Monte Carlo samples of Table 7 "Uncertain".
struct ValueRange {
  double min = 0.0;
  double max = 0.0;
};

/// Our value of an entry: a number, a [min, max] range, a verdict, or coefficients (highest
/// power first); monostate when the study produced none.
using ReproduceValue = std::variant<std::monostate, double, ValueRange, bool, std::vector<double>>;

/// One line of the reproduction report.
struct ReproduceEntry {
  std::string id;     ///< e.g. "table7.P.nominal.GM" (dotted; the first part names the section)
  std::string paper;  ///< the paper's value as printed ("29.9", "[1.7, 34.7]", "true"); "" if none
  ReproduceValue ours;
  std::string unit;  ///< "dB", "deg", "s", "%", "m", "m^2/s", "1", ...
  ComparisonStatus status = ComparisonStatus::kNotComparable;
  std::string note;  ///< what was computed and, when it differs, why
};

/// What to run.
struct ReproduceOptions {
  /// Only entries whose id starts with this prefix (and only the stages that can produce one);
  /// empty: everything.
  std::string only;
  std::size_t monte_carlo_samples = 20;  ///< Table 7 "Uncertain" (the paper's 20)
  std::uint64_t monte_carlo_seed = 1;
  unsigned threads = 0;  ///< for the Monte Carlo and the nonlinear runs; 0 = all cores
                         ///< (results do not depend on it)
  /// The Monte Carlo beyond the paper (histograms, montecarlo.* entries): 1,000 samples by
  /// default, 10,000 with `hevctl reproduce --full`.
  std::size_t large_monte_carlo_samples = 1000;
  /// The nonlinear Monte Carlo of Table 7's controllers (nonlinear.*.mc entries): 200 samples
  /// per controller by default, 1,000 with `hevctl reproduce --full`.
  std::size_t nonlinear_monte_carlo_samples = 200;
  /// The standard cycles' runs (cycles.* entries) cover the first `cycle_seconds` of each
  /// cycle; 0 (the default): the whole cycles. Tests shorten them.
  double cycle_seconds = 0.0;
  /// Build the figures (the stages that produce only figures are skipped when false).
  bool figures = true;
};

/// Called before each stage that runs: (1-based index, number of stages to run, stage name).
using ReproduceProgress = std::function<void(std::size_t, std::size_t, std::string_view)>;

/// The wall time of one stage (not part of the entries, so that reruns compare equal).
struct StageTiming {
  std::string name;
  double elapsed_s = 0.0;
};

struct ReproduceResult {
  std::vector<ReproduceEntry> entries;
  /// The paper's figures (6c, 7-17) and those of the studies beyond it, in stage order.
  std::vector<Figure> figures;
  std::vector<StageTiming> timings;
  /// The modelling choices behind the numbers: (key, sentence).
  std::vector<std::pair<std::string, std::string>> assumptions;
};

/// The stage names in run order ("eq17-28 transfer functions", "table7 nominal", ...).
std::vector<std::string> reproduce_stage_names();

/// Throws std::invalid_argument quoting `only` and the stages' id prefixes ("eq17.",
/// "table7.", ...) when a non-empty `only` selects no stage: a stage is selected when `only` is
/// a prefix of one of its id prefixes or starts with one.
void check_reproduce_selection(std::string_view only);

/// Runs the stages selected by options.only, in order (check_reproduce_selection first). A stage
/// whose study throws makes this throw std::runtime_error naming the stage and the study's
/// message.
ReproduceResult reproduce(const ReproduceOptions& options, const ReproduceProgress& progress = {});

/// reproduce(options, progress).entries.
std::vector<ReproduceEntry> reproduce_entries(const ReproduceOptions& options,
                                              const ReproduceProgress& progress = {});

/// The paper's value formatted as printed: `significant` digits (0: shortest round-trip form),
/// exponents without '+' or leading zeros ("1.82e4", "6.82e-5", "689.7").
std::string printed_number(double value, int significant = 0);

/// Our value as text for tables ("29.885", "[0, 6.55]", "true", "[1, 689.619]"; "" for none).
std::string format_value(const ReproduceValue& value, int significant = 6);

}  // namespace hevctl::study
