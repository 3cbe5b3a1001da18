#!/usr/bin/python3
"""Per-preset verdicts of a twmock instrument campaign (docs/INSTRUMENTS.md).

Reads DIR/results.csv of a run with observation.instrument (swept or fixed)
and prints, per instrument, distance and method: the number of rows, how
many converged inside the field (no "not converged inside the field" in the
reason), the mean Omega_p error (rel_error) and the scatter (the standard
deviation of omega_p / omega_true across the rows, e.g. the orientations),
over the rows with an Omega_p. Usage: instrument_summary.py DIR [--method M]
"""
import argparse
import csv
import math
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--method", default=None, help="only this method (default: every one)")
    a = ap.parse_args()
    path = os.path.join(a.run_dir, "results.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"instrument_summary: {path}: {e.strerror}")
    if not rows or "observation.instrument" not in rows[0] and "status" not in rows[0]:
        sys.exit(f"instrument_summary: {path}: expected a twmock results.csv")
    groups = {}
    for r in rows:
        if a.method and r["method"] != a.method:
            continue
        key = (r.get("observation.instrument", "(fixed)"), r.get("observation.distance_mpc", ""), r["method"])
        groups.setdefault(key, []).append(r)
    print(f"{'instrument':<16} {'D/Mpc':>6} {'method':<11} {'rows':>4} {'converged':>9} "
          f"{'mean err':>9} {'scatter':>8}")
    for (inst, dist, method), rs in groups.items():
        conv = sum("not converged inside the field" not in r["reason"] for r in rs)
        errs = [float(r["rel_error"]) for r in rs if r["rel_error"]]
        ratios = [float(r["omega_p"]) / float(r["omega_true"]) for r in rs
                  if r["omega_p"] and r["omega_true"] and float(r["omega_true"]) != 0.0]
        mean = sum(errs) / len(errs) if errs else float("nan")
        scat = (math.sqrt(sum((x - sum(ratios) / len(ratios)) ** 2 for x in ratios) / (len(ratios) - 1))
                if len(ratios) > 1 else float("nan"))
        print(f"{inst:<16} {dist:>6} {method:<11} {len(rs):>4} {conv:>4}/{len(rs):<4} "
              f"{100 * mean:>+8.1f}% {100 * scat:>7.1f}%")


if __name__ == "__main__":
    main()
