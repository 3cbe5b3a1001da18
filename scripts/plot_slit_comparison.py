#!/usr/bin/python3
"""Individual and cumulative pattern speeds with TW averaging (left) and TW
fitting (right), paper Fig. 9. Left: Omega_p of each slit against its offset
from the major axis (colour = offset, open / filled = positive / negative),
and, as coloured lines ending in large circles, the mean of all slits within
that offset. Right: <V> against <X> of each slit, and the straight-line fits
(slope / sin i = Omega_p) to the slits within each offset. Grey band: within
5% of the true Omega_p. From a twmock run with tw.slits: all (the slit_selection
or convergence config), one view.

    /usr/bin/python3 scripts/plot_slit_comparison.py out/slit_selection -o fig09_slit_comparison.png
"""
import math

import matplotlib.pyplot as plt
import numpy as np

import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory")
    ap.add_argument("--phi", type=float, default=45.0)
    ap.add_argument("--incl", type=float, default=45.0)
    ap.add_argument("--outer", type=int, default=3, help="offsets beyond the inner slits to include")
    args = ap.parse_args()
    slits = tp.run_file(args.run, "slits.csv")
    res = tp.run_file(args.run, "results.csv")
    if "tw.slits" in slits[0]:
        slits = [s for s in slits if s["tw.slits"] == "all"]
    phi = tp.closest(tp.values(slits, "phi_bar"), args.phi)
    incl = tp.closest(tp.values(slits, "incl"), args.incl)
    slits = tp.where(slits, phi_bar=phi, incl=incl)
    task = slits[0]["task"]
    slits = [s for s in slits if s["task"] == task]
    truth = tp.num(tp.where(res, task=float(task))[0], "omega_true")
    inner = sorted({round(abs(float(s["offset_arcsec"])), 6) for s in slits if s["inner"] == "1"})
    offs = sorted({round(abs(float(s["offset_arcsec"])), 6) for s in slits})
    shown = offs[: len(inner) + args.outer]
    cols = tp.offset_colours(shown)
    sin_i = math.sin(math.radians(incl))
    pts = [(float(s["offset_arcsec"]), tp.num(s, "omega_p"), tp.num(s, "x_mean"), tp.num(s, "v_mean"))
           for s in slits if round(abs(float(s["offset_arcsec"])), 6) in cols]
    fig, (ax_a, ax_f) = plt.subplots(1, 2, figsize=(10.0, 4.4))
    for ax in (ax_a,):
        if truth:
            ax.axhspan(0.95 * truth, 1.05 * truth, color="0.9", zorder=0)
    for off, om, x, v in pts:
        c = cols[round(abs(off), 6)]
        if om is not None:
            tp.slit_marker(ax_a, abs(off), om, c, off, ms=5)
        if x is not None and v is not None:
            tp.slit_marker(ax_f, x, v, c, off, ms=5)
    xr = np.array([min(p[2] for p in pts if p[2] is not None), max(p[2] for p in pts if p[2] is not None)])
    for k, mag in enumerate(shown):
        within = [p for p in pts if abs(p[0]) <= mag + 1e-9]
        oms = [p[1] for p in within if p[1] is not None]
        c = cols[mag]
        if oms:
            mean = float(np.mean(oms))
            ax_a.plot([0, mag], [mean, mean], color=c, lw=1.2)
            ax_a.plot(mag, mean, "o", color=c, ms=11, alpha=0.5)
        xv = [(p[2], p[3]) for p in within if p[2] is not None and p[3] is not None]
        if len(xv) >= 2:
            slope, icpt = np.polyfit([q[0] for q in xv], [q[1] for q in xv], 1)
            ax_f.plot(xr, icpt + slope * xr, color=c, lw=1.0,
                      label=rf'$|Y|\leq{mag:.1f}"$: $\Omega_{{\rm p}}={slope / sin_i:.1f}$')
    tp.omega_axis(ax_a, truth)
    if truth:
        ax_f.plot(xr, truth * sin_i * xr, color="0.6", lw=2.5, zorder=0)
    ax_a.set_xlabel(r"slit offset $|Y_{\rm grid}|$ (arcsec)")
    ax_f.set_xlabel(r"$\langle X\rangle$ (kpc)")
    ax_f.set_ylabel(r"$\langle V\rangle$ (km s$^{-1}$)")
    ax_a.set_title("TW averaging", fontsize=10)
    ax_f.set_title("TW fitting (OLS lines; grey: true slope)", fontsize=10)
    ax_f.legend(fontsize=7)
    fig.suptitle(rf"$\phi_{{\rm bar}}={phi:g}^\circ$, $i={incl:g}^\circ$, all slits", fontsize=10)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
