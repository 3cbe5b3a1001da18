#!/usr/bin/python3
"""Relative error of Omega_p against one swept column of a twmock
results.csv (seeing_fwhm, slit_width, target_sn, n_bins, dpa, pa_disk, ...),
one line per value of a grouping column (default phi_bar), one panel per
method (paper Figs. 11, 13, 17, 18).

    /usr/bin/python3 scripts/plot_sweep.py out/seeing/results.csv --x seeing_fwhm --group phi_bar -o seeing.png
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def incomplete_reason(run_dir):
    """Why run_dir is not a whole output set (docs/OUTPUTS.md, .twmock-complete), or ''."""
    marker = os.path.join(run_dir, ".twmock-complete")
    try:
        lines = open(marker).read().splitlines()
    except OSError:
        return "no .twmock-complete: the run did not finish writing its outputs"
    if not lines or lines[0] != "twmock-complete 1":
        return "a damaged .twmock-complete"
    for line in lines[1:]:
        name, _, size = line.partition("\t")
        path = os.path.join(run_dir, name)
        if not os.path.isfile(path) or str(os.path.getsize(path)) != size:
            return f"{name} is not the file the run wrote"
    return ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", help="results.csv of twmock run")
    ap.add_argument("--x", required=True, help="column on the horizontal axis")
    ap.add_argument("--group", default="phi_bar", help="one line per value of this column")
    ap.add_argument("--where", action="append", default=[], metavar="COL=VALUE",
                    help="keep only rows with COL == VALUE (repeatable), e.g. --where incl=45")
    ap.add_argument("-o", "--output", default="sweep.png", help="image file to write")
    args = ap.parse_args()

    why = incomplete_reason(os.path.dirname(os.path.abspath(args.results)))
    if why:
        sys.exit(f"{args.results}: not a complete twmock run: {why}")
    with open(args.results, newline="") as f:
        rows = list(csv.DictReader(f))
    for cond in args.where:
        col, _, value = cond.partition("=")
        rows = [r for r in rows if col in r and r[col] == value]
    if not rows:
        sys.exit(f"{args.results}: no rows (after --where)")
    for col in (args.x, args.group):
        if col not in rows[0]:
            sys.exit(f"{args.results}: no column '{col}'; columns: {', '.join(rows[0].keys())}")
    methods = sorted({r["method"] for r in rows})
    fig, axes = plt.subplots(1, len(methods), figsize=(5.0 * len(methods), 4.0), squeeze=False, sharey=True)
    for ax, method in zip(axes[0], methods):
        lines = defaultdict(list)
        for r in rows:
            if r["method"] == method and r["rel_error"] != "" and r[args.x] != "":
                lines[r[args.group]].append((float(r[args.x]), float(r["rel_error"])))
        for key in sorted(lines, key=lambda s: float(s) if s.replace(".", "", 1).lstrip("-").isdigit() else 0.0):
            pts = sorted(lines[key])
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", ms=3, label=f"{args.group} = {key}")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel(args.x)
        ax.set_title(method)
    axes[0][0].set_ylabel(r"$(\Omega_p - \Omega_{\rm true}) / \Omega_{\rm true}$")
    axes[0][-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
