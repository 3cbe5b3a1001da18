#!/usr/bin/python3
"""Minor-axis offset Xc (top, in spaxels) and systemic velocity offset Vsys
(bottom) fitted by minimising the opposite-pair scatter, against the
inclination for each bar angle (paper Fig. 6; circles phi_bar < 90, squares
phi_bar > 90). Fits on a bound of the search range are drawn hollow. From a
twmock run of configs/paper/xc_vsys.yaml (the rows with the fit on).

    /usr/bin/python3 scripts/plot_xc_vsys.py out/xc_vsys -o fig06_xc_vsys.png
"""
import matplotlib.pyplot as plt

import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/xc_vsys.yaml)")
    args = ap.parse_args()
    rows = tp.where(tp.run_file(args.run, "results.csv"), method="tw_average")
    if "tw.xc_vsys.mode" in rows[0]:  # the paper's estimator: the box fit (Sect. 3.4)
        rows = [r for r in rows if r["tw.xc_vsys.mode"] == "paper_box"]
    cfg = tp.config(args.run)
    obs, xcv = cfg["observation"], cfg["tw"]["xc_vsys"]
    spaxel_kpc = obs["spaxel_arcsec"] * tp.kpc_per_arcsec(obs["distance_mpc"])
    phis = tp.values(rows, "phi_bar")
    fig, (ax_x, ax_v) = plt.subplots(2, 1, figsize=(5.2, 6.4), sharex=True)
    for r in rows:
        xc, vs = tp.num(r, "xc"), tp.num(r, "vsys")
        if xc is None or vs is None:
            continue
        c, mk = tp.phi_style(float(r["phi_bar"]), phis)
        on_bound = (abs(xc * 1e3 - xcv["xc_range_pc"][0]) < 1 or abs(xc * 1e3 - xcv["xc_range_pc"][1]) < 1
                    or abs(vs - xcv["vsys_range_kms"][0]) < 1e-3 or abs(vs - xcv["vsys_range_kms"][1]) < 1e-3)
        face = "none" if on_bound else c
        dx = 0.6 if float(r["phi_bar"]) > 90 else -0.6
        ax_x.plot(float(r["incl"]) + dx, xc / spaxel_kpc, mk, mec=c, mfc=face, ms=5)
        ax_v.plot(float(r["incl"]) + dx, vs, mk, mec=c, mfc=face, ms=5)
    for ax, lim in ((ax_x, [v / 1e3 / spaxel_kpc for v in xcv["xc_range_pc"]]), (ax_v, xcv["vsys_range_kms"])):
        for v in lim:
            ax.axhline(v, color="0.6", ls=":", lw=0.8)
        ax.axhline(0.0, color="k", lw=0.5)
    ax_x.set_ylabel(r"$X_{\rm c}$ (spaxels of %.0f pc)" % (spaxel_kpc * 1e3))
    ax_v.set_ylabel(r"$V_{\rm sys}$ (km s$^{-1}$)")
    ax_v.set_xlabel(r"$i$ (deg)")
    tp.phi_legend(ax_x, phis, loc="upper right")
    ax_x.set_title("Xc, Vsys fitted (hollow: on a bound of the search range)", fontsize=9)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
