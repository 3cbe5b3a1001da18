#!/usr/bin/env bash
# The test command: installs what is missing, configures, builds and runs the
# default test suite (ctest without the long "science" label, the "fault"
# label of tests/faults, the "browser" label of the report in headless
# Chromium, nor the "pip" label, which installs a fresh clone with pip and so
# builds the module a second time: .ci/run runs them on their own).
#   scripts/test.sh                 # Release build in build/
#   BUILD_DIR=build-asan CMAKE_ARGS="-DCMAKE_BUILD_TYPE=Debug -DTWMOCK_SANITIZE=address;undefined" scripts/test.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
scripts/install-deps.sh
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
# shellcheck disable=SC2086
cmake -S . -B "$build" ${CMAKE_ARGS:--DCMAKE_BUILD_TYPE=Release} > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$jobs"
cd "$build"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --output-on-failure -j "$jobs" -LE 'science|fault|browser|pip' "$@"
