#!/usr/bin/env bash
# nbody_bar_flags.sh TWMOCK SOURCE_DIR SCRATCH: the 50-view window
# (configs/validation/nbody_window.yaml) on the six snapshots of the shared
# N-body bar, judged by scripts/validate_flags.py against its truth
# (truth.json: Omega_p 36.7 km/s/kpc, a_bar 4.5 kpc). What must hold, from
# issue 24 (each a property of honest flags, none tuned to this galaxy):
#   - no silent failure: no ok row > 10% off and outside 2 sigma;
#   - recall: at least 95% of the rows > 10% off are flagged;
#   - 2-sigma coverage of the adopted error bar at least 0.90;
#   - precision: every reason carried by 10 rows or more is bad (> 5% off or
#     outside 2 sigma of the noise error bar) at least twice as often as ok
#     rows are, so that no flag is a false alarm.
set -euo pipefail
twmock=$(realpath "$1") src=$(realpath "$2") out=$(realpath -m "$3")
bar="$src/../shared/nbody-bar"
if [ ! -f "$bar/snapshot_080.hdf5" ]; then
  echo "nbody_bar_flags: $bar/snapshot_080.hdf5 not found: skipped"
  exit 77
fi
rm -rf "$out" && mkdir -p "$(dirname "$out")"
snaps=()
for i in 075 076 077 078 079 080; do snaps+=(--snapshot "snapshot_$i.hdf5"); done
# Run inside the snapshots' folder with their bare names: each task's noise
# seed hashes the snapshot path as given, so the numbers do not depend on
# where the checkout lies (docs/VALIDATION.md quotes them).
(cd "$bar" && "$twmock" run "$src/configs/validation/nbody_window.yaml" "${snaps[@]}" \
  --set snapshot.omega_true=36.7 --set tw.bar_half_length_kpc=4.5 --out "$out" --quiet) > "$out.log" 2>&1 ||
  { cat "$out.log"; exit 1; }
/usr/bin/python3 "$src/scripts/validate_flags.py" --truth 36.7 "$out" --label "shared N-body bar" --json "$out.json"
/usr/bin/python3 - "$out.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
bad = []
for name, m in r["methods"].items():
    if m["silent_failures"] != 0:
        bad.append(f"{name}: {m['silent_failures']} silent failures")
    if not m["cover2"] >= 0.90:
        bad.append(f"{name}: 2-sigma coverage {m['cover2']:.2f} < 0.90")
for code, q in r["reasons"].items():
    if q["rows"] >= 10 and not q["precision"] >= 2.0 * r["ok_bad_rate"]:
        bad.append(f"{code}: precision {q['precision']:.2f} < twice the ok rows' bad rate {r['ok_bad_rate']:.2f}")
recall = r["off10_caught"] / r["off10_rows"] if r["off10_rows"] else 1.0
if recall < 0.95:
    bad.append(f"recall of > 10%-off rows {recall:.2f} < 0.95")
print("\n".join(bad) if bad else "nbody_bar_flags: all checks hold")
sys.exit(1 if bad else 0)
PY
