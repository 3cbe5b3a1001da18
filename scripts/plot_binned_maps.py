#!/usr/bin/python3
"""Voronoi-binned flux (top) and mean velocity (bottom) maps at increasing
target S/N (paper Fig. 10; the paper's S/N 0, 50, 100, 150, 200 gave 10101,
516, 142, 64 and 36 bins). Each panel is titled with twmock's target S/N and
bin count. From a twmock run with maps and a target_sn sweep, e.g.
configs/paper/binning.yaml at one view:
    twmock run configs/paper/binning.yaml --set view.phi_bar=45 --set view.incl=45 \
      --set 'observation.binning.target_sn=[0, 50, 100, 150, 200]' --set output.maps=true --out out/binned_maps

    /usr/bin/python3 scripts/plot_binned_maps.py out/binned_maps -o fig10_binned_maps.png
"""
import matplotlib.pyplot as plt
import numpy as np

import twplot as tp

PAPER_BINS = {0: 10101, 50: 516, 100: 142, 150: 64, 200: 36}


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory with maps/")
    args = ap.parse_args()
    res = tp.where(tp.run_file(args.run, "results.csv"), method="tw_average")
    sns = tp.values(res, "target_sn")
    fig, axes = plt.subplots(2, len(sns), figsize=(2.3 * len(sns) + 1.2, 5.0), sharex=True, sharey=True,
                             squeeze=False, layout="constrained")
    vlim = None
    for col, sn in enumerate(sns):
        row = tp.where(res, target_sn=sn)[0]
        m = tp.map_of_task(args.run, row["task"])
        f = m["flux"]
        if vlim is None:
            fmax = np.nanmax(f)
            vlim = np.nanpercentile(np.abs(m["vel"][f > 0]), 99)
        good = f > 0
        axes[0, col].imshow(np.log10(np.where(good, f, np.nan)), origin="lower", extent=m["extent"], cmap="gray_r",
                            vmin=np.log10(fmax) - 2.5, vmax=np.log10(fmax))
        im = axes[1, col].imshow(np.where(good, m["vel"], np.nan), origin="lower", extent=m["extent"], cmap="RdBu_r",
                                 vmin=-vlim, vmax=vlim)
        nb = row["n_bins"] or str(int(np.sum(np.isfinite(f))))
        paper = PAPER_BINS.get(int(sn))
        sub = f" (paper {paper})" if paper else ""
        axes[0, col].set_title(f"S/N {sn:g}: {nb} bins{sub}", fontsize=8)
        axes[1, col].set_xlabel(r"$X_{\rm grid}$ (arcsec)")
    axes[0, 0].set_ylabel(r"$Y_{\rm grid}$ (arcsec)")
    axes[1, 0].set_ylabel(r"$Y_{\rm grid}$ (arcsec)")
    fig.colorbar(im, ax=axes[1, :], label=r"$V_{||}$ (km s$^{-1}$)", shrink=0.9)
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
