// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/test_support/json_systems.h"

#include <cstddef>

namespace hevctl::test_support {

Eigen::MatrixXd json_matrix(const nlohmann::json& rows) {
  const auto r = static_cast<Eigen::Index>(rows.size());
  const auto c = r > 0 ? static_cast<Eigen::Index>(rows[0].size()) : 0;
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index j = 0; j < c; ++j) {
      m(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].get<double>();
    }
  }
  return m;
}

std::complex<double> realization_response(const nlohmann::json& realization, double w) {
  const Eigen::MatrixXd a = json_matrix(realization.at("a"));
  const Eigen::MatrixXd b = json_matrix(realization.at("b"));
  const Eigen::MatrixXd c = json_matrix(realization.at("c"));
  const double d = realization.at("d")[0][0].get<double>();
  if (a.rows() == 0) return d;
  Eigen::MatrixXcd m = -a.cast<std::complex<double>>();
  m.diagonal().array() += std::complex<double>(0.0, w);
  const Eigen::MatrixXcd x = m.partialPivLu().solve(b.cast<std::complex<double>>());
  return (c.cast<std::complex<double>>() * x)(0, 0) + d;
}

std::complex<double> polynomial_response(const nlohmann::json& num, const nlohmann::json& den,
                                         double w) {
  auto eval = [w](const nlohmann::json& p) {
    std::complex<double> v = 0.0;
    for (const auto& c : p) v = v * std::complex<double>(0.0, w) + c.get<double>();
    return v;
  };
  return eval(num) / eval(den);
}

}  // namespace hevctl::test_support
