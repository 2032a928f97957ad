// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// A figure as data: panels of labelled curves, with axis labels (units included) and the
// paper's figure number. Studies fill these; report renders them (gnuplot, CSV, HTML). Data
// only: nothing here knows about files or plotting programs.

#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace hevctl::study {

/// Degrees per radian: the figures draw angles (θ, β, phases) in degrees.
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

enum class SeriesStyle {
  kLine,    ///< solid line
  kDashed,  ///< dashed line (references, bounds, weights)
  kPoints,  ///< markers only
  kBoxes,   ///< histogram bars centred at x, height y
  kSteps,   ///< staircase (value held from x_i to x_{i+1})
};

/// One curve: x[i], y[i] (same length). An empty label keeps it out of the legend (e.g. the
/// 19 other samples of an uncertain family drawn in one colour).
struct FigureSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  SeriesStyle style = SeriesStyle::kLine;
  /// Colour slot (0-based, into report's palette); -1: the series' index in its panel.
  int color = -1;
};

/// One set of axes.
struct FigurePanel {
  std::string title;   ///< e.g. "(a) RM-1"; may be empty
  std::string xlabel;  ///< with the unit, e.g. "time t (s)"
  std::string ylabel;  ///< e.g. "speed V (m/s)"
  bool log_x = false;
  std::optional<std::pair<double, double>> x_range;  ///< autoscaled when empty
  /// Where the legend goes, in gnuplot's words ("bottom left"); empty: top right.
  std::string key_position;
  std::optional<std::pair<double, double>> y_range;  ///< autoscaled when empty
  std::vector<FigureSeries> series;
};

/// A figure: panels stacked vertically.
struct Figure {
  /// The file stem: "fig06c-singular-values", "fig13-uncertain-step-p", "mc-histograms-p".
  std::string id;
  /// The paper's figure number as printed ("6(c)", "13"); empty for studies beyond the paper.
  std::string paper_number;
  std::string title;
  /// What is drawn and how it was computed (and how it relates to the paper's figure).
  std::string caption;
  std::vector<FigurePanel> panels;
};

/// A figure to which the caller adds panels; `paper_number` is empty beyond the paper.
inline Figure make_figure(std::string id, std::string paper_number, std::string title,
                          std::string caption) {
  return {std::move(id), std::move(paper_number), std::move(title), std::move(caption), {}};
}

/// A curve (see FigureSeries for the colour slot).
inline FigureSeries make_series(std::string label, std::vector<double> x, std::vector<double> y,
                                SeriesStyle style = SeriesStyle::kLine, int color = -1) {
  return {std::move(label), std::move(x), std::move(y), style, color};
}

/// Axes with a title (may be empty) and labels with their units; log_x for a frequency axis.
inline FigurePanel make_panel(std::string title, std::string xlabel, std::string ylabel,
                              bool log_x = false) {
  return {std::move(title), std::move(xlabel), std::move(ylabel), log_x, {}, {}, {}, {}};
}

/// The values of a grid or a response (Eigen) as a series' x or y.
inline std::vector<double> to_std_vector(const Eigen::VectorXd& v) { return {v.begin(), v.end()}; }

}  // namespace hevctl::study
