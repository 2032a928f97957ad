// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/physical_box.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>

#include "hevctl/plant/linearize.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"

namespace hevctl::study {

std::string_view to_string(LumpedMode mode) { return core::name_of(kLumpedModeNames, mode); }

LumpedMode lumped_mode_from_string(std::string_view text) {
  return core::parse_name(kLumpedModeNames, text, "lumped J/B mode");
}

namespace {

const std::vector<std::string>& coordinate_names(LumpedMode mode) {
  static const std::vector<std::string> kDerivedNames = {"R_a",  "L_a",   "K_b",   "N",   "K_t",
                                                         "K_sp", "B_m",   "B_t",   "J_m", "J_g",
                                                         "m",    "gamma", "tau_e", "b_w", "r_tire"};
  static const std::vector<std::string> kPrintedNames = {
      "R_a", "L_a", "K_b", "N", "K_t", "K_sp", "J", "B", "m", "gamma", "tau_e", "b_w", "r_tire"};
  return mode == LumpedMode::kDerived ? kDerivedNames : kPrintedNames;
}

struct PointModel {
  plant::Parameters p;
  plant::LumpedMechanics jb;
};

PointModel point_model(LumpedMode mode, const robust::ParameterVector& x) {
  const std::vector<std::string>& names = coordinate_names(mode);
  if (x.size() != names.size()) {
    throw std::invalid_argument("physical_plant: a point of dimension " + std::to_string(x.size()) +
                                " for the " + std::string(to_string(mode)) + " box of dimension " +
                                std::to_string(names.size()));
  }
  PointModel pm{plant::nominal_parameters(), {0.0, 0.0}};
  double j = std::numeric_limits<double>::quiet_NaN();
  double b = j;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (names[i] == "J") {
      j = x[i];
    } else if (names[i] == "B") {
      b = x[i];
    } else {
      plant::set(pm.p, names[i], x[i]);
    }
  }
  pm.jb = mode == LumpedMode::kDerived ? plant::derived_lumped_mechanics(pm.p)
                                       : plant::LumpedMechanics{j, b};
  return pm;
}

}  // namespace

robust::ParameterBox physical_box(LumpedMode mode) {
  std::vector<std::string> names = coordinate_names(mode);
  std::vector<double> lo;
  std::vector<double> hi;
  const std::vector<plant::Parameter> table = plant::parameter_table();
  for (const std::string& name : names) {
    const auto row = std::find_if(table.begin(), table.end(),
                                  [&](const plant::Parameter& r) { return r.symbol == name; });
    if (row == table.end() || !row->interval) {
      throw std::logic_error("physical_box: Table 1 has no interval for " + name);
    }
    lo.push_back(row->interval->lo);
    hi.push_back(row->interval->hi);
  }
  return {std::move(names), std::move(lo), std::move(hi)};
}

lti::TransferFunction physical_plant(LumpedMode mode, const robust::ParameterVector& x) {
  const PointModel pm = point_model(mode, x);
  return plant::paper_plant_transfer_function(pm.p, pm.jb);
}

double closed_loop_spectral_abscissa(const lti::TransferFunction& plant,
                                     const lti::TransferFunction& controller) {
  const lti::TransferFunction loop = controller * plant;
  const lti::Polynomial characteristic = loop.den() + loop.num();
  double abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& r : characteristic.roots()) abscissa = std::max(abscissa, r.real());
  return abscissa;
}

PhysicalBoxResult physical_box_search(const lti::TransferFunction& controller,
                                      std::string controller_label,
                                      const PhysicalBoxOptions& options) {
  if (!controller.is_proper()) {
    throw std::invalid_argument("physical_box_search: the controller " + controller.to_string() +
                                " is improper");
  }
  PhysicalBoxResult r;
  r.controller_label = std::move(controller_label);
  r.controller = controller;
  r.mode = options.mode;
  r.box = physical_box(options.mode);
  robust::BoxSearchOptions search = options.search;
  search.sense = robust::SearchSense::kMaximize;
  std::atomic<bool> any_unstable{false};
  const LumpedMode mode = options.mode;
  r.search = robust::search_box(
      r.box,
      [&controller, &any_unstable, mode](const robust::ParameterVector& x) {
        const double a = closed_loop_spectral_abscissa(physical_plant(mode, x), controller);
        if (!(a < 0.0)) any_unstable.store(true, std::memory_order_relaxed);
        return a;
      },
      search);
  r.worst_spectral_abscissa = r.search.value;
  r.no_unstable_point_found = !any_unstable.load();
  r.worst_plant = physical_plant(mode, r.search.worst);
  const lti::TransferFunction loop = controller * r.worst_plant;
  r.worst_closed_loop_poles = (loop.den() + loop.num()).roots();
  std::sort(r.worst_closed_loop_poles.begin(), r.worst_closed_loop_poles.end(),
            [](const auto& a, const auto& b) {
              if (a.real() != b.real()) return a.real() > b.real();
              return a.imag() > b.imag();
            });
  r.worst_lumped = point_model(mode, r.search.worst).jb;
  const plant::Parameters nominal = plant::nominal_parameters();
  r.nominal_spectral_abscissa = closed_loop_spectral_abscissa(
      plant::paper_plant_transfer_function(nominal, plant::derived_lumped_mechanics(nominal)),
      controller);
  return r;
}

std::vector<PhysicalBoxResult> paper_physical_box_cases(const PhysicalBoxOptions& options) {
  std::vector<PhysicalBoxResult> out;
  // The labels spell the gains as the paper prints them (Sec. 5.3 Case 2, the Appendix).
  out.push_back(physical_box_search(
      lti::TransferFunction(plant::paper_value("kharitonov.case2.controller_gain")), "gain:1e-4",
      options));
  out.push_back(
      physical_box_search(lti::TransferFunction(plant::paper_value("routh_tables.reduced_gain")),
                          "gain:6.82e-5", options));
  out.push_back(
      physical_box_search(plant::paper_transfer_function("C_hinf"), "paper:C_hinf", options));
  return out;
}

}  // namespace hevctl::study
