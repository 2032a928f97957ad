// SPDX-License-Identifier: GPL-3.0-or-later
//
// A computed transfer function against one the paper prints, to the printed digits: the
// coefficients of tf.<name>.{num,den} in data/paper.toml with their significant-figure counts
// (tf.<name>.{num,den}_sig). Shared by paper_models_test and linearize_test.
#pragma once

#include <cmath>
#include <cstddef>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/paper_data.h"

namespace hevctl::plant::testing {

/// Half a unit in the last place of a number printed with `sig` significant figures; 0 for
/// exact (sig = 0) entries. This is the tolerance "to the printed digits".
inline double half_unit(double printed, int sig) {
  if (sig == 0 || printed == 0.0) return 0.0;
  const int exponent = static_cast<int>(std::floor(std::log10(std::abs(printed))));
  return 0.5 * std::pow(10.0, exponent - sig + 1);
}

/// Indices (highest power first) of the coefficients of `ours` that do not round to the printed
/// ones; a size mismatch is reported as index -1. Writes a table of every coefficient to `log`.
inline std::vector<int> mismatches(const std::vector<double>& ours,
                                   const std::vector<double>& printed,
                                   const std::vector<double>& sig, std::ostream& log) {
  if (ours.size() != printed.size() || sig.size() != printed.size()) return {-1};
  std::vector<int> bad;
  for (std::size_t k = 0; k < printed.size(); ++k) {
    const double tol = half_unit(printed[k], static_cast<int>(sig[k]));
    // The relative 1e-12 absorbs the rounding of exact products of decimal literals.
    const double diff = std::abs(ours[k] - printed[k]);
    const bool ok = diff <= tol + 1e-12 * std::abs(printed[k]);
    log << "  [" << k << "] ours " << ours[k] << " printed " << printed[k] << " +- " << tol
        << (ok ? "" : "   MISMATCH") << "\n";
    if (!ok) bad.push_back(static_cast<int>(k));
  }
  return bad;
}

/// The mismatching coefficients of a numerator and a denominator, and the table of all of them.
struct Comparison {
  std::vector<int> num, den;
  std::string log;
};

/// Compares the coefficients `num`, `den` with the published transfer function `name`.
inline Comparison compare_with_paper(const std::vector<double>& num, const std::vector<double>& den,
                                     const std::string& name) {
  std::ostringstream log;
  log.precision(8);
  Comparison c;
  log << name << " numerator:\n";
  c.num = mismatches(num, paper_array("tf." + name + ".num"),
                     paper_array("tf." + name + ".num_sig"), log);
  log << name << " denominator:\n";
  c.den = mismatches(den, paper_array("tf." + name + ".den"),
                     paper_array("tf." + name + ".den_sig"), log);
  c.log = log.str();
  return c;
}

/// Compares `ours` with the published transfer function `name`, coefficients as they are.
inline Comparison compare_with_paper(const lti::TransferFunction& ours, const std::string& name) {
  return compare_with_paper(ours.num().coefficients(), ours.den().coefficients(), name);
}

}  // namespace hevctl::plant::testing
