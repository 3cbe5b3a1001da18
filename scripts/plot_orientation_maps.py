#!/usr/bin/python3
"""Optimal bar angle and inclination (paper Fig. 15): |relative error| of
TW averaging (top) and the relative uncertainty, the rms scatter of the
inner slits' Omega_p over Omega_true (bottom), over (phi_bar, i), for
phi_bar <= 90 (left) and >= 90 (right). White: undefined (i = 0, no inner
slit, or fewer than two slits for a scatter). Grey lines: 10% contours. Red
dashed box: the paper's optimal intrinsic region (10-75 / 105-170 deg,
15 < i < 70). Black lines: the same phi_bar limits as *observed* angles,
tan(phi_obs) = tan(phi_bar) cos(i) (paper footnote 2), i.e. the intrinsic
phi_bar whose observed angle is 10 or 75 deg. From a twmock run of
configs/paper/orientation_grid.yaml.

    /usr/bin/python3 scripts/plot_orientation_maps.py out/orientation_grid -o fig15_orientation_maps.png
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

import twplot as tp


def grids(run, method):
    res = tp.where(tp.run_file(run, "results.csv"), method=method)
    slits = tp.by_task(tp.run_file(run, "slits.csv"))
    phis, incls = tp.values(res, "phi_bar"), tp.values(res, "incl")
    err = np.full((len(incls), len(phis)), np.nan)
    unc = np.full_like(err, np.nan)
    for r in res:
        i, j = incls.index(float(r["incl"])), phis.index(float(r["phi_bar"]))
        e, truth = tp.num(r, "rel_error"), tp.num(r, "omega_true")
        if e is not None:
            err[i, j] = abs(e)
        oms = [tp.num(s, "omega_p") for s in tp.used_slits(slits.get(int(r["task"]), []))]
        if len(oms) >= 2 and truth:
            unc[i, j] = float(np.std(oms)) / truth  # rms about the mean (paper Sect. 4.6)
    return np.array(phis), np.array(incls), err, unc


def observed_limit(phi_obs_deg, incl_deg, upper_half):
    """Intrinsic phi_bar whose projection tan(phi_obs) = tan(phi_bar) cos(i) is phi_obs."""
    p = np.degrees(np.arctan(np.tan(np.radians(phi_obs_deg)) / np.cos(np.radians(incl_deg))))
    return 180.0 - p if upper_half else p


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/orientation_grid.yaml)")
    ap.add_argument("--method", default="tw_average")
    ap.add_argument("--vmax", type=float, default=0.3, help="colour range [fraction]")
    args = ap.parse_args()
    phis, incls, err, unc = grids(args.run, args.method)
    fig, axes = plt.subplots(2, 2, figsize=(9.6, 7.4), sharey=True)
    ii = np.linspace(15, 70, 60)
    for row, (grid, label) in enumerate(((err, "|relative error|"), (unc, "relative uncertainty"))):
        for col, upper in enumerate((False, True)):
            ax = axes[row][col]
            keep = phis >= 90 if upper else phis <= 90
            im = ax.pcolormesh(phis[keep], incls, grid[:, keep], cmap="viridis", vmin=0, vmax=args.vmax,
                               shading="nearest")
            g = np.ma.masked_invalid(grid[:, keep])  # no contour along the edge of the undefined views
            if g.count() > 3 and g.min() < 0.1 < g.max():
                ax.contour(phis[keep], incls, g, levels=[0.1], colors="0.7", linewidths=1.2)
            lo, hi = (105, 170) if upper else (10, 75)
            ax.add_patch(Rectangle((lo, 15), hi - lo, 55, fill=False, ec="r", ls="--", lw=1.5))
            for p_obs in (10, 75):
                ax.plot(observed_limit(p_obs, ii, upper), ii, "k-", lw=1.0)
            ax.set_xlim(phis[keep].min() - 2.5, phis[keep].max() + 2.5)
            ax.set_ylim(incls.min() - 2.5, incls.max() + 2.5)
            ax.set_xlabel(r"$\phi_{\rm bar}$ (deg)")
            if col == 0:
                ax.set_ylabel(r"$i$ (deg)")
            fig.colorbar(im, ax=ax, label=label)
    fig.suptitle(f"{args.method}: grey = 10% contour, red dashed = paper's optimal box, "
                 r"black = the box's $\phi$ limits as observed angles", fontsize=9)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
