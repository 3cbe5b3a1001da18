#!/usr/bin/python3
"""Signed relative error of Omega_p over the (phi_bar, i) grid of a
campaign, one panel per TW method, from a twmock results.csv (paper Fig. 15
shows |error|; plot_orientation_maps.py draws that figure itself).

    /usr/bin/python3 scripts/plot_orientation_grid.py out/orientation_grid/results.csv -o grid.png
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", help="results.csv of twmock run")
    ap.add_argument("-o", "--output", default="orientation_grid.png", help="image file to write")
    ap.add_argument("--vmax", type=float, default=0.3, help="colour range of |rel_error|")
    args = ap.parse_args()

    rows = read_rows(args.results)
    if not rows:
        sys.exit(f"{args.results}: no rows")
    methods = sorted({r["method"] for r in rows})
    phis = sorted({float(r["phi_bar"]) for r in rows})
    incls = sorted({float(r["incl"]) for r in rows})
    fig, axes = plt.subplots(1, len(methods), figsize=(5.0 * len(methods), 4.2), squeeze=False)
    for ax, method in zip(axes[0], methods):
        grid = np.full((len(incls), len(phis)), np.nan)
        for r in rows:
            if r["method"] != method or r["rel_error"] == "":
                continue  # undefined measurements stay blank (reason column)
            grid[incls.index(float(r["incl"])), phis.index(float(r["phi_bar"]))] = float(r["rel_error"])
        im = ax.pcolormesh(phis, incls, grid, cmap="RdBu_r", vmin=-args.vmax, vmax=args.vmax, shading="nearest")
        ax.set_xlabel(r"$\phi_{\rm bar}$ (deg)")
        ax.set_ylabel(r"$i$ (deg)")
        ax.set_title(method)
        fig.colorbar(im, ax=ax, label=r"$(\Omega_p - \Omega_{\rm true}) / \Omega_{\rm true}$")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
