#!/usr/bin/env bash
# Installs every build, test and report dependency of hevctl from Debian packages (chromium:
# the test that loads report.html headless; ninja-build: the presets' generator; clang and its
# sanitizer runtimes, libclang-rt-14-dev: the asan preset and the libFuzzer targets; parallel,
# slurm-wlm and munge: the campaign tests, which run GNU parallel and a private single-node
# Slurm, tools/slurm-single-node.sh; pybind11-dev, python3-dev, python3-numpy: the Python module,
# python3-pytest and python3-matplotlib: its tests and docs/python.md's example;
# libopenblas0-pthread: .ci/run's openblas stage, the test suite with OpenBLAS as the BLAS).
# The system's BLAS/LAPACK stays the reference one (libblas3/liblapack3): installing OpenBLAS
# would switch Debian's alternatives to it (priority 100 against 10), so they are pinned to the
# reference (manual mode) before the install, which then leaves them alone, and again after it;
# the tests select OpenBLAS per process with LD_LIBRARY_PATH=/usr/lib/<triplet>/openblas-pthread.
# Idempotent; run as root (or through sudo). Nothing is downloaded from anywhere else.
#   tools/setup-deps.sh            build + test + report dependencies
#   tools/setup-deps.sh --reference  also GNU Octave + octave-control and Python 3 with scipy and
#                                    numpy (tools/reference/ scripts)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config gfortran
  clang libclang-rt-14-dev
  libeigen3-dev
  libslicot-dev liblapack-dev libblas-dev
  libsundials-dev
  libboost-dev libboost-math-dev librandom123-dev
  libfuzzylite-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox chromium
  parallel slurm-wlm munge
  clang-format clang-tidy
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  libopenblas0-pthread
)
if [[ "${1:-}" == "--reference" ]]; then
  packages+=(octave octave-control python3-scipy python3-numpy)
fi

sudo_cmd=()
if ((EUID != 0)); then
  sudo_cmd=(sudo)
fi

# Points libblas.so.3-<triplet> and liblapack.so.3-<triplet> at the reference implementation
# (.../blas/libblas.so.3, .../lapack/liblapack.so.3) where it is installed and not already the
# manual choice; one update-alternatives call each, nothing else touched.
pin_reference_blas() {
  local name lib ref
  for lib in blas lapack; do
    name="$(update-alternatives --get-selections 2>/dev/null |
      awk -v p="lib$lib.so.3-" 'index($1, p) == 1 { print $1 " " $2 " " $3; exit }')"
    [[ -n "$name" ]] || continue
    read -r name mode current <<<"$name"
    ref="$(update-alternatives --list "$name" | grep "/$lib/lib$lib.so.3\$" | head -1 || true)"
    [[ -n "$ref" ]] || continue
    if [[ "$mode" != manual || "$current" != "$ref" ]]; then
      echo "setup-deps: $name -> $ref (the reference; OpenBLAS is selected per run)"
      "${sudo_cmd[@]}" update-alternatives --quiet --set "$name" "$ref"
    fi
  done
}
pin_reference_blas

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "setup-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
# On a fresh machine the reference and OpenBLAS arrive together, in auto mode: pin again.
pin_reference_blas
