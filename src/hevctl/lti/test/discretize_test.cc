// SPDX-License-Identifier: GPL-3.0-or-later
// c2d and the balanced realization (discretize.h). References:
// - tools/reference/c2d_reference.json (GNU Octave 7.3 + control 3.4, script
//   tools/reference/c2d_reference.m): Octave's c2d of a square-root balanced realization of
//   the paper's eq (56) controller, frequency responses to ~1e-12, compared at 1e-6 relative;
// - closed forms (derivations in the comments): ZOH of a first-order lag, FOH of an
//   integrator, matched pole-zero of a second-order lag, the exact frequency maps of Tustin
//   (with and without prewarping) and backward Euler;
// - convergence orders: at ω ≪ π/T the discrete response approaches the continuous one as
//   (ωT)^p with p = 1 (ZOH, backward Euler, matched) or p = 2 (Tustin, FOH).
#include "hevctl/lti/discretize.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/json_systems.h"
#include "hevctl/test_support/source_tree.h"

namespace hevctl::lti {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

using Complex = std::complex<double>;
using nlohmann::json;

const json& reference() {
  return test_support::reference_json("tools/reference/c2d_reference.json");
}

// The paper's eq (56), with the coefficients the reference script used (data/paper.toml).
TransferFunction c_hinf() {
  const json& s = reference().at("system");
  return {Polynomial(s.at("num").get<std::vector<double>>()),
          Polynomial(s.at("den").get<std::vector<double>>())};
}

StateSpace octave_balanced() {
  const json& b = reference().at("balanced");
  return {test_support::json_matrix(b.at("a")), test_support::json_matrix(b.at("b")),
          test_support::json_matrix(b.at("c")), test_support::json_matrix(b.at("d"))};
}

Eigen::VectorXd omega_grid() {
  const auto w = reference().at("omega").get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
}

std::vector<Complex> complex_list(const json& j) {
  std::vector<Complex> out;
  for (const auto& z : j) out.emplace_back(z[0].get<double>(), z[1].get<double>());
  return out;
}

double relative_error(Complex ours, Complex theirs) {
  return std::abs(ours - theirs) / std::abs(theirs);
}

C2dOptions options_of(const json& c) {
  C2dOptions o;
  o.method = parse_c2d_method(c.at("method").get<std::string>());
  if (!c.at("prewarp_rad_s").is_null()) o.prewarp_rad_s = c.at("prewarp_rad_s").get<double>();
  return o;
}

TEST(C2dMethod, NamesRoundTrip) {
  for (auto m : {C2dMethod::kZoh, C2dMethod::kFoh, C2dMethod::kTustin, C2dMethod::kMatched,
                 C2dMethod::kBackwardEuler}) {
    EXPECT_EQ(parse_c2d_method(to_string(m)), m);
  }
  EXPECT_EQ(to_string(C2dMethod::kBackwardEuler), "backward-euler");
}

TEST(C2dMethod, UnknownNameListsTheAcceptedOnes) {
  EXPECT_THAT(
      [] { parse_c2d_method("bilinear"); },
      ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("'bilinear'"), HasSubstr("zoh, foh, tustin, matched, backward-euler"))));
}

// ZOH of dx/dt = -a x + u: x[k+1] = e^{-aT} x[k] + (1 - e^{-aT})/a u[k] (Franklin, Powell &
// Workman, "Digital Control of Dynamic Systems", 3rd ed., §4.3.3).
TEST(C2d, ZohOfFirstOrderLagIsTheAnalyticExponential) {
  const double a = 3.0;
  for (double t : {1e-3, 0.1, 2.0}) {
    const StateSpace g(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Ones(1, 1),
                       Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
    const DiscreteStateSpace d = c2d(g, t, {C2dMethod::kZoh});
    const double e = std::exp(-a * t);
    EXPECT_NEAR(d.a()(0, 0), e, 4e-16 * 4);
    EXPECT_NEAR(d.b()(0, 0), -std::expm1(-a * t) / a, 1e-15 * d.b()(0, 0) * 4);
    EXPECT_EQ(d.c()(0, 0), 1.0);
    EXPECT_EQ(d.d()(0, 0), 0.0);
    EXPECT_DOUBLE_EQ(d.sample_period(), t);
    EXPECT_NEAR(d.dcgain()(0, 0), 1.0 / a, 1e-14);
  }
}

// FOH (triangle hold) of the integrator 1/s is the trapezoidal rule (T/2)(z + 1)/(z - 1)
// (Franklin, Powell & Workman §6.3.2: the triangle-hold equivalent of 1/s equals its Tustin
// equivalent).
TEST(C2d, FohOfIntegratorIsTrapezoidal) {
  const double t = 0.05;
  const StateSpace g(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                     Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
  const DiscreteStateSpace d = c2d(g, t, {C2dMethod::kFoh});
  EXPECT_EQ(d.nstates(), 1);
  for (Complex z : {Complex(0.3, 0.4), Complex(-2.0, 1.0), Complex(0.9, -0.1)}) {
    const Complex want = t / 2.0 * (z + 1.0) / (z - 1.0);
    EXPECT_LT(relative_error(d(z)(0, 0), want), 1e-14) << z;
  }
}

// Matched pole-zero of 1/(s^2 + 3s + 5) at T = 0.1: poles e^{pT}, relative degree 2 gives one
// zero at z = -1 (the other stays at infinity, Octave's @tf/__c2d__.m convention), and the DC
// gain 1/5 is kept: H(z) = k (z + 1)/((z - p1)(z - p2)), k = (1/5)(1 - p1)(1 - p2)/2.
// Octave prints (0.004302 z + 0.004302)/(z^2 - 1.698 z + 0.7408) for it.
TEST(C2d, MatchedPoleZeroOfSecondOrderLag) {
  const double t = 0.1;
  const TransferFunction g(Polynomial{1.0}, Polynomial{1.0, 3.0, 5.0});
  const DiscreteStateSpace d = c2d(ss(g), t, {C2dMethod::kMatched});
  ASSERT_EQ(d.nstates(), 2);
  const Complex p1 = std::exp(Complex(-1.5, std::sqrt(11.0) / 2.0) * t);
  const Complex p2 = std::conj(p1);
  const Complex k = 0.2 * (1.0 - p1) * (1.0 - p2) / 2.0;
  EXPECT_NEAR(k.real(), 0.004302, 5e-7);  // Octave's printed digits
  for (Complex z : {Complex(0.3, 0.4), Complex(-0.5, 1.0), Complex(1.0, 0.0)}) {
    const Complex want = k * (z + 1.0) / ((z - p1) * (z - p2));
    EXPECT_LT(relative_error(d(z)(0, 0), want), 1e-13) << z;
  }
}

// Matched of a biproper system with a zero: (s + 2)/(s + 10) → (z - e^{-2T})/(z - e^{-10T}),
// scaled to the DC gain 0.2.
TEST(C2d, MatchedBiproper) {
  const double t = 0.01;
  const TransferFunction g(Polynomial{1.0, 2.0}, Polynomial{1.0, 10.0});
  const DiscreteStateSpace d = c2d(ss(g), t, {C2dMethod::kMatched});
  const double q = std::exp(-2.0 * t);
  const double p = std::exp(-10.0 * t);
  const double k = 0.2 * (1.0 - p) / (1.0 - q);
  for (Complex z : {Complex(0.3, 0.4), Complex(-0.5, 1.0)}) {
    EXPECT_LT(relative_error(d(z)(0, 0), k * (z - q) / (z - p)), 1e-13) << z;
  }
}

// Matched with complex zeros over real poles (the section of two real poles): (s^2 + 2s + 5)/
// ((s + 1)(s + 3)) → k (z - q)(z - q̄)/((z - e^{-T})(z - e^{-3T})), q = e^{(-1 + 2j)T}, DC gain
// 5/3 kept.
TEST(C2d, MatchedComplexZerosOverRealPoles) {
  const double t = 0.05;
  const TransferFunction g(Polynomial{1.0, 2.0, 5.0}, Polynomial{1.0, 4.0, 3.0});
  const DiscreteStateSpace d = c2d(ss(g), t, {C2dMethod::kMatched});
  ASSERT_EQ(d.nstates(), 2);
  const Complex q = std::exp(Complex(-1.0, 2.0) * t);
  const double p1 = std::exp(-t);
  const double p2 = std::exp(-3.0 * t);
  auto h = [&](Complex z) { return (z - q) * (z - std::conj(q)) / ((z - p1) * (z - p2)); };
  const Complex k = (5.0 / 3.0) / h(1.0);
  for (Complex z : {Complex(0.3, 0.4), Complex(-0.5, 1.0), Complex(1.0, 0.0)}) {
    EXPECT_LT(relative_error(d(z)(0, 0), k * h(z)), 1e-12) << z;
  }
}

// Tustin: H(e^{jωT}) = G(j (2/T) tan(ωT/2)) exactly, and with prewarping at ω_p,
// H(e^{jωT}) = G(j ω_p tan(ωT/2) / tan(ω_p T/2)), so H(e^{jω_p T}) = G(jω_p) (MATLAB c2d
// documentation, "Tustin approximation with frequency prewarping").
TEST(C2d, TustinFrequencyMapIsExact) {
  const StateSpace g = balanced_realization(c_hinf());
  for (double t : {1e-3, 1e-2}) {
    const DiscreteStateSpace d = c2d(g, t, {C2dMethod::kTustin});
    for (double w : {0.1, 3.0, 100.0, 2500.0}) {
      if (w * t >= std::numbers::pi) continue;
      const Complex h = d(std::polar(1.0, w * t))(0, 0);
      const Complex want = g(Complex(0.0, 2.0 / t * std::tan(w * t / 2.0)))(0, 0);
      EXPECT_LT(relative_error(h, want), 1e-9) << "T " << t << " w " << w;
    }
  }
}

TEST(C2d, TustinPrewarpMatchesAtThePrewarpFrequency) {
  const StateSpace g = balanced_realization(c_hinf());
  for (double t : {1e-3, 1e-2}) {
    for (double wp : {1.0, 50.0, 0.9 * std::numbers::pi / t}) {
      const DiscreteStateSpace d = c2d(g, t, {C2dMethod::kTustin, wp});
      const Complex h = d(std::polar(1.0, wp * t))(0, 0);
      EXPECT_LT(relative_error(h, g(Complex(0.0, wp))(0, 0)), 1e-9) << "T " << t << " wp " << wp;
      // Elsewhere the map is ω ↦ ω_p tan(ωT/2)/tan(ω_p T/2).
      const double w = 7.0;
      const Complex h7 = d(std::polar(1.0, w * t))(0, 0);
      const double mapped = wp * std::tan(w * t / 2.0) / std::tan(wp * t / 2.0);
      EXPECT_LT(relative_error(h7, g(Complex(0.0, mapped))(0, 0)), 1e-9);
    }
  }
}

// Backward Euler: H(z) = G((z - 1)/(zT)).
TEST(C2d, BackwardEulerMapIsExact) {
  const StateSpace g = balanced_realization(c_hinf());
  const double t = 1e-3;
  const DiscreteStateSpace d = c2d(g, t, {C2dMethod::kBackwardEuler});
  for (Complex z : {Complex(0.3, 0.4), std::polar(1.0, 0.01), Complex(-0.9, 0.05)}) {
    EXPECT_LT(relative_error(d(z)(0, 0), g((z - 1.0) / (z * t))(0, 0)), 1e-9) << z;
  }
}

// Every method keeps the DC gain (z = 1 ↔ s = 0; ZOH and FOH reproduce constant inputs
// exactly): eq (56)'s is 770.2/1.13e7. The tolerance allows for the conditioning of
// I - A_d ≈ 1e-5 at the slowest pole (0.01 rad/s, T = 1 ms).
TEST(C2d, EveryMethodKeepsTheDcGainOfEq56) {
  const StateSpace g = balanced_realization(c_hinf());
  const double want = 770.2 / 1.13e7;
  for (double t : {1e-3, 1e-2}) {
    for (auto m : {C2dMethod::kZoh, C2dMethod::kFoh, C2dMethod::kTustin, C2dMethod::kMatched,
                   C2dMethod::kBackwardEuler}) {
      const DiscreteStateSpace d = c2d(g, t, {m});
      EXPECT_NEAR(d.dcgain()(0, 0), want, 1e-7 * want) << to_string(m) << " T " << t;
      EXPECT_TRUE(d.is_stable()) << to_string(m) << " T " << t;
      EXPECT_EQ(d.nstates(), 7) << to_string(m);
    }
  }
}

// Matched: the discrete poles are e^{pT} of the continuous ones.
TEST(C2d, MatchedPolesAreExponentialsOfEq56Poles) {
  const StateSpace g = balanced_realization(c_hinf());
  const double t = 1e-2;
  const DiscreteStateSpace d = c2d(g, t, {C2dMethod::kMatched});
  std::vector<Complex> want;
  for (const Complex& p : g.poles()) want.push_back(std::exp(p * t));
  for (const Complex& z : d.poles()) {
    double best = 1e300;
    for (const Complex& w : want) best = std::min(best, std::abs(z - w));
    EXPECT_LT(best, 1e-10) << z;
  }
}

// At ω ≪ π/T each method approaches G(jω) at its order p: the error at T/10 is 10^p times
// smaller. p = 1 for ZOH (the half-sample delay e^{-jωT/2}) and backward Euler
// (s_eff = jω + ω²T/2 + ...); p = 2 for Tustin (the warping ω ↦ (2/T) tan(ωT/2)) and FOH; and
// p = 2 for matched pole-zero of eq (56), which is biproper with all zeros finite: each factor
// e^{jωT} - e^{qT} = e^{qT} T (jω - q)(1 + (jω - q)T/2 + ...), normalized at DC, contributes
// 1 + jωT/2 + O(T²), and the seven pole and seven zero factors cancel at first order. T = 1 ms
// and 0.1 ms put the fastest pole (662 rad/s) at |pT| <= 0.66, and ω = 5 ... 30 rad/s keeps
// the second-order errors (~(ωT)²/12 >= 2e-10) above the realization's rounding (~1e-10,
// C2dOctaveReference).
TEST(C2d, LowFrequencyResponseConvergesAtTheMethodsOrder) {
  const StateSpace g = balanced_realization(c_hinf());
  struct Case {
    C2dMethod method;
    int order;
  };
  for (const Case& c :
       {Case{C2dMethod::kZoh, 1}, Case{C2dMethod::kBackwardEuler, 1}, Case{C2dMethod::kMatched, 2},
        Case{C2dMethod::kTustin, 2}, Case{C2dMethod::kFoh, 2}}) {
    for (double w : {5.0, 10.0, 30.0}) {
      const Complex want = g(Complex(0.0, w))(0, 0);
      auto error = [&](double t) {
        const DiscreteStateSpace d = c2d(g, t, {c.method});
        return relative_error(d(std::polar(1.0, w * t))(0, 0), want);
      };
      const double t = 1e-3;
      const double ratio = error(t) / error(t / 10.0);
      const double expected = std::pow(10.0, c.order);
      EXPECT_GT(ratio, expected / 2.0) << to_string(c.method) << " w " << w;
      EXPECT_LT(ratio, expected * 2.0) << to_string(c.method) << " w " << w;
      std::printf("[ order ] %-15s w %4.0f: error %.3e at T = 1 ms, ratio to 0.1 ms %.1f\n",
                  std::string(to_string(c.method)).c_str(), w, error(t), ratio);
    }
  }
}

// Octave's c2d of Octave's balanced realization, and ours of ours, against the JSON.
TEST(C2dOctaveReference, AgreesToOneMillionthRelative) {
  const StateSpace octave_model = octave_balanced();
  const StateSpace our_model = balanced_realization(c_hinf());
  const Eigen::VectorXd w = omega_grid();
  ASSERT_EQ(w.size(), 30);
  const json& cases = reference().at("cases");
  ASSERT_EQ(cases.size(), 8u);
  for (const json& c : cases) {
    const double t = c.at("sample_period").get<double>();
    const C2dOptions o = options_of(c);
    const std::string name = c.at("method").get<std::string>() + " T=" + std::to_string(t) +
                             (o.prewarp_rad_s > 0 ? " prewarp" : "");
    SCOPED_TRACE(name);
    const std::vector<Complex> want = complex_list(c.at("response"));
    ASSERT_EQ(want.size(), 30u);
    double max_same = 0.0;
    double max_ours = 0.0;
    const Eigen::VectorXcd h_same = frequency_response(c2d(octave_model, t, o), w);
    const DiscreteStateSpace ours = c2d(our_model, t, o);
    const Eigen::VectorXcd h_ours = frequency_response(ours, w);
    for (Eigen::Index k = 0; k < w.size(); ++k) {
      max_same = std::max(max_same, relative_error(h_same(k), want[static_cast<std::size_t>(k)]));
      max_ours = std::max(max_ours, relative_error(h_ours(k), want[static_cast<std::size_t>(k)]));
    }
    EXPECT_LT(max_same, 1e-6);
    EXPECT_LT(max_ours, 1e-6);
    const double dc = c.at("dcgain").get<double>();
    EXPECT_NEAR(ours.dcgain()(0, 0), dc, 1e-6 * dc);
    EXPECT_EQ(ours.nstates(), c.at("nstates").get<int>());
    std::printf("[ c2d vs Octave ] %-22s max rel. error: same model %.2e, our realization %.2e\n",
                name.c_str(), max_same, max_ours);
  }
}

// The continuous response of both balanced realizations against Octave's (sanity of the
// common starting point).
TEST(C2dOctaveReference, ContinuousResponseOfTheBalancedRealization) {
  const StateSpace ours = balanced_realization(c_hinf());
  const Eigen::VectorXd w = omega_grid();
  const std::vector<Complex> want = complex_list(reference().at("continuous").at("response"));
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    EXPECT_LT(relative_error(ours(Complex(0.0, w(k)))(0, 0), want[static_cast<std::size_t>(k)]),
              1e-8)
        << "w " << w(k);
  }
}

// Certificate of balancing: the gramians W_c (A W + W Aᵀ + B Bᵀ = 0) and W_o (Aᵀ W + W A +
// Cᵀ C = 0), solved here by a Kronecker-product linear system, are equal and diagonal, with
// the Hankel singular values of the JSON (Octave's square-root balancing) on the diagonal.
TEST(BalancedRealization, GramiansOfEq56AreEqualAndDiagonal) {
  const StateSpace g = balanced_realization(c_hinf());
  const Eigen::Index n = g.nstates();
  ASSERT_EQ(n, 7);
  auto lyapunov = [n](const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
    const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n * n, n * n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        k.block(i * n, j * n, n, n) = a(i, j) * eye;              // A ⊗ I
        k.block(i * n, j * n, n, n) += (i == j ? 1.0 : 0.0) * a;  // I ⊗ A
      }
    }
    // vec(A W + W Aᵀ) = (I ⊗ A + A ⊗ I) vec(W) (column-major vec).
    const Eigen::VectorXd x =
        k.fullPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(q.data(), n * n));
    return Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n).eval();
  };
  const Eigen::MatrixXd wc = lyapunov(g.a(), g.b() * g.b().transpose());
  const Eigen::MatrixXd wo = lyapunov(g.a().transpose(), g.c().transpose() * g.c());
  const auto hsv =
      reference().at("balanced").at("hankel_singular_values").get<std::vector<double>>();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double want = i == j ? hsv[static_cast<std::size_t>(i)] : 0.0;
      EXPECT_NEAR(wc(i, j), want, 1e-7 * hsv[0]) << "Wc(" << i << "," << j << ")";
      EXPECT_NEAR(wo(i, j), want, 1e-7 * hsv[0]) << "Wo(" << i << "," << j << ")";
    }
  }
}

// An unstable part (the integrator of a PI controller) is kept, the response unchanged.
TEST(BalancedRealization, KeepsAnIntegrator) {
  const TransferFunction pi(Polynomial{2.0, 0.5}, Polynomial{1.0, 0.0});
  const StateSpace g = balanced_realization(pi);
  ASSERT_EQ(g.nstates(), 1);
  EXPECT_NEAR(g.poles()[0].real(), 0.0, 1e-15);
  for (double w : {0.01, 1.0, 100.0}) {
    EXPECT_LT(relative_error(g(Complex(0.0, w))(0, 0), pi.freqresp(w)), 1e-13);
  }
  EXPECT_THROW(
      balanced_realization(TransferFunction(Polynomial{1.0, 0.0, 0.0}, Polynomial{1.0, 1.0})),
      std::invalid_argument);
}

TEST(C2d, BadInputThrowsQuotingTheValue) {
  const StateSpace g = balanced_realization(c_hinf());
  auto message = [&](double t, C2dOptions o) {
    try {
      c2d(g, t, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(0.0, {}).find("sample period 0 s"), std::string::npos);
  EXPECT_NE(message(-1e-3, {}).find("-0.001"), std::string::npos);
  EXPECT_NE(message(std::nan(""), {}).find("sample period nan s"), std::string::npos);
  EXPECT_NE(message(1e-3, {C2dMethod::kZoh, 10.0}).find("needs the tustin method, not zoh"),
            std::string::npos);
  EXPECT_NE(message(1e-3, {C2dMethod::kTustin, 4000.0}).find("4000 rad/s must be in (0, pi/T)"),
            std::string::npos);
  EXPECT_NE(message(1e-3, {C2dMethod::kTustin, -1.0}).find("-1 rad/s"), std::string::npos);
  const StateSpace mimo(Eigen::MatrixXd::Identity(2, 2) * -1.0, Eigen::MatrixXd::Identity(2, 2),
                        Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
  EXPECT_THROW(c2d(mimo, 0.1, {C2dMethod::kMatched}), std::invalid_argument);
  EXPECT_THROW(frequency_response(c2d(mimo, 0.1, {C2dMethod::kZoh}), omega_grid()),
               std::invalid_argument);
  // Tustin sends a pole at s = 2/T to z = infinity.
  const StateSpace at_2_over_t(Eigen::MatrixXd::Constant(1, 1, 2000.0), Eigen::MatrixXd::Ones(1, 1),
                               Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
  EXPECT_THROW(c2d(at_2_over_t, 1e-3, {C2dMethod::kTustin}), std::invalid_argument);
  EXPECT_THROW(DiscreteStateSpace(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                  Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1), 0.0),
               std::invalid_argument);
}

// A static gain discretizes to itself.
TEST(C2d, StaticGain) {
  const StateSpace k(Eigen::MatrixXd::Constant(1, 1, 2.5));
  for (auto m : {C2dMethod::kZoh, C2dMethod::kFoh, C2dMethod::kTustin, C2dMethod::kMatched,
                 C2dMethod::kBackwardEuler}) {
    const DiscreteStateSpace d = c2d(k, 0.1, {m});
    EXPECT_EQ(d.nstates(), 0);
    EXPECT_EQ(d.dcgain()(0, 0), 2.5);
    EXPECT_TRUE(d.is_stable());
  }
}

}  // namespace
}  // namespace hevctl::lti
