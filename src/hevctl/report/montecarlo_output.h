// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The results of `hevctl montecarlo` as data: the JSON documents of the LTI mode (Table 7's
// "Uncertain" rows), the nonlinear mode (IAE/ISE over the samples) and the physical-box worst
// case, and their CSV files (samples.csv, worst_case.csv).

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "hevctl/robust/sampling.h"
#include "hevctl/study/campaign.h"
#include "hevctl/study/kharitonov_cases.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/physical_box.h"
#include "hevctl/study/scenario.h"

namespace hevctl::report {

/// {"min", "max", "median", "p05", "p95", "mean", "count", "non_finite"}.
nlohmann::json statistics_json(const robust::Statistics& s);

/// The LTI mode; `controller` is the spec the loop was built from (paper:C_hinf, gain:1e-4 add
/// Table 7's printed rows under "paper").
nlohmann::json lti_monte_carlo_json(const std::string& controller,
                                    const study::MonteCarloOptions& options,
                                    const study::LtiMonteCarloResult& result);

/// The nonlinear mode over `scenario`; `grade` is the --grade spec as given.
nlohmann::json nonlinear_monte_carlo_json(const std::string& controller, const std::string& grade,
                                          const study::MonteCarloOptions& options,
                                          const study::PreparedScenario& scenario,
                                          const study::NonlinearMonteCarloResult& result);

/// The physical-box worst case beside Kharitonov's verdict on the coefficient box of eq (61).
nlohmann::json worst_case_json(const study::PhysicalBoxResult& result,
                               const study::IntervalPlantVerdict& kharitonov,
                               robust::SamplingScheme scheme);

/// samples.csv of the LTI mode: index, the parameters, then the loop figures.
std::string lti_samples_csv(const study::LtiMonteCarloResult& result);
/// samples.csv of the nonlinear mode: index, the parameters, status, iae, ise.
std::string nonlinear_samples_csv(const study::NonlinearMonteCarloResult& result);
/// worst_case.csv: parameter,value rows of the worst point and its spectral abscissa.
std::string worst_case_csv(const study::PhysicalBoxResult& result);

/// The run's options as a shard header carries them (study::ShardHeader::options): a compact
/// JSON object's text (samples and seed as decimal strings, the scenario as its TOML), what
/// run_from_options() reads back.
std::string run_options_text(const study::MonteCarloRun& run);
/// The run from a shard header's options; throws std::invalid_argument "merge: SOURCE: its
/// options are not montecarlo's (...)" for anything run_options_text() does not write.
study::MonteCarloRun run_from_options(const std::string& options, const std::string& source);
/// The run as a command line, for people (study::ShardHeader::command).
std::string run_command_line(const study::MonteCarloRun& run);
/// The header of shard `index` of `run`: its range (study::shard_range), the `inputs` with
/// their digests, the numerical libraries of this process and the digest.
study::ShardHeader shard_header(const study::MonteCarloRun& run, study::ShardIndex index,
                                std::map<std::string, std::string> inputs, std::string version);

/// merge --streaming's document: the coverage, the good count (stable_count or ok_count) and
/// the statistics per figure (non-finite values as null).
nlohmann::json streaming_merge_json(const study::StreamingMergeResult& result);

}  // namespace hevctl::report
