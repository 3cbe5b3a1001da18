#!/usr/bin/python3
"""TW Omega_p of the individual inner slits (colour = offset, magenta
innermost; open / filled = positive / negative offset) and their average
(large black circles) against the bar angle, one panel per inclination
(paper Fig. 16). Thick grey: the true Omega_p; shaded: the bar within
10 deg of the major or minor axis. From a twmock run of
configs/paper/orientation_grid.yaml (TW averaging).

    /usr/bin/python3 scripts/plot_omega_phibar.py out/orientation_grid -o fig16_omega_phibar.png
"""
import matplotlib.pyplot as plt

import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/orientation_grid.yaml)")
    ap.add_argument("--incl", type=float, nargs="+", default=[15, 30, 45, 60, 75], help="inclinations, one panel each")
    args = ap.parse_args()
    res = tp.where(tp.run_file(args.run, "results.csv"), method="tw_average")
    slits = tp.by_task(tp.run_file(args.run, "slits.csv"))
    have = tp.values(res, "incl")
    incls = sorted({tp.closest(have, i) for i in args.incl})
    truth = tp.num(res[0], "omega_true")
    fig, axes = plt.subplots(len(incls), 1, figsize=(6.0, 1.9 * len(incls) + 0.6), sharex=True, squeeze=False)
    all_offs = [float(s["offset_arcsec"]) for rows in slits.values() for s in tp.used_slits(rows)]
    cols = tp.offset_colours(all_offs)
    for ax, incl in zip(axes[:, 0], incls):
        for r in tp.where(res, incl=incl):
            phi = float(r["phi_bar"])
            for s in tp.used_slits(slits.get(int(r["task"]), [])):
                off = float(s["offset_arcsec"])
                tp.slit_marker(ax, phi + (0.8 if off > 0 else -0.8), tp.num(s, "omega_p"),
                               cols[round(abs(off), 6)], off, ms=2.5, alpha=0.8)
            om = tp.num(r, "omega_p")
            if om is not None:
                ax.plot(phi, om, "o", color="k", ms=5, zorder=5)
        for lo, hi in ((0, 10), (80, 100), (170, 180)):
            ax.axvspan(lo, hi, color="0.9", zorder=0)
        tp.omega_axis(ax, truth, label=False)
        if truth:
            ax.set_ylim(0.4 * truth, 1.6 * truth)
        ax.set_ylabel(rf"$i={incl:g}^\circ$" + "\n" + r"$\Omega_{\rm p}$", fontsize=9)
    axes[-1, 0].set_xlabel(r"$\phi_{\rm bar}$ (deg)")
    axes[-1, 0].set_xlim(0, 180)
    axes[0, 0].set_title("inner slits (colours) and TW average (black)", fontsize=9)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
