// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's H-infinity synthesis (Section 5.1: G_N of eq 28, the weights of eq 55): the hinfopt
// emulation (tol 0.01, the paper's 9 iterations) and gamma bisection (mixsyn, tol 1e-3 and 1e-4),
// against Octave's mixsyn on the same problem (tools/reference/hinf_reference.json: median
// 92 ms; the issue asks >= 10x faster, i.e. <= 9.2 ms). The manual time of each benchmark is
// the synthesis alone (result.elapsed_s, every SB10FD trial with its closed-loop checks); the
// counter certify_ms is the certificate (AB13DD norms, closed-loop poles), timed apart, and
// BM_Certify times the certificate of eq (56) alone. docs/hinf.md has the numbers.
#include "hevctl/robust/hinf.h"

#include <benchmark/benchmark.h>

#include "hevctl/lti/state_space.h"
#include "hevctl/plant/paper_models.h"

namespace {

namespace plant = hevctl::plant;
namespace robust = hevctl::robust;

robust::MixsynWeights paper_weights() {
  return {plant::paper_transfer_function("W1"), plant::paper_transfer_function("W2"),
          plant::paper_transfer_function("W3")};
}

template <class Result>
void report(benchmark::State& state, const Result& r, double& certify_total) {
  state.SetIterationTime(r.elapsed_s);
  certify_total += r.certify_elapsed_s;
  if (r.status != robust::HinfStatus::kOk) state.SkipWithError(r.message.c_str());
}

void BM_HinfoptPaper(benchmark::State& state) {
  const hevctl::lti::TransferFunction g = plant::paper_transfer_function("G_N");
  const robust::MixsynWeights w = paper_weights();
  robust::HinfoptOptions options;
  options.tol = 0.01;
  double certify_total = 0.0;
  std::size_t trials = 0;
  for (auto _ : state) {
    const robust::HinfoptResult r = robust::hinfopt(g, w, options);
    trials = r.iterations.size();
    report(state, r, certify_total);
  }
  state.counters["certify_ms"] =
      benchmark::Counter(1e3 * certify_total / static_cast<double>(state.iterations()));
  state.counters["sb10fd_calls"] = static_cast<double>(trials);
}
BENCHMARK(BM_HinfoptPaper)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_MixsynBisection(benchmark::State& state) {
  const hevctl::lti::TransferFunction g = plant::paper_transfer_function("G_N");
  const robust::MixsynWeights w = paper_weights();
  robust::HinfOptions options;
  options.tol = state.range(0) == 3 ? 1e-3 : 1e-4;
  double certify_total = 0.0;
  std::size_t trials = 0;
  double gamma = 0.0;
  for (auto _ : state) {
    const robust::HinfResult r = robust::mixsyn(g, w, options);
    trials = r.iterations.size();
    gamma = r.gamma;
    report(state, r, certify_total);
  }
  state.counters["certify_ms"] =
      benchmark::Counter(1e3 * certify_total / static_cast<double>(state.iterations()));
  state.counters["sb10fd_calls"] = static_cast<double>(trials);
  state.counters["gamma"] = gamma;
}
// Argument: -log10(tol).
BENCHMARK(BM_MixsynBisection)->Arg(3)->Arg(4)->UseManualTime()->Unit(benchmark::kMillisecond);

// The whole call including the certificate, wall time (what a caller of mixsyn waits for).
void BM_MixsynBisectionWithCertificate(benchmark::State& state) {
  const hevctl::lti::TransferFunction g = plant::paper_transfer_function("G_N");
  const robust::MixsynWeights w = paper_weights();
  robust::HinfOptions options;
  options.tol = 1e-3;
  for (auto _ : state) benchmark::DoNotOptimize(robust::mixsyn(g, w, options));
}
BENCHMARK(BM_MixsynBisectionWithCertificate)->Unit(benchmark::kMillisecond);

// The certificate of eq (56) in the paper's loop (closed-loop poles, ||M||inf and its three
// channel norms).
void BM_CertifyEq56(benchmark::State& state) {
  const robust::AugmentedPlant aug =
      robust::augw(plant::paper_transfer_function("G_N"), paper_weights());
  const hevctl::lti::StateSpace k = hevctl::lti::ss(plant::paper_transfer_function("C_hinf"));
  for (auto _ : state) benchmark::DoNotOptimize(robust::certify(aug.p, k, 1, 1, aug.nz));
}
BENCHMARK(BM_CertifyEq56)->Unit(benchmark::kMillisecond);

}  // namespace
