#!/usr/bin/env bash
# linear_resampling_nbody.sh TWMOCK SOURCE_DIR SCRATCH: the default (linear)
# error bars against the re-observed jackknife and the map-noise Monte Carlo
# (tw.uncertainty.resampling: reobserve) on the shared N-body bar's paper
# window (configs/validation/nbody_window.yaml, snapshot 075, noise on).
# Issue 28's acceptance, per row (TW averaging and fitting): omega_err within
# 5% of the re-observed one in the median and within 15% at worst; Omega_p
# itself identical (the nominal measurement does not change).
set -euo pipefail
twmock=$(realpath "$1") src=$(realpath "$2") out=$(realpath -m "$3")
bar="${TWMOCK_NBODY_BAR:-$src/../shared/nbody-bar}"  # TWMOCK_NBODY_BAR names another folder
if [ ! -f "$bar/snapshot_075.hdf5" ]; then
  echo "linear_resampling_nbody: $bar/snapshot_075.hdf5 not found: skipped"
  exit 77
fi
rm -rf "$out" && mkdir -p "$out"
for mode in linear reobserve; do
  # Inside the snapshots' folder with the bare name: the noise seeds hash the path as given.
  (cd "$bar" && "$twmock" run "$src/configs/validation/nbody_window.yaml" --snapshot snapshot_075.hdf5 \
    --set snapshot.omega_true=36.7 --set tw.bar_half_length_kpc=4.5 --set tw.uncertainty.resampling=$mode \
    --out "$out/$mode" --quiet) > "$out/$mode.log" 2>&1 || { cat "$out/$mode.log"; exit 1; }
done
/usr/bin/python3 - "$out/linear/results.csv" "$out/reobserve/results.csv" <<'PY'
import csv, statistics, sys
def rows(path):
    with open(path) as f:
        return {(r["task"], r["method"]): r for r in csv.DictReader(f) if r["method"] in ("tw_average", "tw_fit")}
lin, reo = rows(sys.argv[1]), rows(sys.argv[2])
assert lin.keys() == reo.keys(), "the two runs have different rows"
bad, rel = [], {}
for key, a in lin.items():
    b = reo[key]
    if a["omega_p"] != b["omega_p"]:
        bad.append(f"{key}: omega_p {a['omega_p']} (linear) != {b['omega_p']} (reobserve)")
    if not a["omega_err"] or not b["omega_err"]:
        if a["omega_err"] != b["omega_err"]:
            bad.append(f"{key}: omega_err {a['omega_err']!r} (linear) against {b['omega_err']!r}")
        continue
    rel.setdefault(key[1], []).append((abs(float(a["omega_err"]) / float(b["omega_err"]) - 1.0), key))
for method, v in sorted(rel.items()):
    med = statistics.median(x for x, _ in v)
    worst, where = max(v)
    print(f"linear_resampling_nbody {method}: {len(v)} rows, |omega_err ratio - 1| median {med:.4f}, "
          f"max {worst:.4f} ({where[0]})")
    if not med < 0.05:
        bad.append(f"{method}: median {med:.4f} >= 0.05")
    if not worst < 0.15:
        bad.append(f"{method}: max {worst:.4f} >= 0.15 at {where[0]}")
print("\n".join(bad) if bad else "linear_resampling_nbody: all checks hold")
sys.exit(1 if bad else 0)
PY
