// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/parameter_box.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hevctl/core/format.h"

namespace hevctl::robust {

ParameterBox::ParameterBox(std::vector<std::string> names, std::vector<double> lo,
                           std::vector<double> hi)
    : names_(std::move(names)), lo_(std::move(lo)), hi_(std::move(hi)) {
  if (names_.size() != lo_.size() || names_.size() != hi_.size()) {
    throw std::invalid_argument("ParameterBox: " + std::to_string(names_.size()) + " names but " +
                                std::to_string(lo_.size()) + " lower and " +
                                std::to_string(hi_.size()) + " upper bounds");
  }
  if (names_.empty()) throw std::invalid_argument("ParameterBox: the box has no coordinate");
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i].empty()) {
      throw std::invalid_argument("ParameterBox: coordinate " + std::to_string(i) +
                                  " has an empty name");
    }
    if (std::find(names_.begin(), names_.begin() + static_cast<std::ptrdiff_t>(i), names_[i]) !=
        names_.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument("ParameterBox: the name '" + names_[i] + "' appears twice");
    }
    if (!std::isfinite(lo_[i]) || !std::isfinite(hi_[i]) || lo_[i] > hi_[i]) {
      throw std::invalid_argument("ParameterBox: '" + names_[i] + "' has the interval [" +
                                  core::format_value(lo_[i]) + ", " + core::format_value(hi_[i]) +
                                  "]; expected finite lo <= hi");
    }
  }
}

ParameterVector ParameterBox::center() const {
  ParameterVector c(dimension());
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = 0.5 * (lo_[i] + hi_[i]);
  return c;
}

ParameterVector ParameterBox::from_unit(const std::vector<double>& u) const {
  if (u.size() != dimension()) {
    throw std::invalid_argument("ParameterBox::from_unit: a point of dimension " +
                                std::to_string(u.size()) + " for a box of dimension " +
                                std::to_string(dimension()));
  }
  ParameterVector x(dimension());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = lo_[i] + u[i] * (hi_[i] - lo_[i]);
    x[i] = std::clamp(x[i], lo_[i], hi_[i]);  // rounding of lo + 1·(hi − lo)
  }
  return x;
}

bool ParameterBox::contains(const ParameterVector& x) const {
  if (x.size() != dimension()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(lo_[i] <= x[i] && x[i] <= hi_[i])) return false;
  }
  return true;
}

ParameterVector ParameterBox::clamp(ParameterVector x) const {
  for (std::size_t i = 0; i < x.size() && i < dimension(); ++i) {
    x[i] = std::clamp(x[i], lo_[i], hi_[i]);
  }
  return x;
}

std::size_t ParameterBox::index_of(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) {
    std::string list;
    for (const std::string& n : names_) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("ParameterBox: no coordinate '" + name + "'; the box has " + list);
  }
  return static_cast<std::size_t>(it - names_.begin());
}

std::uint64_t vertex_count(const ParameterBox& box) {
  if (box.dimension() >= 63) {
    throw std::invalid_argument("vertex_count: 2^" + std::to_string(box.dimension()) +
                                " vertices do not fit a 64-bit count");
  }
  return std::uint64_t{1} << box.dimension();
}

ParameterVector box_vertex(const ParameterBox& box, std::uint64_t index) {
  const std::uint64_t count = vertex_count(box);
  if (index >= count) {
    throw std::invalid_argument("box_vertex: index " + std::to_string(index) +
                                " is out of range for " + std::to_string(count) + " vertices");
  }
  ParameterVector x(box.dimension());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = ((index >> i) & 1U) != 0 ? box.upper()[i] : box.lower()[i];
  }
  return x;
}

std::vector<ParameterVector> box_vertices(const ParameterBox& box, std::uint64_t max_vertices) {
  const std::uint64_t count = vertex_count(box);
  if (count > max_vertices) {
    throw std::invalid_argument("box_vertices: the box of dimension " +
                                std::to_string(box.dimension()) + " has " + std::to_string(count) +
                                " vertices, more than the limit " + std::to_string(max_vertices));
  }
  std::vector<ParameterVector> out;
  out.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t k = 0; k < count; ++k) out.push_back(box_vertex(box, k));
  return out;
}

}  // namespace hevctl::robust
