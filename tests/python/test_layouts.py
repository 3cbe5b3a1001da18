"""Maps.to_fits(path, layout=...): a mock written through Python as a MaNGA
DAP MAPS file (or nGIST's two files) is read back by twmock.read_maps and by
`twmock measure`, detected as that layout, with the Omega_p of the twmock
layout (docs/OUTPUTS.md, "Maps in survey layouts": the DAP stores float32,
so to 1e-6 relative)."""

import csv

import numpy as np
import pytest

import twmock
from conftest import cli

INCL, PA_DISK = 50.0, 90.0
CENTRE_SKY = (150.0, 2.0)
METHODS = ["tw_average", "tw_fit"]


@pytest.fixture(scope="module")
def noisy_maps(galaxy):
    # Noise: the survey layouts store inverse variances, which need error maps.
    noise = {"enabled": True, "velocity_noise_kms": 5.0}
    return twmock.observe(galaxy, phi_bar=30, incl=INCL, pa_disk=PA_DISK, psf={"fwhm_arcsec": 1.5}, noise=noise)


def omega(measurement):
    return {m: measurement[m]["omega_p"] for m in METHODS}


def test_dap_through_python_measures_as_the_twmock_layout(noisy_maps, tmp_path, twmock_bin):
    written = noisy_maps.to_fits(tmp_path / "mock.fits")
    assert written == [str(tmp_path / "mock.fits")]
    dap = noisy_maps.to_fits(tmp_path / "mock", layout="manga_dap", centre_sky=CENTRE_SKY)
    assert dap == [str(tmp_path / "mock-MAPS.fits")]
    # Any of the layout's own names gives the same file.
    assert noisy_maps.to_fits(tmp_path / "again-MAPS.fits", layout="manga_dap", centre_sky=CENTRE_SKY) == [
        str(tmp_path / "again-MAPS.fits")
    ]
    ref = twmock.measure(twmock.read_maps(tmp_path / "mock.fits"), methods=METHODS)
    back = twmock.read_maps(dap[0], incl=INCL, sky_pa=PA_DISK)
    assert back.survey["layout"] == "manga-dap"
    got = twmock.measure(back, methods=METHODS)
    for m in METHODS:
        assert np.isfinite(ref[m]["omega_p"])
        assert got[m]["omega_p"] == pytest.approx(ref[m]["omega_p"], rel=1e-6), m
    # The command line reads the Python-written file the same way.
    out = tmp_path / "measure_dap"
    r = cli(twmock_bin, "measure", dap[0], "--incl", str(INCL), "--pa", str(PA_DISK), "--methods", ",".join(METHODS),
            "--out", str(out))
    assert "layout manga-dap" in r.stdout, r.stdout
    with open(out / "results.csv", encoding="utf-8") as f:
        rows = {row["method"]: row for row in csv.DictReader(f)}
    for m in METHODS:
        assert float(rows[m]["omega_p"]) == got[m]["omega_p"]


def test_gist_through_python(noisy_maps, tmp_path):
    files = noisy_maps.to_fits(tmp_path / "run", layout="gist", centre_sky=CENTRE_SKY)
    assert sorted(files) == sorted([str(tmp_path / "run_table.fits"), str(tmp_path / "run_KIN_maps.fits")])
    noisy_maps.to_fits(tmp_path / "run.fits")
    ref = twmock.measure(twmock.read_maps(tmp_path / "run.fits"), methods=METHODS)
    # nGIST's files carry no distance: the mock's.
    back = twmock.read_maps(tmp_path / "run_table.fits", incl=INCL, sky_pa=PA_DISK, distance_mpc=noisy_maps.distance_mpc)
    assert back.survey["layout"] == "gist"
    got = twmock.measure(back, methods=METHODS)
    for m in METHODS:
        assert got[m]["omega_p"] == pytest.approx(ref[m]["omega_p"], rel=1e-6), m


def test_bad_layout_and_missing_centre(noisy_maps, tmp_path):
    with pytest.raises(ValueError, match=r"layout fits: expected twmock, manga_dap or gist"):
        noisy_maps.to_fits(tmp_path / "x", layout="fits")
    with pytest.raises(OSError, match=r"centre"):
        noisy_maps.to_fits(tmp_path / "x", layout="manga_dap")
    assert not list(tmp_path.iterdir())  # nothing half-written
