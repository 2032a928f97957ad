// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/state_space.h"

#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/test_support/random.h"

namespace hevctl::lti {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

using Complex = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Test frequencies and points of the complex plane, away from the poles of the systems below.
const std::vector<Complex>& test_points() {
  static const std::vector<Complex> kPoints = {{0.0, 1e-3}, {0.0, 0.1},  {0.0, 1.0},
                                               {0.0, 10.0}, {0.0, 1e3},  {0.7, 0.0},
                                               {-0.3, 2.0}, {2.0, -5.0}, {0.05, 30.0}};
  return kPoints;
}

// The paper's nominal plant, eq (28).
TransferFunction plant_g_n() {
  return {Polynomial{5e7}, Polynomial{1.0, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4}};
}

struct TfCase {
  const char* name;
  TransferFunction g;
};

std::vector<TfCase> round_trip_cases() {
  return {
      {"G_N eq (28)", plant_g_n()},
      {"(100s+1)/(s+100)", {Polynomial{100.0, 1.0}, Polynomial{1.0, 100.0}}},
      {"2/(s^2+s+0.01)", {Polynomial{2.0}, Polynomial{1.0, 1.0, 0.01}}},
      {"biproper (3s^2-2s+5)/(2s^2+0.4s+8)",
       {Polynomial{3.0, -2.0, 5.0}, Polynomial{2.0, 0.4, 8.0}}},
      {"non-monic 10(s+1)/(4s^3+2s^2+s)", {Polynomial{10.0, 10.0}, Polynomial{4.0, 2.0, 1.0, 0.0}}},
      {"static 2.5", TransferFunction(2.5)},
  };
}

double relative_error(Complex value, Complex reference) {
  return std::abs(value - reference) / std::max(std::abs(reference), 1e-300);
}

using test_support::random_matrix;

// A random stable system: A is shifted so that its rightmost eigenvalue sits at -0.2.
StateSpace random_stable(std::uint32_t seed, int n, int m, int p) {
  std::mt19937 gen(seed);
  Eigen::MatrixXd a = random_matrix(gen, n, n);
  double rightmost = -kInf;
  for (const Complex& z : StateSpace(a, Eigen::MatrixXd::Zero(n, 0), Eigen::MatrixXd::Zero(0, n),
                                     Eigen::MatrixXd::Zero(0, 0))
                              .poles()) {
    rightmost = std::max(rightmost, z.real());
  }
  a -= (rightmost + 0.2) * Eigen::MatrixXd::Identity(n, n);
  return {a, random_matrix(gen, n, m), random_matrix(gen, p, n), random_matrix(gen, p, m)};
}

// max over entries of |x - y| / max|y|.
double matrix_relative_error(const Eigen::MatrixXcd& x, const Eigen::MatrixXcd& y) {
  return (x - y).cwiseAbs().maxCoeff() / std::max(y.cwiseAbs().maxCoeff(), 1e-300);
}

// 1-norm of the system matrix [A B; C 0], the quantity TB01ID reduces.
double system_matrix_norm(const StateSpace& sys) {
  const int n = sys.nstates();
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n + sys.noutputs(), n + sys.ninputs());
  s.topLeftCorner(n, n) = sys.a();
  s.topRightCorner(n, sys.ninputs()) = sys.b();
  s.bottomLeftCorner(sys.noutputs(), n) = sys.c();
  return s.cwiseAbs().colwise().sum().maxCoeff();
}

// ---------------------------------------------------------------- construction

TEST(StateSpaceTest, RejectsInconsistentSizesQuotingThem) {
  const Eigen::MatrixXd a2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd b21 = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd c12 = Eigen::MatrixXd::Ones(1, 2);
  const Eigen::MatrixXd d11 = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_NO_THROW(StateSpace(a2, b21, c12, d11));
  EXPECT_THAT([&] { const StateSpace bad(Eigen::MatrixXd::Zero(2, 3), b21, c12, d11); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("2x3")));
  EXPECT_THAT([&] { const StateSpace bad(a2, Eigen::MatrixXd::Ones(3, 1), c12, d11); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("3x1")));
  EXPECT_THROW(StateSpace(a2, b21, Eigen::MatrixXd::Ones(1, 3), d11), std::invalid_argument);
  EXPECT_THROW(StateSpace(a2, b21, c12, Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
  EXPECT_THROW(StateSpace(a2, b21, c12, Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
}

TEST(StateSpaceTest, RejectsNonFiniteEntries) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2);
  a(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(StateSpace(a, Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2),
                          Eigen::MatrixXd::Zero(1, 1)),
               std::invalid_argument);
  EXPECT_THROW(StateSpace(Eigen::MatrixXd::Constant(1, 1, kInf)), std::invalid_argument);
}

TEST(StateSpaceTest, StaticGainHasNoStates) {
  Eigen::MatrixXd d(2, 3);
  d << 1, 2, 3, 4, 5, 6;
  for (const StateSpace& sys :
       {StateSpace(d),
        StateSpace(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 3), Eigen::MatrixXd(2, 0), d),
        StateSpace(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 0), d)}) {
    EXPECT_EQ(sys.nstates(), 0);
    EXPECT_EQ(sys.ninputs(), 3);
    EXPECT_EQ(sys.noutputs(), 2);
    EXPECT_TRUE(sys.poles().empty());
    EXPECT_TRUE(sys.is_stable());
    EXPECT_EQ(sys.dcgain(), d);
    EXPECT_EQ(sys({0.0, 3.0}), d.cast<Complex>());
    EXPECT_EQ(tf(sys, 1, 2).num().coefficients(), std::vector<double>{6.0});
  }
}

// ---------------------------------------------------------------- tf <-> ss

TEST(StateSpaceTest, RealizationReproducesTransferFunction) {
  for (const TfCase& c : round_trip_cases()) {
    SCOPED_TRACE(c.name);
    const StateSpace sys = ss(c.g);
    EXPECT_EQ(sys.nstates(), c.g.den().degree());
    EXPECT_EQ(sys.ninputs(), 1);
    EXPECT_EQ(sys.noutputs(), 1);
    // Certificate: C (sI - A)^-1 B + D equals num/den; the tolerance allows for the
    // conditioning of the (balanced) resolvent, about 1e3 eps here.
    for (const Complex& s : test_points()) {
      EXPECT_LT(relative_error(sys(s)(0, 0), c.g(s)), 1e-10) << "s = " << s;
    }
  }
}

TEST(StateSpaceTest, TfOfSsRoundTripsCoefficients) {
  for (const TfCase& c : round_trip_cases()) {
    SCOPED_TRACE(c.name);
    const TransferFunction back = tf(ss(c.g)).normalized();
    const TransferFunction ref = c.g.normalized();
    ASSERT_EQ(back.den().degree(), ref.den().degree()) << back.to_string();
    ASSERT_EQ(back.num().degree(), ref.num().degree()) << back.to_string();
    // Coefficients from (balanced) eigenvalue computations: each one to 1e-9 of itself, or
    // 1e-12 of the largest coefficient for the exact zeros.
    const auto compare = [](const Polynomial& x, const Polynomial& y) {
      double largest = 0.0;
      for (double v : y.coefficients()) largest = std::max(largest, std::abs(v));
      for (int k = 0; k <= y.degree(); ++k) {
        EXPECT_NEAR(x.coefficient(k), y.coefficient(k),
                    1e-9 * std::abs(y.coefficient(k)) + 1e-12 * largest)
            << "power " << k;
      }
    };
    compare(back.num(), ref.num());
    compare(back.den(), ref.den());
    for (const Complex& s : test_points()) {
      EXPECT_LT(relative_error(back(s), ref(s)), 1e-8) << "s = " << s;
    }
  }
}

TEST(StateSpaceTest, SsRejectsImproperTransferFunction) {
  EXPECT_THAT(
      [&] {
        ss(TransferFunction(Polynomial{1.0, 0.0, 1.0}, Polynomial{1.0, 1.0}));
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("degree 2")));
}

TEST(StateSpaceTest, TfKeepsUncontrollableModesAndPicksChannels) {
  // x1' = -x1 + u, x2' = -2 x2 (not driven), y = x1 + x2: den (s+1)(s+2), num (s+2).
  Eigen::MatrixXd a(2, 2);
  a << -1, 0, 0, -2;
  const StateSpace sys(a, Eigen::Vector2d(1, 0), Eigen::RowVector2d(1, 1),
                       Eigen::MatrixXd::Zero(1, 1));
  const TransferFunction g = tf(sys);
  EXPECT_EQ(g.den().degree(), 2);
  ASSERT_EQ(g.num().degree(), 1);
  // Exact: num = s + 2, den = s^2 + 3 s + 2; rounding of eigenvalue computations only.
  EXPECT_NEAR(g.num().coefficient(1), 1.0, 1e-12);
  EXPECT_NEAR(g.num().coefficient(0), 2.0, 1e-12);
  EXPECT_NEAR(g.den().coefficient(1), 3.0, 1e-12);

  const StateSpace mimo = random_stable(7, 4, 2, 3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j) {
      const TransferFunction gij = tf(mimo, i, j);
      for (const Complex& s : test_points()) {
        EXPECT_LT(relative_error(gij(s), mimo(s)(i, j)), 1e-9) << i << "," << j << " s = " << s;
      }
    }
  }
  EXPECT_THROW(tf(mimo, 3, 0), std::invalid_argument);
  EXPECT_THROW(tf(mimo, 0, -1), std::invalid_argument);
}

TEST(StateSpaceTest, TfTrimsRoundingLevelNumeratorCoefficients) {
  // G_N has a constant numerator: the four leading coefficients of the identity's difference
  // of characteristic polynomials are rounding noise and must vanish.
  const TransferFunction g = tf(ss(plant_g_n()));
  EXPECT_EQ(g.num().degree(), 0) << g.to_string();
  EXPECT_NEAR(g.num().coefficient(0) / g.den().leading(), 5e7, 5e7 * 1e-9);
}

// ---------------------------------------------------------------- balancing

TEST(StateSpaceTest, SsbalPreservesTransferFunctionAndReducesNorm) {
  // The raw controllable canonical form of G_N (eq 28): entries from 1 to 5e7.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 5);
  a.row(0) << -691.7, -1.95e4, -6.17e4, -5.08e4, -25.4;
  a.diagonal(-1).setOnes();
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(5, 1);
  b(0, 0) = 1.0;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, 5);
  c(0, 4) = 5e7;
  const StateSpace raw(a, b, c, Eigen::MatrixXd::Zero(1, 1));
  const StateSpace bal = ssbal(raw);
  for (const Complex& s : test_points()) {
    EXPECT_LT(matrix_relative_error(bal(s), raw(s)), 1e-12) << "s = " << s;
  }
  // Balancing is a diagonal similarity: the poles do not move (to rounding).
  const TransferFunction g_raw = tf(raw);
  const TransferFunction g_bal = tf(bal);
  for (int k = 0; k <= 5; ++k) {
    EXPECT_NEAR(g_bal.den().coefficient(k), g_raw.den().coefficient(k),
                1e-9 * std::abs(g_raw.den().coefficient(k)));
  }
  EXPECT_EQ(bal.d(), raw.d());
  // TB01ID's purpose: a much smaller 1-norm of [A B; C 0] (5e7 before).
  EXPECT_LT(system_matrix_norm(bal), 1e-2 * system_matrix_norm(raw))
      << "balanced norm " << system_matrix_norm(bal);
}

TEST(StateSpaceTest, SsbalOfStaticGainIsIdentity) {
  const StateSpace d(Eigen::MatrixXd::Constant(2, 2, 3.0));
  EXPECT_EQ(ssbal(d).d(), d.d());
  EXPECT_EQ(ssbal(d).nstates(), 0);
}

// ---------------------------------------------------------------- poles, dcgain

TEST(StateSpaceTest, PolesAndStability) {
  // 2/(s^2 + s + 0.01): poles (-1 +- sqrt(0.96))/2, by the quadratic formula.
  const StateSpace sys = ss(TransferFunction(Polynomial{2.0}, Polynomial{1.0, 1.0, 0.01}));
  std::vector<Complex> p = sys.poles();
  ASSERT_EQ(p.size(), 2U);
  std::sort(p.begin(), p.end(), [](Complex x, Complex y) { return x.real() < y.real(); });
  EXPECT_NEAR(p[0].real(), (-1.0 - std::sqrt(0.96)) / 2.0, 1e-13);
  EXPECT_NEAR(p[1].real(), (-1.0 + std::sqrt(0.96)) / 2.0, 1e-13);
  EXPECT_EQ(p[0].imag(), 0.0);
  EXPECT_TRUE(sys.is_stable());
  EXPECT_FALSE(ss(TransferFunction(Polynomial{1.0}, Polynomial{1.0, -1.0})).is_stable());
  // A pole on the imaginary axis is not stable.
  EXPECT_FALSE(ss(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 0.0, 4.0})).is_stable());
}

TEST(StateSpaceTest, DcGain) {
  // Exact rationals: 2/0.01 = 200, 1/100, and G_N(0) = 5e7/25.4.
  EXPECT_NEAR(ss(TransferFunction(Polynomial{2.0}, Polynomial{1.0, 1.0, 0.01})).dcgain()(0, 0),
              200.0, 200.0 * 1e-12);
  EXPECT_NEAR(ss(TransferFunction(Polynomial{100.0, 1.0}, Polynomial{1.0, 100.0})).dcgain()(0, 0),
              0.01, 0.01 * 1e-12);
  EXPECT_NEAR(ss(plant_g_n()).dcgain()(0, 0), 5e7 / 25.4, 5e7 / 25.4 * 1e-10);
  // Integrators: the limit s -> 0+.
  EXPECT_EQ(ss(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0, 0.0})).dcgain()(0, 0), kInf);
  EXPECT_EQ(ss(TransferFunction(Polynomial{-3.0}, Polynomial{2.0, 0.0})).dcgain()(0, 0), -kInf);
  // An integrator that the input does not reach: x1' = 0, x2' = -x2 + u, y = x1 + x2.
  Eigen::MatrixXd a(2, 2);
  a << 0, 0, 0, -1;
  const StateSpace hidden(a, Eigen::Vector2d(0, 1), Eigen::RowVector2d(1, 1),
                          Eigen::MatrixXd::Constant(1, 1, 0.5));
  EXPECT_NEAR(hidden.dcgain()(0, 0), 1.5, 1e-12);
  // MIMO, against the resolvent at s = 0.
  const StateSpace mimo = random_stable(11, 5, 2, 3);
  EXPECT_LT(matrix_relative_error(mimo.dcgain().cast<Complex>(), mimo(0.0)), 1e-12);
}

// ---------------------------------------------------------------- interconnections

TEST(StateSpaceTest, SeriesParallelFeedbackMatchTransferFunctions) {
  const TransferFunction g1(Polynomial{100.0, 1.0}, Polynomial{1.0, 100.0});
  const TransferFunction g2(Polynomial{2.0}, Polynomial{1.0, 1.0, 0.01});
  const TransferFunction g3(Polynomial{3.0, -2.0, 5.0}, Polynomial{2.0, 0.4, 8.0});
  struct Pair {
    const char* name;
    TransferFunction x, y;
  };
  for (const Pair& pr :
       {Pair{"g1,g2", g1, g2}, Pair{"g2,g1", g2, g1}, Pair{"g1,g3 (D1 D2 != 0)", g1, g3}}) {
    SCOPED_TRACE(pr.name);
    const StateSpace x = ss(pr.x);
    const StateSpace y = ss(pr.y);
    const StateSpace ser = series(x, y);
    const StateSpace par = parallel(x, y);
    const StateSpace neg = feedback(x, y);
    const StateSpace pos = feedback(x, y, +1);
    EXPECT_EQ(ser.nstates(), x.nstates() + y.nstates());
    for (const Complex& s : test_points()) {
      EXPECT_LT(relative_error(ser(s)(0, 0), series(pr.x, pr.y)(s)), 1e-10) << s;
      EXPECT_LT(relative_error(par(s)(0, 0), parallel(pr.x, pr.y)(s)), 1e-10) << s;
      EXPECT_LT(relative_error(neg(s)(0, 0), feedback(pr.x, pr.y)(s)), 1e-9) << s;
      EXPECT_LT(relative_error(pos(s)(0, 0), feedback(pr.x, pr.y, +1)(s)), 1e-9) << s;
    }
  }
}

TEST(StateSpaceTest, MimoFeedbackSatisfiesLoopEquation) {
  // Certificate: Gcl = (I - sign G1 G2)^-1 G1 at every test point.
  const StateSpace g1 = random_stable(3, 4, 2, 3);
  const StateSpace g2 = random_stable(5, 3, 3, 2);
  for (int sign : {-1, 1}) {
    const StateSpace cl = feedback(g1, g2, sign);
    for (const Complex& s : test_points()) {
      const Eigen::MatrixXcd x = g1(s);
      const Eigen::MatrixXcd loop =
          Eigen::MatrixXcd::Identity(3, 3) - static_cast<double>(sign) * x * g2(s);
      EXPECT_LT(matrix_relative_error(cl(s), loop.partialPivLu().solve(x)), 1e-9)
          << "sign " << sign << " s = " << s;
    }
  }
  EXPECT_THROW(feedback(g1, g1), std::invalid_argument);
  EXPECT_THROW(feedback(g1, g2, 0), std::invalid_argument);
  // u = r + y, y = u: no solution.
  const StateSpace one(Eigen::MatrixXd::Identity(1, 1));
  EXPECT_THROW(feedback(one, one, +1), std::domain_error);
}

TEST(StateSpaceTest, SeriesAndParallelRejectSizeMismatch) {
  const StateSpace g = random_stable(1, 2, 2, 3);
  EXPECT_THROW(series(g, g), std::invalid_argument);
  EXPECT_THROW(parallel(g, random_stable(2, 2, 3, 2)), std::invalid_argument);
  EXPECT_THROW(vstack(g, random_stable(2, 2, 3, 2)), std::invalid_argument);
}

TEST(StateSpaceTest, VstackStacksOutputs) {
  const StateSpace g1 = random_stable(21, 3, 2, 1);
  const StateSpace g2 = random_stable(22, 2, 2, 2);
  const StateSpace v = vstack(g1, g2);
  ASSERT_EQ(v.noutputs(), 3);
  for (const Complex& s : test_points()) {
    Eigen::MatrixXcd expected(3, 2);
    expected << g1(s), g2(s);
    EXPECT_LT(matrix_relative_error(v(s), expected), 1e-12) << s;
  }
}

TEST(StateSpaceTest, LftOfUnityFeedbackPlantIsClosedLoop) {
  // P: inputs [r; u], outputs [y; e] with y = G u, e = r - G u. F_l(P, K) = G K / (1 + G K).
  const StateSpace g = ss(TransferFunction(Polynomial{3.0, -2.0, 5.0}, Polynomial{2.0, 0.4, 8.0}));
  const StateSpace k = ss(TransferFunction(Polynomial{100.0, 1.0}, Polynomial{1.0, 100.0}));
  Eigen::MatrixXd b(g.nstates(), 2);
  b << Eigen::MatrixXd::Zero(g.nstates(), 1), g.b();
  Eigen::MatrixXd c(2, g.nstates());
  c << g.c(), -g.c();
  Eigen::MatrixXd d(2, 2);
  d << 0.0, g.d()(0, 0), 1.0, -g.d()(0, 0);
  const StateSpace p(g.a(), b, c, d);
  const StateSpace cl = lft(p, k, 1, 1);
  const StateSpace ref = feedback(series(k, g), StateSpace(Eigen::MatrixXd::Identity(1, 1)));
  EXPECT_EQ(cl.nstates(), g.nstates() + k.nstates());
  for (const Complex& s : test_points()) {
    EXPECT_LT(relative_error(cl(s)(0, 0), ref(s)(0, 0)), 1e-10) << s;
  }
}

TEST(StateSpaceTest, LftSatisfiesStarProductFormula) {
  // Certificate: F_l = P11 + P12 K (I - P22 K)^-1 P21 at every test point.
  const StateSpace p = random_stable(31, 5, 4, 5);  // w: 2, u: 2; z: 3, y: 2
  const StateSpace k = random_stable(32, 3, 2, 2);
  const StateSpace cl = lft(p, k, 2, 2);
  ASSERT_EQ(cl.ninputs(), 2);
  ASSERT_EQ(cl.noutputs(), 3);
  for (const Complex& s : test_points()) {
    const Eigen::MatrixXcd ps = p(s);
    const Eigen::MatrixXcd ks = k(s);
    const Eigen::MatrixXcd p11 = ps.topLeftCorner(3, 2);
    const Eigen::MatrixXcd p12 = ps.topRightCorner(3, 2);
    const Eigen::MatrixXcd p21 = ps.bottomLeftCorner(2, 2);
    const Eigen::MatrixXcd p22 = ps.bottomRightCorner(2, 2);
    const Eigen::MatrixXcd loop = Eigen::MatrixXcd::Identity(2, 2) - p22 * ks;
    const Eigen::MatrixXcd expected = p11 + p12 * ks * loop.partialPivLu().solve(p21);
    EXPECT_LT(matrix_relative_error(cl(s), expected), 1e-9) << s;
  }
  EXPECT_THROW(lft(p, k, 3, 2), std::invalid_argument);  // K has 2 outputs, not 3
  EXPECT_THROW(lft(p, k, 2, 6), std::invalid_argument);  // P has only 5 outputs
  EXPECT_THROW(lft(p, k, -1, 2), std::invalid_argument);
}

TEST(StateSpaceTest, LftDetectsIllPosedLoop) {
  // P22 = 1 and K = 1: I - D22 Dk = 0.
  const StateSpace p(Eigen::MatrixXd::Ones(2, 2));
  const StateSpace k(Eigen::MatrixXd::Ones(1, 1));
  EXPECT_THROW(lft(p, k, 1, 1), std::domain_error);
}

}  // namespace
}  // namespace hevctl::lti
