#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs clang-tidy (checks and options: .clang-tidy) on hevctl's own .cc files, in parallel.
#   tools/run-clang-tidy.sh [-p BUILD_DIR] [-u UNITY_BUILD_DIR] [-j JOBS] [-T] [FILE.cc ...]
# BUILD_DIR (default build/) must hold compile_commands.json: configure first, e.g.
# `cmake --preset default`. Without FILEs, every .cc under src/ and bench/ that the
# compilation database lists (generated sources in the build directory are skipped);
# -T leaves out the tests (src/hevctl/*/test/, about 45 % of the files and of the time) and their
# support library (src/hevctl/test_support/: its reference SVD and eigen-solver,
# linear_algebra.cc, cost clang-tidy 19 s alone).
# A unity batch (CMake's Unity/unity_N_cxx.cxx, HEVCTL_UNITY_BUILD) is checked as one
# translation unit for the sources it includes, parsing the headers they share once: the batches
# of UNITY_BUILD_DIR's database with -u (what CI does: -u build-tidy, `cmake --preset tidy`,
# configure only), else those of BUILD_DIR's; a FILE in a batch is checked with its batch.
# Exit status 0 when clean, 1 when clang-tidy reported an error (every enabled check is one).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
unity_dir=""
jobs=2
skip_tests=0
while getopts "p:u:j:Th" opt; do
  case "$opt" in
    p) build_dir="$(cd "$OPTARG" && pwd)" ;;
    u) unity_dir="$(cd "$OPTARG" && pwd)" ;;
    j) jobs="$OPTARG" ;;
    T) skip_tests=1 ;;
    *) sed -n '3,13p' "${BASH_SOURCE[0]}"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))

clang_tidy="${CLANG_TIDY:-clang-tidy}"
command -v "$clang_tidy" >/dev/null || { echo "run-clang-tidy: $clang_tidy not found" >&2; exit 2; }
db="$build_dir/compile_commands.json"
[[ -f "$db" ]] || { echo "run-clang-tidy: no $db (configure first)" >&2; exit 2; }
batch_db="${unity_dir:-$build_dir}/compile_commands.json"
[[ -f "$batch_db" ]] || { echo "run-clang-tidy: no $batch_db (configure first)" >&2; exit 2; }

# The translation units to run clang-tidy on (units) and the project's .cc files they check
# (files); batch_of maps a source to the unity batch that includes it.
db_files() { grep -o '"file": *"[^"]*"' "$1" | sed 's/.*"file": *"\(.*\)"/\1/' | sort -u; }
is_batch() { [[ "$1" =~ /Unity/unity_[0-9]+_cxx\.cxx$ ]]; }
# The Python bindings (src/hevctl/python/) are left out of the default set: pybind11's headers
# cost clang-tidy about 20 s of CPU per file (measured: lti_bindings.cc 24 s), some 100 s for
# the five, which CI's budget does not have; name them as FILEs to check them.
is_project_source() {
  [[ "$1" =~ ^"$root"/(src|bench)/.*\.cc$ ]] &&
    ! [[ "$1" =~ ^"$root"/src/hevctl/python/ ]] &&
    ! { ((skip_tests == 1)) && [[ "$1" =~ ^"$root"/src/(.*/test/|hevctl/test_support/) ]]; }
}
declare -A batch_of=()
batches=()
while read -r b; do
  is_batch "$b" || continue
  batches+=("$b")
  while read -r s; do batch_of["$s"]="$b"; done < <(sed -n 's/^#include "\(.*\)"$/\1/p' "$b")
done < <(db_files "$batch_db")
units=()
files=()
if (($# > 0)); then
  for arg in "$@"; do
    f="$(realpath "$arg")"
    files+=("$f")
    unit="${batch_of["$f"]:-$f}"
    printf '%s\n' "${units[@]}" | grep -qxF "$unit" || units+=("$unit")
  done
else
  # The project's sources as the compilation database names them (absolute paths), minus
  # anything else generated into a build directory; the batches first, as the longest units.
  for b in "${batches[@]}"; do
    checked=0
    for s in "${!batch_of[@]}"; do
      if [[ "${batch_of["$s"]}" == "$b" ]] && is_project_source "$s"; then
        files+=("$s")
        checked=1
      fi
    done
    ((checked == 0)) || units+=("$b")
  done
  while read -r f; do
    if ! is_batch "$f" && is_project_source "$f" && [[ -z "${batch_of["$f"]:-}" ]]; then
      files+=("$f")
      units+=("$f")
    fi
  done < <(db_files "$db")
fi
((${#units[@]} > 0)) || { echo "run-clang-tidy: no files to check" >&2; exit 2; }

logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
# The tests are compiled with a precompiled header (CMakeLists.txt: hevctl_test_pch). g++'s
# .gch is not a PCH that clang can read, and clang-tidy needs none: check against a copy of the
# database without the PCH flags (the tests include what they use; the PCH only adds headers).
if grep -q 'cmake_pch\.hxx' "$db"; then
  mkdir "$logs/db"
  sed -E -e 's# -Winvalid-pch##g' \
         -e 's# -Xclang -include-pch -Xclang [^ "]*cmake_pch\.hxx\.pch##g' \
         -e 's# -Xclang -include -Xclang [^ "]*cmake_pch\.hxx##g' \
         -e 's# -include [^ "]*cmake_pch\.hxx##g' "$db" >"$logs/db/compile_commands.json"
  build_dir="$logs/db"
fi
batch_dir="$(dirname "$batch_db")"
[[ -n "$unity_dir" ]] || batch_dir="$build_dir"
export clang_tidy build_dir batch_dir logs
echo "run-clang-tidy: $("$clang_tidy" --version | grep -o 'version [0-9.]*'), ${#files[@]} files" \
     "in ${#units[@]} translation units, -j$jobs"
start=$SECONDS
status=0
printf '%s\0' "${units[@]}" | xargs -0 -n1 -P"$jobs" bash -c '
  log="$logs/$(echo "$1" | tr / _).log"
  db_dir="$build_dir"
  [[ "$1" =~ /Unity/unity_[0-9]+_cxx\.cxx$ ]] && db_dir="$batch_dir"
  if "$clang_tidy" -p "$db_dir" --quiet "$1" >"$log" 2>&1; then rm -f "$log"; else exit 1; fi
' _ || status=1
# Print the failing files' diagnostics once each (a header's finding shows up in every file that
# includes it), without clang-tidy's "N warnings generated" chatter.
shopt -s nullglob
logs_list=("$logs"/*.log)
if ((${#logs_list[@]} > 0)); then
  cat "${logs_list[@]}" |
    grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Error while processing' |
    awk '/^[^ ].*:[0-9]+:[0-9]+: (error|warning):/ { key = $0; show = !(key in seen); seen[key] = 1 }
         show { print }
         END { n = 0; for (k in seen) n++; print n " distinct findings" }'
fi
echo "run-clang-tidy: ${#files[@]} files in $((SECONDS - start)) s: $([[ $status == 0 ]] && echo clean || echo FAILED)"
exit "$status"
