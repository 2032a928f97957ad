// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace hevctl::cli {

/// Exit codes of the command-line contract (../shared/DESIGN.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitNumericalFailure = 1;
inline constexpr int kExitBadInput = 2;
/// A bug in hevctl (std::logic_error that is not bad input, std::bad_alloc, ...), reported as such.
inline constexpr int kExitInternalError = 3;

/// A numerical outcome that makes the command fail with exit code 1 (unstable loop,
/// solver failure, ...). The command has already printed what it could.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Registers `hevctl analyze` on `app`; `run` is set to the action to execute if chosen.
void register_analyze(CLI::App& app, std::function<int()>& run);
/// `hevctl simulate`: one nonlinear closed-loop run.
void register_simulate(CLI::App& app, std::function<int()>& run);
/// `hevctl linearize`: Jacobian linearization (linmod-compatible or at trim).
void register_linearize(CLI::App& app, std::function<int()>& run);
/// `hevctl kharitonov`: interval-polynomial robust stability and the paper's margins.
void register_kharitonov(CLI::App& app, std::function<int()>& run);
/// `hevctl montecarlo`: uncertain-parameter sweeps, statistics and worst cases.
void register_montecarlo(CLI::App& app, std::function<int()>& run);
/// `hevctl merge`: the shard files of `montecarlo --shard` combined into the unsharded output.
void register_merge(CLI::App& app, std::function<int()>& run);
/// Checks `hevctl montecarlo ARGS --shard I/N --out OUT` for every shard I of `shards` as
/// montecarlo checks its options before it starts (the same code): throws
/// std::invalid_argument (or NumericalFailure) with montecarlo's message; runs nothing, writes
/// nothing. campaign calls it before it prints a script.
void check_montecarlo_shards(const std::vector<std::string>& args, std::size_t shards,
                             const std::string& out);
/// `hevctl campaign slurm|parallel`: a bash script running a sharded montecarlo and its merge.
void register_campaign(CLI::App& app, std::function<int()>& run);
/// `hevctl reduce`: controller order reduction and closed-loop re-verification.
void register_reduce(CLI::App& app, std::function<int()>& run);
/// `hevctl hinf`: mixed-sensitivity H-inf synthesis (hinfopt emulation or gamma bisection).
void register_hinf(CLI::App& app, std::function<int()>& run);
/// `hevctl discretize`: c2d of a controller in state space.
void register_discretize(CLI::App& app, std::function<int()>& run);
/// `hevctl codegen`: a controller as C99 with test vectors.
void register_codegen(CLI::App& app, std::function<int()>& run);
/// `hevctl cycles`: the built-in drive cycles with their regulatory figures.
void register_cycles(CLI::App& app, std::function<int()>& run);
/// `hevctl reproduce`: the paper's tables regenerated, the paper's value beside ours.
void register_reproduce(CLI::App& app, std::function<int()>& run);
/// `hevctl drive-quality`: SAE J2951 ratings and EPA trace tolerance of a driven trace.
void register_drive_quality(CLI::App& app, std::function<int()>& run);

}  // namespace hevctl::cli
