#!/usr/bin/env python3
"""Measure a pattern speed on maps you already hold as numpy arrays: here an
analytic rigidly rotating pattern (a bar of known Omega_p), NaN outside the
field as survey maps have it, and float32 as many pipelines store it.

Here the whole disk, bar included, rotates rigidly at Omega_p: the bar is
then a pattern that continuity carries at Omega_p, the line-of-sight
velocity is Omega_p x sin i, and every slit's TW ratio <V> / <X> / sin i
is Omega_p exactly (Tremaine & Weinberg 1984), whatever the density.

    PYTHONPATH=build/python /usr/bin/python3 examples/measure_numpy_maps.py
"""

import numpy as np

import twmock

omega_p, incl = 40.0, 50.0  # km/s/kpc, deg
spaxel, distance = 0.5, 50.0  # arcsec, Mpc
kpc_per_arcsec = distance * 1e3 * np.pi / (180 * 3600)
n = 121
y, x = (np.mgrid[0:n, 0:n] - (n - 1) / 2) * spaxel * kpc_per_arcsec  # sky kpc, major axis along x
cos_i = np.cos(np.radians(incl))
xd, yd = x, y / cos_i  # disk plane
phi = np.radians(30.0)
xb = xd * np.cos(phi) + yd * np.sin(phi)  # bar frame
yb = -xd * np.sin(phi) + yd * np.cos(phi)
sigma = np.exp(-np.hypot(xd, yd) / 2.0) * (1 + 0.6 * np.exp(-(xb / 3.0) ** 2 - (yb / 1.0) ** 2))
# Solid-body rotation v = Omega_p z x R, seen at inclination i: V_los = Omega_p x sin i.
vel = omega_p * xd * np.sin(np.radians(incl))
r = np.hypot(x, y)
flux = np.where(r < 9.0, sigma, np.nan).astype(np.float32)  # NaN beyond the field, float32
vel = np.where(r < 9.0, vel, np.nan).astype(np.float32)

maps = twmock.Maps.from_arrays(flux, vel, spaxel_arcsec=spaxel, distance_mpc=distance, incl=incl, pa_disk=90)
res = twmock.measure(maps, methods=["tw_average", "tw_fit"], slits="all", bar_half_length_kpc=0)
print(res)
for m in res.methods:
    row = res[m]
    print(f"{m:11s} Omega_p = {row['omega_p']:.4f} (true {omega_p})  {row['status']} {row['reason'] or ''}")
print(f"{int((~maps.valid).sum())} spaxels masked (NaN)")
