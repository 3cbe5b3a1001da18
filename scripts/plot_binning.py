#!/usr/bin/python3
"""Spatial binning test (paper Fig. 11): relative Omega_p error of TW
averaging against the number of Voronoi bins, one panel per inclination,
one colour per bar angle; unbinned maps are drawn at the right ("none"),
errors beyond the plotted range as triangles on its edge.
Dotted: the paper's 200-bin limit and +-10%. From a twmock run of
configs/paper/binning.yaml.

    /usr/bin/python3 scripts/plot_binning.py out/binning -o fig11_binning.png
"""
import matplotlib.pyplot as plt
import numpy as np

import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("runs", nargs="+", help="twmock run directories (configs/paper/binning.yaml, and more S/N)")
    ap.add_argument("--method", default="tw_average", help="TW method (paper: tw_average)")
    ap.add_argument("--ylim", type=float, default=40.0, help="|error| range shown [%%]; beyond: triangles at the edge")
    args = ap.parse_args()
    rows = [r for run in args.runs for r in tp.where(tp.run_file(run, "results.csv"), method=args.method)]
    incls = tp.values(rows, "incl")
    phis = tp.values(rows, "phi_bar")
    nb = [tp.num(r, "n_bins") for r in rows if tp.num(r, "n_bins")]
    x_none = 2.0 * max(nb) if nb else 1.0
    fig, axes = plt.subplots(1, len(incls), figsize=(2.9 * len(incls), 3.5), sharey=True, squeeze=False)
    cmap = plt.get_cmap("plasma")
    for ax, incl in zip(axes[0], incls):
        for k, phi in enumerate(phis):
            pts = []
            for r in tp.where(rows, incl=incl, phi_bar=phi):
                err = tp.num(r, "rel_error")
                if err is None:
                    continue
                n = tp.num(r, "n_bins") if tp.num(r, "target_sn") else x_none
                pts.append((n, 100 * err))
            pts.sort()
            if pts:
                c = cmap(k / max(len(phis) - 1, 1))
                clipped = [(n, max(-args.ylim, min(args.ylim, e))) for n, e in pts]
                ax.plot(*zip(*clipped), "o-", ms=3, lw=0.8, color=c, label=rf"$\phi_{{\rm bar}}={phi:g}^\circ$")
                for n, e in pts:
                    if abs(e) > args.ylim:
                        ax.plot(n, np.sign(e) * args.ylim, "^" if e > 0 else "v", color=c, ms=7)
        ax.set_xscale("log")
        ax.set_ylim(-1.08 * args.ylim, 1.08 * args.ylim)
        ax.axvline(200, color="k", ls=":", lw=0.8)
        for v in (-10, 10):
            ax.axhline(v, color="k", ls=":", lw=0.6)
        ax.axhline(0, color="0.6", lw=1.5, zorder=0)
        ax.set_title(rf"$i={incl:g}^\circ$", fontsize=10)
        ax.set_xlabel("number of bins")
        ticks = [t for t in (10, 100, 1000) if t < x_none]
        ax.set_xticks(ticks + [x_none])
        ax.set_xticklabels([str(t) for t in ticks] + ["none"])
    axes[0][0].set_ylabel(r"$\Delta\Omega_{\rm p} / \Omega_{\rm p,true}$ (%)")
    tp.figure_legend(fig, axes, fontsize=7, loc="center right")
    fig.tight_layout(rect=(0, 0, 0.93, 1))
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
