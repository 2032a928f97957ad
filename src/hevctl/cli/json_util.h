// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <complex>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "hevctl/lti/state_space.h"

namespace hevctl::cli {

/// A number for JSON: non-finite values (inf, NaN) become null, never a bare NaN.
inline nlohmann::json number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

/// [[re, im], ...]
inline nlohmann::json complex_list(const std::vector<std::complex<double>>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : values) out.push_back({number(v.real()), number(v.imag())});
  return out;
}

inline nlohmann::json number_list(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(number(v));
  return out;
}

/// A matrix as an array of row arrays (non-finite entries null).
inline nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(number(m(i, j)));
    rows.push_back(std::move(row));
  }
  return rows;
}

/// The "realization" of a controller file: {"a", "b", "c", "d", "order", "form"}, with form
/// "balanced" (lti::balanced_realization) or "as-synthesized" (the state space the synthesis
/// or reduction produced).
inline nlohmann::json realization_json(const lti::StateSpace& sys, const char* form) {
  return {{"a", matrix_json(sys.a())}, {"b", matrix_json(sys.b())}, {"c", matrix_json(sys.c())},
          {"d", matrix_json(sys.d())}, {"order", sys.nstates()},    {"form", form}};
}

}  // namespace hevctl::cli
