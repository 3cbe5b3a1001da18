#!/usr/bin/python3
"""Face-on (centre), end-on (right) and side-on (top) views of the galaxy
(paper Fig. 1), from a twmock run with maps of the views phi_bar = 0, i = 0
(face-on, bar along X), phi_bar = 0, i = 90 (side-on) and phi_bar = 90,
i = 90 (end-on); configs/reproduce/views.yaml makes them. Colours: surface
density (log); black contours at 95, 80, 70, 60, 50 and 40% of the maximum.

    /usr/bin/python3 scripts/plot_views.py out/views -o fig01_views.png
"""
import matplotlib.pyplot as plt
import numpy as np

import twplot as tp

LEVELS = [0.40, 0.50, 0.60, 0.70, 0.80, 0.95]


def view_map(run, res, phi, incl):
    rows = tp.where(res, phi_bar=phi, incl=incl)
    if not rows:
        tp.die(f"{run}: no task with phi_bar = {phi}, incl = {incl} (configs/reproduce/views.yaml)")
    m = tp.map_of_task(run, rows[0]["task"])
    k = tp.kpc_per_arcsec(m["header"]["DISTMPC"])
    m["extent_kpc"] = [e * k for e in m["extent"]]
    return m


def smooth(a, k=2):
    """Box mean over (2k+1)^2 spaxels, for contours that follow the light, not the particle noise."""
    p = np.pad(a, k, mode="edge")
    out = np.zeros_like(a)
    for dy in range(2 * k + 1):
        for dx in range(2 * k + 1):
            out += p[dy:dy + a.shape[0], dx:dx + a.shape[1]]
    return out / (2 * k + 1) ** 2


def draw(ax, flux, extent, vmin, vmax):
    img = np.log10(np.where(flux > 0, flux, np.nan))
    ax.imshow(img, origin="lower", extent=extent, cmap="magma", vmin=vmin, vmax=vmax, aspect="auto")
    x = np.linspace(extent[0], extent[1], flux.shape[1])
    y = np.linspace(extent[2], extent[3], flux.shape[0])
    sm = smooth(flux)
    ax.contour(x, y, sm, levels=[lv * sm.max() for lv in LEVELS], colors="k", linewidths=0.6)


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory with maps/ (configs/reproduce/views.yaml)")
    ap.add_argument("--zmax", type=float, default=3.0, help="half-height of the edge-on panels [kpc]")
    args = ap.parse_args()
    res = tp.run_file(args.run, "results.csv")
    face = view_map(args.run, res, 0, 0)
    side = view_map(args.run, res, 0, 90)
    end = view_map(args.run, res, 90, 90)
    vmax = np.log10(np.nanmax(face["flux"]))
    vmin = vmax - 3.5  # 3.5 dex below the peak: the disk to ~4 scale lengths
    half = face["extent_kpc"][1]
    z = args.zmax
    fig = plt.figure(figsize=(6.4, 6.4))
    gs = fig.add_gridspec(2, 2, width_ratios=[2 * half, 2 * z], height_ratios=[2 * z, 2 * half],
                          wspace=0.04, hspace=0.04)
    ax_f = fig.add_subplot(gs[1, 0])
    ax_s = fig.add_subplot(gs[0, 0], sharex=ax_f)
    ax_e = fig.add_subplot(gs[1, 1], sharey=ax_f)
    draw(ax_f, face["flux"], face["extent_kpc"], vmin, vmax)
    draw(ax_s, side["flux"], side["extent_kpc"], vmin, vmax)
    ax_s.set_ylim(-z, z)
    # End-on: the sky's vertical axis is z; drawn horizontally beside the face-on view.
    e = end["extent_kpc"]
    draw(ax_e, end["flux"].T, [e[2], e[3], e[0], e[1]], vmin, vmax)
    ax_e.set_xlim(-z, z)
    ax_f.set_xlim(-half, half)
    ax_f.set_ylim(-half, half)
    ax_f.set_xlabel("x (kpc)")
    ax_f.set_ylabel("y (kpc)")
    ax_s.set_ylabel("z (kpc)")
    ax_e.set_xlabel("z (kpc)")
    plt.setp(ax_s.get_xticklabels(), visible=False)
    plt.setp(ax_e.get_yticklabels(), visible=False)
    ax_s.set_title("side-on", fontsize=9, loc="left")
    ax_e.set_title("end-on", fontsize=9)
    ax_f.text(0.03, 0.95, "face-on", transform=ax_f.transAxes, color="w", fontsize=9, va="top")
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
