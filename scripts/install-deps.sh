#!/usr/bin/env bash
# Installs, with apt-get, exactly the Debian packages twmock needs to build, test and plot.
# Idempotent: does nothing when every package is already present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libfftw3-dev libhdf5-dev libcfitsio-dev wcslib-dev
  libyaml-cpp-dev libcli11-dev catch2 libfmt-dev libeigen3-dev
  libopenmpi-dev openmpi-bin
  python3-numpy python3-matplotlib python3-astropy python3-h5py python3-pandas
  python3-scipy  # tests/bench/bench_vs_numpy.py (scripts/bench.sh --vs-numpy)
  pybind11-dev python3-pybind11 python3-dev python3-pytest  # the Python package (python/, docs/PYTHON.md)
  python3-setuptools python3-wheel python3-venv  # pip install --no-build-isolation . (pyproject.toml)
  python3-unyt  # tests/python/test_units.py: unyt arrays as arguments
  python3-mypy  # tests/python/test_typing.py: the .pyi stubs
  python3-yt  # twmock.from_yt (python/twmock/_yt.py) and tests/python/test_from_yt.py
  python3-nbclient python3-nbformat python3-ipykernel  # tests/python/test_notebook.py: examples/tutorial.ipynb
  python3-hypothesis  # tests/python/property_arrays.py: generated hostile arrays and keywords
  python3-tqdm  # twmock.run(progress=True): the bar (a plain line without it; tests/python/test_interrupt.py)
  tmux  # the terminal progress-line test
  chromium  # twmock report checked in a headless browser (ctest -L browser)
  clang libclang-rt-14-dev libomp-14-dev  # libFuzzer targets (scripts/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
sudo_cmd=""
[ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
