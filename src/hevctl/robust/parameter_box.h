// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hevctl::robust {

/// A point of a parameter box: one value per box coordinate, in the box's order.
using ParameterVector = std::vector<double>;

/// An axis-aligned box ∏ [lo_i, hi_i] of named real parameters: the uncertainty set of a
/// robustness study. Generic: the names are labels only; a callable maps a ParameterVector to
/// whatever is studied (a polynomial, a system, a metric). A degenerate interval lo_i = hi_i is
/// allowed (a parameter held fixed).
class ParameterBox {
 public:
  /// Throws std::invalid_argument, naming the coordinate and quoting its values, when the three
  /// vectors differ in length, the box is empty (no coordinate), a name is empty or repeated, or
  /// a bound is not finite or lo_i > hi_i.
  ParameterBox(std::vector<std::string> names, std::vector<double> lo, std::vector<double> hi);

  std::size_t dimension() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& lower() const { return lo_; }
  const std::vector<double>& upper() const { return hi_; }
  /// (lo + hi)/2 per coordinate.
  ParameterVector center() const;
  /// lo + u (hi − lo) per coordinate, u in the unit cube [0, 1]^d. Throws std::invalid_argument
  /// when u has the wrong length.
  ParameterVector from_unit(const std::vector<double>& u) const;
  /// True when x has the box's dimension and lo_i <= x_i <= hi_i for every i.
  bool contains(const ParameterVector& x) const;
  /// x with each coordinate clamped into [lo_i, hi_i] (x must have the box's dimension).
  ParameterVector clamp(ParameterVector x) const;
  /// The index of `name`; throws std::invalid_argument listing the names when absent.
  std::size_t index_of(const std::string& name) const;

 private:
  std::vector<std::string> names_;
  std::vector<double> lo_;
  std::vector<double> hi_;
};

/// The number of vertices, 2^d. Throws std::invalid_argument for d >= 63.
std::uint64_t vertex_count(const ParameterBox& box);

/// Vertex number `index` in [0, 2^d): coordinate i is hi_i when bit i of `index` is set, lo_i
/// otherwise (vertex 0 is the lower corner, 2^d − 1 the upper). Throws std::invalid_argument for
/// an index out of range.
ParameterVector box_vertex(const ParameterBox& box, std::uint64_t index);

/// All 2^d vertices in index order (box_vertex). Throws std::invalid_argument when 2^d exceeds
/// `max_vertices` (memory guard; the default allows d <= 20).
std::vector<ParameterVector> box_vertices(const ParameterBox& box,
                                          std::uint64_t max_vertices = std::uint64_t{1} << 20);

}  // namespace hevctl::robust
