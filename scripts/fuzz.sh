#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with Debian's clang, ASan and
# UBSan in build-fuzz/, and runs each for a bounded time from its seed corpus
# (tests/fuzz/corpus/<target>/); the corpus it grows stays in
# build-fuzz/corpus/<target>/, findings go to build-fuzz/findings/<target>/.
#   scripts/fuzz.sh                          # every target, 60 s each
#   FUZZ_SECONDS=600 scripts/fuzz.sh fits    # one target, 10 minutes
# A finding (crash, sanitizer report, hang > 10 s, a single allocation > 1 GB)
# makes the script exit non-zero; fix it and copy the input into
# tests/fuzz/corpus/<target>/ as a regression input (docs/RELIABILITY.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
scripts/install-deps.sh
build=${FUZZ_BUILD_DIR:-build-fuzz}
seconds=${FUZZ_SECONDS:-60}
# A fixed seed by default, so that CI explores the same inputs on every run
# (FUZZ_SEED=0 lets libFuzzer pick one).
fuzz_seed=${FUZZ_SEED:-1}
jobs=${JOBS:-$(nproc)}
all=(config hdf5 hdf5_built gadget2 ascii fits)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTWMOCK_FUZZ=ON "-DTWMOCK_SANITIZE=address;undefined" -DTWMOCK_BUILD_BENCH=OFF -DTWMOCK_WITH_MPI=OFF \
  "${launcher[@]}" > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"

status=0
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/findings/$t"
  log="$build/fuzz-$t.log"
  echo "fuzz: $t for $seconds s (log $log)"
  # -malloc_limit_mb: one allocation above 1 GB from an input of at most
  # -max_len bytes is a memory blow-up; -timeout: a hang.
  if ! "$build/tests/fuzz_$t" "$build/corpus/$t" "tests/fuzz/corpus/$t" -max_total_time="$seconds" -seed="$fuzz_seed" \
      -timeout=10 -rss_limit_mb=2560 -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$build/findings/$t/" > "$log" 2>&1; then
    echo "fuzz: $t: FINDING, see $log and $build/findings/$t/"
    status=1
  fi
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|#[0-9]+ +DONE)" "$log" | sed "s/^/  /" || true
  grep -E "cov: [0-9]+" -o "$log" | tail -1 | sed "s/^/  /" || true
done
exit $status
