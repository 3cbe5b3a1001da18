#!/usr/bin/env bash
# Fault tests of `twmock run` (ctest label "fault", docs/RELIABILITY.md):
# SIGTERM, SIGINT and SIGKILL at several points, a disk that fills (a small
# tmpfs) during the groups and during the final writes, a read-only
# directory, an unprivileged user, two runs into one directory, links
# planted during a run, a snapshot replaced between a kill and --resume.
# Each run must end with the promised state: no temporaries after a handled
# signal, no completion marker without the whole output set, and a --resume
# that gives the files of an uninterrupted run.
#   tests/faults/faults.sh TWMOCK SCRATCH_DIR
# Needs root for the tmpfs mounts and the unprivileged user (those parts are
# skipped otherwise); exits 77 when nothing could run.
set -uo pipefail
set -m  # job control: background runs are not made to ignore SIGINT

exe=$(realpath "$1")
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1

passed=0
failed=0
skipped=0
ok() { passed=$((passed + 1)); echo "ok    $*"; }
bad() { failed=$((failed + 1)); echo "FAIL  $*"; }
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then ok "$what"; else bad "$what"; fi
}
skip() { skipped=$((skipped + 1)); echo "skip  $*"; }

mounts=()
cleanup() {
  for m in "${mounts[@]}"; do umount -l "$m" 2> /dev/null; done
}
trap cleanup EXIT
can_mount=0
if [ "$(id -u)" -eq 0 ] && mkdir -p probe && mount -t tmpfs -o size=64k tmpfs probe 2> /dev/null; then
  umount probe
  can_mount=1
fi
mount_tmpfs() {  # mount_tmpfs DIR SIZE
  mkdir -p "$1" && mount -t tmpfs -o "size=$2" tmpfs "$1" && mounts+=("$(realpath "$1")")
}

# 23 projection groups of ~0.1 s each, with maps; FFTW_ESTIMATE plans make
# separate runs byte-identical.
cat > c.yaml << 'EOF'
model: {n_particles: 1000000, seed: 5}
view: {phi_bar: {from: 10, to: 120, step: 5}, incl: 50}
observation: {fov_kpc: 12, spaxel_arcsec: 1.0, noise: {enabled: true}}
tw: {methods: [tw_average, tw_fit], slit_width_arcsec: 1.0}
output: {maps: true}
EOF
args=(run c.yaml --quiet --fft-estimate --threads 1)
run() { "$exe" "${args[@]}" "$@"; }
# Background runs start twmock itself (not a function in a subshell), so
# that $! is twmock's pid and the signal reaches it.
entries() {
  local n
  n=$(grep -c '^end ' "$1/.twmock-journal" 2> /dev/null)
  echo "${n:-0}"
}
# wait_entries DIR N PID: until DIR's journal holds N entries (or PID ended).
wait_entries() {
  for _ in $(seq 1 6000); do
    [ "$(entries "$1")" -ge "$2" ] && return 0
    kill -0 "$3" 2> /dev/null || return 1
    sleep 0.01
  done
  return 1
}
no_temporaries() { [ -z "$(find "$1" -name '*.tmp-*' 2> /dev/null)" ]; }
incomplete() { [ ! -e "$1/.twmock-complete" ]; }
same_as_ref() {
  cmp -s "$1/results.csv" ref/results.csv && cmp -s "$1/slits.csv" ref/slits.csv &&
    [ "$(ls "$1/maps" | wc -l)" -eq "$(ls ref/maps | wc -l)" ] && cmp -s "$1/maps/task_000007.fits" ref/maps/task_000007.fits
}
complete() { [ -e "$1/.twmock-complete" ] && no_temporaries "$1" && same_as_ref "$1"; }

run --out ref 2> ref.err || { echo "the reference run failed: $(cat ref.err)"; exit 1; }
n_ref=$(entries ref)

# Signals at several points: right away (planning, sampling the model),
# after the first group, in the middle.
for sig in TERM INT KILL; do
  for point in 0 1 12; do
    d=sig-$sig-$point
    "$exe" "${args[@]}" --out "$d" 2> "$d.err" &
    pid=$!
    if [ "$point" -eq 0 ]; then sleep 0.05; else wait_entries "$d" "$point" "$pid"; fi
    kill -s "$sig" "$pid" 2> /dev/null
    wait "$pid"
    code=$?
    case $sig in
      TERM) want=143 ;;
      INT) want=130 ;;
      KILL) want=137 ;;
    esac
    if [ $code -eq 0 ]; then
      skip "SIG$sig at $point: the run finished first"
      continue
    fi
    check "SIG$sig after $point groups: exit $want" [ $code -eq $want ]
    check "SIG$sig after $point groups: not marked complete" incomplete "$d"
    if [ "$sig" != KILL ]; then
      check "SIG$sig after $point groups: no temporaries" no_temporaries "$d"
      # (At 0 the signal may come before twmock has set up its handling, while
      # the program is still being loaded: nothing has been written then.)
      [ "$point" -gt 0 ] && check "SIG$sig after $point groups: one line naming the signal" \
        grep -q "^twmock: interrupted by SIG$sig" "$d.err"
    fi
    if [ -e "$d/.twmock-journal" ]; then
      run --out "$d" --resume 2> "$d.resume.err"
      check "SIG$sig after $point groups: --resume gives the uninterrupted files" complete "$d"
    else
      run --out "$d" 2> "$d.rerun.err"
      check "SIG$sig before any group: a fresh run gives the uninterrupted files" complete "$d"
    fi
  done
done

# Two runs into one directory: the second is refused, the first unharmed.
"$exe" "${args[@]}" --out conc 2> conc-a.err &
pid=$!
wait_entries conc 1 "$pid"
run --out conc 2> conc-b.err
code=$?
check "a second run into a busy directory exits 1" [ $code -eq 1 ]
check "... saying the directory is locked" grep -q "another twmock run is writing this directory" conc-b.err
wait "$pid"
check "... and the first run completes as if alone" complete conc

# Links planted while a run writes: renames replace them, nothing outside --out is written.
echo precious > victim
"$exe" "${args[@]}" --out planted 2> planted.err &
pid=$!
wait_entries planted 2 "$pid"
ln -s "$work/victim" planted/results.csv
ln -s "$work/victim" planted/maps/task_000022.fits
wait "$pid"
check "links planted during a run: the files they point to are untouched" grep -qx precious victim
regular_outputs() { [ -f planted/results.csv ] && [ ! -L planted/results.csv ] && [ ! -L planted/maps/task_000022.fits ]; }
check "... and the outputs are regular files" regular_outputs

# A snapshot replaced between a kill and --resume is refused; the original
# (copied back with its time stamp) is resumed.
"$exe" make-galaxy --set model.n_particles=300000 --out snap.hdf5 --quiet
cp -p snap.hdf5 snap.orig
cat > s.yaml << 'EOF'
snapshot: {path: snap.hdf5}
view: {phi_bar: {from: 10, to: 120, step: 5}, incl: 50}
observation: {fov_kpc: 12, spaxel_arcsec: 1.0}
tw: {methods: [tw_average], slit_width_arcsec: 1.0}
EOF
sargs=(run s.yaml --quiet --fft-estimate --threads 1)
srun() { "$exe" "${sargs[@]}" "$@"; }
srun --out sref 2> sref.err
"$exe" "${sargs[@]}" --out snap 2> snap.err &
pid=$!
wait_entries snap 3 "$pid"
kill -KILL "$pid"
wait "$pid"
"$exe" make-galaxy --set model.n_particles=300000 --set model.seed=99 --out snap.hdf5 --quiet
srun --out snap --resume 2> snap-replaced.err
code=$?
check "a replaced snapshot: --resume exits 1" [ $code -eq 1 ]
check "... naming the snapshot" grep -q "snapshot snap.hdf5 is not the file the interrupted run" snap-replaced.err
cp -p snap.orig snap.hdf5
srun --out snap --resume 2> snap-restored.err
check "the original snapshot restored: --resume gives the uninterrupted results" cmp -s snap/results.csv sref/results.csv

if [ $can_mount -eq 1 ]; then
  # A disk that fills during the groups: an error naming the cause, no marker, no
  # temporaries; after space is freed, --resume completes the run.
  mount_tmpfs full 300k
  run --out full/out 2> full.err
  code=$?
  check "a full disk during the groups: exit 1" [ $code -eq 1 ]
  check "... one line naming the cause" grep -q "^twmock: error: .*No space left on device" full.err
  check "... no marker" incomplete full/out
  check "... no temporaries" no_temporaries full/out
  mount -o remount,size=64m full
  run --out full/out --resume 2> full-resume.err
  check "... and --resume after space is freed gives the uninterrupted files" complete full/out

  # A disk that fills during the final writes, over an older complete run:
  # the directory is not marked complete (the old marker is gone), the journal
  # is kept and the message says --resume continues.
  journal_kb=$(($(stat -c %s ref/.twmock-journal) / 1024))
  maps_kb=$(du -sk ref/maps | cut -f1)
  mount_tmpfs final 64m
  run --out final/out --set tw.methods=[tw_average] 2> final-old.err
  rm -rf final/out/maps
  mount -o remount,size=$((journal_kb + maps_kb + 60))k final
  run --out final/out 2> final.err
  code=$?
  check "a full disk during the final writes: exit 1" [ $code -eq 1 ]
  check "... the message says how many tasks --resume keeps" grep -q "tasks are journaled in final/out" final.err
  check "... the old run's marker is gone" incomplete final/out
  check "... no temporaries" no_temporaries final/out
  mount -o remount,size=64m final
  run --out final/out --resume 2> final-resume.err
  check "... and --resume gives the uninterrupted files" complete final/out

  # A read-only directory: refused with the reason, nothing changed.
  mount_tmpfs ro 64m
  run --out ro/out 2> /dev/null
  before=$(find ro -type f -exec md5sum {} + | sort)
  mount -o remount,ro ro
  run --out ro/out 2> ro.err
  code=$?
  check "a read-only directory: exit 1" [ $code -eq 1 ]
  check "... one line naming the cause" grep -q "^twmock: error: ro/out.*Read-only file system" ro.err
  run --out ro/out --resume 2> ro-resume.err
  check "... --resume too" grep -q "Read-only file system" ro-resume.err
  check "... and nothing in it changed" [ "$before" = "$(find ro -type f -exec md5sum {} + | sort)" ]
else
  skip "full disk, final writes, read-only directory: need root and tmpfs mounts"
fi

if [ "$(id -u)" -eq 0 ] && command -v setpriv > /dev/null; then
  # An unprivileged user and a directory it may not write.
  mkdir -p rootonly && chmod 755 rootonly && chmod o+rx "$work" c.yaml
  setpriv --reuid=65534 --regid=65534 --clear-groups "$exe" run c.yaml --quiet --fft-estimate \
    --out rootonly/out 2> perm.err
  code=$?
  check "a directory the user may not write: exit 1" [ $code -eq 1 ]
  check "... one line naming the cause" grep -q "^twmock: error: rootonly/out: cannot create the output directory: Permission denied" perm.err
else
  skip "unprivileged user: needs root and setpriv"
fi

echo "faults: $passed passed, $failed failed, $skipped skipped (reference run: $n_ref groups)"
[ $failed -gt 0 ] && exit 1
[ $passed -eq 0 ] && exit 77
exit 0
