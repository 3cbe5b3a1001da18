#!/usr/bin/python3
"""Position-angle test (paper Fig. 13): relative Omega_p error of TW
averaging against the PA misalignment dPA, one panel per inclination, one
colour per bar angle; dotted lines at +-10%. dPA > 0 turns the true disk
counterclockwise (the paper's and Debattista 2003's sign). From a twmock run
of configs/paper/pa_error.yaml.

    /usr/bin/python3 scripts/plot_pa_error.py out/pa_error -o fig13_pa_error.png
"""
import math

import matplotlib.pyplot as plt

import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/pa_error.yaml)")
    ap.add_argument("--method", default="tw_average", help="TW method (paper: tw_average)")
    ap.add_argument("--ylim", type=float, default=100.0, help="|relative error| range shown [%%]")
    args = ap.parse_args()
    rows = tp.where(tp.run_file(args.run, "results.csv"), method=args.method)
    incls = tp.values(rows, "incl")
    phis = tp.values(rows, "phi_bar")
    ncol = min(len(incls), 6)
    nrow = math.ceil(len(incls) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(2.6 * ncol, 2.7 * nrow + 0.5), sharex=True, sharey=True,
                             squeeze=False)
    cmap = plt.get_cmap("turbo")
    for ax, incl in zip(axes.flat, incls):
        for k, phi in enumerate(phis):
            pts = sorted((float(r["dpa"]), 100 * tp.num(r, "rel_error"))
                         for r in tp.where(rows, incl=incl, phi_bar=phi) if tp.num(r, "rel_error") is not None)
            if pts:
                ax.plot(*zip(*pts), "-", lw=1.0, color=cmap(k / max(len(phis) - 1, 1)),
                        label=rf"{phi:g}$^\circ$")
        for v in (-10, 10):
            ax.axhline(v, color="k", ls=":", lw=0.7)
        ax.axhline(0, color="0.6", lw=1.2, zorder=0)
        ax.axvline(0, color="0.8", lw=0.6, zorder=0)
        ax.set_title(rf"$i={incl:g}^\circ$", fontsize=9)
        ax.set_ylim(-args.ylim, args.ylim)
    for ax in axes.flat[len(incls):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(r"$\delta$PA$_{\rm disk}$ (deg)")
    for row in axes:
        row[0].set_ylabel(r"$\Delta\Omega_{\rm p}/\Omega_{\rm p,true}$ (%)")
    tp.figure_legend(fig, axes, title=r"$\phi_{\rm bar}$", fontsize=7, title_fontsize=8, loc="center right")
    fig.tight_layout(rect=(0, 0, 0.92, 1))
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
