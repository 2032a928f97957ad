// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The frequency-domain figures of the H-infinity design (Section 5.1 and the Appendix):
// Fig. 6(c), the singular values of the nominal and extreme plants against the inverse
// weights, and Fig. 17, the singular values of the H-infinity controller of eq (56), of ours
// (hinfopt, docs/hinf.md) and of the Routh-reduced controllers. Data only: report and cli plot.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/robust/hinf.h"

namespace hevctl::study {

/// One curve of a figure: σ_max(jω) in dB (20 log10), one value per frequency of the figure.
struct FrequencySeries {
  std::string name;         ///< short key, e.g. "G_N", "1/W1", "C_r2"
  std::string description;  ///< what it is, with the paper's equation
  std::vector<double> magnitude_db;
};

/// A figure: the common frequency grid (rad/s) and its curves.
struct FrequencyFigure {
  std::vector<double> omega;
  std::vector<FrequencySeries> series;
  /// The series called `name`; throws std::invalid_argument listing the names otherwise.
  const FrequencySeries& at(std::string_view name) const;
};

/// The grid both figures use by default: 401 points, 10^-4 to 10^4 rad/s (50 per decade),
/// covering W1's poles (0.0101, 0.99 rad/s), W3's corner (0.01, 100) and the plants' fastest
/// pole (about 660 rad/s).
Eigen::VectorXd hinf_figure_frequencies();

/// The mixed-sensitivity weights of Section 5.1 (eq 55): W1, W2, W3 from data/paper.toml.
robust::MixsynWeights paper_weights();

/// Fig. 6(c): G_N (eq 28), G_L (eq 29), G_U (eq 30), 1/W1 and 1/W3 (eq 55), each in dB.
/// Throws std::invalid_argument for an empty grid or a frequency that is not finite and >= 0.
FrequencyFigure fig6c_singular_values(const Eigen::VectorXd& omega = hinf_figure_frequencies());

/// Fig. 17 and the comparison of our controller with the paper's.
struct Fig17Data {
  /// Controllers: "C56" (eq 56), "C_ours" (hinfopt on eqs 28 and 55, the best iterate),
  /// "C_r2", "C_r1", "C_r0" (lti::routh_table_reduction of eq 56, the Appendix's method);
  /// and the loops with the nominal plant, "G_N*C56", "G_N*C_ours", "G_N*C_r2", ...
  FrequencyFigure figure;
  lti::StateSpace ours;  ///< our hinfopt controller (8 states)
  double ours_vartheta = 0.0;
  std::vector<lti::TransferFunction> reduced;  ///< orders 2, 1, 0 (in that order)
  /// |C_ours / C56| in dB on the grid, and |lag| of the first-order fit `lag` below.
  std::vector<double> ratio_db;
  /// The lag k/(s + a) with the ratio's DC value k/a and its high-frequency asymptote
  /// k = lim s C_ours(s)/C56(s): C_ours ≈ C56 · lag.
  double lag_gain = 0.0;
  double lag_pole = 0.0;
  /// max over the grid of | |C_ours| − |C56 · lag| | in dB.
  double lag_max_deviation_db = 0.0;
};
/// Fig. 17 on `omega`. Throws as fig6c_singular_values; std::runtime_error if our synthesis
/// fails (it does not on the paper's problem).
Fig17Data fig17_singular_values(const Eigen::VectorXd& omega = hinf_figure_frequencies());

}  // namespace hevctl::study
