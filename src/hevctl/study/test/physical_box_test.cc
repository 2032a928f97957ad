// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/physical_box.h"

#include <vector>

#include <gtest/gtest.h>

#include "hevctl/plant/linearize.h"
#include "hevctl/robust/sampling.h"

namespace hevctl::study {
namespace {

TEST(PhysicalBox, CoordinatesAreTheParametersOfEq16TimesEq27) {
  EXPECT_EQ(physical_box(LumpedMode::kDerived).dimension(), 15U);
  EXPECT_EQ(physical_box(LumpedMode::kPrinted).dimension(), 13U);
  const robust::ParameterBox printed = physical_box(LumpedMode::kPrinted);
  EXPECT_EQ(printed.lower()[printed.index_of("J")], 0.009);  // Table 1's printed J row
  EXPECT_EQ(printed.upper()[printed.index_of("B")], 1.443);
  EXPECT_THROW((void)physical_plant(LumpedMode::kDerived, {1.0}), std::invalid_argument);
}

// The printed-J/B box's lower corner is eq (29)'s parameter column except for mu, alpha, F_i, R_af
// and R_p, which stay nominal in the box: the first two reach eq (27) only through linmod's
// one-sided perturbation δ = 1e-5 of the smooth low-speed fades (VehicleOptions::v_eps), a
// relative effect of ~1e-5 on the constant term (200.015 vs 200.013), so agreement to 1e-4.
TEST(PhysicalBox, LowerCornerOfThePrintedBoxIsEq29) {
  const robust::ParameterBox box = physical_box(LumpedMode::kPrinted);
  const lti::TransferFunction g = physical_plant(LumpedMode::kPrinted, box.lower());
  const lti::TransferFunction gl = plant::paper_plant_transfer_function(plant::TableColumn::kLower);
  const std::vector<double> a = g.normalized().den().coefficients();
  const std::vector<double> b = gl.normalized().den().coefficients();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-4 * b[k]) << k;
  EXPECT_NEAR(g.num().coefficients().back(), gl.num().coefficients().back(),
              1e-9 * gl.num().coefficients().back());
}

// The search is an inner bound: its worst value is at least the nominal one and at least every
// value of an independent uniform sample (seed 99) of the same box.
TEST(PhysicalBox, SearchDominatesNominalAndRandomSamples) {
  PhysicalBoxOptions o;
  o.search.samples = 256;
  o.search.local_starts = 2;
  const lti::TransferFunction c(1e-4);
  const PhysicalBoxResult r = physical_box_search(c, "gain:1e-4", o);
  EXPECT_GE(r.worst_spectral_abscissa, r.nominal_spectral_abscissa);
  EXPECT_TRUE(r.box.contains(r.search.worst));
  for (const auto& x : robust::sample_box(r.box, robust::SamplingScheme::kUniform, 200, 99)) {
    EXPECT_LE(closed_loop_spectral_abscissa(physical_plant(o.mode, x), c),
              r.worst_spectral_abscissa);
  }
  EXPECT_EQ(r.search.vertices_evaluated, 1U << 15);
  // The worst poles certify the value.
  EXPECT_DOUBLE_EQ(r.worst_closed_loop_poles.front().real(), r.worst_spectral_abscissa);
}

}  // namespace
}  // namespace hevctl::study
