#!/usr/bin/env python3
"""Observe the built-in barred galaxy at three views, measure Omega_p with TW
averaging and fitting, and plot each view's FLUX and VEL maps with the
pseudo-slits used and the recovered against the true pattern speed.

    PYTHONPATH=build/python /usr/bin/python3 examples/observe_three_views.py [out.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import twmock  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "three_views.png"
galaxy = twmock.make_galaxy(n_particles=500_000)  # the model's Omega_p is known by construction
views = [dict(phi_bar=30, incl=45), dict(phi_bar=45, incl=60), dict(phi_bar=60, incl=30)]

fig, axes = plt.subplots(len(views), 3, figsize=(12, 3.8 * len(views)))
for row, view in zip(axes, views):
    maps = twmock.observe(galaxy, psf={"fwhm_arcsec": 1.5}, **view)
    res = twmock.measure(maps, methods=["tw_average", "tw_fit"])
    ny, nx = maps.shape
    half = 0.5 * nx * maps.spaxel_arcsec
    extent = [-half, half, -half, half]  # arcsec from the centre; PA_disk = 90: major axis along X
    with np.errstate(divide="ignore", invalid="ignore"):
        logflux = np.log10(np.where(maps.valid & (maps.flux > 0), maps.flux, np.nan))
    row[0].imshow(logflux, origin="lower", extent=extent, cmap="magma")
    row[1].imshow(np.where(maps.valid, maps.vel, np.nan), origin="lower", extent=extent, cmap="RdBu_r", vmin=-150, vmax=150)
    for s in res.slits[res.slits["selected"] == 1]:  # the slits the averages and fits use
        for ax in row[:2]:
            ax.axhspan(s["offset_arcsec"] - 0.5 * res.slit_width_arcsec, s["offset_arcsec"] + 0.5 * res.slit_width_arcsec,
                       fill=False, ec="lime", lw=0.6)
    row[0].set_title(f"FLUX  phi_bar={view['phi_bar']}  i={view['incl']}")
    row[1].set_title("VEL [km/s] and the pseudo-slits used")
    used = res.slits["selected"] == 1
    ax = row[2]
    ax.plot(res.slits["x_mean"][used], res.slits["v_mean"][used], "o", label="slits: <X>, <V>")
    fit = res["tw_fit"]
    x = np.linspace(np.nanmin(res.slits["x_mean"][used]), np.nanmax(res.slits["x_mean"][used]), 2)
    # The fitted line: slope Omega_p sin i, intercept <V> at <X> = 0.
    ax.plot(x, fit["omega_sin_i"] * x + fit["intercept_kms"], "-", label=f"tw_fit {fit['omega_p']:.2f} ({fit['status']})")
    ax.set_xlabel("<X> [kpc]")
    ax.set_ylabel("<V> [km/s]")
    ax.set_title(f"true {galaxy.omega_true:.2f}, tw_average {res['tw_average']['omega_p']:.2f} km/s/kpc")
    ax.legend(fontsize=8)
    print(view, res)
fig.tight_layout()
fig.savefig(out, dpi=90)
print("wrote", out)
