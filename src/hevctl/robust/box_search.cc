// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/box_search.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hevctl/robust/parallel.h"

namespace hevctl::robust {

std::string_view to_string(SearchStage stage) { return core::name_of(kSearchStageNames, stage); }

namespace {

// a strictly better than b in the sense; NaN is never better, anything beats NaN.
bool better(double a, double b, SearchSense sense) {
  if (std::isnan(a)) return false;
  if (std::isnan(b)) return true;
  return sense == SearchSense::kMaximize ? a > b : a < b;
}

void check_steps(const BoxSearchOptions& o) {
  if (!(o.initial_step > 0.0 && o.initial_step <= 1.0) ||
      !(o.min_step > 0.0 && o.min_step <= o.initial_step)) {
    std::ostringstream msg;
    msg << "box search: steps initial_step = " << o.initial_step << ", min_step = " << o.min_step
        << "; expected 0 < min_step <= initial_step <= 1";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

LocalSearchResult local_search(const ParameterBox& box,
                               const std::function<double(const ParameterVector&)>& f,
                               const ParameterVector& start, const BoxSearchOptions& options) {
  check_steps(options);
  if (!box.contains(start)) {
    throw std::invalid_argument("local_search: the start point is not inside the box");
  }
  LocalSearchResult r;
  r.x = start;
  r.value = f(r.x);
  r.evaluations = 1;
  double step = options.initial_step;
  const std::size_t d = box.dimension();
  while (step >= options.min_step && r.evaluations < options.max_evaluations_per_start) {
    ParameterVector best_x;
    double best_value = r.value;
    for (std::size_t i = 0; i < d && r.evaluations < options.max_evaluations_per_start; ++i) {
      const double width = box.upper()[i] - box.lower()[i];
      if (width == 0.0) continue;
      for (const double sign : {1.0, -1.0}) {
        ParameterVector y = r.x;
        y[i] = std::clamp(y[i] + sign * step * width, box.lower()[i], box.upper()[i]);
        if (y[i] == r.x[i]) continue;  // on the face already
        const double v = f(y);
        ++r.evaluations;
        if (better(v, best_value, options.sense)) {
          best_value = v;
          best_x = std::move(y);
        }
      }
    }
    if (best_x.empty()) {
      step *= 0.5;
    } else {
      r.x = std::move(best_x);
      r.value = best_value;
    }
  }
  r.final_step = step;
  return r;
}

BoxSearchResult search_box(const ParameterBox& box,
                           const std::function<double(const ParameterVector&)>& f,
                           const BoxSearchOptions& options) {
  check_steps(options);
  const std::uint64_t nvert = box.dimension() < 63 ? vertex_count(box) : 0;
  const bool do_vertices = options.vertices && nvert != 0 && nvert <= options.max_vertices;
  if (!do_vertices && options.samples == 0) {
    throw std::invalid_argument(
        "search_box: no vertices (disabled or 2^d above max_vertices) and no samples: nothing to "
        "search");
  }
  BoxSearchResult result;
  // Candidates in a fixed order: vertices, then samples.
  std::vector<ParameterVector> points;
  if (do_vertices) points = box_vertices(box, options.max_vertices);
  result.vertices_evaluated = points.size();
  if (options.samples > 0) {
    std::vector<ParameterVector> s = sample_box(box, options.scheme, options.samples, options.seed);
    result.samples_evaluated = s.size();
    points.insert(points.end(), std::make_move_iterator(s.begin()),
                  std::make_move_iterator(s.end()));
  }
  const std::vector<double> values = evaluate_points<double>(points, options.threads, f);
  result.evaluations = values.size();

  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return better(values[a], values[b], options.sense);
  });
  for (std::size_t i = 0; i < points.size(); ++i) {
    double& slot =
        i < result.vertices_evaluated ? result.best_vertex_value : result.best_sample_value;
    if (better(values[i], slot, options.sense)) slot = values[i];
  }
  result.worst = points[order.front()];
  result.value = values[order.front()];
  result.stage =
      order.front() < result.vertices_evaluated ? SearchStage::kVertex : SearchStage::kSample;

  // Stage 3 from the best distinct points.
  std::vector<ParameterVector> starts;
  for (std::size_t k = 0; k < order.size() && starts.size() < options.local_starts; ++k) {
    const ParameterVector& x = points[order[k]];
    if (std::isnan(values[order[k]])) break;
    if (std::find(starts.begin(), starts.end(), x) == starts.end()) starts.push_back(x);
  }
  std::vector<LocalSearchResult> local(starts.size());
  parallel_for(starts.size(), options.threads,
               [&](std::size_t k) { local[k] = local_search(box, f, starts[k], options); });
  for (const LocalSearchResult& l : local) {
    result.local_evaluations += l.evaluations;
    if (better(l.value, result.value, options.sense)) {
      result.value = l.value;
      result.worst = l.x;
      result.stage = SearchStage::kLocal;
    }
  }
  result.evaluations += result.local_evaluations;
  return result;
}

}  // namespace hevctl::robust
