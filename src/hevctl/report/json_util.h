// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// JSON values of results: numbers (null for inf/NaN), lists, matrices and state-space
// realizations, shared by every command's output and by library users (find_package(hevctl)).

#include <cmath>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "hevctl/lti/state_space.h"

namespace hevctl::report {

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

/// One stage's wall time, for timings.json.
struct StageTime {
  std::string stage;
  double elapsed_s = 0.0;
};

/// timings.json: {"stages": [{"stage", "elapsed_s"}, ...]} and a newline. The one file under a
/// command's --out that holds wall time (every other file depends on the inputs alone).
inline std::string timings_json(const std::vector<StageTime>& stages) {
  nlohmann::json list = nlohmann::json::array();
  for (const StageTime& s : stages)
    list.push_back({{"stage", s.stage}, {"elapsed_s", s.elapsed_s}});
  return nlohmann::json{{"stages", list}}.dump(2) + "\n";
}

}  // namespace hevctl::report
