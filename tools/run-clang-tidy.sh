#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs clang-tidy (checks and options: .clang-tidy) on hevctl's own .cc files, in parallel.
#   tools/run-clang-tidy.sh [-p BUILD_DIR] [-j JOBS] [-T] [FILE.cc ...]
# BUILD_DIR (default build/) must hold compile_commands.json: configure first, e.g.
# `cmake --preset default`. Without FILEs, every .cc under src/ and bench/ that the
# compilation database lists (generated sources in the build directory are skipped);
# -T leaves out the tests (src/hevctl/*/test/, about 45 % of the files and of the time).
# Exit status 0 when clean, 1 when clang-tidy reported an error (every enabled check is one).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
jobs=2
skip_tests=0
while getopts "p:j:Th" opt; do
  case "$opt" in
    p) build_dir="$(cd "$OPTARG" && pwd)" ;;
    j) jobs="$OPTARG" ;;
    T) skip_tests=1 ;;
    *) sed -n '3,9p' "${BASH_SOURCE[0]}"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))

clang_tidy="${CLANG_TIDY:-clang-tidy}"
command -v "$clang_tidy" >/dev/null || { echo "run-clang-tidy: $clang_tidy not found" >&2; exit 2; }
db="$build_dir/compile_commands.json"
[[ -f "$db" ]] || { echo "run-clang-tidy: no $db (configure first)" >&2; exit 2; }

files=()
if (($# > 0)); then
  for f in "$@"; do files+=("$(realpath "$f")"); done
else
  # The project's sources as the compilation database names them (absolute paths), minus
  # anything generated into a build directory.
  mapfile -t files < <(grep -o '"file": *"[^"]*"' "$db" | sed 's/.*"file": *"\(.*\)"/\1/' |
    grep -E "^$root/(src|bench)/.*\.cc$" | sort -u)
  if ((skip_tests == 1)); then
    mapfile -t files < <(printf '%s\n' "${files[@]}" | grep -v -E "^$root/src/.*/test/")
  fi
fi
((${#files[@]} > 0)) || { echo "run-clang-tidy: no files to check" >&2; exit 2; }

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
export clang_tidy build_dir logs
echo "run-clang-tidy: $("$clang_tidy" --version | grep -o 'version [0-9.]*'), ${#files[@]} files, -j$jobs"
start=$SECONDS
status=0
printf '%s\0' "${files[@]}" | xargs -0 -n1 -P"$jobs" bash -c '
  log="$logs/$(echo "$1" | tr / _).log"
  if "$clang_tidy" -p "$build_dir" --quiet "$1" >"$log" 2>&1; then rm -f "$log"; else exit 1; fi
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
