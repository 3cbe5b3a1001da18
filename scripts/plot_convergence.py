#!/usr/bin/python3
"""Convergence test (paper Fig. 8): the TW numerator int V Sigma dX (top) and
denominator int X Sigma dX (middle), both divided by the slit's total flux,
and their ratio Omega_p (bottom) against the slit half-length, for the inner
slits and the next few beyond the bar (colour = offset, magenta innermost;
open / filled = positive / negative offset). Thick grey: the true Omega_p;
dashed: the half-length at which Omega_p is taken. With the spiral on and
maps written, the coloured horizontal lines are the paper's Eq. 8 weighted
pattern speeds (flux inside / outside the projected bar region). From a
twmock run with output.profiles (configs/paper/convergence.yaml).

    /usr/bin/python3 scripts/plot_convergence.py out/convergence -o fig08_convergence.png
"""
import os

import matplotlib.pyplot as plt
import numpy as np

import twplot as tp


def bar_region_kpc(model):
    """Extent of the m = 2 turning with the bar: the co-rotating outer m = 2
    when the model has one (model.outer_m2), else the bar half-length (the
    paper took this extent from its spectrogram, Fig. 2: 8 kpc)."""
    outer = model.get("outer_m2", {})
    if outer.get("amplitude", 0) > 0:
        return outer["r_outer_kpc"]
    return model["bar_half_length_kpc"]


def eq8_weighted(run, task, slits, cfg, region_kpc, ellipticity):
    """Paper Eq. 8 per slit: flux-weighted mean of the bar and spiral pattern
    speeds, the bar's weight being the slit flux inside the projected ellipse
    (semi-major axis region_kpc along the bar, axis ratio 1 - ellipticity)."""
    m = tp.map_of_task(run, task)
    v = cfg["view"]
    if v["pa_disk"] != 90 or v["dpa"] != 0:
        return {}
    k = tp.kpc_per_arcsec(m["header"]["DISTMPC"])
    ny, nx = m["flux"].shape
    e = m["extent"]
    d = (e[1] - e[0]) / nx
    X, Y = np.meshgrid(e[0] + d * (np.arange(nx) + 0.5), e[2] + d * (np.arange(ny) + 0.5))
    phi, inc = np.radians(v["phi_bar"]), np.radians(v["incl"])
    # Sky (X, Y) -> disk plane (docs/CONVENTIONS.md): undo the inclination, then the bar rotation.
    xd, yd = X * k, Y * k / np.cos(inc)
    xb = xd * np.cos(phi) + yd * np.sin(phi)
    yb = -xd * np.sin(phi) + yd * np.cos(phi)
    in_bar = (xb / region_kpc) ** 2 + (yb / (region_kpc * (1 - ellipticity))) ** 2 <= 1
    w = cfg["tw"]["slit_width_arcsec"]
    half = cfg["tw"]["half_length_kpc"] / k
    flux = np.clip(m["flux"], 0, None)
    om_b, om_s = cfg["model"]["omega_bar_kms_kpc"], cfg["model"]["spiral"]["omega_kms_kpc"]
    out = {}
    for s in slits:
        off = float(s["offset_arcsec"])
        sel = (np.abs(Y - off) < w / 2) & (np.abs(X) <= half)
        fb, fs = flux[sel & in_bar].sum(), flux[sel & ~in_bar].sum()
        if fb + fs > 0:
            out[(s["pair"], s["side"])] = (fb * om_b + fs * om_s) / (fb + fs)
    return out


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory with profiles.csv")
    ap.add_argument("--task", type=int, default=None, help="task to draw (default: the first)")
    ap.add_argument("--outer", type=int, default=3, help="offsets beyond the inner slits to draw")
    ap.add_argument("--region-kpc", type=float, default=None,
                    help="Eq. 8 bar region semi-major axis [kpc] (default: model.outer_m2.r_outer_kpc if on, "
                         "else model.bar_half_length_kpc; paper: 8)")
    ap.add_argument("--ellipticity", type=float, default=0.47, help="Eq. 8 bar region ellipticity (paper: 0.47)")
    args = ap.parse_args()
    prof = tp.run_file(args.run, "profiles.csv")
    slits = tp.run_file(args.run, "slits.csv")
    res = tp.run_file(args.run, "results.csv")
    cfg = tp.config(args.run)
    task = args.task if args.task is not None else int(prof[0]["task"])
    prof = tp.where(prof, task=float(task))
    slits = tp.where(slits, task=float(task))
    res = tp.where(res, task=float(task))
    inner = sorted({round(abs(float(s["offset_arcsec"])), 6) for s in slits if s["inner"] == "1"})
    offs = sorted({round(abs(float(s["offset_arcsec"])), 6) for s in slits})
    shown = offs[: len(inner) + args.outer]
    cols = tp.offset_colours(shown)
    flux = {(s["pair"], s["side"]): tp.num(s, "sum_sigma") for s in slits}
    weighted = {}
    spiral = cfg["model"]["spiral"]["enabled"] and not cfg["snapshot"]["path"]
    if spiral and os.path.isdir(os.path.join(args.run, "maps")):
        region = args.region_kpc or bar_region_kpc(cfg["model"])
        weighted = eq8_weighted(args.run, task, slits, cfg, region, args.ellipticity)
    curves = {}
    for p in prof:
        curves.setdefault((p["pair"], p["side"], float(p["offset_arcsec"])), []).append(
            (float(p["profile_half_length_kpc"]), tp.num(p, "num"), tp.num(p, "den"), tp.num(p, "profile_omega_p")))
    fig, axes = plt.subplots(3, 1, figsize=(5.6, 8.4), sharex=True)
    for (pair, side, off), pts in sorted(curves.items(), key=lambda kv: abs(kv[0][2])):
        mag = round(abs(off), 6)
        if mag not in cols or not flux.get((pair, side)):
            continue
        c = cols[mag]
        pts.sort()
        L = [q[0] for q in pts]
        face = "none" if off > 0 else c
        for ax, k, scale in ((axes[0], 1, flux[(pair, side)]), (axes[1], 2, flux[(pair, side)]), (axes[2], 3, 1.0)):
            y = [np.nan if q[k] is None else q[k] / scale for q in pts]
            ax.plot(L, y, "-", color=c, lw=0.6)
            ax.plot(L[::3], y[::3], "o", mfc=face, mec=c, ms=3)
        if (pair, side) in weighted:
            axes[2].axhline(weighted[(pair, side)], color=c, lw=0.9, ls=":" if off > 0 else "-")
    truth = tp.num(res[0], "omega_true")
    tp.omega_axis(axes[2], truth)
    axes[2].set_ylim(0, 2.2 * (truth or 40))
    L_meas = cfg["tw"]["half_length_kpc"]
    for ax in axes:
        ax.axvline(L_meas, color="0.5", ls="--", lw=0.8)
    axes[0].set_ylabel(r"$\int V_{||}\Sigma\,dX / \int\Sigma\,dX$ (km s$^{-1}$)")
    axes[1].set_ylabel(r"$\int X\Sigma\,dX / \int\Sigma\,dX$ (kpc)")
    axes[2].set_xlabel("slit half-length (kpc)")
    r0 = res[0]
    note = "; Eq. 8 lines" if weighted else ""
    axes[0].set_title(rf'$\phi_{{\rm bar}}={float(r0["phi_bar"]):g}^\circ$, $i={float(r0["incl"]):g}^\circ$, '
                      f'seeing {float(r0["seeing_fwhm"]):g}", slit {float(r0["slit_width"]):g}"{note}', fontsize=9)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
