#!/usr/bin/python3
"""The demo's picture (scripts/demo.sh): one mock's FLUX and VEL maps with
the pseudo-slits the TW methods used (colour = offset, open / filled circle =
positive / negative offset), and the recovered Omega_p of every mock of the
grid, TW averaging and TW fitting with their error bars, against the true
Omega_p (grey line, 5% band). From a twmock run with output.maps.

    /usr/bin/python3 scripts/plot_demo.py out/quickstart -o out/quickstart/demo.png
"""
import matplotlib.pyplot as plt
import numpy as np

import twplot as tp


def draw_used_slits(ax, slits, half_arcsec, width):
    used = tp.used_slits(slits)
    cols = tp.offset_colours([float(s["offset_arcsec"]) for s in used])
    for s in used:
        off = float(s["offset_arcsec"])
        c = cols[round(abs(off), 6)]
        ax.fill_between([-half_arcsec, half_arcsec], off - width / 2, off + width / 2, color=c, alpha=0.25, lw=0)
        ax.plot([-half_arcsec, half_arcsec], [off, off], color=c, lw=0.8)
        tp.slit_marker(ax, -half_arcsec - 1.0, off, c, off, ms=4)


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory with maps/ (output.maps: true)")
    ap.add_argument("--phi", type=float, default=45.0, help="bar angle of the mock shown")
    ap.add_argument("--incl", type=float, default=45.0, help="inclination of the mock shown")
    args = ap.parse_args()
    res = tp.run_file(args.run, "results.csv")
    slits = tp.run_file(args.run, "slits.csv")
    phi = tp.closest(tp.values(res, "phi_bar"), args.phi)
    incl = tp.closest(tp.values(res, "incl"), args.incl)
    row = tp.where(res, phi_bar=phi, incl=incl)[0]
    m = tp.map_of_task(args.run, row["task"])
    task_slits = tp.where(slits, task=float(row["task"]))
    half = min(float(task_slits[0]["half_length_kpc"]) / tp.kpc_per_arcsec(m["header"]["DISTMPC"]),
               m["extent"][1] - 1.0)
    width = float(row["slit_width"])
    fig, axes = plt.subplots(1, 3, figsize=(15.0, 4.6), gridspec_kw={"width_ratios": [1, 1, 1.25]})
    f = m["flux"]
    fmax = np.nanmax(f)
    im = axes[0].imshow(np.log10(np.clip(f, fmax * 1e-3, None)), origin="lower", extent=m["extent"], cmap="gray_r")
    fig.colorbar(im, ax=axes[0], label="log$_{10}$ FLUX (" + m["header"].get("BUNIT", "") + ")", shrink=0.85)
    vlim = np.nanpercentile(np.abs(m["vel"][f > 0]), 99)
    im = axes[1].imshow(np.where(f > 0, m["vel"], np.nan), origin="lower", extent=m["extent"], cmap="RdBu_r",
                        vmin=-vlim, vmax=vlim)
    fig.colorbar(im, ax=axes[1], label="VEL (km s$^{-1}$)", shrink=0.85)
    for ax, name in ((axes[0], "FLUX"), (axes[1], "VEL")):
        draw_used_slits(ax, task_slits, half, width)
        ax.set_xlabel(r"$X_{\rm grid}$ (arcsec)")
        ax.set_ylabel(r"$Y_{\rm grid}$ (arcsec)")
        ax.set_title(rf'{name}: $\phi_{{\rm bar}}={phi:g}^\circ$, $i={incl:g}^\circ$, seeing '
                     f'{float(row["seeing_fwhm"]):g}", {width:g}" slits used', fontsize=9)
    ax = axes[2]
    views = sorted({(float(r["phi_bar"]), float(r["incl"])) for r in res})
    truth = tp.num(res[0], "omega_true")
    if truth:
        ax.axhspan(0.95 * truth, 1.05 * truth, color="0.92", zorder=0)
    tp.omega_axis(ax, truth)
    for dx, method, mk, label in ((-0.12, "tw_average", "o", "TW averaging"), (0.12, "tw_fit", "*", "TW fitting")):
        for k, (p, i) in enumerate(views):
            rs = tp.where(res, phi_bar=p, incl=i, method=method)
            if not rs or tp.num(rs[0], "omega_p") is None:
                continue
            r = rs[0]
            hollow = r["status"] != "ok"
            ax.errorbar(k + dx, tp.num(r, "omega_p"), yerr=tp.num(r, "omega_err") or 0, fmt=mk, color="k",
                        mfc="none" if hollow else "k", ms=6 if mk == "o" else 9, capsize=2,
                        label=label if k == 0 else None)
    ax.set_xticks(range(len(views)))
    ax.set_xticklabels([f"{p:g}/{i:g}" for p, i in views], fontsize=8)
    ax.set_xlabel(r"mock: $\phi_{\rm bar}$ / $i$ (deg)")
    ax.set_title(r"recovered $\Omega_{\rm p}$ against the true value (grey; band: 5%); hollow: flagged", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
