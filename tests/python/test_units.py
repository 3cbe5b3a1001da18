"""Units at the edge (python/twmock/_units.py): astropy Quantities, unyt
arrays and pynbody SimArrays are converted to each argument's unit, plain
numbers keep theirs, incompatible units are refused naming the argument;
and the old keyword spellings still work, with a DeprecationWarning."""

import warnings

import numpy as np
import pytest

import twmock

u = pytest.importorskip("astropy.units")

VIEW = dict(phi_bar=30, incl=50, psf={"fwhm_arcsec": 1.5}, noise={"enabled": False})
METHODS = ["tw_average", "tw_fit"]


def columns(snap):
    pos = np.column_stack([snap.x, snap.y, snap.z]).astype(np.float64)
    vel = np.column_stack([snap.vx, snap.vy, snap.vz]).astype(np.float64)
    return pos, vel, snap.mass.astype(np.float64)


def omegas(snap, **view):
    m = twmock.measure(twmock.observe(snap, **(view or VIEW)), methods=METHODS)
    return [m[k]["omega_p"] for k in METHODS], [m[k]["omega_err"] for k in METHODS]


@pytest.fixture(scope="module")
def plain(galaxy):
    """The galaxy's particles as floats in kpc, km/s, Msun, and its Omega_p."""
    pos, vel, mass = columns(galaxy)
    snap = twmock.Snapshot.from_arrays(pos, vel, mass)
    return pos, vel, mass, snap, omegas(snap)


def assert_same_particles(a, b):
    for c in ("x", "y", "z", "vx", "vy", "vz", "mass"):
        assert np.array_equal(getattr(a, c), getattr(b, c)), c


def test_astropy_pc_m_s_kg_equal_kpc_km_s_msun(plain):
    pos, vel, mass, snap, want = plain
    q = twmock.Snapshot.from_arrays(pos * 1000 * u.pc, vel * 1000 * u.m / u.s, (mass * u.Msun).to(u.kg))
    # The stored columns are float32: a value that was float32 in kpc comes
    # back to the same float after kpc -> pc -> kpc in double (the round
    # trip errs by about 1e-16, far inside half a float32 step), so the
    # particles, and every number measured on them, are identical.
    assert_same_particles(snap, q)
    assert omegas(q) == want
    assert all(np.isfinite(w) for w in want[0])


def test_quantity_keywords_equal_plain_numbers(plain):
    pos, vel, mass, snap, want = plain
    got = omegas(
        snap,
        phi_bar=30 * u.deg,
        incl=50 * u.deg,
        psf={"fwhm_arcsec": 1.5 * u.arcsec},
        noise={"enabled": False},
        distance_mpc=100 * u.Mpc,
    )
    assert got == want
    # A conversion, not a relabelling: 1.5 arcsec given in degrees (a
    # different double) moves the numbers only by float rounding.
    got = omegas(snap, phi_bar=30, incl=50, psf={"fwhm_arcsec": (1.5 * u.arcsec).to(u.deg)}, noise={"enabled": False})
    np.testing.assert_allclose(got[0], want[0], rtol=1e-6)


def test_seconds_for_a_length_refused_naming_the_argument(plain, galaxy):
    pos, vel, mass, _, _ = plain
    with pytest.raises(ValueError, match=r"^Snapshot.from_arrays: pos: a quantity in 's' is not convertible to kpc$"):
        twmock.Snapshot.from_arrays(pos * u.s, vel, mass)
    with pytest.raises(ValueError, match=r"^Snapshot.from_arrays: vel: a quantity in 'kpc' is not convertible to km/s$"):
        twmock.Snapshot.from_arrays(pos, vel * u.kpc, mass)
    with pytest.raises(ValueError, match=r"^observation.fov_kpc: a quantity in 's' is not convertible to kpc$"):
        twmock.observe(galaxy, fov_kpc=3 * u.s)
    with pytest.raises(ValueError, match=r"^view.incl: a quantity in 'kpc' is not convertible to deg$"):
        twmock.run({"view": {"incl": [30 * u.deg, 2 * u.kpc]}})
    with pytest.raises(ValueError, match=r"^observation.binning.target_sn: takes a plain number \(dimensionless\)"):
        twmock.observe(galaxy, binning={"target_sn": 3 * u.kpc})
    flux = np.ones((8, 8))
    with pytest.raises(ValueError, match=r"^Maps.from_arrays: distance_mpc: a quantity in 's' is not convertible to Mpc$"):
        twmock.Maps.from_arrays(flux, flux, spaxel_arcsec=1, distance_mpc=3 * u.s)
    with pytest.raises(ValueError, match=r"^Maps.from_arrays: flux in 'Jy' and flux_err in 'mJy': give them in one unit$"):
        twmock.Maps.from_arrays(flux * u.Jy, flux, spaxel_arcsec=1, distance_mpc=10, flux_err=flux * u.mJy)


def test_maps_from_quantities(plain):
    maps = twmock.observe(plain[3], **VIEW)
    ok = maps.valid
    flux = np.where(ok, maps.flux, np.nan)
    vel = np.where(ok, maps.vel, np.nan)
    kw = dict(spaxel_arcsec=maps.spaxel_arcsec, distance_mpc=maps.distance_mpc, incl=50)
    a = twmock.measure(twmock.Maps.from_arrays(flux, vel, **kw), methods=METHODS)
    b = twmock.measure(
        twmock.Maps.from_arrays(
            flux * u.erg / u.s,
            vel * 1000 * u.m / u.s,
            spaxel_arcsec=maps.spaxel_arcsec * u.arcsec,
            distance_mpc=maps.distance_mpc * 1000 * u.kpc,
            incl=50 * u.deg,
        ),
        methods=METHODS,
    )
    for k in METHODS:
        np.testing.assert_allclose(b[k]["omega_p"], a[k]["omega_p"], rtol=1e-12)  # double rounding of m/s -> km/s
        assert np.isfinite(a[k]["omega_p"])
    m = twmock.Maps.from_arrays(flux, vel, **kw)
    m.incl = 0.5 * u.rad
    assert m.incl == pytest.approx(28.64788975654116, rel=1e-15)
    with pytest.raises(ValueError, match=r"^Maps.incl: a quantity in 'kpc' is not convertible to deg$"):
        m.incl = 1 * u.kpc


def test_unyt_arrays(plain):
    unyt = pytest.importorskip("unyt")  # Debian: python3-unyt
    pos, vel, mass, snap, want = plain
    q = twmock.Snapshot.from_arrays(
        unyt.unyt_array(pos * 1000, "pc"), unyt.unyt_array(vel * 1000, "m/s"), unyt.unyt_array(mass, "Msun").to("kg")
    )
    assert_same_particles(snap, q)
    assert omegas(q) == want
    with pytest.raises(ValueError, match=r"^Snapshot.from_arrays: pos: a quantity in 's' is not convertible to kpc$"):
        twmock.Snapshot.from_arrays(unyt.unyt_array(pos, "s"), vel, mass)
    with pytest.raises(ValueError, match=r"^view.phi_bar: a quantity in 'kpc' is not convertible to deg$"):
        twmock.observe(snap, phi_bar=unyt.unyt_quantity(3, "kpc"))


# pynbody is not in Debian: a stand-in with the documented API of
# pynbody.array.SimArray (pynbody/array.py, "Getting the array in specified
# units"): an ndarray with `.units` (pynbody.units.no_unit, which has the
# attribute `_no_unit`, when it has none) and `.in_units(unit)`, a converted
# copy, raising pynbody.units.UnitsException (not a ValueError) between
# dimensions. Units spelled as pynbody spells them ("km s**-1", "Msol").
class FakeUnitsException(Exception):
    pass


class FakeUnit:
    # name -> (dimension, value in SI)
    TABLE = {
        "pc": ("L", 3.0856775814913673e16),
        "kpc": ("L", 3.0856775814913673e19),
        "m s**-1": ("V", 1.0),
        "km s**-1": ("V", 1e3),
        "kg": ("M", 1.0),
        "Msol": ("M", 1.988409870698051e30),
        "s": ("T", 1.0),
    }

    def __init__(self, name):
        self.name = name

    def __str__(self):
        return self.name


class FakeNoUnit:
    _no_unit = True

    def __str__(self):
        return "NoUnit()"


class FakeSimArray(np.ndarray):
    def __new__(cls, data, units=None):
        a = np.asarray(data, dtype=np.float64).view(cls)
        a.units = FakeUnit(units) if units else FakeNoUnit()
        return a

    def __array_finalize__(self, obj):
        self.units = getattr(obj, "units", FakeNoUnit())

    def in_units(self, unit):
        (d0, s0), (d1, s1) = FakeUnit.TABLE[str(self.units)], FakeUnit.TABLE[unit]
        if d0 != d1:
            raise FakeUnitsException(f"Not convertible: {self.units} -> {unit}")
        return FakeSimArray(np.asarray(self) * (s0 / s1), unit)


def test_pynbody_simarrays(plain):
    pos, vel, mass, snap, want = plain
    q = twmock.Snapshot.from_arrays(
        FakeSimArray(pos * 1000, "pc"), FakeSimArray(vel * 1000, "m s**-1"), FakeSimArray(mass, "Msol")
    )
    assert_same_particles(snap, q)
    assert omegas(q) == want
    with pytest.raises(ValueError, match=r"^Snapshot.from_arrays: pos: a quantity in 's' is not convertible to kpc$"):
        twmock.Snapshot.from_arrays(FakeSimArray(pos, "s"), vel, mass)
    with pytest.raises(ValueError, match=r"^Snapshot.from_arrays: mass: a pynbody array without units"):
        twmock.Snapshot.from_arrays(pos, vel, FakeSimArray(mass))
    with pytest.raises(ValueError, match=r"^view.incl: pynbody has no unit deg"):
        twmock.observe(snap, incl=FakeSimArray(3.0, "kpc"))


def test_old_spellings_warn_and_work(galaxy):
    flux = np.ones((9, 9))
    vel = np.zeros((9, 9))
    with pytest.warns(DeprecationWarning, match=r"Maps.from_arrays: incl_deg is now incl"):
        m = twmock.Maps.from_arrays(flux, vel, spaxel_arcsec=1, distance_mpc=10, incl_deg=40, pa_disk_deg=80)
    assert (m.incl, m.pa_disk) == (40, 80)
    with pytest.warns(DeprecationWarning, match=r"Maps.incl_deg is now Maps.incl"):
        assert m.incl_deg == 40
    with pytest.warns(DeprecationWarning, match=r"Maps.pa_disk_deg is now Maps.pa_disk"):
        m.pa_disk_deg = 70
    assert m.pa_disk == 70
    with pytest.raises(ValueError, match=r"both incl and its old spelling incl_deg"):
        twmock.Maps.from_arrays(flux, vel, spaxel_arcsec=1, distance_mpc=10, incl=40, incl_deg=40)
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'inclination'"):
        twmock.Maps.from_arrays(flux, vel, spaxel_arcsec=1, distance_mpc=10, inclination=40)
    res = twmock.measure(twmock.observe(galaxy, **VIEW), methods=METHODS)
    assert res.incl == 50
    with pytest.warns(DeprecationWarning, match=r"Measurement.phi_bar_deg is now Measurement.phi_bar"):
        assert res.phi_bar_deg == res.phi_bar
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the new names warn of nothing
        twmock.Maps.from_arrays(flux, vel, spaxel_arcsec=1, distance_mpc=10, incl=40, pa_disk=80)


def test_read_maps_old_spellings(tmp_path, galaxy):
    path = tmp_path / "v.fits"
    twmock.observe(galaxy, **VIEW).to_fits(path)
    with pytest.warns(DeprecationWarning, match=r"twmock.read_maps: incl_deg is now incl"):
        old = twmock.read_maps(path, incl_deg=45)
    new = twmock.read_maps(path, incl=45 * u.deg, distance_mpc=100 * u.Mpc)
    assert old.incl == new.incl == 45
    with pytest.raises(ValueError, match=r"^twmock.read_maps: sky_pa: a quantity in 's' is not convertible to deg$"):
        twmock.read_maps(path, sky_pa=3 * u.s)
