"""Shared helpers of the scripts/plot_*.py figures (Zou, Shen, Bureau & Li):
reading a twmock run directory (results.csv, slits.csv, profiles.csv,
pa_scan.csv, manifest.json, maps/*.fits; docs/OUTPUTS.md), the paper's
colour code for slit offsets, and one way of saving a figure.

Numbers from the CSVs are returned as floats, or None for an empty field (an
undefined measurement: its reason is in the `reason` column).
"""
import argparse
import csv
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap  # noqa: E402

# Offsets from the major axis, innermost first: magenta, red, orange, green
# (the last inner slits), then blues for slits beyond the bar (paper Fig. 8).
OFFSET_CMAP = LinearSegmentedColormap.from_list(
    "tw_offsets", ["#d400d4", "#e41a1c", "#ff8c00", "#2ca02c", "#1f77b4", "#08306b"])


def die(msg):
    sys.exit(f"{os.path.basename(sys.argv[0])}: {msg}")


def parser(doc):
    """argparse with the script's docstring as help and the usual -o option."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", required=True, help="PNG file to write")
    return ap


def read_csv(path):
    if not os.path.isfile(path):
        die(f"{path}: no such file (run twmock first; docs/OUTPUTS.md)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        die(f"{path}: no rows")
    return rows


def run_file(run, name):
    return read_csv(os.path.join(run, name))


def manifest(run):
    path = os.path.join(run, "manifest.json")
    if not os.path.isfile(path):
        die(f"{path}: no such file")
    with open(path) as f:
        return json.load(f)


def config(run):
    """The resolved config of a run (manifest.json 'config')."""
    return manifest(run)["config"]


def get(row, key):
    """A column by its name (docs/OUTPUTS.md)."""
    if key in row:
        return row[key]
    die(f"no column '{key}' (columns: {', '.join(row)})")


def num(row, key):
    v = get(row, key)
    return None if v in ("", None) else float(v)


def where(rows, **cond):
    """Rows whose columns equal the given values (numbers compared as numbers)."""
    out = []
    for r in rows:
        ok = True
        for k, v in cond.items():
            x = get(r, k)
            if isinstance(v, (int, float)):
                ok = x != "" and math.isclose(float(x), v, abs_tol=1e-9)
            else:
                ok = x == v
            if not ok:
                break
        if ok:
            out.append(r)
    return out


def values(rows, key):
    """Sorted distinct numeric values of a column."""
    return sorted({float(get(r, key)) for r in rows if get(r, key) != ""})


def closest(vals, target):
    return min(vals, key=lambda v: abs(v - target))


def by_task(rows):
    groups = defaultdict(list)
    for r in rows:
        groups[int(r["task"])].append(r)
    return groups


def used_slits(slit_rows):
    """Slits the TW methods used (selected, with a defined Omega_p)."""
    return [s for s in slit_rows if s["selected"] == "1" and num(s, "omega_p") is not None]


def offset_colours(offsets):
    """Colour per |offset| (innermost magenta ... outermost dark blue)."""
    mags = sorted({round(abs(o), 6) for o in offsets})
    n = max(len(mags) - 1, 1)
    return {m: OFFSET_CMAP(k / n) for k, m in enumerate(mags)}


def slit_marker(ax, x, y, colour, offset, **kw):
    """Open circle for a positive offset, filled for a negative one (paper Fig. 4)."""
    face = "none" if offset > 0 else colour
    ax.plot(x, y, "o", mfc=face, mec=colour, ms=kw.pop("ms", 4), **kw)


def read_maps(path):
    """FLUX, VEL (numpy [iy, ix]), primary header and the extent in arcsec of a
    twmock FITS map set (docs/FORMATS.md: linear WCS in arcsec centred on the
    galaxy)."""
    from astropy.io import fits

    if not os.path.isfile(path):
        die(f"{path}: no such file")
    with fits.open(path) as h:
        flux = np.array(h["FLUX"].data, dtype=float)
        vel = np.array(h["VEL"].data, dtype=float)
        head = h["FLUX"].header
    ny, nx = flux.shape
    d = head["CDELT1"]
    x0 = (1 - head["CRPIX1"]) * d - d / 2
    y0 = (1 - head["CRPIX2"]) * head["CDELT2"] - head["CDELT2"] / 2
    extent = (x0, x0 + nx * d, y0, y0 + ny * head["CDELT2"])
    return {"flux": flux, "vel": vel, "header": head, "extent": extent}


def map_of_task(run, task):
    return read_maps(os.path.join(run, "maps", f"task_{int(task):06d}.fits"))


def kpc_per_arcsec(distance_mpc):
    return distance_mpc * 1e3 * math.pi / (180.0 * 3600.0)


def save(fig, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def omega_axis(ax, truth, label=True):
    """The true pattern speed as the paper's thick grey line."""
    if truth is not None:
        ax.axhline(truth, color="0.6", lw=2.5, zorder=0)
    if label:
        ax.set_ylabel(r"$\Omega_{\rm p}$ (km s$^{-1}$ kpc$^{-1}$)")


def omega_vs_parameter(run, xkey, xlabel, output, phi=45.0, incl=45.0, title=""):
    """Paper Figs. 17-18: Omega_p of every used slit (colour = offset) and the
    TW averaging (black circle) and TW fitting (black star) results against a
    swept parameter, for one view."""
    res = run_file(run, "results.csv")
    slits = run_file(run, "slits.csv")
    phi = closest(values(res, "phi_bar"), phi)
    incl = closest(values(res, "incl"), incl)
    res = where(res, phi_bar=phi, incl=incl)
    slits = where(slits, phi_bar=phi, incl=incl)
    fig, ax = plt.subplots(figsize=(5.2, 4.2))
    cols = offset_colours([float(s["offset_arcsec"]) for s in used_slits(slits)])
    dx = 0.012 * (max(values(res, xkey)) - min(values(res, xkey)) or 1.0)
    for s in used_slits(slits):
        off = float(s["offset_arcsec"])
        slit_marker(ax, num(s, xkey) + (dx if off > 0 else -dx), num(s, "omega_p"),
                    cols[round(abs(off), 6)], off, ms=3.5, alpha=0.8)
    for method, mk in (("tw_average", "o"), ("tw_fit", "*")):
        pts = sorted((num(r, xkey), num(r, "omega_p")) for r in where(res, method=method)
                     if num(r, "omega_p") is not None)
        if pts:
            ax.plot(*zip(*pts), mk, color="k", ms=9 if mk == "*" else 7, zorder=5,
                    label="TW averaging" if mk == "o" else "TW fitting")
    omega_axis(ax, num(res[0], "omega_true"))
    ax.set_xlabel(xlabel)
    ax.set_title(title or rf"$\phi_{{\rm bar}}={phi:g}^\circ$, $i={incl:g}^\circ$", fontsize=10)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    save(fig, output)


def phi_style(phi, phis):
    """Colour by min(phi, 180 - phi) (phi and 180 - phi alike), circle for
    phi < 90, square for phi > 90 (paper Figs. 6-7)."""
    folded = sorted({min(p, 180.0 - p) for p in phis})
    k = folded.index(min(phi, 180.0 - phi))
    colour = plt.get_cmap("viridis")(k / max(len(folded) - 1, 1))
    return colour, ("o" if phi < 90 else ("s" if phi > 90 else "D"))


def phi_legend(ax, phis, **kw):
    for phi in phis:
        c, m = phi_style(phi, phis)
        ax.plot([], [], m, color=c, label=rf"$\phi_{{\rm bar}}={phi:g}^\circ$")
    ax.legend(fontsize=7, ncol=2, **kw)


def figure_legend(fig, axes, **kw):
    """One legend for the figure, with every label of every panel once."""
    seen = {}
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen.keys()), **kw)
