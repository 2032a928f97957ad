// SPDX-License-Identifier: GPL-3.0-or-later
// Cost of the sim core's integrators on the 5-state stiff linear test system
// (src/hevctl/sim/ode/test/stiff_test_system.h: eigenvalues ≈ −661, −27, −2, −1.4, −0.02) driven
// through a zero-order hold sampled every 1 ms for 20 s — the shape of the paper's
// closed-loop run without the controller. Each iteration is one whole 20-s run (20 000
// samples). Counters per run: rhs evaluations, steps, Jacobians, and max_rel_err, the largest
// error at the sample instants against the exact ZOH discretization (lti::forced_response),
// relative to each state's peak magnitude.
// Run build*/bin/hevctl_sim_bench (a Release build gives the honest numbers).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Dense>
#include <arkode/arkode_erkstep.h>
#include <benchmark/benchmark.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/sim/ode/test/stiff_test_system.h"

namespace {

using hevctl::sim::CvodeIntegrator;
using hevctl::sim::CvodeOptions;
using hevctl::sim::ErkIntegrator;
using hevctl::sim::ErkPair;
using hevctl::sim::InputHold;
using hevctl::sim::RestartPolicy;
using hevctl::sim::Rk4Integrator;
using hevctl::sim::testing::StiffTestSystem;

constexpr double kPeriod = 1e-3;
constexpr int kSamples = 20000;

enum class Input { kMoving, kSlow };

// The held input: moving at every sample, or only at the 0.65-s square-wave edges.
double input_at(Input kind, double t) {
  if (kind == Input::kMoving) return hevctl::sim::testing::sampled_test_input(t);
  return (static_cast<long>(t / 0.65) % 2 == 0) ? 1.5 : 0.5;
}

// Exact states at the sample instants, and each state's peak magnitude.
struct Reference {
  Eigen::MatrixXd x;
  Eigen::VectorXd scale;
};

const Reference& reference(Input kind) {
  static const auto kMake = [](Input k) {
    const StiffTestSystem sys;
    Eigen::MatrixXd a(5, 5), b(5, 1);
    for (int i = 0; i < 5; ++i) {
      b(i, 0) = sys.b[i];
      for (int j = 0; j < 5; ++j) a(i, j) = sys.a[i][j];
    }
    const hevctl::lti::StateSpace ss(a, b, Eigen::MatrixXd::Identity(5, 5),
                                     Eigen::MatrixXd::Zero(5, 1));
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(kSamples + 1, 0.0, kSamples * kPeriod);
    Eigen::MatrixXd u(kSamples + 1, 1);
    for (int i = 0; i <= kSamples; ++i) u(i, 0) = input_at(k, i * kPeriod);
    Reference r;
    r.x = hevctl::lti::forced_response(ss, t, u, {}, true).x;
    r.scale = r.x.cwiseAbs().colwise().maxCoeff().transpose();
    return r;
  };
  static const Reference kMovingInput = kMake(Input::kMoving);
  static const Reference kSlowInput = kMake(Input::kSlow);
  return kind == Input::kMoving ? kMovingInput : kSlowInput;
}

template <class Integ>
double run(Integ& integ, RestartPolicy policy, Input kind, bool user_jacobian) {
  const StiffTestSystem sys;
  const Reference& ref = reference(kind);
  InputHold hold(1);
  double worst = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double u_k = input_at(kind, k * kPeriod);
    const bool changed = hold.update({&u_k, 1});
    if (k > 0 && InputHold::needs_restart(policy, changed)) integ.restart();
    const auto f = [&](double, const double* x, double* dx) { sys.rhs(u_k, x, dx); };
    const auto jac = [&](double, const double*, double* j) { sys.jacobian(j); };
    const auto r = user_jacobian ? integ.advance_to(f, jac, (k + 1) * kPeriod)
                                 : integ.advance_to(f, (k + 1) * kPeriod);
    if (!r.ok()) return std::numeric_limits<double>::infinity();
    for (int i = 0; i < 5; ++i) {
      worst = std::max(worst, std::abs(integ.state()[i] - ref.x(k + 1, i)) / ref.scale(i));
    }
  }
  return worst;
}

// The counters of one run (the first iteration's integrator).
template <class Integ>
void report(benchmark::State& state, const Integ& integ, double worst) {
  const auto c = integ.counters();
  state.counters["rhs_evals"] = static_cast<double>(c.rhs_evals);
  state.counters["steps"] = static_cast<double>(c.steps);
  state.counters["jacobians"] = static_cast<double>(c.jacobian_evals);
  state.counters["max_rel_err"] = worst;
}

void bm_cvode(benchmark::State& state, RestartPolicy policy, Input kind, bool user_jacobian,
              double rtol) {
  const std::array<double, 5> x0{};
  reference(kind);
  double worst = 0.0;
  std::optional<CvodeIntegrator> first;
  for (auto _ : state) {
    CvodeIntegrator cv(5, 0.0, x0, {.rtol = rtol, .atol = 1e-9});
    worst = run(cv, policy, kind, user_jacobian);
    if (!first) first.emplace(std::move(cv));
  }
  report(state, *first, worst);
}

void bm_rk4(benchmark::State& state, double step, Input kind) {
  const std::array<double, 5> x0{};
  reference(kind);
  double worst = 0.0;
  std::optional<Rk4Integrator> first;
  for (auto _ : state) {
    Rk4Integrator rk4(5, 0.0, x0, {.step = step});
    worst = run(rk4, RestartPolicy::kNever, kind, false);
    if (!first) first.emplace(std::move(rk4));
  }
  report(state, *first, worst);
}

// The embedded explicit pairs of sim/ode/erk.h (Boost.Odeint's stages) on the same sampled loop.
void bm_erk(benchmark::State& state, ErkPair pair, double rtol) {
  const std::array<double, 5> x0{};
  reference(Input::kMoving);
  double worst = 0.0;
  std::optional<ErkIntegrator> first;
  for (auto _ : state) {
    ErkIntegrator erk(5, 0.0, x0, {.pair = pair, .rtol = rtol, .atol = 1e-9});
    worst = run(erk, RestartPolicy::kEverySample, Input::kMoving, false);
    if (!first) first.emplace(std::move(erk));
  }
  report(state, *first, worst);
}

// The same pairs from SUNDIALS ARKODE's ERKStep (the alternative issue 14 names), driven the
// way the sampled loop drives an integrator: a reset at every sample (ERKStepReset: the new
// held input), the stop time at the next sample. Bench-only: measured to choose, not used.
struct ArkodeErk {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  double u = 0.0;
  StiffTestSystem sys;
  ArkodeErk(ARKODE_ERKTableID table, double rtol) {
    SUNContext_Create(nullptr, &ctx);
    y = N_VNew_Serial(5, ctx);
    N_VConst(0.0, y);
    mem = ERKStepCreate(&ArkodeErk::rhs, 0.0, y, ctx);
    ERKStepSetUserData(mem, this);
    ERKStepSetTableNum(mem, table);
    ERKStepSStolerances(mem, rtol, 1e-9);
    ERKStepSetMaxNumSteps(mem, 100000);
  }
  ~ArkodeErk() {
    ERKStepFree(&mem);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }
  ArkodeErk(const ArkodeErk&) = delete;
  ArkodeErk& operator=(const ArkodeErk&) = delete;
  static int rhs(double /*t*/, N_Vector x, N_Vector dx, void* self) {
    auto* me = static_cast<ArkodeErk*>(self);
    me->sys.rhs(me->u, N_VGetArrayPointer(x), N_VGetArrayPointer(dx));
    return 0;
  }
};

void bm_arkode_erk(benchmark::State& state, ARKODE_ERKTableID table, double rtol) {
  const Reference& ref = reference(Input::kMoving);
  double worst = 0.0;
  long steps = 0;
  long evals = 0;
  for (auto _ : state) {
    ArkodeErk ark(table, rtol);
    worst = 0.0;
    double t = 0.0;
    for (int k = 0; k < kSamples; ++k) {
      ark.u = input_at(Input::kMoving, k * kPeriod);
      if (k > 0) ERKStepReset(ark.mem, t, ark.y);
      const double t_next = (k + 1) * kPeriod;
      ERKStepSetStopTime(ark.mem, t_next);
      if (ERKStepEvolve(ark.mem, t_next, ark.y, &t, ARK_NORMAL) < 0) {
        worst = std::numeric_limits<double>::infinity();
        break;
      }
      const double* x = N_VGetArrayPointer(ark.y);
      for (int i = 0; i < 5; ++i) {
        worst = std::max(worst, std::abs(x[i] - ref.x(k + 1, i)) / ref.scale(i));
      }
    }
    ERKStepGetNumSteps(ark.mem, &steps);
    long fe = 0;
    ERKStepGetNumRhsEvals(ark.mem, &fe);
    evals = fe;
  }
  state.counters["rhs_evals"] = static_cast<double>(evals);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["max_rel_err"] = worst;
}

// A continuous input (no jumps: the case of a continuous-time controller, or of sampled
// data at a period far below the plant's time scales): one advance_to() over the 20 s, the
// state logged every 1 ms from the dense output inside the step observer, so that the log
// does not force stops. max_rel_err: against a run at rtol 1e-12.
void bm_cvode_continuous(benchmark::State& state, double rtol) {
  const StiffTestSystem sys;
  const std::array<double, 5> x0{};
  const auto u = [](double t) { return 1.0 + 0.5 * std::sin(2.0 * std::numbers::pi * 0.7 * t); };
  const auto f = [&](double t, const double* x, double* dx) { sys.rhs(u(t), x, dx); };
  const auto solve = [&](double tol, std::vector<double>& log) {
    CvodeIntegrator cv(5, 0.0, x0, {.rtol = tol, .atol = 1e-9 * tol / 1e-6, .max_steps = 1000000});
    int next = 1;
    std::array<double, 5> x{};
    const auto observe = [&](double, double t1) {
      while (next <= kSamples && next * kPeriod <= t1) {
        cv.dense(next * kPeriod, x);
        log[static_cast<std::size_t>(next)] = x[4];
        ++next;
      }
    };
    (void)cv.advance_to(f, kSamples * kPeriod, observe);
    return cv.counters();
  };
  std::vector<double> exact(kSamples + 1, 0.0);
  std::vector<double> log(kSamples + 1, 0.0);
  solve(1e-12, exact);
  hevctl::sim::OdeCounters c;
  for (auto _ : state) c = solve(rtol, log);
  double worst = 0.0;
  double scale = 0.0;
  for (int k = 0; k <= kSamples; ++k) scale = std::max(scale, std::abs(exact[k]));
  for (int k = 0; k <= kSamples; ++k) worst = std::max(worst, std::abs(log[k] - exact[k]) / scale);
  state.counters["rhs_evals"] = static_cast<double>(c.rhs_evals);
  state.counters["steps"] = static_cast<double>(c.steps);
  state.counters["jacobians"] = static_cast<double>(c.jacobian_evals);
  state.counters["max_rel_err"] = worst;  // of V, the slowest state
}

// One CVodeReInit (restart()) on its own, between two 1-ms intervals of a converged run.
void bm_cvode_restart_call(benchmark::State& state) {
  const std::array<double, 5> x0{};
  CvodeIntegrator cv(5, 0.0, x0, {.rtol = 1e-6, .atol = 1e-9});
  const StiffTestSystem sys;
  const auto f = [&](double, const double* x, double* dx) { sys.rhs(1.0, x, dx); };
  (void)cv.advance_to(f, 1.0);
  for (auto _ : state) cv.restart();
}

}  // namespace

BENCHMARK_CAPTURE(bm_cvode, every_sample_rtol_1e_6, RestartPolicy::kEverySample, Input::kMoving,
                  false, 1e-6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_cvode, every_sample_user_jac_rtol_1e_6, RestartPolicy::kEverySample,
                  Input::kMoving, true, 1e-6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_cvode, never_rtol_1e_6, RestartPolicy::kNever, Input::kMoving, false, 1e-6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_cvode, every_sample_rtol_1e_4, RestartPolicy::kEverySample, Input::kMoving,
                  false, 1e-4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_cvode, slow_input_every_sample_rtol_1e_6, RestartPolicy::kEverySample,
                  Input::kSlow, false, 1e-6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_cvode, slow_input_on_change_rtol_1e_6, RestartPolicy::kOnInputChange,
                  Input::kSlow, false, 1e-6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_rk4, h_1ms, 1e-3, Input::kMoving)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_rk4, h_500us, 5e-4, Input::kMoving)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_rk4, h_100us, 1e-4, Input::kMoving)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_cvode_continuous, rtol_1e_6, 1e-6)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_cvode_restart_call);
BENCHMARK_CAPTURE(bm_erk, dopri5_rtol_1e_6, ErkPair::kDopri5, 1e-6)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_erk, bs32_rtol_1e_3, ErkPair::kBs32, 1e-3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_erk, bs32_rtol_1e_6, ErkPair::kBs32, 1e-6)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_arkode_erk, dormand_prince_rtol_1e_6, ARKODE_DORMAND_PRINCE_7_4_5, 1e-6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_arkode_erk, bogacki_shampine_rtol_1e_3, ARKODE_BOGACKI_SHAMPINE_4_2_3, 1e-3)
    ->Unit(benchmark::kMillisecond);
