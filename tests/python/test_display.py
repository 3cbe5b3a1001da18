"""What a notebook shows: the reprs and HTML of Snapshot, Maps and
Measurement, Measurement.to_table() (astropy QTable, the units of
docs/OUTPUTS.md) and the matplotlib plots."""

import os
import re

import numpy as np
import pytest

import twmock
from twmock import _display

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VIEW = dict(phi_bar=30, incl=50, psf={"fwhm_arcsec": 1.5})


@pytest.fixture(scope="module")
def observed(galaxy):
    maps = twmock.observe(galaxy, **VIEW)
    return maps, twmock.measure(maps, methods=["tw_average", "tw_fit"])


def test_reprs_say_what_the_object_is(galaxy, observed):
    maps, res = observed
    r = repr(galaxy)
    assert r.startswith("<twmock.Snapshot 100,000 particles, ") and "omega_true 36.3 km/s/kpc" in r, r
    assert "<td>100,000</td>" in galaxy._repr_html_()
    r = repr(maps)
    assert f"{maps.shape[0]} x {maps.shape[1]}" in r and "phi_bar=30" in r and "incl=50" in r, r
    planes = [k for k in ("flux_err", "vel_err") if getattr(maps, k) is not None]
    assert planes and f"error maps {', '.join(planes)};" in r, r  # the default observation has noise
    assert "<th style='text-align:left'>spaxel</th>" in maps._repr_html_()
    r = repr(res)
    for k in ("tw_average", "tw_fit"):
        row = res[k]
        assert re.search(rf"{k}\s+{row['omega_p']:.3f} \+- {row['omega_err']:.3f} km/s/kpc  {row['status']}", r), r
    h = res._repr_html_()
    assert "<th>omega_p [km/s/kpc]</th>" in h and h.count("<tr>") == 1 + len(res.results)


def test_to_table_units(observed):
    u = pytest.importorskip("astropy.units")
    _, res = observed
    t = res.to_table()
    assert t["omega_p"].unit == u.km / u.s / u.kpc and t["xc"].unit == u.kpc and t["vsys"].unit == u.km / u.s
    np.testing.assert_array_equal(t["omega_p"].value, res.results["omega_p"])
    assert t["omega_p"][0].to_value(u.km / u.s / u.kpc) == res.results["omega_p"][0]
    assert list(t["method"]) == res.methods
    s = res.to_table("slits")
    assert s["offset_arcsec"].unit == u.arcsec and s["x_mean"].unit == u.kpc and s["v_mean"].unit == u.km / u.s
    with pytest.raises(ValueError, match=r"no pa_scan table"):
        res.to_table("pa_scan")


def documented_units():
    """(column, unit) of every row of docs/OUTPUTS.md's column tables."""
    out = []
    with open(os.path.join(ROOT, "docs", "OUTPUTS.md"), encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^\| ((?:`[a-z0-9_]+`(?:, )?)+) \| ([^|]*) \|", line)
            if not m:
                continue
            names = re.findall(r"`([a-z0-9_]+)`", m.group(1))
            units = [x.strip() for x in m.group(2).split(",")] if m.group(2).strip() else [""]
            units = units if len(units) == len(names) else [m.group(2).strip()] * len(names)
            out += list(zip(names, units))
    return out


def test_column_units_are_the_documented_ones():
    known = {"km/s/kpc", "kpc", "km/s", "deg", "arcsec", "Mpc", "pc", "Gyr", "pixel"}
    rows = documented_units()
    assert len(rows) > 100, len(rows)
    checked, wrong = 0, []
    for name, unit in rows:
        mine = _display.column_unit(name)
        if unit in known:
            checked += 1
            if mine != ("pix" if unit == "pixel" else unit):
                wrong.append((name, unit, mine))
        elif unit in ("", "-") and mine is not None:
            wrong.append((name, unit, mine))
    assert not wrong, wrong
    assert checked > 40, checked


def test_plots(observed, tmp_path):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    maps, res = observed
    fig, axes = plt.subplots(1, 3, figsize=(12, 4))
    assert maps.plot(axes[0], quantity="flux") is axes[0]
    maps.plot(axes[1], slits=res)
    n_used = int(np.sum(res.slits["selected"] == 1))
    assert len(axes[1].images) == 1 and len(axes[1].lines) == n_used  # one outline per slit used
    res.plot(axes=(axes[2], fig.add_subplot(2, 3, 6)))
    assert len(axes[2].lines) >= 2
    fig.savefig(tmp_path / "p.png")
    with pytest.raises(ValueError, match=r"quantity = 'losvd'"):
        maps.plot(quantity="losvd")
    plt.close(fig)
