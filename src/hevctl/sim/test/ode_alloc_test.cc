// SPDX-License-Identifier: GPL-3.0-or-later
// The inner stepping allocates nothing after construction. This test binary replaces the C
// allocator (malloc, calloc, realloc, free — glibc supports replacing them in the
// executable, and SUNDIALS, a C library, allocates only through them) and the global
// operator new/delete, counting every allocation made while the counter is armed. It then
// runs sampled-data loops of the kind the closed loop will run — held input, restart,
// advance_to with a lambda, dense output, counters — and requires zero allocations.
#include <malloc.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "hevctl/control/lti_controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/cycles.h"
#include "hevctl/sim/metrics.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/sim/ode/test/stiff_test_system.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/sim/trajectory.h"

#if defined(__SANITIZE_ADDRESS__)
#define HEVCTL_COUNT_ALLOCATIONS 0  // ASan owns the allocator
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HEVCTL_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef HEVCTL_COUNT_ALLOCATIONS
#define HEVCTL_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_mallocs{0};
std::atomic<long> g_news{0};
}  // namespace

// Called for every counted allocation: `break hevctl_counted_allocation` in gdb shows who
// allocated.
extern "C" __attribute__((noinline)) void hevctl_counted_allocation() { asm volatile(""); }

#if HEVCTL_COUNT_ALLOCATIONS
// glibc's own entry points, which the replacements forward to; their names are glibc's.
// NOLINTBEGIN(bugprone-reserved-identifier, readability-identifier-naming)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_mallocs.fetch_add(1, std::memory_order_relaxed);
    hevctl_counted_allocation();
  }
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_mallocs.fetch_add(1, std::memory_order_relaxed);
    hevctl_counted_allocation();
  }
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_mallocs.fetch_add(1, std::memory_order_relaxed);
    hevctl_counted_allocation();
  }
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
// NOLINTEND(bugprone-reserved-identifier, readability-identifier-naming)

void* operator new(std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_news.fetch_add(1, std::memory_order_relaxed);
    hevctl_counted_allocation();
  }
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
#endif

namespace hevctl::sim {
namespace {

// Arms the counters for its lifetime.
class CountAllocations {
 public:
  CountAllocations() {
    g_mallocs = 0;
    g_news = 0;
    g_armed = true;
  }
  ~CountAllocations() { g_armed = false; }
  long mallocs() const { return g_mallocs.load(); }
  long news() const { return g_news.load(); }
};

// GTEST_SKIP() returns from the function it is written in, so each test writes
//   if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
// itself: a skip inside a helper would let the test body run on (and fail under ASan).
constexpr bool kCountAllocations = HEVCTL_COUNT_ALLOCATIONS != 0;
constexpr const char* kNotCounting = "allocation counting is disabled under AddressSanitizer";

TEST(AllocationCounter, SeesMallocAndNew) {
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  long mallocs = 0;
  long news = 0;
  {
    CountAllocations count;
    void* p = std::malloc(16);
    int* q = new int(3);
    mallocs = count.mallocs();
    news = count.news();
    delete q;
    std::free(p);
  }
  EXPECT_GE(mallocs, 1);  // operator new forwards to __libc_malloc, not to malloc
  EXPECT_EQ(news, 1);
}

// A sampled-data loop over `samples` 1-ms intervals with a moving held input.
template <class Integ>
void sampled_loop(Integ& integ, InputHold& hold, RestartPolicy policy, int samples,
                  int first_sample, bool user_jacobian) {
  const testing::StiffTestSystem sys;
  std::array<double, 5> dense{};
  for (int k = first_sample; k < first_sample + samples; ++k) {
    const double u_k = testing::sampled_test_input(k * 1e-3);
    const bool changed = hold.update({&u_k, 1});
    if (InputHold::needs_restart(policy, changed)) integ.restart();
    const auto f = [&](double, const double* x, double* dx) { sys.rhs(u_k, x, dx); };
    const auto jac = [&](double, const double*, double* j) { sys.jacobian(j); };
    const auto observe = [&](double t0, double t1) { integ.dense(0.5 * (t0 + t1), dense); };
    const OdeResult r = user_jacobian ? integ.advance_to(f, jac, (k + 1) * 1e-3, observe)
                                      : integ.advance_to(f, (k + 1) * 1e-3, observe);
    ASSERT_TRUE(r.ok());
    const DenseInterval iv = integ.dense_interval();
    integ.dense(iv.end, dense);
    const OdeCounters c = integ.counters();
    ASSERT_GT(c.steps, 0);
  }
}

TEST(NoAllocation, CvodeSteppingRestartsAndDenseOutput) {
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  const std::array<double, 5> x0{};
  for (const RestartPolicy policy :
       {RestartPolicy::kEverySample, RestartPolicy::kOnInputChange, RestartPolicy::kNever}) {
    CvodeIntegrator cv(5, 0.0, x0, {.rtol = 1e-6, .atol = 1e-9});
    InputHold hold(1);
    CountAllocations count;  // from the first step on: the first CVode call must not allocate
    sampled_loop(cv, hold, policy, 500, 0, false);
    sampled_loop(cv, hold, policy, 500, 500, true);  // switches to the user Jacobian and back
    sampled_loop(cv, hold, policy, 100, 1000, false);
    EXPECT_EQ(count.mallocs(), 0) << to_string(policy);
    EXPECT_EQ(count.news(), 0) << to_string(policy);
  }
}

TEST(NoAllocation, ErkSteppingAndDenseOutput) {
  // Both pairs, on the compile-time sized state (n = 5) and the run-time sized one (n = 20).
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  for (const ErkPair pair : {ErkPair::kDopri5, ErkPair::kBs32}) {
    const std::array<double, 5> x0{};
    ErkIntegrator erk(5, 0.0, x0, {.pair = pair, .rtol = 1e-6, .atol = 1e-9});
    InputHold hold(1);
    CountAllocations count;
    sampled_loop(erk, hold, RestartPolicy::kOnInputChange, 1000, 0, false);
    erk.reinit(2.0, x0);
    sampled_loop(erk, hold, RestartPolicy::kOnInputChange, 100, 2000, true);
    EXPECT_EQ(count.mallocs() + count.news(), 0) << static_cast<int>(pair);
  }
  const std::array<double, 20> big{};
  ErkIntegrator erk(20, 0.0, big, {.rtol = 1e-6});
  const auto f = [](double, const double* x, double* dx) {
    for (int i = 0; i < 20; ++i) dx[i] = -x[i] + 1.0;
  };
  std::array<double, 20> dense{};
  CountAllocations count;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(erk.advance_to(f, (k + 1) * 1e-2).ok());
    erk.dense(erk.dense_interval().end, dense);
  }
  EXPECT_EQ(count.mallocs() + count.news(), 0);
}

TEST(NoAllocation, CvodeReinitFromNewState) {
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  const std::array<double, 5> x0{};
  const std::array<double, 5> x1 = {0.1, 0.2, 0.0, 100.0, 20.0};
  CvodeIntegrator cv(5, 0.0, x0, {.rtol = 1e-6, .atol = 1e-9});
  const testing::StiffTestSystem sys;
  const auto f = [&](double, const double* x, double* dx) { sys.rhs(1.0, x, dx); };
  CountAllocations count;
  for (int k = 0; k < 50; ++k) {
    cv.reinit(k * 0.1, x1);
    ASSERT_TRUE(cv.advance_to(f, k * 0.1 + 0.05).ok());
  }
  EXPECT_EQ(count.mallocs() + count.news(), 0);
}

// A relay oscillator with its sign frozen between switches (as the continuous closed loop
// integrates its saturations and stops): advance_to_event, root_directions, restart, and the
// dense output in the observer, 20 s of it; returns the switches.
template <class Integ>
long relay_with_events(Integ& integ) {
  double relay = -1.0;
  const auto f = [&](double, const double* x, double* dx) {
    dx[0] = x[1];
    dx[1] = relay - 0.1 * x[1];
  };
  const auto g = [](double t, const double* x, double* out) {
    out[0] = x[0];
    out[1] = std::sin(10.0 * t);  // roots that change nothing: integrated past
  };
  std::array<double, 2> dense{};
  const auto observe = [&](double t0, double t1) { integ.dense(0.5 * (t0 + t1), dense); };
  long switches = 0;
  while (integ.time() < 20.0) {
    const OdeResult r = integ.advance_to_event(f, {}, g, 20.0, observe);
    if (!r.ok()) return -1;
    if (r.root_found && integ.root_directions()[0] != 0) {
      relay = -relay;
      integ.restart();
      ++switches;
    }
  }
  return switches;
}

// relay_with_events on an Integrator (its event location and restarts) allocates nothing.
template <typename Integrator>
void expect_events_allocate_nothing() {
  const std::array<double, 2> x0 = {1.0, 0.0};
  Integrator integrator(2, 0.0, x0, {.rtol = 1e-8, .atol = 1e-10, .root_count = 2});
  CountAllocations count;
  const long switches = relay_with_events(integrator);
  EXPECT_EQ(count.mallocs() + count.news(), 0);
  EXPECT_GT(switches, 5);
}

TEST(NoAllocation, CvodeRootFindingAndRestartsAtEvents) {
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  expect_events_allocate_nothing<CvodeIntegrator>();
}

TEST(NoAllocation, ErkRootFindingAndRestartsAtEvents) {
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  expect_events_allocate_nothing<ErkIntegrator>();
}

TEST(NoAllocation, ContinuousClosedLoopAllocatesOnlyInItsSetUp) {
  // The event-located continuous cascade (the paper's scenario) makes the same number of
  // allocations for a 13-s and a 20-s run (trim, integrator, the trajectory's reserve, and the
  // step metrics of the same first step, 6–12 s): its integration loop, with some 50 more
  // events, restarts and 2000 more steps in the long run, allocates nothing.
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  const plant::Parameters p = plant::nominal_parameters();
  const plant::HevModel model(p);
  const control::PiTuning pi = control::tune_throttle_pi(p);
  const ReferenceProfile profile = paper_drive_profile();
  const GradeProfile grade = GradeProfile::constant_deg(10.0);
  for (const IntegratorOptions& integrator :
       {IntegratorOptions{}, continuous_loop_integrator(), sampled_loop_integrator()}) {
    auto allocations = [&](double t_final, long& events) {
      control::PidController outer(control::paper_pid_parameters());
      control::PidController inner(control::pi_parameters(pi));
      ClosedLoopOptions o;
      o.realization = LoopRealization::kContinuous;
      o.t_final = t_final;
      o.integrator = integrator;
      CountAllocations count;
      const ClosedLoopResult r = simulate(model, LoopLaws{&outer, &inner}, profile, grade, o);
      const long n = count.mallocs() + count.news();
      EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
      events = r.events;
      return n;
    };
    long short_events = 0;
    long long_events = 0;
    const long short_run = allocations(13.0, short_events);
    const long long_run = allocations(20.0, long_events);
    EXPECT_EQ(long_run, short_run) << to_string(integrator.method);
    EXPECT_GT(long_events, short_events + 40) << to_string(integrator.method);
  }
}

TEST(NoAllocation, ExponentialPlantLoopAllocatesOnlyInItsSetUp) {
  // ClosedLoopOptions::exponential_plant on WLTC class 3b with the friction brake (the CLI's
  // cycle run): a 30-s and a 60-s run make the same allocations (e^{hA} and the φ's, the
  // trajectory's reserve, the step metrics), though the long one takes 30,000 more
  // exponential steps and more of the integrator's samples.
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  const plant::Parameters p = plant::nominal_parameters();
  const plant::HevModel model(p);
  const control::PiTuning pi = control::tune_throttle_pi(p);
  const ReferenceProfile profile = drive_cycle(DriveCycle::kWltc3b);
  const GradeProfile grade = GradeProfile::none();
  auto allocations = [&](double t_final, ClosedLoopResult& r) {
    ClosedLoopOptions o;
    o.integrator = sampled_loop_integrator();
    o.exponential_plant = true;
    o.start = StartMode::kStanding;
    o.t_final = t_final;
    o.brake.enabled = true;
    control::PidParameters speed = control::paper_pid_parameters();
    speed.u_min = -o.brake.demand_span;
    control::PidController outer(speed);
    control::PidController inner(control::pi_parameters(pi));
    CountAllocations count;
    r = simulate(model, LoopLaws{&outer, &inner}, profile, grade, o);
    return count.mallocs() + count.news();
  };
  ClosedLoopResult short_result;
  ClosedLoopResult long_result;
  const long short_run = allocations(30.0, short_result);
  const long long_run = allocations(60.0, long_result);
  ASSERT_EQ(short_result.status, RunStatus::kOk) << short_result.message;
  ASSERT_EQ(long_result.status, RunStatus::kOk) << long_result.message;
  EXPECT_EQ(long_run, short_run);
  EXPECT_GT(long_result.exponential_steps, short_result.exponential_steps + 25'000);
  EXPECT_GT(long_result.counters.steps - long_result.exponential_steps,
            short_result.counters.steps - short_result.exponential_steps);
}

TEST(NoAllocation, LtiControllerLoopsAllocateOnlyInTheirSetUp) {
  // The 7th-order H-infinity controller of eq (56) in the single loop, sampled (Tustin, Hanus
  // anti-windup: LtiController::update) and continuous (its states integrated with the plant):
  // a 13-s and a 20-s run make the same number of allocations, so neither the law's update
  // nor its continuous derivatives allocate.
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  const plant::HevModel model(plant::nominal_parameters());
  const ReferenceProfile profile = paper_drive_profile();
  const GradeProfile grade = GradeProfile::constant_deg(10.0);
  control::LtiControllerParameters lp;
  lp.law = lti::balanced_realization(plant::paper_transfer_function("C_hinf"));
  lp.u_min = -12.0;
  lp.u_max = 12.0;
  lp.anti_windup = control::LtiAntiWindup::kHanus;
  auto allocations = [&](double t_final, bool continuous) {
    control::LtiController law(lp);
    ClosedLoopOptions o;
    o.t_final = t_final;
    o.integrator.method = IntegratorMethod::kRk4;
    o.integrator.rk4.step = 2.5e-4;
    if (continuous) {
      o.realization = LoopRealization::kContinuous;
      o.integrator.method = IntegratorMethod::kCvodeBdf;
    }
    CountAllocations count;
    const ClosedLoopResult r = simulate(model, LoopLaws{&law, nullptr}, profile, grade, o);
    const long n = count.mallocs() + count.news();
    EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
    return n;
  };
  EXPECT_EQ(allocations(20.0, false), allocations(13.0, false));
  EXPECT_EQ(allocations(20.0, true), allocations(13.0, true));
}

TEST(NoAllocation, Rk4AndTheRunTimeChoice) {
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  const std::array<double, 5> x0{};
  Rk4Integrator rk4(5, 0.0, x0, {.step = 5e-4});
  Integrator either(5, 0.0, x0, {.method = IntegratorMethod::kCvodeBdf});
  InputHold hold(1);
  CountAllocations count;
  sampled_loop(rk4, hold, RestartPolicy::kEverySample, 1000, 0, false);
  sampled_loop(either, hold, RestartPolicy::kEverySample, 1000, 0, false);
  EXPECT_EQ(count.mallocs() + count.news(), 0);
}

TEST(NoAllocation, ProfilesQuadratureAndLogging) {
  if (!kCountAllocations) GTEST_SKIP() << kNotCounting;
  const ReferenceProfile drive = paper_drive_profile();
  const ReferenceProfile sine = throttle_sine_reference();
  const GradeProfile grade = GradeProfile::random(42);
  Trajectory log;
  log.reserve(2001);
  double q[MetricQuadrature::kSize] = {};
  double sum = 0.0;
  CountAllocations count;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 0.01;
    const double v_ref = drive.value(t);
    sum += drive.derivative(t) + sine.value(t) + (drive.next_breakpoint(t) > t ? 1.0 : 0.0);
    const double beta = grade.beta(t, 20.0 * t);
    MetricQuadrature::derivatives(t, v_ref - 20.0, 3.0, 0.1, q);
    log.push_back({t, v_ref, 20.0, 0.2, 0.2, 1.0, 3.0, 5000.0, beta});
  }
  EXPECT_EQ(count.mallocs() + count.news(), 0);
  EXPECT_EQ(log.size(), 2001u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace hevctl::sim
