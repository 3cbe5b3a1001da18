#!/usr/bin/env bash
# The soak (docs/RELIABILITY.md, "Kills at random moments"): a campaign of
# VIEWS views is killed with SIGKILL at KILLS moments drawn from SEED, resumed
# after each, and must end byte-identical to an uninterrupted run: every
# table, every map, the resolved config, no temporaries left. Then the same
# campaign into an output directory on another filesystem than TMPDIR, and
# into a directory where flock fails (an LD_PRELOAD shim returning ENOLCK):
# the first runs and gives the same bytes, the second is refused with why,
# leaving nothing.
#   tests/faults/soak.sh TWMOCK SCRATCH_DIR [VIEWS [KILLS [SEED]]]
set -uo pipefail

exe=$(realpath "$1")
work=$2
views=${3:-60}
kills=${4:-3}
seed=${5:-1}
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
failed=0
ok() { echo "ok    $*"; }
bad() { failed=$((failed + 1)); echo "FAIL  $*"; }
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then ok "$what"; else bad "$what"; fi
}

# One view per group, ~10-20 ms each at 1e5 particles on 1" spaxels, maps on.
step=$(awk -v n="$views" 'BEGIN { printf "%.12g", 180.0 / n }')
cat > c.yaml << YAML
model: {n_particles: 100000, seed: 5}
view: {phi_bar: {from: 0, to: $(awk -v s="$step" -v n="$views" 'BEGIN { printf "%.12g", s * (n - 1) }'), step: $step}, incl: 50}
observation: {fov_kpc: 12, spaxel_arcsec: 1.0, noise: {enabled: true}}
tw: {methods: [tw_average, tw_fit], slit_width_arcsec: 1.0, uncertainty: {particle_groups: 0}}
output: {maps: true}
YAML
args=(run c.yaml --quiet --threads 1)

start=$(date +%s.%N)
"$exe" "${args[@]}" --out ref || { echo "FAIL  the uninterrupted run"; exit 1; }
ref_seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
n_tasks=$(($(wc -l < ref/results.csv) - 1))
echo "      $views views ($n_tasks result rows) in $ref_seconds s uninterrupted"

# Same bytes as the reference: every file but the journal (it keeps stage
# timings) and manifest.json (times, the command), which docs/OUTPUTS.md
# exempts; the marker lists manifest.json's size.
same_as_ref() {
  local d=$1 f
  [ -e "$d/.twmock-complete" ] || return 1
  [ -z "$(find "$d" -name '*.tmp-*')" ] || return 1
  for f in $(cd ref && find . -type f ! -name .twmock-journal ! -name manifest.json ! -name .twmock-complete); do
    cmp -s "ref/$f" "$d/$f" || { echo "      differs: $f"; return 1; }
  done
  [ "$(cd ref && find . -type f | wc -l)" -eq "$(cd "$d" && find . -type f | wc -l)" ]
}

# Kill moments: each run (the first, then each --resume) is killed after a
# time uniform in (0.05, 0.05 + the uninterrupted run's time / KILLS) s,
# drawn from SEED (awk's srand), so that the kills spread over the whole run.
moments=$(awk -v s="$seed" -v k="$kills" -v t="$ref_seconds" 'BEGIN { srand(s); for (i = 0; i < k; i++) printf "%.3f ", 0.05 + rand() * t / k }')
killed=0
first=1
for m in $moments; do
  if [ $first -eq 1 ]; then "$exe" "${args[@]}" --out soak & else "$exe" "${args[@]}" --resume --out soak & fi
  pid=$!
  sleep "$m"
  if kill -KILL "$pid" 2> /dev/null; then killed=$((killed + 1)); fi
  wait "$pid" 2> /dev/null
  # A kill before the journal exists leaves nothing to resume: start again.
  if [ $first -eq 1 ] && [ -e soak/.twmock-journal ]; then first=0; fi
  [ -e soak/.twmock-complete ] && break  # finished before this kill
done
if [ $first -eq 1 ]; then "$exe" "${args[@]}" --out soak; else "$exe" "${args[@]}" --resume --out soak; fi
echo "      $killed SIGKILLs at $moments s"
check "killed $killed times at seeded moments and resumed: the files of the uninterrupted run" same_as_ref soak
[ "$killed" -eq "$kills" ] || bad "only $killed of the $kills kills landed before the run finished"

# An output directory on another filesystem than TMPDIR (renames stay in
# the output directory: temporaries are written beside their final names).
if [ -d /dev/shm ] && [ -w /dev/shm ]; then
  shm=$(mktemp -d /dev/shm/twmock-soak-XXXXXX)
  mkdir -p tmp
  TMPDIR=$work/tmp "$exe" "${args[@]}" --out "$shm/out"
  check "output on /dev/shm, TMPDIR on $(df --output=fstype "$work" | tail -1): the same bytes" same_as_ref "$shm/out"
  rm -rf "$shm"
else
  echo "skip  /dev/shm not writable: cross-device output not tested"
fi

# flock failing (a filesystem without locks): refused, with why, nothing left.
if command -v cc > /dev/null; then
  cat > noflock.c << 'C'
#include <errno.h>
int flock(int fd, int op) { (void)fd; (void)op; errno = ENOLCK; return -1; }
C
  cc -shared -fPIC -o noflock.so noflock.c
  LD_PRELOAD=$work/noflock.so "$exe" "${args[@]}" --out nolock 2> nolock.err
  rc=$?
  check "flock failing (ENOLCK): refused (exit $rc)" [ $rc -eq 1 ]
  check "flock failing: the message says why ($(head -c 160 nolock.err))" grep -q "cannot lock the output directory" nolock.err
  check "flock failing: no output directory left" [ ! -e nolock ]
else
  echo "skip  no C compiler for the flock shim"
fi
exit $((failed > 0))
