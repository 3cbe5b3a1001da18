"""Bad arguments raise ValueError (a value) or OSError (a file) with the
command line's one-line message: the same loader and validate() produce
both. The CLI names an override "--set key"; a keyword argument has no such
origin, so the Python message is the CLI's without that prefix."""

import pytest

import twmock
from conftest import cli_error


def cli_set_error(twmock_bin, tmp_path, *sets):
    (tmp_path / "empty.yaml").write_text("{}\n")
    args = ["run", str(tmp_path / "empty.yaml"), "--out", str(tmp_path / "out")]
    for s in sets:
        args += ["--set", s]
    message = cli_error(twmock_bin, *args)
    assert message.startswith("--set "), message
    return message[len("--set "):]


@pytest.mark.parametrize(
    "kwargs, override",
    [
        ({"incl": -5}, "view.incl=-5"),
        ({"psf": {"fwhm_arcsec": -1}}, "observation.psf.fwhm_arcsec=-1"),
        ({"psf": {"type": "gauss"}}, "observation.psf.type=gauss"),
        ({"noise": {"enabled": "maybe"}}, "observation.noise.enabled=maybe"),
        ({"spaxel_arcsec": 0}, "observation.spaxel_arcsec=0"),
        ({"binning": {"target_sn": -3}}, "observation.binning.target_sn=-3"),
        ({"psf": {"fwhm": 2}}, "observation.psf.fwhm=2"),
    ],
)
def test_observe_messages_are_the_cli_messages(twmock_bin, tmp_path, galaxy, kwargs, override):
    expected = cli_set_error(twmock_bin, tmp_path, override)
    with pytest.raises(ValueError) as e:
        twmock.observe(galaxy, **kwargs)
    assert str(e.value) == expected


@pytest.mark.parametrize(
    "kwargs, override",
    [
        ({"methods": ["tw_avg"]}, "tw.methods=[tw_avg]"),
        ({"half_length_kpc": -1}, "tw.half_length_kpc=-1"),
        ({"xc_vsys": {"fit": "perhaps"}}, "tw.xc_vsys.fit=perhaps"),
        ({"slits": "outer"}, "tw.slits=outer"),
    ],
)
def test_measure_messages_are_the_cli_messages(twmock_bin, tmp_path, galaxy, kwargs, override):
    expected = cli_set_error(twmock_bin, tmp_path, override)
    maps = twmock.observe(galaxy, incl=45)
    with pytest.raises(ValueError) as e:
        twmock.measure(maps, **kwargs)
    assert str(e.value) == expected


def test_model_messages_are_the_cli_messages(twmock_bin, tmp_path):
    expected = cli_set_error(twmock_bin, tmp_path, "model.n_particles=0")
    with pytest.raises(ValueError) as e:
        twmock.make_galaxy(n_particles=0)
    assert str(e.value) == expected


def test_unknown_keyword_names_the_sections(galaxy):
    with pytest.raises(ValueError, match=r"unknown keyword 'inclination'.*did you mean 'incl'"):
        twmock.observe(galaxy, inclination=45)
    with pytest.raises(ValueError, match=r"view.phi_bar is a sweep of 3 values: twmock.observe takes one value"):
        twmock.observe(galaxy, phi_bar=[10, 20, 30])


def test_missing_snapshot_is_the_cli_oserror(twmock_bin, tmp_path):
    missing = str(tmp_path / "nothing.hdf5")
    expected = cli_error(twmock_bin, "info", missing)
    with pytest.raises(OSError) as e:
        twmock.read_snapshot(missing)
    assert str(e.value) == expected


def test_damaged_maps_file_is_the_cli_oserror(twmock_bin, tmp_path):
    bad = tmp_path / "maps.fits"
    bad.write_bytes(b"SIMPLE  =                    T" + b" " * 50 + b"\n" * 10)
    expected = cli_error(twmock_bin, "measure", str(bad), "--incl", "45", "--out", str(tmp_path / "m"))
    with pytest.raises(OSError) as e:
        twmock.read_maps(bad)
    assert str(e.value) == expected


def test_bad_threads(galaxy):
    with pytest.raises(ValueError, match=r"threads = -1: must be >= 0"):
        twmock.observe(galaxy, threads=-1)
