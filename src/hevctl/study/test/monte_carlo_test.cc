// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/plant/paper_models.h"
#include "hevctl/study/campaign.h"

namespace hevctl::study {
namespace {

// `samples` uniform samples of seed `seed` on `threads` threads.
MonteCarloOptions options(std::size_t samples, std::uint64_t seed, unsigned threads) {
  MonteCarloOptions o;
  o.samples = samples;
  o.seed = seed;
  o.threads = threads;
  return o;
}

// tools/reference/analyze_reference.json, loop "G_N*1e-4" (GNU Octave 7.3 + control 3.4):
// GM 29.885145 dB at 1.6141488 rad/s, PM 83.466678 deg at 0.098148943 rad/s, rise 19.426347 s,
// settling 35.666573 s, overshoot 0. Tolerance: the 4 significant digits of `hevctl analyze`'s
// own test (cli/test/analyze_test.cc).
TEST(LoopFigures, ReproduceAnalyzeOnThePrintedNominalLoop) {
  const LoopFigures f =
      loop_figures(plant::paper_transfer_function("G_N"), lti::TransferFunction(1e-4));
  EXPECT_TRUE(f.stable);
  EXPECT_NEAR(f.gain_margin_db, 29.885145, 1e-4 * 29.885);
  EXPECT_NEAR(f.phase_crossover_rad_s, 1.6141488, 1e-4 * 1.614);
  EXPECT_NEAR(f.phase_margin_deg, 83.466678, 1e-4 * 83.47);
  EXPECT_NEAR(f.gain_crossover_rad_s, 0.098148943, 1e-4 * 0.0981);
  EXPECT_NEAR(f.rise_time_s, 19.426347, 1e-4 * 19.43);
  EXPECT_NEAR(f.settling_time_s, 35.666573, 1e-4 * 35.67);
  EXPECT_EQ(f.overshoot_pct, 0.0);
  // closed_loop_poles of the same reference: slowest -0.11419424525517662.
  EXPECT_NEAR(f.spectral_abscissa, -0.11419424525517662, 1e-8);
}

// The sampled family at Table 1 nominal is eq (28) before the paper's rounding to 3-4 digits
// (its den[1] 691.62 vs printed 691.7): the figures agree with Table 7's "P Nominal" row
// (GM 29.9 dB, PM 83.5 deg, RT 19.4 s, ST 35.7 s), which the paper computed on the rounded
// eq (28), to within one unit of its last printed digit (the unrounded family gives GM 29.846,
// PM 83.449: the rounding of eq 28 alone moves them by 0.04).
TEST(LoopFigures, SampledFamilyAtNominalIsEq28) {
  const LtiMonteCarloResult r = [] {
    MonteCarloOptions o;
    o.samples = 1;
    return lti_monte_carlo(lti::TransferFunction(1e-4), o);
  }();
  EXPECT_NEAR(r.nominal.gain_margin_db, 29.9, 0.1);
  EXPECT_NEAR(r.nominal.phase_margin_deg, 83.5, 0.1);
  EXPECT_NEAR(r.nominal.rise_time_s, 19.4, 0.1);
  EXPECT_NEAR(r.nominal.settling_time_s, 35.7, 0.2);  // 35.54: eq 28's rounding moves ST most
  // Eq (29) G_L is the lower column with Table 1's printed J = 0.009, B = 0.082: den
  // s^5 + 764 s^4 + 1.19e4 s^3 + 9.1e4 s^2 + 2.5e5 s + 200, num 1.87e8 (printed 3 digits).
  ASSERT_EQ(r.columns.size(), 3U);
  EXPECT_EQ(r.columns[0].column, "lower");
  const std::vector<double> den = r.columns[0].plant.normalized().den().coefficients();
  const double printed[] = {1.0, 764.0, 1.19e4, 9.1e4, 2.5e5, 200.0};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(den[k], printed[k], 5e-3 * printed[k]) << k;
}

TEST(MonteCarlo, IdenticalForAnyThreadCount) {
  const LtiMonteCarloResult one = lti_monte_carlo(lti::TransferFunction(1e-4), options(24, 7, 1));
  const LtiMonteCarloResult two = lti_monte_carlo(lti::TransferFunction(1e-4), options(24, 7, 2));
  ASSERT_EQ(one.samples.size(), two.samples.size());
  for (std::size_t i = 0; i < one.samples.size(); ++i) {
    EXPECT_EQ(one.samples[i].x, two.samples[i].x);
    EXPECT_EQ(one.samples[i].figures.gain_margin_db, two.samples[i].figures.gain_margin_db);
    EXPECT_EQ(one.samples[i].figures.rise_time_s, two.samples[i].figures.rise_time_s);
  }
  EXPECT_EQ(one.gain_margin_db.median, two.gain_margin_db.median);
  EXPECT_EQ(one.worst_index, two.worst_index);
  for (const LtiSample& s : one.samples) EXPECT_TRUE(one.box.contains(s.x));
}

TEST(MonteCarlo, Table1BoxHasTheTwentyIntervals) {
  const robust::ParameterBox box = table1_box();
  EXPECT_EQ(box.dimension(), 20U);  // Table 1: 24 numeric rows − θ0, g − printed J, B
  const std::size_t m = box.index_of("m");
  EXPECT_EQ(box.lower()[m], 750.0);
  EXPECT_EQ(box.upper()[m], 1250.0);
}

// The paper's scenario with RK4 at 1 ms (the montecarlo command's default solver).
Scenario fast_scenario(const std::string& controller) {
  Scenario s;
  hevctl::study::set_option(s, "controller", controller);
  hevctl::study::set_option(s, "solver", "rk4");
  s.rk4_step = 1e-3;
  return s;
}

TEST(MonteCarlo, BadInputThrows) {
  MonteCarloOptions o;
  o.samples = 0;
  EXPECT_THROW((void)lti_monte_carlo(lti::TransferFunction(1e-4), o), std::invalid_argument);
  EXPECT_THROW((void)nonlinear_monte_carlo(PreparedScenario(fast_scenario("pid")), o),
               std::invalid_argument);
}

// The nominal nonlinear run finishes and its IAE is positive and finite (the paper's
// profile, 10° grade). Two samples with 1 and 2 threads give identical numbers.
TEST(NonlinearMonteCarlo, DeterministicAndFinite) {
  const PreparedScenario scenario(fast_scenario("pid"));
  const NonlinearMonteCarloResult one = nonlinear_monte_carlo(scenario, options(2, 3, 1));
  const NonlinearMonteCarloResult two = nonlinear_monte_carlo(scenario, options(2, 3, 2));
  EXPECT_TRUE(one.nominal.ok) << one.nominal.status;
  EXPECT_GT(one.nominal.iae, 0.0);
  EXPECT_TRUE(std::isfinite(one.nominal.ise));
  for (std::size_t i = 0; i < one.samples.size(); ++i) {
    EXPECT_EQ(one.samples[i].status, two.samples[i].status);
    if (one.samples[i].ok) {
      EXPECT_EQ(one.samples[i].iae, two.samples[i].iae);
      // The drive-quality figures of each run (study::drive_metrics), in the statistics too.
      EXPECT_EQ(one.samples[i].rmsse_mps, two.samples[i].rmsse_mps);
      EXPECT_GT(one.samples[i].rmsse_mps, 0.0);
      EXPECT_TRUE(std::isfinite(one.samples[i].dr_pct));
      EXPECT_EQ(one.samples[i].trace_violations, 0.0);  // the PID holds the 2 mph band
    }
  }
  EXPECT_EQ(one.rmsse.count, one.ok_count);
  EXPECT_EQ(one.trace_violations.count, one.ok_count);
  EXPECT_LE(one.rmsse.min, one.rmsse.max);
}

// Every controller runs on the nonlinear plant: the H∞ controller of eq (56) in the single loop
// gives statistics of its own (not the PID's), deterministic for 1 and 2 threads, and a random
// grade per sample gives each sample its own seed.
TEST(NonlinearMonteCarlo, RunsTheScenariosController) {
  const PreparedScenario hinf(fast_scenario("paper:C_hinf"));
  EXPECT_EQ(hinf.topology(), sim::LoopTopology::kSingle);
  const MonteCarloOptions o = options(3, 5, 2);
  const NonlinearMonteCarloResult one = nonlinear_monte_carlo(hinf, options(3, 5, 1));
  const NonlinearMonteCarloResult two = nonlinear_monte_carlo(hinf, o);
  const NonlinearMonteCarloResult pid =
      nonlinear_monte_carlo(PreparedScenario(fast_scenario("pid")), o);
  ASSERT_TRUE(one.nominal.ok) << one.nominal.status;
  ASSERT_TRUE(pid.nominal.ok) << pid.nominal.status;
  EXPECT_NE(one.nominal.iae, pid.nominal.iae);
  for (std::size_t i = 0; i < one.samples.size(); ++i) {
    EXPECT_EQ(one.samples[i].status, two.samples[i].status);
    EXPECT_EQ(one.samples[i].iae, two.samples[i].iae);
  }
  NonlinearOptions per_sample;
  per_sample.random_grade_per_sample = true;
  const NonlinearMonteCarloResult graded = nonlinear_monte_carlo(hinf, o, per_sample);
  EXPECT_NE(graded.samples[0].grade_seed, graded.samples[1].grade_seed);
}

TEST(MonteCarlo, ShardsPartitionTheSamplesAndEachIsTheWholeRunsSlice) {
  for (const std::size_t n : {1U, 7U, 40U, 1001U}) {
    for (const std::size_t shards : {1U, 3U, 7U}) {
      if (shards > n) continue;
      std::size_t next = 0;
      for (std::size_t k = 0; k < shards; ++k) {
        const auto [first, last] = shard_range(n, k, shards);
        EXPECT_EQ(first, next);
        EXPECT_LT(first, last);
        next = last;
      }
      EXPECT_EQ(next, n);
    }
  }
  EXPECT_THROW(shard_range(5, 5, 5), std::invalid_argument);
  EXPECT_THROW(shard_range(5, 0, 6), std::invalid_argument);
  MonteCarloOptions o;
  o.samples = 12;
  o.scheme = robust::SamplingScheme::kLatinHypercube;
  const lti::TransferFunction c(1e-4);
  const LtiMonteCarloResult whole = lti_monte_carlo(c, o);
  const std::vector<LtiSample> part = lti_monte_carlo_samples(c, o, 5, 9);
  ASSERT_EQ(part.size(), 4U);
  for (std::size_t k = 0; k < part.size(); ++k) {
    EXPECT_EQ(part[k].index, 5 + k);
    EXPECT_EQ(part[k].x, whole.samples[5 + k].x);
    EXPECT_EQ(part[k].figures.spectral_abscissa, whole.samples[5 + k].figures.spectral_abscissa);
  }
}

// A campaign of study::Campaign's tests: 12 LTI samples of gain:1e-4 (Latin hypercube, seed 3)
// in 4 shards, each computed alone as `montecarlo --shard I/4` computes it.
struct TestCampaign {
  MonteCarloOptions options;
  lti::TransferFunction controller = lti::TransferFunction(1e-4);
  std::vector<Shard> shards;

  TestCampaign() {
    options.samples = 12;
    options.seed = 3;
    options.scheme = robust::SamplingScheme::kLatinHypercube;
    for (std::size_t k = 0; k < 4; ++k) {
      Shard s;
      s.source = "shard-" + std::to_string(k) + "-of-4.json";
      ShardHeader& h = s.header;
      h.version = "test";
      h.options = "{}";
      h.mode = MonteCarloMode::kLti;
      h.seed = options.seed;
      h.samples = options.samples;
      h.shards = 4;
      h.shard = k;
      std::tie(h.first, h.last) = shard_range(h.samples, k, h.shards);
      h.numerics = "blas";
      h.digest = "0123456789abcdef";
      s.lti = lti_monte_carlo_samples(controller, options, h.first, h.last);
      shards.push_back(std::move(s));
    }
  }
};

void expect_same_samples(const std::vector<LtiSample>& a, const std::vector<LtiSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].index, b[i].index);
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].figures.stable, b[i].figures.stable);
    EXPECT_EQ(a[i].figures.spectral_abscissa, b[i].figures.spectral_abscissa);
  }
}

// Every one of the 4! orders merges to the unsharded run's samples in index order, and so to
// its summary (the whole run computed by lti_monte_carlo is the reference).
TEST(Campaign, MergeOfShardsInAnyOrderIsTheUnshardedRun) {
  const TestCampaign c;
  const LtiMonteCarloResult whole = lti_monte_carlo(c.controller, c.options);
  std::vector<std::size_t> order = {0, 1, 2, 3};
  std::size_t orders = 0;
  do {
    Campaign campaign(1000);
    for (const std::size_t k : order) campaign.add(c.shards[k]);
    EXPECT_EQ(campaign.header().shard, order[0]);
    const MergedSamples m = std::move(campaign).merge(false);
    EXPECT_TRUE(m.missing_shards.empty());
    EXPECT_EQ(m.coverage, "");
    EXPECT_EQ(m.present_samples, 12U);
    EXPECT_EQ(m.campaign_source, c.shards[order[0]].source);
    expect_same_samples(m.lti, whole.samples);
    const LtiMonteCarloResult merged = lti_monte_carlo_summary(c.controller, c.options, m.lti);
    EXPECT_EQ(merged.stable_count, whole.stable_count);
    EXPECT_EQ(merged.worst_index, whole.worst_index);
    EXPECT_EQ(merged.spectral_abscissa.median, whole.spectral_abscissa.median);
    EXPECT_EQ(merged.spectral_abscissa.mean, whole.spectral_abscissa.mean);
    ++orders;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(orders, 24U);
}

// The streaming merge of the same shards, in any order, against the exact merge's samples:
// counts, min and max exact, the mean to rounding (a sum in another order), and the median,
// p05 and p95 within alpha of the order statistic x_(floor(q (n - 1))) of the sorted values
// (robust::QuantileSketch's contract).
TEST(Campaign, StreamingMergeEqualsTheInMemoryMerge) {
  const TestCampaign c;
  const double alpha = 1e-3;
  Campaign campaign(1000);
  for (const Shard& s : c.shards) campaign.add(s);
  const MergedSamples exact = std::move(campaign).merge(false);
  std::vector<double> abscissa;
  for (const LtiSample& s : exact.lti) abscissa.push_back(s.figures.spectral_abscissa);
  std::sort(abscissa.begin(), abscissa.end());
  const auto order_statistic = [&](double q) {
    return abscissa[static_cast<std::size_t>(q * static_cast<double>(abscissa.size() - 1))];
  };
  for (const std::vector<std::size_t>& order :
       {std::vector<std::size_t>{0, 1, 2, 3}, {3, 1, 0, 2}, {2, 3, 1, 0}}) {
    StreamingMerge merge(alpha);
    for (const std::size_t k : order) merge.add(c.shards[k]);
    const StreamingMergeResult r = merge.result(false);
    EXPECT_EQ(r.mode, MonteCarloMode::kLti);
    EXPECT_EQ(r.samples, 12U);
    EXPECT_EQ(r.of_samples, 12U);
    EXPECT_EQ(r.shards, 4U);
    EXPECT_EQ(r.of_shards, 4U);
    EXPECT_EQ(r.figures.size(), 6U);
    const robust::Statistics& st = r.figures.at("spectral_abscissa");
    EXPECT_EQ(st.count, abscissa.size());
    EXPECT_EQ(st.min, abscissa.front());
    EXPECT_EQ(st.max, abscissa.back());
    const double mean = std::accumulate(abscissa.begin(), abscissa.end(), 0.0) / 12.0;
    EXPECT_NEAR(st.mean, mean, 1e-14 * std::abs(mean));
    EXPECT_NEAR(st.median, order_statistic(0.5), alpha * std::abs(order_statistic(0.5)));
    EXPECT_NEAR(st.p05, order_statistic(0.05), alpha * std::abs(order_statistic(0.05)));
    EXPECT_NEAR(st.p95, order_statistic(0.95), alpha * std::abs(order_statistic(0.95)));
    std::size_t stable = 0;
    for (const LtiSample& s : exact.lti) stable += s.figures.stable ? 1 : 0;
    EXPECT_EQ(r.good, stable);
    EXPECT_EQ(r.figures.at("overshoot_pct").count + r.figures.at("overshoot_pct").non_finite,
              stable);
  }
}

TEST(Campaign, MissingDuplicateAndForeignShardsAreNamed) {
  const TestCampaign c;
  {
    Campaign campaign(1000);
    campaign.add(c.shards[2]);
    campaign.add(c.shards[0]);
    EXPECT_THROW(Campaign(campaign).merge(false), std::invalid_argument);
    const MergedSamples m = std::move(campaign).merge(true);
    EXPECT_EQ(m.missing_shards, (std::vector<std::size_t>{1, 3}));
    EXPECT_EQ(m.coverage, "6/12 samples, 2/4 shards (missing: 1, 3)");
    ASSERT_EQ(m.lti.size(), 6U);
    EXPECT_EQ(m.lti.front().index, 0U);
    EXPECT_EQ(m.lti.back().index, 8U);
  }
  {
    Campaign campaign(1000);
    campaign.add(c.shards[1]);
    campaign.add(c.shards[1]);
    EXPECT_THROW(std::move(campaign).merge(true), std::invalid_argument);
  }
  Shard other = c.shards[1];
  other.header.seed = 4;
  Campaign campaign(1000);
  campaign.add(c.shards[0]);
  try {
    campaign.add(other);
    ADD_FAILURE() << "a shard of another seed was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "merge: shard-1-of-4.json belongs to another seed than shard-0-of-4.json");
  }
  Campaign small(5);  // 3 samples a shard: the second exceeds 5
  small.add(c.shards[0]);
  EXPECT_THROW(small.add(c.shards[1]), std::invalid_argument);
  StreamingMerge streaming(1e-3);
  streaming.add(c.shards[3]);
  EXPECT_THROW(streaming.add(c.shards[3]), std::invalid_argument);
  EXPECT_THROW(streaming.result(false), std::invalid_argument);
  EXPECT_EQ(streaming.result(true).samples, 3U);
  EXPECT_EQ(samples_held(12, ShardIndex{3, 4}), 3U);
  EXPECT_EQ(samples_held(12, std::nullopt), 12U);
}

}  // namespace
}  // namespace hevctl::study
