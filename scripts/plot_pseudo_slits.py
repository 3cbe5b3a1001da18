#!/usr/bin/python3
"""Pseudo-slits drawn on a mock image (paper Fig. 4): one panel per slit
width (1.2" and 0.4" by default), the inner slits and the next few beyond
the bar, coloured by offset from the major axis (magenta innermost), arrows
along +X (the slits' positive direction), open / filled circles for positive /
negative offsets. From a twmock run with maps and slits: all
(configs/reproduce/mock_maps.yaml).

    /usr/bin/python3 scripts/plot_pseudo_slits.py out/mock_maps -o fig04_pseudo_slits.png
"""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

import twplot as tp


def draw_slits(ax, slits, half_arcsec, width, n_outer):
    """Rectangles of the inner slits and the n_outer next offsets; colours by |offset|."""
    offs = sorted({round(abs(float(s["offset_arcsec"])), 6) for s in slits})
    inner = {round(abs(float(s["offset_arcsec"])), 6) for s in slits if s["inner"] == "1"}
    n_in = len(inner)
    shown = offs[: n_in + n_outer]
    cols = tp.offset_colours(shown)
    for s in slits:
        off = float(s["offset_arcsec"])
        mag = round(abs(off), 6)
        if mag not in cols:
            continue
        c = cols[mag]
        ls = "-" if mag in inner else "--"
        ax.plot([-half_arcsec, half_arcsec], [off, off], color=c, lw=1.2, ls=ls)
        if width >= 1.0:  # the footprint of wide slits; narrow ones would hide the image
            ax.add_patch(Rectangle((-half_arcsec, off - width / 2), 2 * half_arcsec, width, fc="none", ec=c,
                                   alpha=0.6, lw=0.5, ls=ls))
        ax.annotate("", xy=(half_arcsec, off), xytext=(half_arcsec - 3.0, off),
                    arrowprops=dict(arrowstyle="->", color=c, lw=0.8))
        tp.slit_marker(ax, -half_arcsec - 1.2, off, c, off, ms=4)
    return n_in, len(shown) - n_in


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory with maps/ and slits.csv")
    ap.add_argument("--widths", type=float, nargs="+", default=[1.2, 0.4], help="slit widths [arcsec], one panel each")
    ap.add_argument("--seeing", type=float, default=2.0, help="PSF FWHM of the map shown [arcsec]")
    ap.add_argument("--outer", type=int, default=3, help="offsets beyond the inner slits to draw")
    args = ap.parse_args()
    res = tp.where(tp.run_file(args.run, "results.csv"), method="tw_average", seeing_fwhm=args.seeing)
    slits = tp.run_file(args.run, "slits.csv")
    fig, axes = plt.subplots(1, len(args.widths), figsize=(4.6 * len(args.widths), 4.6), squeeze=False)
    for ax, w in zip(axes[0], args.widths):
        rows = tp.where(res, slit_width=w)
        if not rows:
            tp.die(f"{args.run}: no task with slit_width = {w:g} and seeing_fwhm = {args.seeing:g}")
        task = rows[0]["task"]
        m = tp.map_of_task(args.run, task)
        f = m["flux"]
        fmax = np.nanmax(f)
        ax.imshow(np.log10(np.clip(f, fmax * 1e-3, None)), origin="lower", extent=m["extent"], cmap="gray_r")
        half = float(tp.where(slits, task=float(task))[0]["half_length_kpc"]) / tp.kpc_per_arcsec(
            m["header"]["DISTMPC"])
        half = min(half, m["extent"][1] - 1.5)
        n_in, n_out = draw_slits(ax, tp.where(slits, task=float(task)), half, w, args.outer)
        ax.set_title(f'{w:g}" slits: {n_in} inner offsets (solid), {n_out} beyond the bar (dashed)', fontsize=9)
        ax.set_xlabel(r"$X_{\rm grid}$ (arcsec)")
        ax.set_ylabel(r"$Y_{\rm grid}$ (arcsec)")
        ax.set_xlim(m["extent"][0], m["extent"][1])
        ax.set_ylim(m["extent"][2], m["extent"][3])
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
