// SPDX-License-Identifier: GPL-3.0-or-later
// Timings of the LTI core on the paper's systems: the nominal plant G_N of eq (28), the
// seventh-order H∞ controller of eq (56) and the loop G_N * 1e-4 that `hevctl analyze`
// examines. Run build*/bin/hevctl_lti_bench (a Release build gives the honest numbers).
#include <string>

#include <benchmark/benchmark.h>

#include "hevctl/lti/frequency.h"
#include "hevctl/lti/norms.h"
#include "hevctl/lti/polynomial.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/lti/transfer_function.h"

namespace {

using hevctl::lti::Polynomial;
using hevctl::lti::TransferFunction;

// The paper's numbers below repeat data/paper.toml ([tf.G_N], [tf.C_hinf]): this bench links
// only hevctl::lti, which sits below the plant library that embeds the file, and the parser
// benchmarks measure exactly this text.
// Eq (28): G_N(s) = 5e7 / (s^5 + 691.7 s^4 + 1.95e4 s^3 + 6.17e4 s^2 + 5.08e4 s + 25.4).
constexpr const char* kPlantGn = "5e7/(s^5+691.7s^4+1.95e4s^3+6.17e4s^2+5.08e4s+25.4)";

// Eq (56): the H∞ controller, as printed.
constexpr const char* kControllerHinf =
    "(0.23s^7+183.7s^6+2.1e4s^5+5e5s^4+2.1e6s^3+3.1e6s^2+1.53e6s+770.2)/"
    "(s^7+824.4s^6+1.15e5s^5+5.16e6s^4+1.12e8s^3+1.23e9s^2+1.13e9s+1.13e7)";

TransferFunction nominal_loop() {
  return TransferFunction::parse(kPlantGn) * TransferFunction(1e-4);
}

void bm_polynomial_roots_eq28(benchmark::State& state) {
  const Polynomial den{1.0, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4};
  for (auto _ : state) {
    benchmark::DoNotOptimize(den.roots());
  }
}
BENCHMARK(bm_polynomial_roots_eq28);

void bm_parse_controller_eq56(benchmark::State& state) {
  const std::string text = kControllerHinf;
  for (auto _ : state) {
    benchmark::DoNotOptimize(TransferFunction::parse(text));
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(text.size()));
}
BENCHMARK(bm_parse_controller_eq56);

void bm_stability_margins_nominal_loop(benchmark::State& state) {
  const TransferFunction loop = nominal_loop();
  for (auto _ : state) {
    benchmark::DoNotOptimize(hevctl::lti::stability_margins(loop));
  }
}
BENCHMARK(bm_stability_margins_nominal_loop);

void bm_step_info_nominal_closed_loop(benchmark::State& state) {
  const TransferFunction closed = hevctl::lti::feedback(nominal_loop());
  for (auto _ : state) {
    benchmark::DoNotOptimize(hevctl::lti::step_info(closed));
  }
}
BENCHMARK(bm_step_info_nominal_closed_loop)->Unit(benchmark::kMicrosecond);

void bm_hinf_norm_nominal_closed_loop(benchmark::State& state) {
  const TransferFunction closed = hevctl::lti::feedback(nominal_loop());
  for (auto _ : state) {
    benchmark::DoNotOptimize(hevctl::lti::hinf_norm(closed));
  }
}
BENCHMARK(bm_hinf_norm_nominal_closed_loop)->Unit(benchmark::kMicrosecond);

void bm_hinf_norm_controller_eq56(benchmark::State& state) {
  const TransferFunction controller = TransferFunction::parse(kControllerHinf);
  for (auto _ : state) {
    benchmark::DoNotOptimize(hevctl::lti::hinf_norm(controller));
  }
}
BENCHMARK(bm_hinf_norm_controller_eq56)->Unit(benchmark::kMicrosecond);

}  // namespace
