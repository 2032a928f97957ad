// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string_view>

#include "hevctl/core/name_table.h"
#include "hevctl/robust/parameter_box.h"
#include "hevctl/robust/sampling.h"

namespace hevctl::robust {

/// Whether the worst case of a box search is the largest or the smallest value of f.
enum class SearchSense { kMaximize, kMinimize };

/// The three stages of search_box(), each optional.
struct BoxSearchOptions {
  SearchSense sense = SearchSense::kMaximize;
  /// Stage 1: evaluate all 2^d vertices when 2^d <= max_vertices (skipped otherwise).
  bool vertices = true;
  std::uint64_t max_vertices = std::uint64_t{1} << 16;
  /// Stage 2: `samples` points of the box by `scheme` (seed for uniform/LHS); 0 skips it.
  SamplingScheme scheme = SamplingScheme::kSobol;
  std::size_t samples = 1024;
  std::uint64_t seed = 1;
  /// Stage 3: a compass search (local_search) from each of the `local_starts` best points of
  /// stages 1–2 (distinct points, best first; 0 skips it).
  std::size_t local_starts = 4;
  /// Compass step, as a fraction of each coordinate's width: starts at initial_step, halves on
  /// every unsuccessful poll, stops below min_step.
  double initial_step = 0.25;
  double min_step = 1e-6;
  std::size_t max_evaluations_per_start = 4000;
  /// Workers for stages 1–3 (0 = all cores); the result does not depend on it.
  unsigned threads = 0;
};

enum class SearchStage { kVertex, kSample, kLocal };
inline constexpr core::NameTable<SearchStage, 3> kSearchStageNames = {{
    {SearchStage::kVertex, "vertex"},
    {SearchStage::kSample, "sample"},
    {SearchStage::kLocal, "local"},
}};
std::string_view to_string(SearchStage stage);

/// The worst point found and how it was found.
struct BoxSearchResult {
  ParameterVector worst;                                    ///< in the box's coordinate order
  double value = std::numeric_limits<double>::quiet_NaN();  ///< f(worst)
  SearchStage stage = SearchStage::kVertex;                 ///< the stage that found it
  double best_vertex_value = std::numeric_limits<double>::quiet_NaN();  ///< NaN when skipped
  double best_sample_value = std::numeric_limits<double>::quiet_NaN();  ///< NaN when skipped
  std::size_t vertices_evaluated = 0;
  std::size_t samples_evaluated = 0;
  std::size_t local_evaluations = 0;
  std::size_t evaluations = 0;  ///< total calls of f
};

/// The result of one compass search.
struct LocalSearchResult {
  ParameterVector x;
  double value = std::numeric_limits<double>::quiet_NaN();
  std::size_t evaluations = 0;
  double final_step = 0.0;  ///< the step (fraction of width) when it stopped
};

/// Compass (coordinate pattern) search inside the box (Kolda, Lewis & Torczon, "Optimization by
/// direct search: new perspectives on some classical and modern methods", SIAM Review 45, 2003,
/// Algorithm 3.2): from x, poll x ± Δ·w_i e_i for every coordinate i (w_i = hi_i − lo_i; polls are
/// clamped into the box, so faces and vertices are reachable), move to the best poll if it
/// improves on f(x), else halve Δ; stop when Δ < min_step or after max_evaluations_per_start
/// calls. Converges to a point where no coordinate move of size min_step improves (a local
/// optimum of a smooth f, or a KKT point on a face). Deterministic; serial. Non-finite values
/// (NaN) never count as an improvement. Throws std::invalid_argument for a start outside the box
/// or bad steps.
LocalSearchResult local_search(const ParameterBox& box,
                               const std::function<double(const ParameterVector&)>& f,
                               const ParameterVector& start, const BoxSearchOptions& options = {});

/// The worst case of f over the box: stage 1 all vertices, stage 2 samples, stage 3 compass
/// searches from the best points so far (see BoxSearchOptions). f must be a pure function of
/// its argument (it is called from several threads at once); ties are broken by the earliest
/// point (vertex order, then sample order, then start order), so the result is identical for any
/// thread count. It is a search, not a proof: the reported value bounds the true worst case from
/// the inside. Throws std::invalid_argument when every stage is disabled, and rethrows what f
/// throws.
BoxSearchResult search_box(const ParameterBox& box,
                           const std::function<double(const ParameterVector&)>& f,
                           const BoxSearchOptions& options = {});

}  // namespace hevctl::robust
