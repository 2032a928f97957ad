#!/usr/bin/env bash
# Installs every build, test and report dependency of hevctl from Debian packages (chromium:
# the test that loads report.html headless; ninja-build: the presets' generator; clang and its
# sanitizer runtimes, libclang-rt-14-dev: the asan preset and the libFuzzer targets; lld: the
# linker of every preset (a third of GNU ld's time, CMakeLists.txt HEVCTL_LINKER); parallel,
# slurm-wlm and munge: the campaign tests, which run GNU parallel and a private single-node
# Slurm, tools/slurm-single-node.sh; pybind11-dev, python3-dev, python3-numpy: the Python module,
# python3-pytest and python3-matplotlib: its tests and docs/python.md's example;
# libopenblas0-pthread: .ci/run's openblas stage, the test suite with OpenBLAS as the BLAS).
# The system's BLAS/LAPACK choice is left as it was (see the end); the tests select the other
# one per process with LD_LIBRARY_PATH (.ci/run's openblas stage).
# Idempotent; run as root (or through sudo). Nothing is downloaded from anywhere else.
#   tools/setup-deps.sh            build + test + report dependencies
#   tools/setup-deps.sh --reference  also GNU Octave + octave-control and Python 3 with scipy and
#                                    numpy (tools/reference/ scripts)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config gfortran
  clang libclang-rt-14-dev lld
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

# The system's BLAS/LAPACK choice (Debian's libblas.so.3-<triplet> and liblapack.so.3-<triplet>
# alternatives) as "name path" lines.
blas_selections() {
  update-alternatives --get-selections 2>/dev/null |
    awk '$1 ~ /^lib(blas|lapack)\.so\.3-/ { print $1 " " $3 }'
}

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
blas_before="$(blas_selections)"
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
# Installing libopenblas0-pthread would switch an existing reference BLAS/LAPACK to OpenBLAS
# (priority 100 against 10): put back what the system had, so that this script changes no
# program's BLAS. A choice the system already had, OpenBLAS included, is never touched; on a
# fresh machine, where both arrive together, Debian's choice (OpenBLAS) stands. .ci/run's
# openblas stage runs the suite again with whichever of the two the test stage did not use.
while read -r name path; do
  [[ -n "$name" ]] || continue
  now="$(blas_selections | awk -v n="$name" '$1 == n { print $2 }')"
  if [[ -n "$now" && "$now" != "$path" ]]; then
    echo "setup-deps: $name back to $path (the system's choice before the install)"
    "${sudo_cmd[@]}" update-alternatives --quiet --set "$name" "$path"
  fi
done <<<"$blas_before"
