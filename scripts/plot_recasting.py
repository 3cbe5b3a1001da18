#!/usr/bin/python3
"""Grid recasting test (paper Fig. 12): Omega_p against PA_disk (the angle
of the major axis from Y_grid) for each bar angle, without recasting
(irregular whole-spaxel slits), after recasting the grid, and, as twmock's
third option, without recasting but with exact fractional-spaxel slits.
TW averaging: circles; TW fitting: stars; one colour per slit width
(black 0.4", red 1.2" as in the paper). The panel titles give the spread
Delta = (max - min) / Omega_true of TW averaging over PA_disk. From a twmock
run of configs/paper/recasting.yaml.

    /usr/bin/python3 scripts/plot_recasting.py out/recasting -o fig12_recasting.png
"""
import math

import matplotlib.pyplot as plt

import twplot as tp

CASES = [("without recasting", "false", "irregular"), ("recast", "true", None),
         ("exact footprint", "false", "exact")]
WIDTH_COLOURS = {0.4: "k", 1.2: "tab:red"}


def case_rows(rows, recast, footprint):
    out = [r for r in rows if r["recast"] == recast and (footprint is None or r["footprint"] == footprint)]
    if footprint is None and out:  # recast grids: one footprint suffices (the slits are aligned)
        fp = sorted({r["footprint"] for r in out})[0]
        out = [r for r in out if r["footprint"] == fp]
    return out


def spread(rows, truth):
    oms = [tp.num(r, "omega_p") for r in rows if r["method"] == "tw_average" and tp.num(r, "omega_p") is not None]
    return (max(oms) - min(oms)) / truth if len(oms) > 1 and truth else math.nan


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/recasting.yaml)")
    args = ap.parse_args()
    rows = tp.run_file(args.run, "results.csv")
    phis = tp.values(rows, "phi_bar")
    truth = tp.num(rows[0], "omega_true")
    cases = [c for c in CASES if case_rows(rows, c[1], c[2])]
    per_row = 2
    nrow = math.ceil(len(phis) / per_row)
    ncol = per_row * len(cases)
    fig, axes = plt.subplots(nrow, ncol, figsize=(2.3 * ncol, 2.3 * nrow + 0.6), sharex=True, sharey=True,
                             squeeze=False)
    for k, phi in enumerate(phis):
        for j, (label, recast, fp) in enumerate(cases):
            ax = axes[k // per_row][(k % per_row) * len(cases) + j]
            sel = case_rows(tp.where(rows, phi_bar=phi), recast, fp)
            for r in sel:
                om = tp.num(r, "omega_p")
                if om is None:
                    continue
                c = WIDTH_COLOURS.get(round(float(r["slit_width"]), 6), "tab:blue")
                mk = "o" if r["method"] == "tw_average" else "*"
                ax.plot(float(r["pa_disk"]), om, mk, color=c, ms=3.5 if mk == "o" else 5, alpha=0.85)
            tp.omega_axis(ax, truth, label=False)
            delta = rf"$\Delta$ = {100 * spread(sel, truth):.1f}%"
            ax.set_title(rf"$\phi_{{\rm bar}}={phi:g}^\circ$ {label}" + "\n" + delta, fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel(r"PA$_{\rm disk}$ (deg)", fontsize=8)
    for row in axes:
        row[0].set_ylabel(r"$\Omega_{\rm p}$", fontsize=8)
    for ax in axes.flat[len(phis) * len(cases):]:
        ax.set_visible(False)
    if truth:
        axes[0][0].set_ylim(0.85 * truth, 1.15 * truth)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
