// SPDX-License-Identifier: GPL-3.0-or-later
// The systems a command prints as JSON, read back by its tests: matrices as arrays of rows, a
// realization {"a", "b", "c", "d"} and a transfer function's coefficient lists, evaluated on
// the imaginary axis independently of lti (a complex LU solve, Horner's rule).
#pragma once

#include <complex>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace hevctl::test_support {

// A matrix from an array of rows ([] gives 0×0).
Eigen::MatrixXd json_matrix(const nlohmann::json& rows);

// C (jωI − A)⁻¹ B + D of a single-input single-output realization {"a", "b", "c", "d"}
// (arrays of rows; D alone when A is empty).
std::complex<double> realization_response(const nlohmann::json& realization, double w);

// num(jω)/den(jω) of coefficient lists, highest power first.
std::complex<double> polynomial_response(const nlohmann::json& num, const nlohmann::json& den,
                                         double w);

}  // namespace hevctl::test_support
