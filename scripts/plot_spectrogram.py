#!/usr/bin/python3
"""m = 2 spectrogram: contours of the m = 2 Fourier amplitude against radius
and pattern speed (paper Fig. 2, after Sparke & Sellwood 1987), 5% to 50% of
the maximum in steps of 5%, with the pattern speeds marked by dotted lines.

Input: a snapshot of the built-in galaxy (twmock make-galaxy) and each
population's pattern speed, --pattern TYPE:OMEGA (Gadget type: 2 = bar
population, 4 = spiral). The model defines its density at time t as the
snapshot's pattern turned by Omega t (docs/MODEL.md), so the time series
here is that: each population's particles turned at its own pattern speed.
The figure therefore shows where each pattern carries m = 2 power and how far
the bar's extends; it does not measure the pattern speeds. For an N-body
series, use the spectrogram of `twmock intrinsic`.

    /usr/bin/python3 scripts/plot_spectrogram.py galaxy.hdf5 --pattern 2:36.3 --pattern 4:20.7 -o fig02.png
"""
import h5py
import matplotlib.pyplot as plt
import numpy as np

import twplot as tp

TIME_UNIT_GYR = 0.9778  # 1 kpc/(km/s) in Gyr: Omega [km/s/kpc] * t [Gyr] / 0.9778 is in radians


def load(path, ptype):
    with h5py.File(path, "r") as f:
        g = f.get(f"PartType{ptype}")
        if g is None:
            tp.die(f"{path}: no PartType{ptype}")
        pos = np.asarray(g["Coordinates"], dtype=float)
        mass = np.asarray(g["Masses"], dtype=float) if "Masses" in g else np.ones(len(pos))
    return np.hypot(pos[:, 0], pos[:, 1]), np.arctan2(pos[:, 1], pos[:, 0]), mass


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("snapshot", help="HDF5 snapshot of the built-in galaxy (twmock make-galaxy)")
    ap.add_argument("--pattern", action="append", required=True, metavar="TYPE:OMEGA",
                    help="particle type and its pattern speed [km/s/kpc] (repeatable)")
    ap.add_argument("--rmax", type=float, default=14.0, help="outer radius [kpc]")
    ap.add_argument("--bar-half-length", type=float, default=None, help="mark a_bar [kpc]")
    args = ap.parse_args()

    pops = []
    for p in args.pattern:
        t, _, om = p.partition(":")
        pops.append((load(args.snapshot, int(t)), float(om)))
    edges = np.linspace(0.25, args.rmax, 56)
    radii = 0.5 * (edges[1:] + edges[:-1])
    # 128 samples over 1.6 Gyr (Hann window): Omega resolution ~ pi * 0.98 / T ~ 2 km/s/kpc,
    # no aliasing below Omega = pi * 0.98 / (2 dt) = 123 km/s/kpc.
    n_t, span_gyr = 128, 1.6
    times = np.linspace(0.0, span_gyr, n_t, endpoint=False)
    window = np.hanning(n_t)
    omegas = np.linspace(0.0, 80.0, 321)
    # c(R, t) = sum_k m_k exp(-2i theta_k(t)) / sum_k m_k: the ring's m = 2 coefficient.
    coef = np.zeros((len(radii), n_t), dtype=complex)
    mass_ring = np.zeros(len(radii))
    for (r, th, m), om in pops:
        ring = np.digitize(r, edges) - 1
        ok = (ring >= 0) & (ring < len(radii))
        mass_ring += np.bincount(ring[ok], weights=m[ok], minlength=len(radii))
        z0 = np.bincount(ring[ok], weights=m[ok] * np.cos(2 * th[ok]), minlength=len(radii)) \
            - 1j * np.bincount(ring[ok], weights=m[ok] * np.sin(2 * th[ok]), minlength=len(radii))
        # A pattern turned by Omega t multiplies its ring coefficients by exp(-2i Omega t).
        coef += z0[:, None] * np.exp(-2j * om * times[None, :] / TIME_UNIT_GYR)
    coef /= mass_ring[:, None]
    # Amplitude at pattern speed Omega: |sum_t w c(R, t) exp(2i Omega t)| / sum_t w.
    phase = np.exp(2j * omegas[:, None] * times[None, :] / TIME_UNIT_GYR)
    amp = np.abs((coef * window[None, :]) @ phase.T) / window.sum()

    fig, ax = plt.subplots(figsize=(5.4, 4.4))
    levels = np.arange(0.05, 0.501, 0.05) * amp.max()
    cs = ax.contour(radii, omegas, amp.T, levels=levels, cmap="viridis")
    fig.colorbar(cs, ax=ax, label=r"$m=2$ amplitude $A_2$")
    for (_, _, _), om in pops:
        ax.axhline(om, color="k", ls=":", lw=1)
        ax.text(edges[-1] * 0.99, om + 1.2, rf"$\Omega={om:g}$", ha="right", fontsize=8)
    if args.bar_half_length:
        ax.axvline(args.bar_half_length, color="0.5", ls="--", lw=0.8)
    ax.set_xlabel("R (kpc)")
    ax.set_ylabel(r"$\Omega$ (km s$^{-1}$ kpc$^{-1}$)")
    ax.set_title("m = 2 spectrogram (model series: patterns turned at their speeds)", fontsize=9)
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
