// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's fifth-order condition (59) and stability margin (60). Reference values: the λ
// numbers printed after eqs (66) and (67), compared to half a unit in their last printed digit;
// λ1..λ3 as the paper computed them, from its own rounded λr/λq (see PaperArithmetic).
#include "hevctl/robust/lambda_margin.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/robust/interval_plant.h"
#include "hevctl/test_support/random.h"

namespace hevctl::robust {
namespace {

IntervalPolynomial paper_case(double a0_lo, double a0_hi) {
  return IntervalPolynomial({1.0, 655.0, 1.19e4, 3.9e4, 1.56e4, a0_lo},
                            {1.0, 764.0, 2.2e4, 9.1e4, 2.5e5, a0_hi});
}

struct PrintedLambda {
  double r1, r2, r3, r4, q1, q2, q3, q4;
  double r1_tol, r2_tol, r3_tol, r4_tol;
};

// After eq (66): λr1,2 = 138.9, 0.0187; λr3,4 = 58.97, 0.571; λq1,2 = 2.2e4, 0.71;
// λq3,4 = 11879, 21. After eq (67): λr1,2 = 138.9, 0.0128; λr3,4 = 59.152, 0.39; λq the same.
void expect_printed(const LambdaMargin& m, const PrintedLambda& p) {
  EXPECT_NEAR(m.r1, p.r1, p.r1_tol);
  EXPECT_NEAR(m.r2, p.r2, p.r2_tol);
  EXPECT_NEAR(m.r3, p.r3, p.r3_tol);
  EXPECT_NEAR(m.r4, p.r4, p.r4_tol);
  EXPECT_NEAR(m.q1, p.q1, 0.05e4);  // "2.2 · 10^4"
  EXPECT_NEAR(m.q2, p.q2, 0.005);   // "0.71"
  EXPECT_NEAR(m.q3, p.q3, 0.5);     // "11879"
  EXPECT_NEAR(m.q4, p.q4, 0.5);     // "21"
}

TEST(LambdaMargin, PaperCases2And3PrintedVariantReproduceEqs66And67Numbers) {
  const struct {
    double a0_lo, a0_hi;  // the case's α0, β0
    PrintedLambda printed;
  } cases[] = {
      {1705.5,
       18900.0,  // case 2, eq (66)
       {138.9, 0.0187, 58.97, 0.571, 2.2e4, 0.71, 11879.0, 21.0, 0.05, 0.00005, 0.005, 0.0005}},
      {1164.9,
       12953.0,  // case 3, eq (67)
       {138.9, 0.0128, 59.152, 0.39, 2.2e4, 0.71, 11879.0, 21.0, 0.05, 0.00005, 0.0005, 0.005}}};
  for (const auto& c : cases) {
    const LambdaMargin m =
        fifth_order_lambda_margin(paper_case(c.a0_lo, c.a0_hi), LambdaFormula::kPrinted);
    expect_printed(m, c.printed);
    EXPECT_EQ(m.status, LambdaStatus::kConditionHolds);
    EXPECT_TRUE(m.condition_holds());
  }
}

TEST(LambdaMargin, PaperArithmetic) {
  // The paper forms λ1..λ3 from its ROUNDED λr, λq: λ1 = 11879 − 138.9 = 11740.1,
  // λ2 = 58.97 − 21 = 37.97 (case 2) and 59.152 − 21 = 38.152 (case 3), λ3 = 0.71 − 0.571 =
  // 0.139 (case 2) and 0.71 − 0.39 = 0.32 (case 3). Ours use unrounded operands, so they agree
  // with the printed λ_k to the rounding of those operands (sum of their half-ulps).
  const LambdaMargin c2 =
      fifth_order_lambda_margin(paper_case(1705.5, 18900.0), LambdaFormula::kPrinted);
  EXPECT_NEAR(c2.lambda1, 11740.1, 0.5 + 0.05);
  EXPECT_NEAR(c2.lambda2, 37.97, 0.005 + 0.5);
  EXPECT_NEAR(c2.lambda3, 0.139, 0.005 + 0.0005);
  EXPECT_NEAR(c2.margin, 0.139, 0.005 + 0.0005);
  EXPECT_DOUBLE_EQ(c2.margin, c2.lambda3);
  const LambdaMargin c3 =
      fifth_order_lambda_margin(paper_case(1164.9, 12953.0), LambdaFormula::kPrinted);
  EXPECT_NEAR(c3.lambda1, 11740.1, 0.5 + 0.05);
  EXPECT_NEAR(c3.lambda2, 38.152, 0.0005 + 0.5);
  EXPECT_NEAR(c3.lambda3, 0.32, 0.005 + 0.005);
  EXPECT_NEAR(c3.margin, 0.32, 0.005);  // also to the digits printed for the margin itself
  // Exact definitions (60) on our own operands.
  EXPECT_DOUBLE_EQ(c2.lambda1, c2.q3 - c2.r1);
  EXPECT_DOUBLE_EQ(c2.lambda2, c2.r3 - std::max(c2.q2, c2.q4));
  EXPECT_DOUBLE_EQ(c2.lambda3, std::min(c2.q2, c2.q4) - std::max(c2.r2, c2.r4));
}

TEST(LambdaMargin, CorrectedVariantDividesByTwoBeta4) {
  // Analytic: the corrected λr3,4 are the printed ones times α4/β4 = 655/764.
  for (const auto& p : {paper_case(1705.5, 18900.0), paper_case(1164.9, 12953.0)}) {
    const LambdaMargin pr = fifth_order_lambda_margin(p, LambdaFormula::kPrinted);
    const LambdaMargin co = fifth_order_lambda_margin(p, LambdaFormula::kCorrected);
    EXPECT_NEAR(co.r3, pr.r3 * 655.0 / 764.0, 1e-12 * pr.r3);
    EXPECT_NEAR(co.r4, pr.r4 * 655.0 / 764.0, 1e-12 * pr.r4);
    EXPECT_EQ(co.r1, pr.r1);
    EXPECT_EQ(co.q2, pr.q2);
    EXPECT_TRUE(co.condition_holds());
    // λr are the zeros in ω² of the Kharitonov even parts: E_max(λr3) = 0 (corrected only).
    auto e_max = [&](double x) {
      return p.upper_coefficient(0) - p.lower_coefficient(2) * x + p.upper_coefficient(4) * x * x;
    };
    EXPECT_NEAR(e_max(co.r3), 0.0, 1e-9 * p.lower_coefficient(2) * co.r3);
    EXPECT_NEAR(e_max(co.r4), 0.0, 1e-9 * p.lower_coefficient(2) * co.r4);
    EXPECT_GT(std::abs(e_max(pr.r3)), 1e-3 * p.lower_coefficient(2) * pr.r3);
  }
}

TEST(LambdaMargin, PaperCase1HasComplexRoots) {
  // Eq (63): β2² − 4 α0 α4 = 9.1e4² − 4 * 1.7e7 * 655 < 0, so λr1,2 (and λr3,4) are not real:
  // the condition cannot hold, as the paper says ("not satisfied").
  for (LambdaFormula f : {LambdaFormula::kPrinted, LambdaFormula::kCorrected}) {
    const LambdaMargin m = fifth_order_lambda_margin(paper_case(1.7e7, 1.87e8), f);
    EXPECT_EQ(m.status, LambdaStatus::kComplexRoots);
    EXPECT_TRUE(std::isnan(m.r1));
    EXPECT_TRUE(std::isnan(m.margin));
    EXPECT_FALSE(std::isnan(m.q1));
    EXPECT_FALSE(m.condition_holds());
  }
}

TEST(LambdaMargin, RejectsOtherDegreesAndFlagsNonPositiveCoefficients) {
  EXPECT_THROW(fifth_order_lambda_margin(IntervalPolynomial({1.0, 1.0}, {1.0, 2.0}),
                                         LambdaFormula::kPrinted),
               std::invalid_argument);
  const IntervalPolynomial p({1.0, 655.0, 1.19e4, -3.9e4, 1.56e4, 1705.5},
                             {1.0, 764.0, 2.2e4, 9.1e4, 2.5e5, 18900.0});
  EXPECT_EQ(fifth_order_lambda_margin(p, LambdaFormula::kCorrected).status,
            LambdaStatus::kNonPositiveCoefficient);
  // A negative leading interval is negated first: same λ.
  const LambdaMargin a =
      fifth_order_lambda_margin(paper_case(1705.5, 18900.0).negated(), LambdaFormula::kPrinted);
  EXPECT_NEAR(a.margin, 0.138382, 1e-6);
}

TEST(LambdaMargin, CorrectedMarginVanishesAtTheMaxRobustGain) {
  // Analytic: on eq (61) with C = K the binding Kharitonov polynomial at K* is p2 (E_max with
  // O_min), whose crossing is the λ3 interlacing λq2 = λr4 — so the corrected margin is 0 at K*.
  const IntervalPlant g(IntervalPolynomial({1.7e7}, {1.87e8}),
                        IntervalPolynomial({1.0, 655.0, 1.19e4, 3.9e4, 1.56e4, 5.5},
                                           {1.0, 764.0, 2.2e4, 9.1e4, 2.5e5, 200.0}));
  const MaxRobustGain k = max_robust_gain(g);
  ASSERT_EQ(k.status, MaxRobustGain::Status::kOk);
  const LambdaMargin at =
      fifth_order_lambda_margin(closed_loop_interval(g, k.gain), LambdaFormula::kCorrected);
  EXPECT_NEAR(at.margin, 0.0, 1e-7);
  EXPECT_GT(
      fifth_order_lambda_margin(closed_loop_interval(g, 0.999 * k.gain), LambdaFormula::kCorrected)
          .margin,
      0.0);
  // The printed variant does not vanish there (it is not the interlacing condition).
  EXPECT_LT(
      fifth_order_lambda_margin(closed_loop_interval(g, k.gain), LambdaFormula::kPrinted).margin,
      -0.05);
}

using test_support::uniform;

TEST(LambdaMargin, CorrectedConditionIsKharitonovForPositiveFifthOrderFamilies) {
  // Property (Hermite–Biehler on the Kharitonov even/odd parts): for positive intervals the
  // corrected (59) holds iff the four Kharitonov polynomials are Hurwitz. The printed variant
  // disagrees on some families (counted, at least one of them seen). Seeded.
  std::mt19937_64 rng(59);
  int printed_disagrees = 0;
  int stable = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<std::complex<double>> roots;
    for (int k = 0; k < 2; ++k) {
      const double re = -0.1 - 2.0 * uniform(rng);
      const double im = 3.0 * uniform(rng);
      roots.emplace_back(re, im);
      roots.emplace_back(re, -im);
    }
    roots.emplace_back(-0.1 - 2.0 * uniform(rng), 0.0);
    const lti::Polynomial nominal = lti::Polynomial::from_roots(roots);
    const double width = 0.8 * uniform(rng);
    std::vector<double> lo;
    std::vector<double> hi;
    for (double c : nominal.coefficients()) {
      const double w = width * uniform(rng) * c;
      lo.push_back(c - w);
      hi.push_back(c + w);
    }
    lo.front() = 1.0;
    if (lo[1] <= 0.0 || lo[3] <= 0.0 || lo[5] <= 0.0 || lo[2] <= 0.0 || lo[4] <= 0.0) continue;
    const IntervalPolynomial p(lo, hi);
    const bool kh = kharitonov_analysis(p).robustly_stable;
    stable += kh ? 1 : 0;
    const bool corrected =
        fifth_order_lambda_margin(p, LambdaFormula::kCorrected).condition_holds();
    const bool printed = fifth_order_lambda_margin(p, LambdaFormula::kPrinted).condition_holds();
    EXPECT_EQ(corrected, kh) << "trial " << trial;
    printed_disagrees += printed != kh ? 1 : 0;
  }
  EXPECT_GE(stable, 40);
  EXPECT_GE(printed_disagrees, 1);
}

}  // namespace
}  // namespace hevctl::robust
