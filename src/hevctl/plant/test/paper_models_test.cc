// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/paper_models.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/plant/test/printed_digits.h"

namespace hevctl::plant {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

using testing::compare_with_paper;
using testing::Comparison;
using testing::mismatches;

using Indices = std::vector<int>;

// V(s)/θ(s) of the vehicle, eqs (18)–(20), (25), linearized as Simulink's linmod does at the
// origin (V = 0, θ = 0, F_e = 0) with its default one-sided perturbation δ = 1e-5: the engine
// map's slope d(γ√θ)/dθ, infinite at θ = 0, becomes γ√δ/δ = γ/√δ; drag 2αV vanishes at V = 0 and
// the grade and rolling forces are constant. (DESIGN.md: this is how eq 27 arises.)
//   V/θ = (γ / (√δ m τe)) / ((s + 1/τe)(s + b_w/(r_tire m)))
lti::TransferFunction vehicle_linmod_at_origin(const Parameters& p) {
  const double delta = 1e-5;
  const double gain = p.gamma / std::sqrt(delta) / (p.m * p.tau_e);
  return lti::TransferFunction(
      lti::Polynomial{gain},
      lti::Polynomial{1.0, 1.0 / p.tau_e} * lti::Polynomial{1.0, p.b_w / (p.r_tire * p.m)});
}

TEST(EtcsTransferFunction, NominalHandCalculation) {
  // Reference: eq (16) at Table 1 nominal, by hand: L_a J = 0.003·0.021 = 6.3e-5,
  // N K_t/(L_a J) = 0.4/6.3e-5 = 6349.206, (R_a J + B L_a)/(L_a J) = 0.043446/6.3e-5 = 689.619,
  // (R_a B + N² K_t K_b + 2 K_sp L_a)/(L_a J) = 1.1424/6.3e-5 = 18133.33,
  // 2 K_sp R_a/(L_a J) = 1.6/6.3e-5 = 25396.83. Tolerance: the 7 digits written here.
  const lti::TransferFunction g = etcs_transfer_function(nominal_parameters());
  ASSERT_EQ(g.num().degree(), 0);
  ASSERT_EQ(g.den().degree(), 3);
  EXPECT_NEAR(g.num().coefficient(0), 6349.206, 5e-4);
  EXPECT_EQ(g.den().coefficient(3), 1.0);
  EXPECT_NEAR(g.den().coefficient(2), 689.6190, 5e-5);
  EXPECT_NEAR(g.den().coefficient(1), 18133.33, 5e-3);
  EXPECT_NEAR(g.den().coefficient(0), 25396.83, 5e-3);
}

TEST(EtcsTransferFunction, ReproducesEq17GainAndConstantTerm) {
  // Eq (17) prints 6349 (4 s.f.) and 2.54e4 (3 s.f.).
  const lti::TransferFunction g = etcs_transfer_function(nominal_parameters());
  EXPECT_NEAR(g.num().coefficient(0), 6349.0, 0.5);
  EXPECT_NEAR(g.den().coefficient(0), 2.54e4, 50.0);
}

// DISCREPANCY with the paper (documented, not bent): eq (16) at the Table 1 nominal values does
// not round to two of eq (17)'s printed coefficients.
//   s² coefficient: ours 689.619 → 689.6 at 4 s.f.; printed 689.7 (off by 0.081, 1.2e-4 rel.)
//   s  coefficient: ours 18133.3 → 1.81e4 at 3 s.f.; printed 1.82e4 (off by 66.7, 3.7e-3 rel.)
// No single Table 1 parameter explains both within Table 1's own digits (a search over ±20 %
// of each one finds only B_m ∈ [0.03004, 0.03017] instead of 0.03).
TEST(EtcsTransferFunction, Eq17DiscrepancyInTwoCoefficients) {
  const lti::TransferFunction g = etcs_transfer_function(nominal_parameters());
  std::ostringstream log;
  const Indices bad = mismatches(g.den().coefficients(), paper_array("tf.G_ETCS.den"),
                                 paper_array("tf.G_ETCS.den_sig"), log);
  EXPECT_EQ(bad, (Indices{1, 2})) << log.str();  // s² and s¹ (highest power first)
  const double a2 = g.den().coefficient(2), a1 = g.den().coefficient(1);
  EXPECT_NEAR(689.7 - a2, 0.081, 5e-4);
  EXPECT_NEAR(1.82e4 - a1, 66.7, 0.05);
  EXPECT_LT(std::abs(689.7 - a2) / 689.7, 2e-4);
  EXPECT_LT(std::abs(1.82e4 - a1) / 1.82e4, 4e-3);
  const Comparison c = compare_with_paper(g, "G_ETCS");
  EXPECT_TRUE(c.num.empty()) << c.log;
}

TEST(EtcsTransferFunction, Theta0AndAirflowParametersDoNotEnter) {
  // Eq (14): T_a = 0 and θ0 replaced by θ, so θ0, R_af and R_p drop out of eq (16).
  Parameters p = nominal_parameters();
  const lti::TransferFunction reference = etcs_transfer_function(p);
  p.theta_0 = 0.3;
  p.R_af = 0.003;
  p.R_p = 0.002;
  const lti::TransferFunction g = etcs_transfer_function(p);
  EXPECT_EQ(g.num(), reference.num());
  EXPECT_EQ(g.den(), reference.den());
}

TEST(EtcsTransferFunction, ExplicitLumpedMechanics) {
  const Parameters p = nominal_parameters();
  const lti::TransferFunction derived = etcs_transfer_function(p);
  const lti::TransferFunction explicit_jb = etcs_transfer_function(p, {p.J(), p.B()});
  EXPECT_EQ(derived.den(), explicit_jb.den());
  auto message = [&](LumpedMechanics jb) {
    try {
      (void)etcs_transfer_function(p, jb);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_THAT(message({0.0, 0.482}), HasSubstr("J = 0 must be finite and > 0"));
  EXPECT_THAT(message({0.021, -1.0}), HasSubstr("B = -1 must be finite and >= 0"));
  EXPECT_THAT(message({std::nan(""), 0.482}), HasSubstr("J = nan"));
}

TEST(EtcsTransferFunction, InvalidParametersThrowNamingTheParameter) {
  Parameters p = nominal_parameters();
  p.L_a = 0.0;
  EXPECT_THAT([&] { (void)etcs_transfer_function(p); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("parameter L_a = 0 must be > 0")));
}

TEST(PaperModels, PublishedTransferFunctionsLoadWithTheirDegrees) {
  struct Case {
    const char* name;
    const char* equation;
    int num_degree, den_degree;
  };
  const Case cases[] = {
      {"G_ETCS", "17", 0, 3},      {"G_vehicle", "27", 0, 2},   {"G_N", "28", 0, 5},
      {"G_L", "29", 0, 5},         {"G_U", "30", 0, 5},         {"W1", "55", 0, 2},
      {"W2", "55", 0, 0},          {"W3", "55", 1, 1},          {"C_hinf", "56", 7, 7},
      {"C_hinf_r2", "App.", 2, 2}, {"C_hinf_r1", "App.", 1, 1}, {"C_hinf_r0", "App.", 0, 0},
      {"RM1", "Table 3", 0, 2},    {"RM2", "Table 3", 0, 2},
  };
  const std::vector<std::string> names = paper_model_names();
  ASSERT_EQ(names.size(), std::size(cases));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Case& c = cases[i];
    SCOPED_TRACE(c.name);
    EXPECT_EQ(names[i], c.name);
    const PaperModel model = paper_model(c.name);
    EXPECT_EQ(model.name, c.name);
    EXPECT_EQ(model.equation, c.equation);
    EXPECT_FALSE(model.description.empty());
    EXPECT_EQ(model.tf.num().degree(), c.num_degree);
    EXPECT_EQ(model.tf.den().degree(), c.den_degree);
    EXPECT_EQ(paper_transfer_function(c.name).den(), model.tf.den());
  }
  // Spot values as printed: eq (28) numerator 5e7, eq (56) leading 0.23 and constant 1.13e7,
  // eq (55) W3 = (100 s + 1)/(s + 100).
  EXPECT_EQ(paper_transfer_function("G_N").num().coefficient(0), 5e7);
  EXPECT_EQ(paper_transfer_function("C_hinf").num().leading(), 0.23);
  EXPECT_EQ(paper_transfer_function("C_hinf").den().coefficient(0), 1.13e7);
  EXPECT_EQ(paper_transfer_function("W3").num(), (lti::Polynomial{100.0, 1.0}));
  EXPECT_EQ(paper_transfer_function("W3").den(), (lti::Polynomial{1.0, 100.0}));
}

TEST(PaperModels, UnknownNameListsTheValidOnes) {
  for (const char* bad : {"G_X", "", "tf", "G_N.num", "g_n"}) {
    SCOPED_TRACE(bad);
    EXPECT_THAT([&] { (void)paper_transfer_function(bad); },
                ThrowsMessage<std::invalid_argument>(
                    AllOf(HasSubstr("unknown model '" + std::string(bad) + "'"),
                          HasSubstr("G_ETCS, G_vehicle, G_N, G_L, G_U, W1, W2, W3, C_hinf"))));
  }
}

// Eq (28) is printed as eq (17) times eq (27). With the PRINTED eq (17) the product misses two
// of eq (28)'s printed coefficients; with our unrounded eq (16) it hits those two and misses the
// s⁴ one instead. So eq (28) was computed from unrounded values that are neither eq (17) as
// printed nor eq (16) at Table 1 exactly (see Eq17DiscrepancyInTwoCoefficients).
TEST(PaperModels, Eq28VersusEq17TimesEq27) {
  const lti::TransferFunction vehicle = paper_transfer_function("G_vehicle");
  {
    // Printed eq (17) × eq (27): s³ 19579.4 (printed 1.95e4 ± 50), s² 61800.7 (6.17e4 ± 50).
    const Comparison c = compare_with_paper(paper_transfer_function("G_ETCS") * vehicle, "G_N");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_EQ(c.den, (Indices{2, 3})) << c.log;
  }
  {
    // Eq (16) at nominal × eq (27): s⁴ 691.619 (printed 691.7 ± 0.05); the rest match.
    const Comparison c =
        compare_with_paper(etcs_transfer_function(nominal_parameters()) * vehicle, "G_N");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_EQ(c.den, (Indices{1})) << c.log;
  }
}

// The origin linmod of the vehicle reproduces eq (27) at the nominal values.
TEST(PaperModels, VehicleLinmodAtOriginReproducesEq27) {
  const Comparison c =
      compare_with_paper(vehicle_linmod_at_origin(nominal_parameters()), "G_vehicle");
  EXPECT_TRUE(c.num.empty()) << c.log;  // 7905.69 → 7906
  EXPECT_TRUE(c.den.empty()) << c.log;  // s² + 2.0005 s + 0.001 → printed s² + 2 s + 0.001
}

// FINDING — where eqs (29) and (30) come from. Both are eq (16) × the origin linmod vehicle
// (above) evaluated at a Table 1 column:
//   G_U (30): at the upper column, with J, B from eq (6) (which equal the printed upper J, B):
//             every coefficient matches to the printed digits.
//   G_L (29): at the lower column, eq (6)'s J = 0.0062, B = 0.081 do NOT give eq (29)
//             (numerator 2.72e8 vs 1.87e8, s⁴ 768.1 vs 764, ... constant 290 vs 200);
//             Table 1's PRINTED lower J = 0.009 and B = 0.082 do, every coefficient.
// So the paper treated J and B as independent Table 1 rows and used their printed intervals.
TEST(PaperModels, Eqs29And30AreEq16TimesTheOriginLinmodAtTable1Columns) {
  const Parameters lower = lower_parameters();
  const Parameters upper = upper_parameters();
  {
    const Comparison c =
        compare_with_paper(etcs_transfer_function(upper) * vehicle_linmod_at_origin(upper), "G_U");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_TRUE(c.den.empty()) << c.log;
  }
  {
    const Comparison c =
        compare_with_paper(etcs_transfer_function(lower) * vehicle_linmod_at_origin(lower), "G_L");
    EXPECT_EQ(c.num, (Indices{0})) << c.log;
    EXPECT_EQ(c.den, (Indices{1, 2, 3, 4, 5})) << c.log;
  }
  {
    const lti::TransferFunction g =
        etcs_transfer_function(lower, printed_lumped_mechanics(TableColumn::kLower)) *
        vehicle_linmod_at_origin(lower);
    const Comparison c = compare_with_paper(g, "G_L");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_TRUE(c.den.empty()) << c.log;
  }
  {
    // Nominal: the same construction gives eq (28) up to the eq (17) discrepancy (s⁴ only).
    const Parameters nominal = nominal_parameters();
    const Comparison c = compare_with_paper(
        etcs_transfer_function(nominal) * vehicle_linmod_at_origin(nominal), "G_N");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_EQ(c.den, (Indices{1})) << c.log;
  }
}

}  // namespace
}  // namespace hevctl::plant
