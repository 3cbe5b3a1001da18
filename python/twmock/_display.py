"""How twmock's objects show themselves: __repr__ and _repr_html_ (what
Jupyter displays), Measurement.to_table() (an astropy QTable with units)
and the matplotlib plots of Maps and Measurement."""

from __future__ import annotations

import html

import numpy as np

from . import _units

# Units of the table columns not named with a unit suffix (docs/OUTPUTS.md:
# results.csv, slits.csv, profiles, pa_scan.csv, radial_tw.csv); a column
# named with a suffix (_kpc, _deg, ...) has that suffix's unit
# (_units.SUFFIXES). tests/python/test_display.py checks both against the
# docs' tables. Columns in the map's flux unit (sum_sigma, den_err, ...)
# carry none: a map's flux unit is the reader's text (Maps.flux_unit).
COLUMN_UNITS = {
    "omega_p": "km/s/kpc",
    "omega_err": "km/s/kpc",
    "omega_err_noise": "km/s/kpc",
    "omega_p_thin_disk": "km/s/kpc",
    "omega_true": "km/s/kpc",
    "omega_sin_i": "km/s/kpc",
    "omega_err_scatter": "km/s/kpc",
    "omega_err_jackknife": "km/s/kpc",
    "omega_err_bootstrap": "km/s/kpc",
    "omega_err_monte_carlo": "km/s/kpc",
    "omega_err_particle_jackknife": "km/s/kpc",
    "omega_err_particle_bootstrap": "km/s/kpc",
    "omega_err_least_squares": "km/s/kpc",
    "noise_bias": "km/s/kpc",
    "omega_p_bar_end": "km/s/kpc",
    "profile_omega_p": "km/s/kpc",
    "xc": "kpc",
    "x_mean": "kpc",
    "x_mean_err": "kpc",
    "vsys": "km/s",
    "v_mean": "km/s",
    "v_mean_err": "km/s",
    "mk_v_mean": "km/s",
    "phi_bar": "deg",
    "incl": "deg",
    "pa_disk": "deg",
    "dpa": "deg",
    "trial_dpa": "deg",
    "trial_pa_disk": "deg",
    "best_dpa_pairs": "deg",
    "best_dpa_mean": "deg",
    "best_dpa_sum": "deg",
    "seeing_fwhm": "arcsec",
    "slit_width": "arcsec",
}


def column_unit(name):
    """The unit (a key of _units.SPELLINGS, or pix) of table column `name`, or None."""
    if name in COLUMN_UNITS:
        return COLUMN_UNITS[name]
    for suffix, unit in _units.SUFFIXES.items():
        if name.endswith(suffix):
            return unit
    return "pix" if name.endswith("_pix") else None


def qtable(table, meta=None):
    """A numpy structured array -> astropy QTable, each column with its unit."""
    import astropy.units as u
    from astropy.table import QTable

    t = QTable(meta=meta or {})
    for name in table.dtype.names:
        unit = column_unit(name)
        t[name] = table[name] * u.Unit(_units.SPELLINGS.get(unit, (unit,))[0]) if unit else table[name]
    return t


def _fmt(v, digits=4):
    if v is None:
        return "-"
    if isinstance(v, (float, np.floating)):
        return "-" if np.isnan(v) else f"{v:.{digits}g}"
    return str(v)


def _html_rows(pairs):
    cells = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>" for k, v in pairs)
    return f"<table>{cells}</table>"


def _html_table(table, columns):
    cols = [c for c in columns if c in table.dtype.names]
    head = "".join(
        f"<th>{html.escape(c)}" + (f" [{column_unit(c)}]" if column_unit(c) else "") + "</th>" for c in cols
    )
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(r[c]))}</td>" for c in cols) + "</tr>" for r in table)
    return f"<table><tr>{head}</tr>{body}</table>"


# --- Snapshot --------------------------------------------------------------


def snapshot_summary(s):
    n = len(s)
    if n == 0:
        return [("particles", "0")]
    x, y, z = (np.asarray(c, dtype=np.float64) for c in (s.x, s.y, s.z))
    r = np.hypot(x, y)
    types = np.unique(np.asarray(s.type))
    return [
        ("particles", f"{n:,}"),
        ("mass", f"{float(np.sum(s.mass, dtype=np.float64)):.4g} Msun"),
        ("R 90% / max", f"{np.percentile(r, 90):.3g} / {r.max():.3g} kpc"),
        ("|z| 90%", f"{np.percentile(np.abs(z), 90):.3g} kpc"),
        ("types", ", ".join(str(t) for t in types)),
        ("omega_true", "unknown" if s.omega_true is None else f"{s.omega_true:.4g} km/s/kpc"),
        ("source", s.source),
    ]


def snapshot_repr(s):
    d = dict(snapshot_summary(s))
    if len(s) == 0:
        return f"<twmock.Snapshot 0 particles, from {s.source}>"
    return (
        f"<twmock.Snapshot {d['particles']} particles, {d['mass']}, R 90% / max {d['R 90% / max']},"
        f" types {d['types']}, omega_true {d['omega_true']}, from {s.source}>"
    )


def snapshot_html(s):
    return "<b>twmock.Snapshot</b>" + _html_rows(snapshot_summary(s))


# --- Maps ------------------------------------------------------------------


def maps_summary(m):
    p = m.provenance
    view = ", ".join(
        f"{k}={_fmt(p.get(k + '_deg'))}" for k in ("phi_bar", "incl", "pa_disk", "dpa") if p.get(k + "_deg") is not None
    )
    rows = [
        ("shape (ny, nx)", f"{m.shape[0]} x {m.shape[1]}, {int(np.count_nonzero(m.valid))} spaxels used"),
        ("spaxel", f"{m.spaxel_arcsec:.4g} arcsec = {m.spaxel_kpc:.4g} kpc at {m.distance_mpc:.4g} Mpc"),
        ("geometry", f"incl={_fmt(m.incl)} deg, pa_disk={_fmt(m.pa_disk)} deg, centre_pix={tuple(round(c, 2) for c in m.centre_pix)}"),
        ("view", view or "unknown (not a mock)"),
        ("seeing", f"{_fmt(p.get('seeing_fwhm_arcsec'))} arcsec"),
        ("error maps", ", ".join(k for k in ("flux_err", "vel_err") if getattr(m, k) is not None) or "none"),
        ("binning", f"{m.n_bins} Voronoi bins" if m.binid is not None else "none"),
        ("source", m.source),
    ]
    return rows


def maps_repr(m):
    d = dict(maps_summary(m))
    return f"<twmock.Maps {d['shape (ny, nx)']}; {d['spaxel']}; {d['geometry']}; view {d['view']}; error maps {d['error maps']}; binning {d['binning']}>"


def maps_html(m):
    return "<b>twmock.Maps</b>" + _html_rows(maps_summary(m))


QUANTITIES = {"vel": ("vel", "V [km/s]", "RdBu_r"), "flux": ("flux", "log10 flux", "magma"),
              "sigma": ("sigma", "sigma [km/s]", "viridis"), "vel_err": ("vel_err", "V error [km/s]", "viridis"),
              "flux_err": ("flux_err", "flux error", "viridis")}


def maps_plot(m, ax=None, quantity="vel", slits=None):
    import matplotlib.pyplot as plt

    if quantity not in QUANTITIES:
        raise ValueError(f"Maps.plot: quantity = {quantity!r}: expected one of {', '.join(QUANTITIES)}")
    attr, label, cmap = QUANTITIES[quantity]
    data = getattr(m, attr)
    if data is None:
        raise ValueError(f"Maps.plot: quantity = {quantity!r}: these maps have no {attr} plane")
    ax = ax if ax is not None else plt.gca()
    img = np.where(m.valid, data, np.nan)
    kw = {}
    if quantity == "flux":
        with np.errstate(divide="ignore", invalid="ignore"):
            img = np.log10(np.where(img > 0, img, np.nan))
    elif quantity == "vel":
        lim = np.nanpercentile(np.abs(img), 99) if np.isfinite(img).any() else 1.0
        kw = dict(vmin=-lim, vmax=lim)
    ny, nx = m.shape
    s = m.spaxel_arcsec
    cx, cy = m.centre_pix
    # arcsec from the centre; pixel k covers [k - 0.5, k + 0.5]
    extent = [(-0.5 - cx) * s, (nx - 0.5 - cx) * s, (-0.5 - cy) * s, (ny - 0.5 - cy) * s]
    im = ax.imshow(img, origin="lower", extent=extent, cmap=cmap, **kw)
    ax.figure.colorbar(im, ax=ax, label=label)
    ax.set_xlabel("X_grid [arcsec]")
    ax.set_ylabel("Y_grid [arcsec]")
    if slits is not None:
        draw_slits(ax, m, slits)
    return ax


def draw_slits(ax, m, res):
    """The selected pseudo-slits: strips parallel to the assumed major axis
    (at 90 - pa_disk deg from X_grid), offset along the minor axis."""
    theta = np.radians(90.0 - res.pa_disk)
    major = np.array([np.cos(theta), np.sin(theta)])
    minor = np.array([-major[1], major[0]])
    w = res.slit_width_arcsec
    arcsec_per_kpc = m.spaxel_arcsec / m.spaxel_kpc
    for row in res.slits[res.slits["selected"] == 1]:
        half = row["half_length_kpc"] * arcsec_per_kpc
        c = minor * row["offset_arcsec"]
        corners = [c + a * major * half + b * minor * 0.5 * w for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1))]
        xs, ys = zip(*corners)
        ax.plot(xs, ys, "-", color="lime", lw=0.7)


# --- Measurement -----------------------------------------------------------

RESULT_COLUMNS = ["method", "omega_p", "omega_err", "omega_err_method", "n_slits", "n_pairs", "xc", "vsys", "status", "reason"]


def measurement_repr(res):
    lines = [f"<twmock.Measurement incl={_fmt(res.incl)} deg, pa_disk={_fmt(res.pa_disk)} deg, slit width {_fmt(res.slit_width_arcsec)} arcsec"]
    for r in res.results:
        err = "" if np.isnan(r["omega_err"]) else f" +- {r['omega_err']:.3f}"
        p = "-" if np.isnan(r["omega_p"]) else f"{r['omega_p']:.3f}"
        lines.append(f"  {r['method']:<12} {p}{err} km/s/kpc  {r['status']}" + (f": {r['reason']}" if r["reason"] else ""))
    return "\n".join(lines) + ">"


def measurement_html(res):
    return "<b>twmock.Measurement</b>" + _html_table(res.results, RESULT_COLUMNS)


def measurement_plot(res, axes=None):
    """Omega_p per slit (against its offset) with each method's value, and
    the slits' <V> against <X> with the TW fit's line."""
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10, 4))
    a, b = axes
    sl = res.slits
    used = sl["selected"] == 1
    a.errorbar(sl["offset_arcsec"][used], sl["omega_p"][used], yerr=sl["omega_err"][used], fmt="o", ms=3, label="slits used")
    if (~used).any():
        a.plot(sl["offset_arcsec"][~used], sl["omega_p"][~used], "x", color="0.6", label="slits left out")
    for k, r in enumerate(res.results):
        if np.isfinite(r["omega_p"]):
            a.axhline(r["omega_p"], color=f"C{k + 1}", lw=1, label=f"{r['method']} {r['omega_p']:.2f} ({r['status']})")
    a.set_xlabel("slit offset [arcsec]")
    a.set_ylabel("Omega_p [km/s/kpc]")
    a.legend(fontsize=7)
    b.plot(sl["x_mean"][used], sl["v_mean"][used], "o", ms=3, label="slits: <X>, <V>")
    fit = [r for r in res.results if r["method"] == "tw_fit"]
    if fit and np.isfinite(fit[0]["omega_sin_i"]) and used.any():
        x = np.linspace(np.nanmin(sl["x_mean"][used]), np.nanmax(sl["x_mean"][used]), 2)
        b.plot(x, fit[0]["omega_sin_i"] * x + fit[0]["intercept_kms"], "-", label="tw_fit")
    b.set_xlabel("<X> [kpc]")
    b.set_ylabel("<V> [km/s]")
    b.legend(fontsize=7)
    return axes
