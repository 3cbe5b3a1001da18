#!/usr/bin/python3
"""Mock surface brightness (top) and mean velocity (bottom) maps at two
seeings, 0" (left) and 2" (right), for one view (paper Fig. 3), from a twmock
run with maps (configs/reproduce/mock_maps.yaml).

    /usr/bin/python3 scripts/plot_mock_maps.py out/mock_maps -o fig03_mock_maps.png
"""
import matplotlib.pyplot as plt
import numpy as np

import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory with maps/")
    ap.add_argument("--seeing", type=float, nargs=2, default=[0.0, 2.0], help="the two PSF FWHM [arcsec]")
    args = ap.parse_args()
    res = tp.where(tp.run_file(args.run, "results.csv"), method="tw_average")
    maps = []
    for fwhm in args.seeing:
        rows = tp.where(res, seeing_fwhm=fwhm)
        if not rows:
            tp.die(f"{args.run}: no task with seeing_fwhm = {fwhm:g}")
        maps.append((fwhm, rows[0], tp.map_of_task(args.run, rows[0]["task"])))
    fmax = max(np.nanmax(m["flux"]) for _, _, m in maps)
    vlim = np.nanpercentile(np.abs(maps[-1][2]["vel"]), 99)
    fig, axes = plt.subplots(2, 2, figsize=(7.6, 7.0), sharex=True, sharey=True)
    for col, (fwhm, row, m) in enumerate(maps):
        f = m["flux"]
        im_f = axes[0, col].imshow(np.log10(np.clip(f, fmax * 1e-4, None)), origin="lower", extent=m["extent"],
                                   cmap="gray_r", vmin=np.log10(fmax) - 3, vmax=np.log10(fmax))
        v = np.where(f > 0, m["vel"], np.nan)
        im_v = axes[1, col].imshow(v, origin="lower", extent=m["extent"], cmap="RdBu_r", vmin=-vlim, vmax=vlim)
        axes[0, col].set_title(f'seeing {fwhm:g}"', fontsize=10)
        axes[1, col].set_xlabel(r"$X_{\rm grid}$ (arcsec)")
    for r in range(2):
        axes[r, 0].set_ylabel(r"$Y_{\rm grid}$ (arcsec)")
    fig.colorbar(im_f, ax=axes[0, :], label=r"log$_{10}$ flux (" + maps[0][2]["header"].get("BUNIT", "") + ")",
                 shrink=0.9)
    fig.colorbar(im_v, ax=axes[1, :], label=r"$V_{||}$ (km s$^{-1}$)", shrink=0.9)
    row = maps[0][1]
    fig.suptitle(rf'$\phi_{{\rm bar}}={float(row["phi_bar"]):g}^\circ$, $i={float(row["incl"]):g}^\circ$, no binning',
                 fontsize=10)
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
