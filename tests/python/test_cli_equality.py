"""The module's numbers are the command line's, bit for bit, on the same
inputs: observe + measure against a `twmock run` task, and measure against
`twmock measure` on the same FITS file. FFTW_ESTIMATE plans on both sides
(the default of both since issue 17: FFTW_MEASURE plans are chosen by timing
and may differ in the last bit between processes, docs/OUTPUTS.md)."""

import csv
import json
import io

import numpy as np
import pytest

import twmock
from conftest import N_PARTICLES, cli

METHOD_COLUMNS = ["n_slits", "omega_p", "omega_err", "xc", "vsys", "status", "reason"]


def read_csv(path):
    with open(path, encoding="utf-8") as f:
        return list(csv.DictReader(f))


def cell(value):
    """A Python value as twmock's CSV writes it: shortest round-trip text, '' for a missing number."""
    if isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if np.isnan(value):
        return ""
    return repr(float(value))


def run_cli(twmock_bin, tmp_path, sets, name="run"):
    out = tmp_path / name
    # No config file: every key by --set, as the Python call gives them.
    args = ["run", str(tmp_path / "empty.yaml"), "--out", str(out), "--quiet"]
    (tmp_path / "empty.yaml").write_text("{}\n")
    for s in sets:
        args += ["--set", s]
    cli(twmock_bin, *args)
    return read_csv(out / "results.csv"), read_csv(out / "slits.csv")


def compare_task(results, slits, task, measurement):
    rows = [r for r in results if r["task"] == str(task)]
    assert [r["method"] for r in rows] == [m for m in measurement.methods if m in {r["method"] for r in rows}]
    for row in rows:
        mine = measurement[row["method"]]
        for col in METHOD_COLUMNS:
            assert cell(mine[col]) == row[col], (row["method"], col, mine[col], row[col])
    # slits.csv: the task's rows, the columns of `twmock measure`'s slits.csv.
    cli_slits = [r for r in slits if r["task"] == str(task)]
    mine = list(csv.DictReader(io.StringIO(measurement.slits_csv)))
    assert len(cli_slits) == len(mine) > 0
    for a, b in zip(cli_slits, mine):
        for col in b:
            assert a[col] == b[col], (col, a[col], b[col])


def test_observe_measure_equal_twmock_run(twmock_bin, tmp_path, galaxy):
    # Three views, each its own task group (one projection per view and seeing).
    # Without noise: a campaign task's noise seed mixes its swept view keys
    # (pipelines::task_seed), a single observe() call has none to mix.
    sets = [
        f"model.n_particles={N_PARTICLES}",
        "view.phi_bar=[30, 60, 210]",  # 210: a bar is the same after a half turn
        "view.incl=50",
        "observation.psf.fwhm_arcsec=1.5",
        "observation.noise.enabled=false",
        "tw.methods=[tw_average, tw_fit]",
        # A sweep task's resampling seed mixes its swept keys too: no particle jackknife here
        # (the one-task tests below have it, at its default).
        "tw.uncertainty.particle_groups=0",
    ]
    results, slits = run_cli(twmock_bin, tmp_path, sets)
    for task, phi_bar in enumerate([30, 60, 210]):
        maps = twmock.observe(galaxy, phi_bar=phi_bar, incl=50, psf={"fwhm_arcsec": 1.5}, noise={"enabled": False})
        m = twmock.measure(maps, methods=["tw_average", "tw_fit"], uncertainty={"particle_groups": 0})
        compare_task(results, slits, task, m)
        # The rows are a measurement, not a wall of empty cells.
        assert np.isfinite(m["tw_fit"]["omega_p"])


def test_noise_and_binning_equal_twmock_run(twmock_bin, tmp_path, galaxy):
    # One task: its noise seed is the base seed's hash with no swept keys, on both sides.
    sets = [
        f"model.n_particles={N_PARTICLES}",
        "view.phi_bar=45",
        "view.incl=45",
        "observation.noise.enabled=true",
        "observation.noise.seed=7",
        "observation.binning.target_sn=20",
        "tw.methods=[tw_average, tw_fit]",
        "tw.slits=all",
    ]
    results, slits = run_cli(twmock_bin, tmp_path, sets)
    maps = twmock.observe(galaxy, phi_bar=45, incl=45, noise={"enabled": True, "seed": 7}, binning={"target_sn": 20})
    assert maps.binid is not None and maps.n_bins > 1
    m = twmock.measure(maps, methods=["tw_average", "tw_fit"], slits="all")
    compare_task(results, slits, 0, m)


def test_measure_equals_twmock_measure(twmock_bin, tmp_path, galaxy):
    maps = twmock.observe(galaxy, phi_bar=30, incl=60, psf={"fwhm_arcsec": 1.0}, noise={"enabled": True})
    path = tmp_path / "maps.fits"
    maps.to_fits(path)
    out = tmp_path / "measure"
    cli(twmock_bin, "measure", str(path), "--methods", "tw_average,tw_fit", "--out", str(out))
    m = twmock.measure(twmock.read_maps(path), methods=["tw_average", "tw_fit"])
    # slits.csv: the same text; results.csv: the same cells, before the geometry columns `measure` appends.
    assert (out / "slits.csv").read_text() == m.slits_csv
    cli_rows = read_csv(out / "results.csv")
    mine = list(csv.DictReader(io.StringIO(m.results_csv)))
    assert len(cli_rows) == len(mine) == 3  # tw_average, tw_fit, tw_fit_odr
    for a, b in zip(cli_rows, mine):
        for col in b:
            assert a[col] == b[col], (col, a[col], b[col])


def test_measure_default_methods_equal_twmock_measure(twmock_bin, tmp_path, galaxy):
    # Methods not given, maps read from a file: TW averaging and fitting, and MK only for maps with
    # an LOSVD cube, as `twmock measure`.
    for cube in (False, True):
        maps = twmock.observe(galaxy, phi_bar=30, incl=60, cube={"enabled": cube})
        assert (maps.losvd is not None) == cube
        path = tmp_path / f"maps_{cube}.fits"
        maps.to_fits(path)
        out = tmp_path / f"measure_{cube}"
        cli(twmock_bin, "measure", str(path), "--out", str(out))
        m = twmock.measure(twmock.read_maps(path))
        cli_methods = [row["method"] for row in read_csv(out / "results.csv")]
        assert cli_methods == list(m.methods)
        assert cli_methods == ["tw_average", "tw_fit", "tw_fit_odr"] + (["mk"] if cube else [])
        # The observed maps themselves: a campaign's rows (`twmock run`'s
        # default tw.methods, no tw_fit_odr row: test_default_methods_...).
        assert twmock.measure(maps).methods == ["tw_average", "tw_fit"]


def test_run_equals_twmock_run(twmock_bin, tmp_path):
    sets = [f"model.n_particles={N_PARTICLES}", "view.incl=[40, 60]", "tw.methods=[tw_fit]"]
    results, _ = run_cli(twmock_bin, tmp_path, sets)
    r = twmock.run(
        {"model": {"n_particles": N_PARTICLES}, "view": {"incl": [40, 60]}, "tw": {"methods": ["tw_fit"]}},
        out=tmp_path / "py",
    )
    mine = r.results
    assert len(mine) == len(results) == 2
    for row, a in zip(mine, results):
        assert float(row["incl"]) == float(a["incl"])
        for col in ["task", "method", "omega_p", "omega_err", "status"]:
            assert cell(row[col].item()) == a[col], col
    frame, slits = r.to_pandas()  # the run's tables as DataFrames: the same rows
    assert list(frame["omega_p"]) == [float(a["omega_p"]) for a in results]
    assert len(slits) == len(r.slits) > 0


def test_read_snapshot_observe_equal_twmock_run_snapshot(twmock_bin, tmp_path, galaxy):
    # A file: read, centred and bar-aligned by read_snapshot as the campaign does it.
    path = tmp_path / "galaxy.hdf5"
    galaxy.write_hdf5(path)
    (tmp_path / "empty.yaml").write_text("{}\n")
    out = tmp_path / "run"
    cli(twmock_bin, "run", str(tmp_path / "empty.yaml"), "--snapshot", str(path), "--out", str(out),
        "--quiet", "--set", "view.incl=55", "--set", "view.phi_bar=20",
        "--set", "tw.methods=[tw_average, tw_fit]", "--set", "snapshot.omega_true=36.3")
    results, slits = read_csv(out / "results.csv"), read_csv(out / "slits.csv")
    snap = twmock.read_snapshot(path, omega_true=36.3)
    assert snap.omega_true == 36.3
    maps = twmock.observe(snap, incl=55, phi_bar=20)
    compare_task(results, slits, 0, twmock.measure(maps, methods=["tw_average", "tw_fit"]))


def test_intrinsic_equals_twmock_intrinsic(twmock_bin, tmp_path, galaxy):
    path = tmp_path / "galaxy.hdf5"
    galaxy.write_hdf5(path)
    out = tmp_path / "intrinsic"
    cli(twmock_bin, "intrinsic", str(path), "--out", str(out))
    with open(out / "intrinsic.json", encoding="utf-8") as f:
        expected = json.load(f)
    mine = twmock.intrinsic(path, out=tmp_path / "py")
    # Everything but how it was invoked and by which build (the module and the
    # executable may be built at different commits of a working tree).
    for d in (expected, mine):
        for k in ("command", "notes", "git_hash", "version"):
            d.pop(k, None)
    assert mine == expected
    assert (tmp_path / "py" / "intrinsic.json").exists()


def test_field_of_view_equals_twmock_run(twmock_bin, tmp_path, galaxy):
    # A hexagonal field (issue 16): the mask and the convergence verdict at its edge, as the campaign applies them.
    sets = [
        f"model.n_particles={N_PARTICLES}",
        "view.phi_bar=45",
        "view.incl=45",
        "observation.fov.shape=hexagon",
        "observation.fov.width_arcsec=16",
        "tw.methods=[tw_average, tw_fit]",
    ]
    results, slits = run_cli(twmock_bin, tmp_path, sets)
    maps = twmock.observe(galaxy, phi_bar=45, incl=45, fov={"shape": "hexagon", "width_arcsec": 16})
    assert not maps.valid.all()
    m = twmock.measure(maps, methods=["tw_average", "tw_fit"])
    compare_task(results, slits, 0, m)


def test_radial_tw_equals_twmock_measure(twmock_bin, tmp_path, galaxy):
    # --methods ...,twr writes radial_tw.csv, its bins from --config's tw.twr;
    # Python's Measurement.radial_tw has the same cells.
    maps = twmock.observe(galaxy, phi_bar=45, incl=45, psf={"fwhm_arcsec": 2.0}, noise={"enabled": False})
    path = tmp_path / "maps.fits"
    maps.to_fits(path)
    cfg = tmp_path / "twr.yaml"
    cfg.write_text("tw:\n  twr:\n    bins_kpc: [0, 2.5, 5, 7.5]\n")
    out = tmp_path / "measure"
    cli(twmock_bin, "measure", str(path), "--methods", "tw_fit,twr", "--config", str(cfg), "--out", str(out))
    rows = read_csv(out / "radial_tw.csv")
    assert [r["r_in_kpc"] for r in rows][:3] == ["0", "2.5", "5"]
    assert all(r["method"] == "twr" for r in rows)
    m = twmock.measure(twmock.read_maps(path), methods=["tw_fit", "twr"], twr={"bins_kpc": [0, 2.5, 5, 7.5]})
    assert len(m.radial_tw) == len(rows)
    for a, b in zip(rows, m.radial_tw):
        for col in ("r_in_kpc", "r_out_kpc", "status"):
            assert str(a[col]) == str(b[col]) or float(a[col]) == float(b[col])
        if a["omega_p"]:
            assert float(a["omega_p"]) == b["omega_p"]


def test_intrinsic_keys_equal_twmock_run(twmock_bin, tmp_path, galaxy):
    # Every key set to intrinsic, the simulation's own truth measured from its
    # particles: Omega_p to judge against, the inner slits' bar length and
    # ellipticity, Re sizing an instrument field. observe + measure run the
    # executor's steps (pipelines::measure_task), so the rows and the truth
    # columns are the campaign's.
    snap_path = tmp_path / "galaxy.hdf5"
    galaxy.write_hdf5(snap_path)
    sets = [
        f"snapshot.path={snap_path}",
        "snapshot.omega_true=intrinsic",
        "snapshot.re_kpc=intrinsic",
        "view.phi_bar=40",
        "view.incl=55",
        "observation.noise.enabled=false",
        "observation.fov.shape=circle",
        "observation.fov.size_re=2.5",
        "tw.methods=[tw_average, tw_fit]",
        "tw.bar_half_length_kpc=intrinsic",
        "tw.bar_ellipticity=intrinsic",
    ]
    results, slits = run_cli(twmock_bin, tmp_path, sets)
    snap = twmock.read_snapshot(snap_path, omega_true="intrinsic", re_kpc="intrinsic")
    maps = twmock.observe(
        snap, phi_bar=40, incl=55, noise={"enabled": False}, fov={"shape": "circle", "size_re": 2.5}
    )
    m = twmock.measure(
        maps, methods=["tw_average", "tw_fit"], bar_half_length_kpc="intrinsic", bar_ellipticity="intrinsic"
    )
    compare_task(results, slits, 0, m)
    for row in results:
        assert row["omega_true_source"] == m.truth["omega_true_source"] == "intrinsic:single"
        assert row["omega_true"] == cell(m.truth["omega_true"])
        assert row["bar_half_length_kpc"] == cell(m.truth["bar_half_length_kpc"])
    # The truth is a measurement, and the bar length is not the 4.6 kpc default.
    assert abs(m.truth["omega_true"] - galaxy.omega_true) < 0.1 * galaxy.omega_true
    assert m.truth["bar_half_length_kpc"] != 4.6


def test_intrinsic_key_on_maps_without_particles_refused(galaxy):
    maps = twmock.Maps.from_arrays(
        np.ones((8, 8)), np.zeros((8, 8)), spaxel_arcsec=1.0, distance_mpc=20.0, incl=45.0, pa_disk=90.0
    )
    with pytest.raises(ValueError, match="intrinsic.*needs the simulation's particles"):
        twmock.measure(maps, bar_half_length_kpc="intrinsic")


def compare_results(rows, m):
    """Every column results.csv and m.results share, cell by cell (NaN = empty)."""
    assert m.methods == [r["method"] for r in rows] == ["tw_average", "tw_fit"]
    shared = [c for c in m.results.dtype.names if c in rows[0]]
    assert len(shared) >= 15, shared
    for row, mine in zip(rows, m.results):
        for col in shared:
            assert cell(mine[col]) == row[col], (row["method"], col, mine[col], row[col])
        for col in ("xc", "vsys", "omega_p", "omega_err"):
            assert (row[col] == "") == bool(np.isnan(mine[col])), (col, row[col], mine[col])


def test_default_methods_and_undefined_rows_equal_twmock_run(twmock_bin, tmp_path, galaxy):
    # No methods given: the campaign's default tw.methods, and no row the
    # campaign does not write (tw_fit_odr is `twmock measure`'s: maps read from
    # a file keep it). i = 0: undefined rows, whose Omega_p and error bar
    # results.csv leaves empty; slits far out (tw.slits = [24, -24]): no inner
    # pair for Xc/Vsys, which results.csv leaves empty. Every column the two
    # tables share is compared cell by cell, an empty cell being NaN in Python.
    base = [
        f"model.n_particles={N_PARTICLES}",
        "view.phi_bar=30",
        "observation.psf.fwhm_arcsec=1.5",
        "observation.noise.enabled=false",
        "tw.uncertainty.particle_groups=0",
    ]
    view = dict(phi_bar=30, psf={"fwhm_arcsec": 1.5}, noise={"enabled": False})
    results, _ = run_cli(twmock_bin, tmp_path, base + ["view.incl=[0, 50]"], "incl")
    for task, incl in enumerate([0, 50]):
        m = twmock.measure(twmock.observe(galaxy, incl=incl, **view), uncertainty={"particle_groups": 0})
        compare_results([r for r in results if r["task"] == str(task)], m)
    assert sum(r["status"] == "undefined" and r["omega_p"] == "" for r in results) == 2  # i = 0
    results, _ = run_cli(twmock_bin, tmp_path, base + ["view.incl=50", "tw.slits=[24, -24]"], "far")
    m = twmock.measure(twmock.observe(galaxy, incl=50, **view), uncertainty={"particle_groups": 0}, slits=[24, -24])
    assert m.xc_vsys["status"] == "undefined" and all(r["xc"] == "" for r in results)
    compare_results(results, m)
