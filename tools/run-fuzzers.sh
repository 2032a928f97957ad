#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds hevctl's libFuzzer targets (fuzz/*_fuzzer.cc) with clang, AddressSanitizer and UBSan,
# straight from the few sources each needs, and runs each for a bounded time.
#   tools/run-fuzzers.sh [-b BUILD_DIR] [-t SECONDS] [-j JOBS] [-n] [TARGET ...]
#   -b  where the binaries, the working corpora and any crash artifacts go (default build-fuzz/)
#   -t  seconds per target (default $HEVCTL_FUZZ_SECONDS, else 60); -n builds only
#   -j  targets built and run at a time (default $HEVCTL_CI_JOBS, else 2)
#   TARGET: tf_parser, params_toml, profile_csv, controller_file, shard_reader (default: all)
# Each run starts from the seed corpus fuzz/corpus/TARGET/ (hand-written valid and near-valid
# inputs; new inputs go to BUILD_DIR/corpus/TARGET/, never into the repository). The exit status
# is non-zero if a build failed or any target crashed, leaked, timed out (-timeout=10 s per
# input) or ran out of memory; the input that did it is BUILD_DIR/artifacts/TARGET-*.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build-fuzz"
seconds="${HEVCTL_FUZZ_SECONDS:-60}"
build_only=0
jobs="${HEVCTL_CI_JOBS:-2}"
while getopts "b:t:j:nh" opt; do
  case "$opt" in
    b) build_dir="$(mkdir -p "$OPTARG" && cd "$OPTARG" && pwd)" ;;
    t) seconds="$OPTARG" ;;
    j) jobs="$OPTARG" ;;
    n) build_only=1 ;;
    *) sed -n '3,14p' "${BASH_SOURCE[0]}"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
targets=("$@")
# The longest build first (controller_file, 47 s alone; the others 6-17 s): with two builds at a
# time the other four fit beside it, and the build phase lasts about as long as it does (59 s
# in the order tf_parser, params_toml, profile_csv, controller_file, shard_reader).
((${#targets[@]} > 0)) || targets=(controller_file shard_reader params_toml profile_csv tf_parser)

cxx="${HEVCTL_FUZZ_CXX:-clang++}"
command -v "$cxx" >/dev/null || { echo "run-fuzzers: $cxx not found (needs clang)" >&2; exit 2; }
mkdir -p "$build_dir/artifacts"

# The library sources (and libraries) each target needs: no SUNDIALS, SLICOT or fuzzylite.
# toml++ is compiled header-only, so that its parser is instrumented too, and without its
# internal assertions, as Debian builds libtomlplusplus: 3.3.0's parse_key() asserts on table
# headers such as "[*a]" that it then rejects with a parse error (an upstream bug, fixed by
# marzer/tomlplusplus#301; hevctl reports "[*a]" as bad input, exit 2), and without UBSan
# checks (fuzz/ubsan-ignorelist.txt says why).
src="$root/src/hevctl"
sources_of() {
  case "$1" in
    tf_parser)  # Polynomial::roots() calls LAPACK's dgeev
      echo "$src/lti/tf_parser.cc $src/lti/polynomial.cc $src/lti/transfer_function.cc -llapack" ;;
    params_toml)
      echo "$src/plant/parameter_sets.cc $src/plant/parameters.cc $src/plant/paper_data.cc" \
           "$build_dir/paper_toml_embedded.cc" ;;
    profile_csv)  # the paper's drive profile reads data/paper.toml
      echo "$src/sim/profiles.cc $src/plant/paper_data.cc $build_dir/paper_toml_embedded.cc" ;;
    controller_file)  # StateSpace's checks call SLICOT (eigenvalues, balancing)
      echo "$src/study/controller_file.cc $src/lti/state_space.cc $src/lti/slicot.cc" \
           "$src/lti/transfer_function.cc $src/lti/polynomial.cc -lslicot -llapack -lblas" ;;
    shard_reader)  # merge's shard file reader; study::shard_range alone (shard_range.cc)
      echo "$src/report/montecarlo_shard.cc $src/study/shard_range.cc" ;;
    *)
      echo "run-fuzzers: unknown target '$1' (tf_parser, params_toml, profile_csv," \
           "controller_file, shard_reader)" >&2
      return 2
      ;;
  esac
}

# data/paper.toml as the plant library embeds it (src/hevctl/plant/CMakeLists.txt).
cmake "-DINPUT=$root/data/paper.toml" "-DOUTPUT=$build_dir/paper_toml_embedded.cc" \
      "-DNAMESPACE=hevctl::plant::internal" "-DFUNCTION=embedded_paper_toml" \
      -P "$root/cmake/embed_data.cmake"

flags=(-std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
       -fno-sanitize-recover=all "-fsanitize-ignorelist=$root/fuzz/ubsan-ignorelist.txt"
       -I "$root/src" -isystem /usr/include/eigen3 -DTOML_HEADER_ONLY=1
       "-DTOML_ASSERT(expr)=static_assert(true)")

# One target: build, then (unless -n) run; prints its result lines, returns non-zero on failure.
build_one() {
  local t="$1" start=$SECONDS sources
  read -r -a sources <<<"$(sources_of "$t")"
  if ! "$cxx" "${flags[@]}" "$root/fuzz/${t}_fuzzer.cc" "${sources[@]}" \
      -o "$build_dir/${t}_fuzzer" >"$build_dir/$t.build.log" 2>&1; then
    cat "$build_dir/$t.build.log"
    echo "run-fuzzers: $t: build FAILED"
    return 1
  fi
  echo "run-fuzzers: $t built in $((SECONDS - start)) s"
}

run_one() {
  local t="$1" corpus="$build_dir/corpus/$1" log="$build_dir/$1.log" dict=()
  mkdir -p "$corpus"
  [[ -f "$root/fuzz/$t.dict" ]] && dict=("-dict=$root/fuzz/$t.dict")
  if "$build_dir/${t}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build_dir/artifacts/$t-" "${dict[@]}" \
      "$corpus" "$root/fuzz/corpus/$t" >"$log" 2>&1; then
    echo "run-fuzzers: $t passed in $seconds s: $(awk '/^stat::number_of_executed_units/ \
      { print $2 }' "$log") executions, corpus $(find "$corpus" -type f | wc -l) inputs"
  else
    tail -n 40 "$log"
    echo "run-fuzzers: $t FAILED (log $log, artifacts $build_dir/artifacts/$t-*)"
    return 1
  fi
}

# `fn` on each target, at most `n` at a time; non-zero if any failed.
in_parallel() {
  local n="$1" fn="$2" t running=0 rc=0
  shift 2
  for t in "$@"; do
    if ((running >= n)); then
      wait -n || rc=1
      running=$((running - 1))
    fi
    "$fn" "$t" &
    running=$((running + 1))
  done
  while ((running > 0)); do
    wait -n || rc=1
    running=$((running - 1))
  done
  return "$rc"
}

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
for t in "${targets[@]}"; do sources_of "$t" >/dev/null || exit 2; done
# Every target is built before any runs: a fuzzer running beside a build would take the cores
# the build needs (the controller_file target, with SLICOT and Eigen, took 110 s of wall time
# beside four running fuzzers, 50 s alone), and the stage lasts as long as its last target.
# The builds use at most as many jobs as there are cores; then up to JOBS fuzzers run at once
# (each one process on one core's share: -max_total_time is wall time).
cores="$(nproc)"
status=0
in_parallel "$((jobs < cores ? jobs : cores))" build_one "${targets[@]}" || status=1
if ((status == 0 && build_only == 0)); then
  in_parallel "$jobs" run_one "${targets[@]}" || status=1
fi
exit "$status"
