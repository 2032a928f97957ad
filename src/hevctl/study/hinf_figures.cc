// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/hinf_figures.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <utility>

#include "hevctl/lti/frequency.h"
#include "hevctl/lti/reduction.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/robust/hinf.h"
#include "hevctl/study/figure.h"

namespace hevctl::study {

namespace {

void check_grid(const Eigen::VectorXd& omega) {
  if (omega.size() == 0) throw std::invalid_argument("hinf figures: empty frequency grid");
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    if (!std::isfinite(omega(k)) || omega(k) < 0.0) {
      throw std::invalid_argument("hinf figures: frequency " + std::to_string(omega(k)) +
                                  " rad/s at index " + std::to_string(k) +
                                  " is not finite and >= 0");
    }
  }
}

// 20 log10 |G(jω)| (the only singular value of a SISO system), by polynomial evaluation.
std::vector<double> magnitude_db(const lti::TransferFunction& g, const Eigen::VectorXd& omega) {
  return to_std_vector(lti::bode(g, omega).magnitude_db);
}

// 20 log10 σ_max(G(jω)) of a state-space system.
std::vector<double> magnitude_db(const lti::StateSpace& g, const Eigen::VectorXd& omega) {
  const Eigen::MatrixXd sv = lti::singular_values(g, omega);
  std::vector<double> out(static_cast<std::size_t>(omega.size()));
  for (Eigen::Index k = 0; k < omega.size(); ++k)
    out[static_cast<std::size_t>(k)] = 20.0 * std::log10(sv(0, k));
  return out;
}

std::vector<double> negated(std::vector<double> v) {
  for (double& x : v) x = -x;
  return v;
}

}  // namespace

robust::MixsynWeights paper_weights() {
  return {plant::paper_transfer_function("W1"), plant::paper_transfer_function("W2"),
          plant::paper_transfer_function("W3")};
}

const FrequencySeries& FrequencyFigure::at(std::string_view name) const {
  for (const FrequencySeries& s : series) {
    if (s.name == name) return s;
  }
  std::string names;
  for (const FrequencySeries& s : series) names += (names.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("no series '" + std::string(name) + "'; the figure has " + names);
}

Eigen::VectorXd hinf_figure_frequencies() { return lti::logspace(-4.0, 4.0, 401); }

FrequencyFigure fig6c_singular_values(const Eigen::VectorXd& omega) {
  check_grid(omega);
  FrequencyFigure fig;
  fig.omega = to_std_vector(omega);
  const lti::TransferFunction w1 = plant::paper_transfer_function("W1");
  const lti::TransferFunction w3 = plant::paper_transfer_function("W3");
  fig.series.push_back({"G_N", "nominal plant, eq (28)",
                        magnitude_db(plant::paper_transfer_function("G_N"), omega)});
  fig.series.push_back({"G_L", "lower-limit plant, eq (29)",
                        magnitude_db(plant::paper_transfer_function("G_L"), omega)});
  fig.series.push_back({"G_U", "upper-limit plant, eq (30)",
                        magnitude_db(plant::paper_transfer_function("G_U"), omega)});
  // 1/W in dB is −(W in dB); evaluating W avoids the improper 1/W1.
  fig.series.push_back({"1/W1", "inverse performance weight, bound on S (eqs 53, 55)",
                        negated(magnitude_db(w1, omega))});
  fig.series.push_back({"1/W3", "inverse robustness weight, bound on T (eqs 53, 55)",
                        negated(magnitude_db(w3, omega))});
  return fig;
}

Fig17Data fig17_singular_values(const Eigen::VectorXd& omega) {
  check_grid(omega);
  Fig17Data out;
  const lti::TransferFunction g = plant::paper_transfer_function("G_N");
  const lti::TransferFunction c56 = plant::paper_transfer_function("C_hinf");
  const robust::HinfoptResult synthesis = robust::hinfopt(g, paper_weights());
  if (synthesis.status != robust::HinfStatus::kOk) {
    throw std::runtime_error("fig17: hinfopt on the paper's problem failed: " + synthesis.message);
  }
  out.ours = synthesis.controller;
  out.ours_vartheta = synthesis.vartheta;
  for (int order : {2, 1, 0}) out.reduced.push_back(lti::routh_table_reduction(c56, order).reduced);

  FrequencyFigure& fig = out.figure;
  fig.omega = to_std_vector(omega);
  fig.series.push_back({"C56", "H-infinity controller, eq (56)", magnitude_db(c56, omega)});
  fig.series.push_back({"C_ours", "our hinfopt controller (iteration 7 of 9, 8 states)",
                        magnitude_db(out.ours, omega)});
  const char* names[] = {"C_r2", "C_r1", "C_r0"};
  for (std::size_t i = 0; i < out.reduced.size(); ++i) {
    fig.series.push_back(
        {names[i],
         "Routh-table reduction of eq (56) to order " + std::to_string(2 - i) + " (Appendix)",
         magnitude_db(out.reduced[i], omega)});
  }
  const lti::StateSpace plant_ss = lti::ss(g);
  fig.series.push_back({"G_N*C56", "loop with eq (56)", magnitude_db(g * c56, omega)});
  fig.series.push_back({"G_N*C_ours", "loop with our controller",
                        magnitude_db(lti::series(out.ours, plant_ss), omega)});
  for (std::size_t i = 0; i < out.reduced.size(); ++i) {
    fig.series.push_back({std::string("G_N*") + names[i],
                          "loop with the order-" + std::to_string(2 - i) + " reduction",
                          magnitude_db(g * out.reduced[i], omega)});
  }

  // C_ours / C56 and its first-order fit k/(s + a).
  const lti::TransferFunction ours_tf = lti::tf(out.ours);
  const double dc_ratio = ours_tf.dcgain() / c56.dcgain();
  const bool one_more_pole = ours_tf.relative_degree() == c56.relative_degree() + 1;
  out.lag_gain = one_more_pole ? (ours_tf.num().leading() / ours_tf.den().leading()) /
                                     (c56.num().leading() / c56.den().leading())
                               : std::numeric_limits<double>::quiet_NaN();
  out.lag_pole = out.lag_gain / dc_ratio;
  out.lag_max_deviation_db = one_more_pole ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const std::complex<double> s(0.0, omega(k));
    const std::complex<double> ours = out.ours(s)(0, 0);
    const std::complex<double> paper = c56(s);
    out.ratio_db.push_back(20.0 * std::log10(std::abs(ours / paper)));
    if (one_more_pole) {
      const double lag_db = 20.0 * std::log10(std::abs(out.lag_gain / (s + out.lag_pole)));
      out.lag_max_deviation_db =
          std::max(out.lag_max_deviation_db, std::abs(out.ratio_db.back() - lag_db));
    }
  }
  return out;
}

}  // namespace hevctl::study
