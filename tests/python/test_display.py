"""What a notebook shows: the reprs and HTML of Snapshot, Maps and
Measurement, Measurement.to_table() (astropy QTable, the units of
docs/OUTPUTS.md) and the matplotlib plots."""

import os
import re
import warnings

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


# The sections of docs/OUTPUTS.md that describe each table of the code's
# column list (pipelines/output_columns.cpp): "task" is every table's task
# columns, documented with results.csv; `twmock measure`'s results.csv
# columns are results.csv's and its own section's.
TASK_COLUMNS = {"task", "snapshot", "phi_bar", "incl", "pa_disk", "dpa", "seeing_fwhm", "slit_width", "target_sn"}
SECTIONS = {
    "results": ["### results.csv", "## `twmock measure` outputs"],
    "slits": ["### slits.csv"],
    "profiles": ["### profiles.csv"],
    "pa_scan": ["### pa_scan.csv"],
    "radial_tw": ["### radial_tw.csv"],
}


def documented_columns():
    """{(table, column): (unit, meaning)} of docs/OUTPUTS.md's column tables,
    the meaning without Markdown backquotes."""
    with open(os.path.join(ROOT, "docs", "OUTPUTS.md"), encoding="utf-8") as f:
        doc = f.read()
    out = {}
    for table, heads in SECTIONS.items():
        for head in heads:
            start = doc.index(head)
            end = doc.find("\n#", start + len(head))
            for line in doc[start : end if end > 0 else None].splitlines():
                cells = [c.strip().replace("\0", "|") for c in line.replace("\\|", "\0").split("|")[1:-1]]
                if len(cells) < 3 or not cells[0].startswith("`"):
                    continue
                names = re.findall(r"`([A-Za-z0-9_.]+)`", cells[0])
                units = [x.strip() for x in cells[1].split(",")] if cells[1] else [""]
                units = units if len(units) == len(names) else [cells[1]] * len(names)
                for name, unit in zip(names, units):
                    group = "task" if table == "results" and name in TASK_COLUMNS else table
                    out[(group, name)] = (unit, cells[2].replace("`", ""))
    return out


def same_unit(code, doc):
    """Whether the code's unit (astropy text, "" for none) is the docs' unit
    cell: a physical unit the same unit; F (the map's flux unit), flux, Re,
    - or nothing: no unit in the code."""
    u = pytest.importorskip("astropy.units")
    if doc in ("", "-", "Re", "flux") or doc.split()[0] == "F":
        return code == ""
    m = re.fullmatch(r"\((.*)\)\^2", doc)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # astropy warns about km/s/kpc's two slashes
        want = u.Unit(m.group(1)) ** 2 if m else u.Unit(doc)
    return code != "" and u.Unit(code) == want


def test_column_table_is_the_documented_one():
    # pipelines/output_columns.cpp, the list the ECSV headers, to_table()
    # and to_pandas() take their units and descriptions from, against
    # docs/OUTPUTS.md: the same columns, units and descriptions.
    code = {(t, n): (dt, unit, d) for t, n, dt, unit, d in twmock._twmock._output_columns()}
    docs = documented_columns()
    assert len(code) > 120, len(code)
    assert sorted(set(docs) - set(code)) == [], "documented, not in the code's list"
    assert sorted(set(code) - set(docs)) == [], "in the code's list, not documented"
    wrong = [(k, code[k][1], docs[k][0]) for k in code if not same_unit(code[k][1], docs[k][0])]
    assert not wrong, wrong
    wrong = [(k, code[k][2], docs[k][1]) for k in code if code[k][2] != docs[k][1]]
    assert not wrong, wrong
    assert {dt for dt, _, _ in code.values()} == {"int64", "float64", "string"}


def test_column_units_of_every_table(observed):
    # What to_table() and to_pandas() attach is the list's, table by table
    # (omega_p is km/s/kpc in every table, offset_arcsec arcsec).
    _, res = observed
    assert _display.column_unit("omega_p", "pa_scan") == "km / (kpc s)"
    assert _display.column_unit("sum_sigma", "slits") is None  # the map's flux unit: none
    # A swept key's column: the config key's unit and help.
    dt, unit, description = _display.column_spec("observation.psf.fwhm_arcsec", "results")
    assert (dt, unit) == ("float64", "arcsec") and description.startswith("swept key: ")
    t = res.to_table("slits")
    assert t["offset_arcsec"].info.description == _display.column_spec("offset_arcsec", "slits")[2]


def test_to_pandas_units(observed):
    pytest.importorskip("pandas")
    _, res = observed
    df, sl = res.to_pandas()
    assert df.attrs["units"]["omega_p"] == "km / (kpc s)" and df.attrs["units"]["xc"] == "kpc"
    assert "method" not in df.attrs["units"] and "n_slits" not in df.attrs["units"]
    assert sl.attrs["units"]["offset_arcsec"] == "arcsec" and sl.attrs["units"]["v_mean"] == "km / s"
    # Every unit given is the to_table() column's, as astropy reads it.
    u = pytest.importorskip("astropy.units")
    t = res.to_table()
    for name, unit in df.attrs["units"].items():
        assert t[name].unit == u.Unit(unit), name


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
    # Without axes: a third panel, the used slits' convergence profiles
    # (Omega_p against half-length, from res.profiles), one line per slit.
    pairs = {(int(r["pair"]), int(r["side"])) for r in res.slits if r["selected"] == 1}
    assert len(res.profiles) > len(pairs)
    assert set(res.profiles.dtype.names) >= {"profile_half_length_kpc", "profile_omega_p"}
    three = res.plot()
    profiles = [ln for ln in three[2].lines if ln.get_linestyle() == "-" and len(ln.get_xdata()) > 2]
    assert len(three) == 3 and len(profiles) == len(pairs)
    assert three[2].get_xlabel() == "slit half-length L [kpc]"
    plt.close(three[0].figure)
    with pytest.raises(ValueError, match=r"quantity = 'losvd'"):
        maps.plot(quantity="losvd")
    plt.close(fig)
