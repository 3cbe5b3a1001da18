#!/usr/bin/python3
"""twmock next to a plain numpy/scipy TW pipeline, on one snapshot and the same views.

The numpy pipeline does per view what a scientist would write by hand
(Zou et al., Sect. 3.2-3.4): rotate the particles, deposit Sigma and V Sigma
on the fine grid (numpy.histogram2d), convolve with the Gaussian PSF
(scipy.signal.fftconvolve), rebin to spaxels (reshape-sum), sum rows of
spaxels into slits parallel to the major axis, and take the TW average and
the <V>-<X> fit. It has no noise, no Xc/Vsys fit, no masks and no error bars,
and it takes the snapshot as it is (make-galaxy writes it centred, in the
disk frame); twmock centres and aligns it (its "load" stage), adds noise and
computes error bars. So twmock is timed twice: with its default uncertainty
(particle jackknife + map-noise Monte Carlo) and with both off
(tw.uncertainty.particle_groups=0, tw.uncertainty.n_monte_carlo=0), the
closer match to the numpy work.

Run by `scripts/bench.sh --vs-numpy` (or directly:
/usr/bin/python3 tests/bench/bench_vs_numpy.py --twmock build/pipelines/twmock).
A benchmark, not a test: it prints times and asserts nothing about them;
--smoke (tiny snapshot, 2 views) only checks that both pipelines run.
"""
import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
from scipy.signal import fftconvolve

ARCSEC_RAD = np.pi / (180.0 * 3600.0)


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def self_cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def view_axes(step_phi, incls):
    phis = list(range(0, 181, step_phi))
    return phis, incls


def write_config(path, phis, incls):
    # The paper's geometry (Sect. 4.3): 100 Mpc, 0.4" spaxels, 20 kpc field,
    # 2" Gaussian seeing, 1.2" slits; TW averaging and fitting.
    with open(path, "w") as f:
        f.write("view:\n")
        f.write("  phi_bar: [%s]\n" % ", ".join(str(p) for p in phis))
        f.write("  incl: [%s]\n" % ", ".join(str(i) for i in incls))
        f.write("observation:\n  fov_kpc: 20\n  psf: {fwhm_arcsec: 2.0}\n")
        # The bar length given, as before the default measured a snapshot's
        # (tw.bar_half_length_kpc: auto): the timings have no intrinsic analysis.
        f.write("tw:\n  methods: [tw_average, tw_fit]\n  slit_width_arcsec: 1.2\n  bar_half_length_kpc: 4.6\n")


def run_twmock(twmock, config, snapshot, out, threads, extra):
    cmd = [twmock, "run", config, "--snapshot", snapshot, "--set", "snapshot.omega_true=36.3", "--quiet",
           "--out", out, "--threads", str(threads)] + extra
    c0, w0 = child_cpu(), time.perf_counter()
    subprocess.run(cmd, check=True)
    wall, cpu = time.perf_counter() - w0, child_cpu() - c0
    with open(os.path.join(out, "manifest.json")) as f:
        stages = json.load(f)["stage_seconds"]
    omega = []
    with open(os.path.join(out, "results.csv")) as f:
        for row in csv.DictReader(f):
            if row["method"] == "tw_average" and row["omega_p"]:
                omega.append(float(row["omega_p"]))
    return wall, cpu, stages, omega


class NumpyPipeline:
    """The paper's mock on the fine grid, as plain numpy/scipy."""

    def __init__(self, distance_mpc=100.0, spaxel_arcsec=0.4, ratio=5, fov_kpc=20.0, fwhm_arcsec=2.0,
                 margin_spaxels=12, slit_width_spaxels=3, half_length_kpc=10.0, inner_kpc=3.0):
        self.spaxel_kpc = distance_mpc * 1e3 * spaxel_arcsec * ARCSEC_RAD
        n = int(np.ceil(fov_kpc / self.spaxel_kpc))
        self.n_spaxels = n + 1 - n % 2  # odd: the centre on a spaxel
        self.ratio = ratio
        self.margin = margin_spaxels
        n_fine = (self.n_spaxels + 2 * margin_spaxels) * ratio
        self.half_fine_kpc = 0.5 * n_fine * self.spaxel_kpc / ratio
        self.edges = np.linspace(-self.half_fine_kpc, self.half_fine_kpc, n_fine + 1)
        sigma_pix = fwhm_arcsec / spaxel_arcsec * ratio / (2.0 * np.sqrt(2.0 * np.log(2.0)))
        h = margin_spaxels * ratio
        r = np.arange(-h, h + 1)
        g = np.exp(-0.5 * (r / sigma_pix) ** 2)
        self.kernel = np.outer(g, g) / np.outer(g, g).sum()
        self.width = slit_width_spaxels
        self.half_length_kpc = half_length_kpc
        self.inner_kpc = inner_kpc
        c = self.n_spaxels // 2
        self.x_kpc = (np.arange(self.n_spaxels) - c) * self.spaxel_kpc

    def view(self, pos, vel, mass, phi_bar_deg, incl_deg):
        # twcore::view_matrix at PA 90 (conventions.hpp): X, Y on the sky, V along the line of sight.
        p, i = np.radians(phi_bar_deg), np.radians(incl_deg)
        cp, sp, ci, si = np.cos(p), np.sin(p), np.cos(i), np.sin(i)
        x = cp * pos[:, 0] - sp * pos[:, 1]
        y = ci * (sp * pos[:, 0] + cp * pos[:, 1]) - si * pos[:, 2]
        v = si * (sp * vel[:, 0] + cp * vel[:, 1]) + ci * vel[:, 2]
        # histogram2d's first axis is x: transpose to (row = y, column = x).
        sigma = np.histogram2d(x, y, bins=(self.edges, self.edges), weights=mass)[0].T
        vsigma = np.histogram2d(x, y, bins=(self.edges, self.edges), weights=mass * v)[0].T
        sigma = fftconvolve(sigma, self.kernel, mode="same")
        vsigma = fftconvolve(vsigma, self.kernel, mode="same")
        m, r, n = self.margin * self.ratio, self.ratio, self.n_spaxels
        s = sigma[m:m + n * r, m:m + n * r].reshape(n, r, n, r).sum(axis=(1, 3))
        vs = vsigma[m:m + n * r, m:m + n * r].reshape(n, r, n, r).sum(axis=(1, 3))
        return self.tw(s, vs, si)

    def tw(self, s, vs, sin_i):
        if sin_i <= 0.0:
            return None, None
        c = self.n_spaxels // 2
        use = np.abs(self.x_kpc) <= self.half_length_kpc
        xm, vm = [], []
        # Rows c+2..c+4, c+5..c+7, ... and their mirrors (slits of 3 spaxels
        # off the central one), while inside the grid.
        first = c + 2
        while first + self.width <= self.n_spaxels:
            for rows in (slice(first, first + self.width), slice(2 * c - first - self.width + 1, 2 * c - first + 1)):
                sl = s[rows, :][:, use].sum(axis=0)
                vl = vs[rows, :][:, use].sum(axis=0)
                offset = abs((rows.start + rows.stop - 1) / 2 - c) * self.spaxel_kpc
                if offset <= self.inner_kpc and sl.sum() > 0:
                    xm.append((sl * self.x_kpc[use]).sum() / sl.sum())
                    vm.append(vl.sum() / sl.sum())
            first += self.width
        xm, vm = np.array(xm), np.array(vm)
        if len(xm) < 2:
            return None, None
        average = np.mean(vm / xm) / sin_i
        fit = np.polyfit(xm, vm, 1)[0] / sin_i
        return average, fit


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--twmock", default="build/pipelines/twmock")
    ap.add_argument("--snapshot", help="HDF5 snapshot (default: make one with twmock make-galaxy)")
    ap.add_argument("--particles", type=float, default=1e6, help="particles of the made snapshot")
    ap.add_argument("--threads", type=int, default=1, help="twmock --threads (numpy runs on one core)")
    ap.add_argument("--smoke", action="store_true", help="2e4 particles, 2 views: only check that it runs")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory(prefix="twmock_vs_numpy_") as tmp:
        phis, incls = ([0, 90], [45]) if args.smoke else view_axes(20, [10, 30, 50, 70])
        n_views = len(phis) * len(incls)
        snapshot = args.snapshot
        if not snapshot:
            snapshot = os.path.join(tmp, "galaxy.hdf5")
            n = 2e4 if args.smoke else args.particles
            subprocess.run([args.twmock, "make-galaxy", "--out", snapshot, "--set", "model.n_particles=%g" % n,
                            "--quiet"], check=True)
        config = os.path.join(tmp, "views.yaml")
        write_config(config, phis, incls)

        rows = []
        for label, extra in (("twmock, default error bars", []),
                             ("twmock, no error bars", ["--set", "tw.uncertainty.particle_groups=0", "--set",
                                                        "tw.uncertainty.n_monte_carlo=0"])):
            out = os.path.join(tmp, "out_%d" % len(rows))
            wall, cpu, st, omega = run_twmock(args.twmock, config, snapshot, out, args.threads, extra)
            load = st.get("load", 0.0)
            views = sum(v for k, v in st.items() if k != "load")
            rows.append((label, wall, cpu, load, views, omega))

        c0, w0 = self_cpu(), time.perf_counter()
        with h5py.File(snapshot, "r") as f:
            pos = np.asarray(f["PartType2/Coordinates"], dtype=np.float64)
            vel = np.asarray(f["PartType2/Velocities"], dtype=np.float64)
            mass = np.asarray(f["PartType2/Masses"], dtype=np.float64)
        np_load = time.perf_counter() - w0
        pipe = NumpyPipeline()
        v0 = time.perf_counter()
        omega = []
        for p in phis:
            for i in incls:
                a, _ = pipe.view(pos, vel, mass, p, i)
                if a is not None:
                    omega.append(a)
        np_views = time.perf_counter() - v0
        np_wall, np_cpu = time.perf_counter() - w0, self_cpu() - c0
        rows.append(("numpy/scipy pipeline", np_wall, np_cpu, np_load, np_views, omega))

    print("%d views, %d particles, twmock --threads %d; load average %.1f"
          % (n_views, len(mass), args.threads, os.getloadavg()[0]))
    print("%-28s %8s %8s %8s %10s %12s %14s" % ("", "wall s", "CPU s", "load s", "views s", "ms/view",
                                               "median Omega_p"))
    for label, wall, cpu, load, views, om in rows:
        med = "%.1f" % np.median(om) if om else "-"
        print("%-28s %8.2f %8.2f %8.2f %10.2f %12.1f %14s" % (label, wall, cpu, load, views,
                                                             1e3 * views / n_views, med))
    print("(twmock load/views: manifest.json stage seconds, wall clock, summed over threads;"
          " numpy: wall clock, one core)")
    npv = rows[-1][4]
    for label, wall, cpu, load, views, om in rows[:-1]:
        print("numpy / %s: per view %.1fx, whole run (wall) %.1fx" % (label, npv / views if views > 0 else 0,
                                                                     rows[-1][1] / wall))
    if args.smoke and not all(r[5] for r in rows):
        sys.exit("smoke: a pipeline measured no Omega_p")
    return 0


if __name__ == "__main__":
    sys.exit(main())
