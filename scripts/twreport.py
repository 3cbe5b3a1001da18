#!/usr/bin/python3
"""One self-contained HTML page for a twmock output directory: a `twmock run`
campaign, a `twmock measure` directory or a `twmock intrinsic` directory
(docs/OUTPUTS.md, "twmock report"). Figures are inlined as PNG data, the
sort script is inline: the page opens offline and fetches nothing.

    /usr/bin/python3 scripts/twreport.py DIR [--out DIR/report.html] [--views TASK,TASK,...]

`twmock report DIR` and `twmock run ... --report` run this module. It reads
the directory's files only, so a copied run directory gives the same page.
The page's parts (style, tables, figures, the sort script) live here once;
scripts/paper_report.py builds reproduce-paper.sh's index.html from them.
Bad input: one line naming the file and what is missing, exit 1, no page.
"""
import argparse
import base64
import csv
import glob
import html
import itertools
import io
import json
import math
import os
import re
import signal
import sys
import tempfile
from collections import Counter, defaultdict


class ReportError(Exception):
    """A directory or file that cannot be reported on; the message names it."""


# ---------------------------------------------------------------- page parts

CSS = (
    "body{font-family:sans-serif;max-width:1250px;margin:auto;padding:0 12px;color:#222}"
    "table{border-collapse:collapse;margin:6px 0}"
    "td,th{border:1px solid #bbb;padding:2px 6px;font-size:12px;vertical-align:top;text-align:left}"
    "th{background:#eee}table.sortable th{cursor:pointer}"
    "figure{margin:8px 8px 8px 0;display:inline-block;vertical-align:top;max-width:100%}"
    "figcaption{font-size:12px;max-width:720px}img{max-width:100%;border:1px solid #ddd}"
    ".side{display:flex;flex-wrap:wrap;gap:24px;align-items:flex-start}.side>div{flex:1 1 0;min-width:420px}"
    "pre{background:#f6f6f6;padding:6px;font-size:11px;overflow:auto;max-height:420px}"
    ".ok{color:#186018}.flagged{color:#a05a00}.undefined{color:#a00000}"
    "tr:target{background:#ffef9e}.rows{max-height:640px;overflow:auto}"
    ".counts span{font-weight:bold}"
)

# Sorts a table.sortable by the clicked column: numbers as numbers, empty
# cells last, a second click reverses. No library, no network.
SORT_SCRIPT = """
document.querySelectorAll('table.sortable').forEach(function (t) {
  t.querySelectorAll('th').forEach(function (th, col) {
    th.addEventListener('click', function () {
      var body = t.tBodies[0], rows = Array.prototype.slice.call(body.rows);
      var dir = th.dataset.dir === 'asc' ? -1 : 1;
      t.querySelectorAll('th').forEach(function (h) { delete h.dataset.dir; });
      th.dataset.dir = dir === 1 ? 'asc' : 'desc';
      function key(r) { return r.cells[col] ? r.cells[col].textContent.trim() : ''; }
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x === '' || y === '') return (x === '') - (y === '');
        var nx = Number(x), ny = Number(y);
        if (!isNaN(nx) && !isNaN(ny)) return dir * (nx - ny);
        return dir * x.localeCompare(y);
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
"""


def esc(s):
    return html.escape(str(s))


def page(title, parts, script=True):
    """The whole HTML document: title, the inline style, the parts in order."""
    head = (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{esc(title)}</title>"
            f"<style>{CSS}</style></head><body>")
    tail = f"<script>{SORT_SCRIPT}</script>" if script else ""
    return head + "\n" + "\n".join(parts) + "\n" + tail + "</body></html>\n"


def table(header, rows, sortable=False, row_ids=None, raw=False):
    """An HTML table (header None: key-value rows). Cells are escaped unless
    raw (then they are HTML)."""
    cell = (lambda v: str(v)) if raw else esc
    head = "" if header is None else "<thead><tr>" + "".join(f"<th>{esc(c)}</th>" for c in header) + "</tr></thead>"
    h = [f"<table{' class=sortable' if sortable else ''}>{head}<tbody>"]
    for k, r in enumerate(rows):
        rid = f" id='{esc(row_ids[k])}'" if row_ids else ""
        h.append(f"<tr{rid}>" + "".join(f"<td>{cell(v)}</td>" for v in r) + "</tr>")
    h.append("</tbody></table>")
    return "".join(h)


def png(fig, caption, dpi=80):
    """A matplotlib figure as an inline PNG. No Software or date metadata, so
    the same data gives the same bytes."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(fig)
    data = base64.b64encode(buf.getvalue()).decode("ascii")
    return (f"<figure><img src='data:image/png;base64,{data}' alt='{esc(caption)}'>"
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def write_atomically(path, text):
    """The page under a temporary name in its directory, renamed when whole."""
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".report-", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


# ---------------------------------------------------------------- reading

# Columns the page needs (docs/OUTPUTS.md).
CAMPAIGN_COLUMNS = ["task", "phi_bar", "incl", "pa_disk", "dpa", "seeing_fwhm", "slit_width", "target_sn",
                    "method", "n_slits", "omega_p", "omega_err", "omega_err_method", "omega_true",
                    "omega_true_source", "rel_error", "status", "reason"]
MEASURE_COLUMNS = ["method", "omega_p", "omega_err", "omega_err_method", "n_slits", "status", "reason",
                   "layout", "incl_deg", "pa_disk_deg"]
SLIT_COLUMNS = ["offset_arcsec", "omega_p", "omega_err", "selected", "status"]
PROFILE_COLUMNS = ["task", "pair", "side", "offset_arcsec", "profile_half_length_kpc", "profile_omega_p"]
RADIAL_COLUMNS = ["task", "r_in_kpc", "r_out_kpc", "omega_p", "omega_err", "status"]
INTRINSIC_KEYS = ["omega_p", "omega_p_method", "bar_half_length_kpc", "re_kpc"]
INTRINSIC_PROFILE_COLUMNS = ["r_mean_kpc", "a2", "bar_angle_deg", "omega_c_kms_kpc"]


# Required columns that hold numbers (empty = undefined, never nan or inf).
NUMERIC = {"task", "phi_bar", "incl", "pa_disk", "dpa", "seeing_fwhm", "slit_width", "target_sn", "n_slits",
           "omega_p", "omega_err", "omega_true", "rel_error", "offset_arcsec", "half_length_kpc", "pair", "side",
           "selected", "profile_half_length_kpc", "profile_omega_p", "r_in_kpc", "r_out_kpc", "r_mean_kpc", "a2",
           "bar_angle_deg", "omega_c_kms_kpc", "incl_deg", "pa_disk_deg"}


def check_number(path, line, column, v):
    if v == "":
        return
    try:
        x = float(v)
    except ValueError:
        x = math.nan
    if not math.isfinite(x) or (column == "task" and not v.isdigit()):
        what = "a task id (0, 1, ...)" if column == "task" else "a finite number or empty (undefined)"
        raise ReportError(f"{path}: line {line}, column '{column}': '{v}': expected {what}")


def table_path(d, name):
    """d/name, or its ECSV twin (output.table_format: ecsv writes
    results.ecsv, ... instead of results.csv, ...)."""
    path = os.path.join(d, name)
    twin = path[:-len(".csv")] + ".ecsv"
    return twin if name.endswith(".csv") and not os.path.exists(path) and os.path.exists(twin) else path


def read_table(path, required, task_filter=None):
    """Rows of a CSV (or of an ECSV: its CSV lines below the '#' header) as
    dicts; every required column present, numbers where they should be,
    every row as long as the header; or a ReportError naming the file (and
    the line and column)."""
    if not os.path.isfile(path):
        raise ReportError(f"{path}: no such file")
    with open(path, newline="", encoding="utf-8") as f:
        skipped, first = 0, f.readline()
        while first.startswith("#"):
            skipped, first = skipped + 1, f.readline()
        reader = csv.reader(itertools.chain([first] if first else [], f))
        header = next(reader, None)
        if header is None:
            raise ReportError(f"{path}: empty: expected a header line and rows (docs/OUTPUTS.md)")
        missing = [c for c in required if c not in header]
        if missing:
            raise ReportError(f"{path}: no column {', '.join(repr(c) for c in missing)} "
                              f"(expected the columns docs/OUTPUTS.md lists for {os.path.basename(path)})")
        rows = []
        numeric = [c for c in required if c in NUMERIC]
        ti = header.index("task") if task_filter is not None else -1
        for cells in reader:
            if not cells:  # a blank line (a hand-edited file's last one)
                continue
            if len(cells) != len(header):
                raise ReportError(f"{path}: line {skipped + reader.line_num} has {len(cells)} fields, "
                                  f"the header {len(header)}")
            if ti >= 0 and cells[ti] not in task_filter:
                continue
            row = dict(zip(header, cells))
            for c in numeric:
                check_number(path, skipped + reader.line_num, c, row[c])
            rows.append(row)
    return header, rows


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise ReportError(f"{path}: cannot read: {e.strerror}")
    except ValueError as e:
        raise ReportError(f"{path}: not valid JSON: {e}")


def num(row, key):
    v = row.get(key, "")
    return None if v in ("", None) else float(v)


def incomplete_reason(d):
    """Why d is not a whole output set (docs/OUTPUTS.md, .twmock-complete):
    (fatal reason, per-file warnings)."""
    marker = os.path.join(d, ".twmock-complete")
    try:
        with open(marker, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError:
        return "no .twmock-complete: the run has not finished writing its outputs (still running, or killed: " \
               "finish it with twmock run CONFIG --out DIR --resume)", []
    if not lines or lines[0] != "twmock-complete 1":
        return f"{marker}: damaged: expected 'twmock-complete 1' on its first line", []
    warnings = []
    for line in lines[1:]:
        name, _, size = line.partition("\t")
        p = os.path.join(d, name)
        if not os.path.isfile(p):
            warnings.append(f"{name}: listed in .twmock-complete but missing")
        elif str(os.path.getsize(p)) != size:
            warnings.append(f"{name}: {os.path.getsize(p)} bytes, the run wrote {size} (edited since?)")
    return "", warnings


def detect(d):
    """The kind of output directory d is: campaign, measure or intrinsic."""
    if not os.path.isdir(d):
        raise ReportError(f"{d}: no such directory: expected the output directory of twmock run, "
                          "measure or intrinsic")
    has = lambda name: os.path.exists(os.path.join(d, name))  # noqa: E731
    if has("intrinsic.json"):
        return "intrinsic"
    if has("manifest.json") and read_json(os.path.join(d, "manifest.json")).get("program") == "twmock measure":
        return "measure"
    if has("manifest.json") or has(".twmock-journal") or has("resolved_config.yaml"):
        return "campaign"
    if os.path.exists(table_path(d, "results.csv")):
        with open(table_path(d, "results.csv"), newline="", encoding="utf-8") as f:
            header = next(csv.reader(line for line in f if not line.startswith("#")), [])
        if "layout" in header:
            return "measure"
        raise ReportError(f"{os.path.join(d, 'results.csv')}: a results table without manifest.json "
                          "(twmock run) or a 'layout' column (twmock measure): not a twmock output directory")
    raise ReportError(f"{d}: not a twmock output directory: no manifest.json or .twmock-journal "
                      "(twmock run), results.csv (twmock measure) or intrinsic.json (twmock intrinsic)")


# ---------------------------------------------------------------- figures

def plt_():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 8, "svg.hashsalt": "twmock"})
    return plt


def positions(values):
    """x positions of sweep values: numbers as numbers, text as 0, 1, ..."""
    try:
        return [float(v) for v in values], None
    except ValueError:
        labels = sorted(set(values))
        return [float(labels.index(v)) for v in values], labels


def sweep_figure(rows, method, keys, truth):
    """Omega_p against each swept key, one panel per key; hollow = flagged."""
    plt = plt_()
    fig, axes = plt.subplots(1, len(keys), figsize=(max(4.0 * len(keys), 6.0), 3.2), squeeze=False)
    for ax, key in zip(axes[0], keys):
        defined = [r for r in rows if num(r, "omega_p") is not None]
        xs, labels = positions([r[key] for r in defined])
        for status, colour in (("ok", "k"), ("flagged", "C1")):
            pts = [(x, r) for x, r in zip(xs, defined) if r["status"] == status]
            if pts:
                ax.errorbar([p[0] for p in pts], [num(r, "omega_p") for _, r in pts],
                            yerr=[num(r, "omega_err") or 0.0 for _, r in pts], fmt="o", ms=3, capsize=1.5,
                            color=colour, mfc="none" if status != "ok" else colour, lw=0.6, label=status)
        if truth is not None:
            ax.axhline(truth, color="0.6", lw=2.0, zorder=0, label="Omega_true")
        ys = sorted(num(r, "omega_p") for r in defined) + ([truth] if truth is not None else [])
        if len(ys) > 10:  # a few wild views (the bar on the minor axis) would hide the rest
            lo, hi = ys[int(0.02 * len(ys))], ys[int(0.98 * len(ys)) - 1]
            lo, hi = min(lo, truth if truth is not None else lo), max(hi, truth if truth is not None else hi)
            pad = 0.15 * max(hi - lo, 1e-3 * max(abs(hi), 1.0))
            ax.set_ylim(lo - pad, hi + pad)
            out = sum(y < lo - pad or y > hi + pad for y in ys)
            if out:
                ax.set_title(f"{out} outside the 2-98% range shown", fontsize=7)
        if labels:
            ax.set_xticks(range(len(labels)))
            ax.set_xticklabels(labels, rotation=30, fontsize=6)
        ax.set_xlabel(key)
        ax.set_ylabel("Omega_p (km/s/kpc)")
        ax.legend(fontsize=6)
    fig.suptitle(f"{method}: Omega_p against each swept key (hollow: flagged)")
    fig.tight_layout()
    return png(fig, f"{method}: Omega_p with its error bar against each swept key")


def orientation_map_figure(rows, method):
    """Paper Fig. 15: |rel_error| and omega_err / omega_true over (phi_bar, i)."""
    import numpy as np

    plt = plt_()
    phis = sorted({float(r["phi_bar"]) for r in rows})
    incls = sorted({float(r["incl"]) for r in rows})
    err = np.full((len(incls), len(phis)), np.nan)
    unc = np.full_like(err, np.nan)
    for r in rows:
        i, p = incls.index(float(r["incl"])), phis.index(float(r["phi_bar"]))
        if num(r, "rel_error") is not None:
            err[i, p] = abs(num(r, "rel_error"))
        if num(r, "omega_err") is not None and num(r, "omega_true"):
            unc[i, p] = num(r, "omega_err") / abs(num(r, "omega_true"))
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.4))
    for ax, grid, name in ((axes[0], err, "|Omega_p - Omega_true| / Omega_true"),
                           (axes[1], unc, "omega_err / Omega_true")):
        im = ax.pcolormesh(phis, incls, np.clip(grid, 0, 0.5), shading="nearest", cmap="viridis",
                           vmin=0, vmax=0.5)
        if len(phis) > 1 and len(incls) > 1 and np.nanmin(grid) < 0.1 < np.nanmax(grid):
            ax.contour(phis, incls, np.ma.masked_invalid(grid), levels=[0.1], colors="w", linewidths=1.0)
        fig.colorbar(im, ax=ax, label=name + " (clipped at 0.5)")
        ax.set_xlabel("phi_bar (deg)")
        ax.set_ylabel("i (deg)")
    fig.suptitle(f"{method}: error and uncertainty over the orientation grid (white: 10%; blank: undefined)")
    fig.tight_layout()
    return png(fig, f"{method}: error and error bar over (phi_bar, i), as the paper's Fig. 15")


def error_figure(rows_by_method):
    """The error against the truth and the pulls, with the unit normal."""
    import numpy as np

    plt = plt_()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.2))
    g = np.linspace(-5, 5, 201)
    for k, (method, rows) in enumerate(rows_by_method.items()):
        rel = [100.0 * num(r, "rel_error") for r in rows if num(r, "rel_error") is not None]
        pulls = pull_values(rows)
        if rel:
            axes[0].hist(np.clip(rel, -50, 50), bins=40, range=(-50, 50), histtype="step", color=f"C{k}",
                         label=f"{method} ({len(rel)})")
        if pulls:
            axes[1].hist(np.clip(pulls, -5, 5), bins=40, range=(-5, 5), density=True, histtype="step",
                         color=f"C{k}", label=f"{method} ({len(pulls)})")
    axes[1].plot(g, np.exp(-0.5 * g * g) / math.sqrt(2 * math.pi), color="k", lw=1.0, label="unit normal")
    axes[0].set_xlabel("(Omega_p - Omega_true) / Omega_true (%, clipped at 50)")
    axes[0].set_ylabel("rows")
    axes[1].set_xlabel("pull (Omega_p - Omega_true) / omega_err (clipped at 5)")
    axes[1].set_ylabel("density")
    for ax in axes:
        ax.legend(fontsize=6)
    fig.tight_layout()
    return png(fig, "error against the truth, and the pull distribution with the unit normal over it")


def pull_values(rows):
    out = []
    for r in rows:
        p, e, t = num(r, "omega_p"), num(r, "omega_err"), num(r, "omega_true")
        if p is not None and e and t is not None:
            out.append((p - t) / e)
    return out


def slits_figure(slit_rows, results, truth, title):
    """Omega_p of each slit against its offset; the methods' values as lines."""
    plt = plt_()
    fig, ax = plt.subplots(figsize=(5.0, 3.2))
    for sel, mk, label in (("1", "o", "used"), ("0", "x", "not used")):
        pts = [s for s in slit_rows if s["selected"] == sel and num(s, "omega_p") is not None]
        if pts:
            ax.errorbar([num(s, "offset_arcsec") for s in pts], [num(s, "omega_p") for s in pts],
                        yerr=[num(s, "omega_err") or 0.0 for s in pts], fmt=mk, ms=4, capsize=1.5, lw=0.6,
                        label=f"slit, {label}")
    for k, r in enumerate(results):
        if num(r, "omega_p") is not None:
            ax.axhline(num(r, "omega_p"), color=f"C{k + 2}", lw=1.0, ls="--",
                       label=f"{r['method']} {num(r, 'omega_p'):.2f}")
    if truth is not None:
        ax.axhline(truth, color="0.6", lw=2.0, zorder=0, label="Omega_true")
    # The used slits and the methods set the scale; a wild unused slit is clipped.
    ys = [num(s, "omega_p") for s in slit_rows if s["selected"] == "1" and num(s, "omega_p") is not None]
    ys += [num(r, "omega_p") for r in results if num(r, "omega_p") is not None]
    ys += [truth] if truth is not None else []
    if ys:
        lo, hi = min(ys), max(ys)
        pad = 0.3 * max(hi - lo, 0.2 * abs(hi), 1.0)
        ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel("slit offset from the major axis (arcsec)")
    ax.set_ylabel("Omega_p (km/s/kpc)")
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=6)
    fig.tight_layout()
    return png(fig, f"{title}: Omega_p per slit")


def maps_figure(path, slit_rows, width, title):
    """FLUX and VEL of a view's FITS map set with the pseudo-slits used."""
    import numpy as np
    from astropy.io import fits

    plt = plt_()
    with fits.open(path) as h:
        flux = np.array(h["FLUX"].data, dtype=float)
        vel = np.array(h["VEL"].data, dtype=float)
        head = h["FLUX"].header
    ny, nx = flux.shape
    dx, dy = head["CDELT1"], head["CDELT2"]
    x0 = (1 - head["CRPIX1"]) * dx - dx / 2
    y0 = (1 - head["CRPIX2"]) * dy - dy / 2
    extent = (x0, x0 + nx * dx, y0, y0 + ny * dy)
    kpc_per_arcsec = head["DISTMPC"] * 1e3 * math.pi / (180.0 * 3600.0)
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6))
    good = np.isfinite(flux) & (flux > 0)
    fmax = np.nanmax(np.where(good, flux, np.nan)) if good.any() else 1.0
    im = axes[0].imshow(np.log10(np.clip(np.where(good, flux, fmax * 1e-3), fmax * 1e-3, None)), origin="lower",
                        extent=extent, cmap="gray_r")
    fig.colorbar(im, ax=axes[0], label="log10 FLUX (" + str(head.get("BUNIT", "")) + ")")
    vlim = np.nanpercentile(np.abs(vel[good]), 99) if good.any() else 1.0
    im = axes[1].imshow(np.where(good, vel, np.nan), origin="lower", extent=extent, cmap="RdBu_r",
                        vmin=-vlim, vmax=vlim)
    fig.colorbar(im, ax=axes[1], label="VEL (km/s)")
    used = [s for s in slit_rows if s["selected"] == "1" and num(s, "omega_p") is not None]
    for ax, name in ((axes[0], "FLUX"), (axes[1], "VEL")):
        for s in used:
            off = num(s, "offset_arcsec")
            half = (num(s, "half_length_kpc") or 0.0) / kpc_per_arcsec
            ax.fill_between([-half, half], off - width / 2, off + width / 2, color="C2", alpha=0.3, lw=0)
        ax.set_xlabel("X_grid (arcsec)")
        ax.set_ylabel("Y_grid (arcsec)")
        ax.set_title(f"{name}, {len(used)} slits used", fontsize=8)
    fig.suptitle(title, fontsize=8)
    fig.tight_layout()
    return png(fig, f"{title}: FLUX and VEL maps with the pseudo-slits used")


def profiles_figure(prof_rows, truth, title):
    """The convergence profiles: Omega_p of each slit against its half-length."""
    plt = plt_()
    fig, ax = plt.subplots(figsize=(5.0, 3.2))
    slits = defaultdict(list)
    for p in prof_rows:
        if num(p, "profile_omega_p") is not None:
            slits[(p["pair"], p["side"], p["offset_arcsec"])].append(
                (num(p, "profile_half_length_kpc"), num(p, "profile_omega_p")))
    offs = sorted({abs(float(k[2])) for k in slits})
    cmap = plt.get_cmap("plasma")
    for key in sorted(slits, key=lambda k: (int(k[0]), -int(k[1]))):
        pts = sorted(slits[key])
        c = cmap(offs.index(abs(float(key[2]))) / max(len(offs), 2))
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=c, lw=0.7, ls="-" if key[1] == "1" else "--")
    if truth is not None:
        ax.axhline(truth, color="0.6", lw=2.0, zorder=0)
        ax.set_ylim(truth - 1.5 * abs(truth), truth + 1.5 * abs(truth))
    ax.set_xlabel("slit half-length L (kpc)")
    ax.set_ylabel("Omega_p(L) (km/s/kpc)")
    ax.set_title(title + " (colour: |offset|; dashed: side -1)", fontsize=8)
    fig.tight_layout()
    return png(fig, f"{title}: convergence profiles")


def radial_figure(radial_by_task, labels, truth):
    """Omega_p(R) of the radial TW for the views shown."""
    plt = plt_()
    fig, ax = plt.subplots(figsize=(5.5, 3.4))
    for k, (task, rows) in enumerate(radial_by_task.items()):
        pts = [r for r in rows if num(r, "omega_p") is not None]
        if not pts:
            continue
        mid = [0.5 * (num(r, "r_in_kpc") + num(r, "r_out_kpc")) for r in pts]
        ax.errorbar(mid, [num(r, "omega_p") for r in pts], yerr=[num(r, "omega_err") or 0.0 for r in pts],
                    fmt="o-", ms=3, capsize=1.5, lw=0.7, color=f"C{k}", label=labels.get(task, f"task {task}"))
        flagged = [(m, r) for m, r in zip(mid, pts) if r["status"] != "ok"]
        if flagged:
            ax.plot([m for m, _ in flagged], [num(r, "omega_p") for _, r in flagged], "o", mfc="w",
                    mec=f"C{k}", ms=5)
    if truth is not None:
        ax.axhline(truth, color="0.6", lw=2.0, zorder=0, label="Omega_true")
    ax.set_xlabel("R (kpc, disk plane)")
    ax.set_ylabel("Omega_p(R) (km/s/kpc)")
    ax.set_title("radial TW (white: flagged bin)", fontsize=8)
    ax.legend(fontsize=6)
    fig.tight_layout()
    return png(fig, "Omega_p(R) of the radial TW for the views shown")


def epicyclic(r, omega):
    """kappa(R) of a tabulated Omega_c(R): kappa^2 = R dOmega^2/dR + 4 Omega^2
    (Binney & Tremaine 2008, Eq. 3.80), NaN where kappa^2 <= 0."""
    import numpy as np

    k2 = r * np.gradient(omega * omega, r) + 4.0 * omega * omega
    return np.sqrt(np.where(k2 > 0, k2, np.nan))


def intrinsic_figure(d, summary):
    """A2(R) with the m = 2 phase, and Omega_c(R) with Omega_c -/+ kappa/2
    (the ILR and OLR curves), Omega_p and R_CR."""
    import numpy as np

    plt = plt_()
    _, prof = read_table(os.path.join(d, "profiles.csv"), INTRINSIC_PROFILE_COLUMNS)
    col = lambda k: np.array([num(r, k) if num(r, k) is not None else np.nan for r in prof])  # noqa: E731
    r, a2, phase, om = col("r_mean_kpc"), col("a2"), col("bar_angle_deg"), col("omega_c_kms_kpc")
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.4))
    ax = axes[0]
    ax.plot(r, a2, color="C0", label="A2")
    ax.set_xlabel("R (kpc)")
    ax.set_ylabel("A2", color="C0")
    region = summary.get("bar_region_kpc")
    if region:
        ax.axvspan(region[0], region[1], color="C0", alpha=0.1, label="bar region")
    twin = ax.twinx()
    twin.plot(r, phase, color="C1", lw=0.8)
    twin.set_ylabel("m = 2 phase / 2 (deg)", color="C1")
    twin.set_ylim(-90, 90)
    ax.legend(fontsize=6)
    ax = axes[1]
    ok = np.isfinite(om) & np.isfinite(r) & (r > 0)
    if ok.sum() >= 3:
        rr, oo = r[ok], om[ok]
        kappa = epicyclic(rr, oo)
        ax.plot(rr, oo, color="k", label="Omega_c")
        ax.plot(rr, oo - kappa / 2, color="k", ls="--", lw=0.8, label="Omega_c -/+ kappa/2")
        ax.plot(rr, oo + kappa / 2, color="k", ls="--", lw=0.8)
    if summary.get("omega_p") is not None:
        ax.axhline(summary["omega_p"], color="C3", lw=1.0, label=f"Omega_p {summary['omega_p']:.2f}")
        ax.set_ylim(0, 4.0 * summary["omega_p"])
    if summary.get("corotation_kpc") is not None:
        ax.axvline(summary["corotation_kpc"], color="C3", ls=":", label=f"R_CR {summary['corotation_kpc']:.2f} kpc")
    ax.set_xlabel("R (kpc)")
    ax.set_ylabel("km/s/kpc")
    ax.legend(fontsize=6)
    fig.tight_layout()
    return png(fig, "A2(R) and the m = 2 phase; Omega_c(R) with Omega_c -/+ kappa/2, Omega_p and corotation")


# ---------------------------------------------------------------- sections

def fmt(v, digits=4):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def pm(v, e, unit=""):
    """'v +- e unit', or 'not measured' when v is null (intrinsic.json)."""
    if v is None:
        return "not measured"
    return f"{fmt(v)}{'' if e is None else ' +- ' + fmt(e)}{' ' + unit if unit else ''}"


def counts_html(rows, what="rows"):
    """Counts of ok / flagged / undefined, with data-count for the browser test."""
    c = Counter(r["status"] for r in rows)
    parts = [f"<span data-count='rows'>{len(rows)}</span> {what}"]
    for s in ("ok", "flagged", "undefined"):
        parts.append(f"<span class='{s}' data-count='{s}'>{c.get(s, 0)}</span> {s}")
    other = len(rows) - sum(c.get(s, 0) for s in ("ok", "flagged", "undefined"))
    if other:
        parts.append(f"<span data-count='other'>{other}</span> with another status")
    return "<p class='counts'>" + ", ".join(parts) + "</p>"


def per_method_counts(rows):
    by = defaultdict(Counter)
    for r in rows:
        by[r["method"]][r["status"]] += 1
    return table(["method", "ok", "flagged", "undefined"],
                 [[m, c["ok"], c["flagged"], c["undefined"]] for m, c in by.items()])


def row_id(r):
    return f"r-{r.get('task', '0')}-{r['method']}"


def reason_kind(reason):
    """A reason without its details in parentheses and with its counts and
    values as N, so that "2 of 2 slits flagged (...)" and "4 of 4 slits
    flagged (...)" are one kind of flag."""
    while True:
        shorter = re.sub(r"\s*\([^()]*\)", "", reason)
        if shorter == reason:
            break
        reason = shorter
    return re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "N", reason).strip()


def flags_section(rows):
    """Each reason, how many rows carry it, and which views, linked to the rows."""
    reasons = defaultdict(list)
    example = {}
    for r in rows:
        for x in filter(None, (x.strip() for x in r["reason"].split(";"))):
            kind = reason_kind(x)
            example.setdefault(kind, x)
            if not reasons[kind] or reasons[kind][-1] is not r:
                reasons[kind].append(r)
    if not reasons:
        return "<h2 id='flags'>Flags</h2><p>No row carries a reason.</p>"
    out = []
    for reason, rs in sorted(reasons.items(), key=lambda kv: (-len(kv[1]), kv[0])):
        status = Counter(r["status"] for r in rs)
        links = " ".join(f"<a href='#{esc(row_id(r))}'>{esc(r.get('task', r['method']))}"
                         f"{'' if 'task' not in r else '/' + esc(r['method'])}</a>" for r in rs[:400])
        more = f" ... and {len(rs) - 400} more" if len(rs) > 400 else ""
        out.append([esc(reason), esc(example[reason]), len(rs),
                    esc(", ".join(f"{v} {k}" for k, v in sorted(status.items()))),
                    f"<details><summary>{len(rs)} rows</summary>{links}{more}</details>"])
    return ("<h2 id='flags'>Flags</h2><p>Each reason (docs/TW_METHOD.md, \"Statuses and reasons\"; N stands for "
            "the row's own counts and values, its details in parentheses are in the row), the rows that carry it, "
            "and their task/method, linked to the row in the table below.</p>"
            + table(["reason", "first row's text", "rows", "status", "rows (task/method)"], out, raw=True))


def coverage_table(rows_by_method):
    out = []
    for method, rows in rows_by_method.items():
        pulls = pull_values(rows)
        n = len(pulls)
        if not n:
            out.append([method, 0, "", "", ""])
            continue
        c1 = sum(abs(p) <= 1 for p in pulls) / n
        c2 = sum(abs(p) <= 2 for p in pulls) / n
        se = lambda p: math.sqrt(p * (1 - p) / n)  # noqa: E731  binomial standard error at the nominal rate
        out.append([method, n, f"{100 * c1:.1f}% (nominal 68.3 +- {100 * se(0.683):.1f})",
                    f"{100 * c2:.1f}% (nominal 95.4 +- {100 * se(0.954):.1f})",
                    f"{sorted(abs(p) for p in pulls)[n // 2]:.3g}"])
    return table(["method", "rows with omega_err and Omega_true", "coverage at 1 sigma", "coverage at 2 sigma",
                  "median |pull|"], out)


def rows_section(header, rows, d, shown):
    """Every row, sortable; each view linked to its maps (and its section)."""
    body = []
    maps = os.path.isdir(os.path.join(d, "maps"))
    for r in rows:
        cells = []
        for c in header:
            v = esc(r[c])
            if c == "task":
                links = []
                if r["task"] in shown:
                    links.append(f"<a href='#view-{v}'>view</a>")
                if maps and os.path.isfile(os.path.join(d, "maps", f"task_{int(r['task']):06d}.fits")):
                    links.append(f"<a href='maps/task_{int(r['task']):06d}.fits'>maps</a>")
                v += (" " + " ".join(links)) if links else ""
            elif c == "status":
                v = f"<span class='{v}'>{v}</span>"
            cells.append(v)
        body.append(cells)
    return ("<h2 id='rows'>Every row</h2><p>results.csv as written (click a column to sort; "
            f"<span data-count='table-rows'>{len(rows)}</span> rows).</p><div class='rows'>"
            + table(header, body, sortable=True, row_ids=[row_id(r) for r in rows], raw=True) + "</div>")


def truth_intrinsic(d, title):
    """The truth from a `twmock intrinsic` directory."""
    s = read_json(os.path.join(d, "intrinsic.json"))
    missing = [k for k in INTRINSIC_KEYS if k not in s]
    if missing:
        raise ReportError(f"{os.path.join(d, 'intrinsic.json')}: no key {', '.join(missing)} "
                          "(expected the keys docs/INTRINSIC.md, \"Outputs\" lists)")
    g = lambda k: s.get(k)  # noqa: E731
    facts = [["Omega_p", f"{pm(g('omega_p'), g('omega_p_err'), 'km/s/kpc')} ({fmt(g('omega_p_method'))})"],
             ["Omega_p, single snapshot", pm(g("omega_p_single"), g("omega_p_single_err"))
              + (f" ({g('omega_p_single_note')})" if g("omega_p_single_note") else "")],
             ["Omega_p, series", pm(g("omega_p_series"), g("omega_p_series_err"))],
             ["bar angle", pm(g("bar_angle_deg"), g("bar_angle_err_deg"), "deg")],
             ["A2 max", f"{fmt(g('a2_max'))} at R = {fmt(g('a2_max_radius_kpc'))} kpc"],
             ["bar half-length adopted", pm(g("bar_half_length_adopted_kpc"), g("bar_half_length_err_kpc"), "kpc")
              + f" ({fmt(g('bar_half_length_criterion'))})"],
             ["corotation R_CR", pm(g("corotation_kpc"), g("corotation_err_kpc"), "kpc")
              + f" ({fmt(g('corotation_curve'))})" + (f"; {g('corotation_note')}" if g("corotation_note") else "")],
             ["Re", pm(g("re_kpc"), None, "kpc")],
             ["R = R_CR / a_bar", pm(g("rotation_rate"), g("rotation_rate_err"))
              + f": {fmt(g('bar_class'))} (range {fmt(g('bar_class_range'))})"],
             ["snapshot", f"{fmt(g('analysed_snapshot'))} at t = {fmt(g('time_gyr'))} Gyr, "
              f"{fmt(g('n_particles'))} particles"]]
    notes = s.get("bar_half_length_notes") or {}
    crit = [[k, fmt(v), fmt(notes.get(k, ""))] for k, v in (s.get("bar_half_length_kpc") or {}).items()]
    parts = [f"<h3>{esc(title)}</h3>", table(["quantity", "value"], facts),
             "<p>Bar half-length by criterion (docs/INTRINSIC.md):</p>",
             table(["criterion", "a_bar (kpc)", "how it was found"], crit)]
    if os.path.isfile(table_path(d, "profiles.csv")):
        parts.append(intrinsic_figure(d, s))
    return "\n".join(parts)


# ---------------------------------------------------------------- pages

def chosen_views(rows, methods, asked):
    """Task ids shown in full, each with why: the ones asked for, or the best,
    the worst and one flagged."""
    tasks = {r["task"] for r in rows}
    if asked:
        bad = [t for t in asked if t not in tasks]
        if bad:
            raise ReportError(f"--views {','.join(bad)}: no such task in results.csv (tasks 0 to "
                              f"{max(int(t) for t in tasks)})")
        return [(t, "asked for") for t in asked]
    first = [r for r in rows if r["method"] == methods[0]]
    out = []
    defined = [r for r in first if num(r, "rel_error") is not None]
    ok = [r for r in defined if r["status"] == "ok"]
    if ok:
        out.append((min(ok, key=lambda r: (abs(num(r, "rel_error")), int(r["task"])))["task"],
                    f"best: smallest |error| of the ok {methods[0]} rows"))
    if defined:
        t = max(defined, key=lambda r: (abs(num(r, "rel_error")), -int(r["task"])))["task"]
        if t not in [o[0] for o in out]:
            out.append((t, f"worst: largest |error| of the defined {methods[0]} rows"))
    flagged = [r for r in rows if r["status"] == "flagged" and r["task"] not in [o[0] for o in out]]
    if flagged:
        out.append((flagged[0]["task"], f"flagged: the first flagged row ({flagged[0]['method']})"))
    return out


VIEW_KEYS = ["phi_bar", "incl", "pa_disk", "dpa", "seeing_fwhm", "slit_width", "target_sn"]


def view_label(r):
    return ", ".join(f"{k} {r[k]}" for k in VIEW_KEYS if r.get(k, "") != "")


def swept_columns(manifest, header):
    """Result columns of the swept keys (manifest sweep_axes with > 1 value)."""
    standard = {"view.phi_bar": "phi_bar", "view.incl": "incl", "view.pa_disk": "pa_disk", "view.dpa": "dpa",
                "observation.psf.fwhm_arcsec": "seeing_fwhm", "tw.slit_width_arcsec": "slit_width",
                "observation.binning.target_sn": "target_sn", "snapshot.path": "snapshot"}
    out = []
    for a in manifest.get("sweep_axes", []):
        if a.get("count", 0) > 1:
            c = standard.get(a["key"], a["key"])
            if c in header and c not in out:
                out.append(c)
    return out


def run_section(d, manifest):
    cfg_path = os.path.join(d, "resolved_config.yaml")
    cfg = open(cfg_path, encoding="utf-8").read() if os.path.isfile(cfg_path) else "(no resolved_config.yaml)"
    axes = ", ".join(f"{a['key']} ({a['count']})" for a in manifest.get("sweep_axes", [])) or "none"
    facts = [["config file", manifest.get("config_file", "")],
             ["resolved config hash", manifest.get("config_hash", "not recorded by this twmock")],
             ["twmock", f"{manifest.get('version', '?')} (git {manifest.get('git_hash', '?')})"],
             ["machine", manifest.get("machine", "not recorded by this twmock")],
             ["tasks", f"{manifest.get('task_count', '?')} in {manifest.get('group_count', '?')} projection groups"],
             ["sweep axes", axes], ["FFT plans", manifest.get("fft_plans", "")],
             ["outputs", ", ".join(manifest.get("outputs", []))]]
    return ("<h2 id='run'>The run</h2>" + table(None, facts)
            + f"<details><summary>resolved config (resolved_config.yaml)</summary><pre>{esc(cfg)}</pre></details>")


def timing_section(manifest):
    """Everything that describes the execution, not the results: a resumed
    run's page differs from an uninterrupted one's here only."""
    st = manifest.get("stage_seconds", {})
    facts = [["command", manifest.get("command", "")], ["start", manifest.get("start_time", "")],
             ["end", manifest.get("end_time", "")], ["wall seconds", fmt(manifest.get("wall_seconds"))],
             ["threads", manifest.get("threads", "")], ["MPI ranks", manifest.get("mpi_ranks", "")],
             ["tasks resumed from the journal", manifest.get("tasks_resumed", "")]]
    return ("<!-- timing:begin --><section id='timing'><h2>Execution</h2>" + table(None, facts)
            + "<p>Seconds per stage, summed over tasks (docs/OUTPUTS.md, manifest.json):</p>"
            + table(["stage", "seconds"], [[k, fmt(v)] for k, v in st.items()])
            + "</section><!-- timing:end -->")


def campaign_page(d, views_asked):
    results = table_path(d, "results.csv")
    if not os.path.isfile(results):
        raise ReportError(f"{results}: no such file: the run has no results yet (still running, or killed: "
                          "finish it with twmock run CONFIG --out DIR --resume)")
    header, rows = read_table(results, CAMPAIGN_COLUMNS)
    if not rows:
        raise ReportError(f"{results}: no rows: the run has no results yet")
    fatal, warnings = incomplete_reason(d)
    if fatal:
        raise ReportError(f"{d}: not a complete twmock run: {fatal}")
    manifest = read_json(os.path.join(d, "manifest.json"))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    by_method = {m: [r for r in rows if r["method"] == m] for m in methods}
    truths = Counter((r["omega_true"], r["omega_true_source"]) for r in rows)
    truth_values = [num(r, "omega_true") for r in rows if num(r, "omega_true") is not None]
    truth = truth_values[0] if truth_values and len(set(truth_values)) == 1 else None
    shown = chosen_views(rows, methods, views_asked)
    shown_ids = {t for t, _ in shown}
    name = os.path.basename(os.path.abspath(d))
    parts = [f"<h1>twmock run: {esc(name)}</h1>",
             "<p>A twmock campaign (docs/OUTPUTS.md). Sections: <a href='#run'>run</a>, "
             "<a href='#timing'>execution</a>, <a href='#truth'>truth</a>, <a href='#methods'>methods</a>, "
             "<a href='#flags'>flags</a>, <a href='#views'>views</a>, <a href='#rows'>every row</a>.</p>",
             counts_html(rows), per_method_counts(rows)]
    for w in warnings:
        parts.append(f"<p class='flagged'>warning: {esc(w)}: the page shows the files as they are now</p>")
        sys.stderr.write(f"twmock: warning: {os.path.join(d, w)}: the page shows the files as they are now\n")
    parts += ["<div class='side'><div>", run_section(d, manifest), "</div><div>", timing_section(manifest),
              "</div></div>"]
    # The truth.
    parts.append("<h2 id='truth'>The truth</h2>")
    parts.append(table(["Omega_true (km/s/kpc)", "source", "rows"],
                       [[t or "unknown", s or "none", n] for (t, s), n in sorted(truths.items())]))
    parts.append(f"<p>manifest.json truth: <code>{esc(json.dumps(manifest.get('truth', {}), sort_keys=True))}"
                 "</code></p>")
    for j in sorted(glob.glob(os.path.join(d, "intrinsic", "*", "intrinsic.json"))):
        sub = os.path.dirname(j)
        parts.append(truth_intrinsic(sub, f"intrinsic analysis: {os.path.relpath(sub, d)}"))
        if os.path.isfile(os.path.join(sub, "series", "intrinsic.json")):
            parts.append(truth_intrinsic(os.path.join(sub, "series"),
                                         f"intrinsic analysis of the series: {os.path.relpath(sub, d)}/series"))
    # Per method.
    keys = swept_columns(manifest, header)
    parts.append("<h2 id='methods'>Per method</h2>")
    for m, rs in by_method.items():
        parts.append(f"<h3>{esc(m)}</h3>" + counts_html(rs))
        if keys:
            parts.append(sweep_figure(rs, m, keys, truth))
        if "phi_bar" in keys and "incl" in keys:
            parts.append(orientation_map_figure(rs, m))
    if truth_values:
        parts.append("<h3>Error against the truth, pulls and coverage</h3>" + error_figure(by_method)
                     + coverage_table(by_method))
    else:
        parts.append("<p>No Omega_true: no error, pull or coverage.</p>")
    parts.append(flags_section(rows))
    parts += views_section(d, rows, shown, methods, truth)
    parts.append(rows_section(header, rows, d, shown_ids))
    return page(f"twmock run: {name}", parts)


def views_section(d, rows, shown, methods, truth):
    ids = {t for t, _ in shown}
    _, slits = read_table(table_path(d, "slits.csv"), SLIT_COLUMNS + ["task", "half_length_kpc"], ids)
    prof_path = table_path(d, "profiles.csv")
    profiles = read_table(prof_path, PROFILE_COLUMNS, ids)[1] if os.path.isfile(prof_path) else None
    radial_path = table_path(d, "radial_tw.csv")
    radial = read_table(radial_path, RADIAL_COLUMNS, ids)[1] if os.path.isfile(radial_path) else None
    out = ["<h2 id='views'>Views in full</h2>"]
    labels = {}
    for task, why in shown:
        rs = [r for r in rows if r["task"] == task]
        r0 = rs[0]
        label = f"task {task}: {view_label(r0)}"
        labels[task] = f"task {task}"
        out.append(f"<h3 id='view-{esc(task)}'>{esc(label)} ({esc(why)})</h3>")
        out.append(table(["method", "Omega_p", "omega_err", "err method", "rel_error", "status", "reason"],
                         [[r["method"], r["omega_p"], r["omega_err"], r["omega_err_method"], r["rel_error"],
                           r["status"], r["reason"]] for r in rs]))
        ts = [s for s in slits if s["task"] == task]
        fits_path = os.path.join(d, "maps", f"task_{int(task):06d}.fits")
        if os.path.isfile(fits_path):
            try:
                out.append(maps_figure(fits_path, ts, float(r0["slit_width"]), f"task {task}"))
            except ImportError:
                out.append("<p>maps: not drawn: /usr/bin/python3 has no astropy (python3-astropy)</p>")
            except (OSError, KeyError, TypeError, ValueError, IndexError) as e:
                raise ReportError(f"{fits_path}: cannot draw its FLUX and VEL maps (docs/FORMATS.md): {e}")
        else:
            out.append("<p>maps: not written (output.maps: true writes them)</p>")
        if ts:
            out.append(slits_figure(ts, rs, truth, f"task {task}"))
        if profiles is not None:
            tp = [p for p in profiles if p["task"] == task]
            if tp:
                out.append(profiles_figure(tp, truth, f"task {task}"))
    if radial is not None:
        by_task = {t: [r for r in radial if r["task"] == t] for t, _ in shown}
        out.append("<h2 id='radial'>Omega_p(R), radial TW</h2>" + radial_figure(by_task, labels, truth))
    return out


def measure_page(d):
    results = table_path(d, "results.csv")
    header, rows = read_table(results, MEASURE_COLUMNS)
    if not rows:
        raise ReportError(f"{results}: no rows: no measurement yet")
    _, slits = read_table(table_path(d, "slits.csv"), SLIT_COLUMNS)
    name = os.path.basename(os.path.abspath(d))
    r0 = rows[0]
    geo = [[k, r0[k]] for k in header if k in ("layout", "pa_sky_deg", "pa_disk_deg", "incl_deg", "centre_x_pix",
                                               "centre_y_pix", "centre_ra_deg", "centre_dec_deg", "spaxel_arcsec",
                                               "distance_mpc", "vsys_subtracted_kms", "vsys_file_kms", "n_masked")]
    mpath = os.path.join(d, "manifest.json")
    if os.path.isfile(mpath):
        m = read_json(mpath)
        run = [table(None, [["maps", m.get("maps", "")],
                            ["twmock", f"{m.get('version', '?')} (git {m.get('git_hash', '?')})"],
                            ["machine", m.get("machine", "")], ["outputs", ", ".join(m.get("outputs", []))]]),
               "<!-- timing:begin --><section id='timing'><h2>Execution</h2>"
               + table(None, [["command", m.get("command", "")], ["start", m.get("start_time", "")],
                              ["end", m.get("end_time", "")], ["wall seconds", fmt(m.get("wall_seconds"))]])
               + "</section><!-- timing:end -->"]
    else:
        run = ["<p>No manifest.json (a twmock measure older than the report): the command, version, machine "
               "and timing of the measurement are not recorded in the directory.</p>"]
    parts = [f"<h1>twmock measure: {esc(name)}</h1>",
             "<p>TW on one map set (docs/OUTPUTS.md, \"twmock measure outputs\").</p>", counts_html(rows),
             "<h2 id='run'>The measurement</h2>", *run, "<h2>Geometry used</h2>", table(None, geo),
             "<h2 id='truth'>The truth</h2><p>Unknown for measured maps: no error, pull or coverage.</p>",
             "<h2 id='methods'>Per method</h2>",
             table(["method", "Omega_p", "omega_err", "err method", "slits", "status", "reason"],
                   [[r["method"], r["omega_p"], r["omega_err"], r["omega_err_method"], r["n_slits"], r["status"],
                     r["reason"]] for r in rows])]
    if slits:
        parts.append(slits_figure(slits, rows, None, name))
    radial_path = table_path(d, "radial_tw.csv")
    if os.path.isfile(radial_path):
        _, radial = read_table(radial_path, RADIAL_COLUMNS[1:])
        parts.append("<h2 id='radial'>Omega_p(R), radial TW</h2>" + radial_figure({"0": radial}, {"0": name}, None))
    parts.append(flags_section(rows))
    parts.append(rows_section(header, rows, d, set()))
    return page(f"twmock measure: {name}", parts)


def intrinsic_page(d):
    s = read_json(os.path.join(d, "intrinsic.json"))
    name = os.path.basename(os.path.abspath(d))
    parts = [f"<h1>twmock intrinsic: {esc(name)}</h1>",
             "<p>The simulation's own truth from its particles (docs/INTRINSIC.md).</p>",
             "<h2 id='run'>The run</h2>",
             table(None, [["command", s.get("command", "")],
                              ["twmock", f"{s.get('version', '?')} (git {s.get('git_hash', '?')})"],
                              ["snapshots", ", ".join(map(str, s.get("snapshots", [])))],
                              ["options", json.dumps(s.get("options", {}), sort_keys=True)]]),
             "<h2 id='truth'>The truth</h2>", truth_intrinsic(d, name)]
    ridges = (s.get("spectrogram") or {}).get("ridges") or []
    if ridges:
        parts.append("<p>Spectrogram ridges:</p>" + table(
            ["Omega_p", "err", "R from (kpc)", "R to (kpc)", "peak amplitude"],
            [[fmt(r.get("omega_p")), fmt(r.get("omega_p_err")), fmt(r.get("r_inner_kpc")),
              fmt(r.get("r_outer_kpc")), fmt(r.get("peak_amplitude"))] for r in ridges]))
    return page(f"twmock intrinsic: {name}", parts, script=False)


def report(d, views=None):
    """The page of output directory d, as text."""
    kind = detect(d)
    if kind == "campaign":
        return campaign_page(d, views or [])
    if views:
        raise ReportError(f"--views: only for a twmock run directory ({d} is a twmock {kind} directory)")
    return measure_page(d) if kind == "measure" else intrinsic_page(d)


def main():
    ap = argparse.ArgumentParser(prog="twmock report", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="output directory of twmock run, measure or intrinsic")
    ap.add_argument("--out", help="HTML file to write (default DIR/report.html)")
    ap.add_argument("--views", default="", help="comma-separated task ids to show in full")
    ap.add_argument("--quiet", action="store_true", help="no 'wrote' line")
    args = ap.parse_args()
    out = args.out or os.path.join(args.dir, "report.html")
    # An interrupt unwinds (write_atomically removes its temporary) and exits
    # 128 + the signal; the flag also stops the write when a library swallowed
    # the exit raised inside one of its callbacks.
    interrupted = []

    def on_signal(n, _frame):
        interrupted.append(n)
        sys.exit(128 + n)

    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, on_signal)
    try:
        try:
            import matplotlib  # noqa: F401
            import numpy  # noqa: F401
        except ImportError as e:
            raise ReportError(f"{sys.executable}: cannot import {e.name}: the report needs Debian's "
                              "python3-matplotlib and python3-numpy (scripts/install-deps.sh)")
        views = [v.strip() for v in args.views.split(",") if v.strip()]
        for v in views:
            if not v.isdigit():
                raise ReportError(f"--views {args.views}: '{v}' is not a task id (expected e.g. --views 0,12)")
        views = [str(int(v)) for v in views]
        text = report(args.dir, views)
        if interrupted:
            sys.exit(128 + interrupted[0])
        if not os.path.isdir(os.path.dirname(os.path.abspath(out))):
            raise ReportError(f"{out}: its directory does not exist")
        write_atomically(out, text)
    except ReportError as e:
        sys.stderr.write(f"twmock: error: {e}\n")
        return 1
    except OSError as e:
        sys.stderr.write(f"twmock: error: {e.filename or args.dir}: {e.strerror}\n")
        return 1
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        # A file of the directory not laid out as docs/OUTPUTS.md says (a JSON
        # value of another type, edited by hand): one line, not a traceback.
        sys.stderr.write(f"twmock: error: {args.dir}: a file is not laid out as docs/OUTPUTS.md describes "
                         f"({type(e).__name__}: {e})\n")
        return 1
    except SystemExit:
        if not interrupted:
            raise
        sys.stderr.write(f"twmock report: interrupted by signal {interrupted[0]}: no page written ({out})\n")
        return 128 + interrupted[0]
    if not args.quiet:
        print(f"twmock report: wrote {out} ({os.path.getsize(out) / 1e6:.2f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
