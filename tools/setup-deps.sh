#!/usr/bin/env bash
# Installs every build, test and report dependency of hevctl from Debian packages (chromium:
# the test that loads report.html headless; ninja-build: the presets' generator; clang and its
# sanitizer runtimes, libclang-rt-14-dev: the asan preset and the libFuzzer targets; parallel,
# slurm-wlm and munge: the campaign tests, which run GNU parallel and a private single-node
# Slurm, tools/slurm-single-node.sh; pybind11-dev, python3-dev, python3-numpy: the Python module,
# python3-pytest and python3-matplotlib: its tests and docs/python.md's example).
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
)
if [[ "${1:-}" == "--reference" ]]; then
  packages+=(octave octave-control python3-scipy python3-numpy)
fi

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

sudo_cmd=()
if ((EUID != 0)); then
  sudo_cmd=(sudo)
fi
echo "setup-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
