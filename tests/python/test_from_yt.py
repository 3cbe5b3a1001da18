"""twmock.from_yt against twmock's own readers, for layouts yt reads:
Gadget-style HDF5 (the file twmock make-galaxy writes) and tipsy (written
by tests/mock/snapshot_py/format_writers.py from tipsy's documentation).
The same particles must give the same count, mass and Omega_p (1e-5
relative, the issue's bound; both read the same float32 values), up to
the unit constants yt uses (test_tipsy). RAMSES is not compared: yt's
RAMSES frontend needs the AMR files, which the test writer does not
write. Skipped without yt (Debian python3-yt)."""

import os
import sys

import numpy as np
import pytest

import twmock

yt = pytest.importorskip("yt")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "mock", "snapshot_py"))
fw = pytest.importorskip("format_writers")

VIEW = dict(phi_bar=30, incl=50, psf={"fwhm_arcsec": 1.5}, noise={"enabled": False})
METHODS = ["tw_average", "tw_fit"]
OMEGA_TOL = 1e-5


def omegas(snap):
    m = twmock.measure(twmock.observe(snap, **VIEW), methods=METHODS)
    return np.array([m[k]["omega_p"] for k in METHODS])


def same(native, from_yt):
    from_yt.to_disk_frame()  # read_snapshot's frame
    assert len(from_yt) == len(native)
    np.testing.assert_allclose(from_yt.mass.astype(np.float64).sum(), native.mass.astype(np.float64).sum(),
                               rtol=1e-6)
    np.testing.assert_allclose(omegas(from_yt), omegas(native), rtol=OMEGA_TOL)


def test_gadget_hdf5(tmp_path, galaxy):
    path = str(tmp_path / "galaxy.hdf5")
    galaxy.write_hdf5(path)
    native = twmock.read_snapshot(path)
    # twmock's file stores kpc, km/s and Msun (its to_cgs attributes, which
    # yt does not read): yt is told the units.
    ds = yt.load(path, unit_base={"UnitLength_in_cm": fw.KPC_CM, "UnitMass_in_g": fw.MSUN_G,
                                  "UnitVelocity_in_cm_per_s": 1e5})
    assert set(native.type.tolist()) == {2}  # the built-in galaxy: one type
    same(native, twmock.from_yt(ds, ptype="PartType2"))


def test_tipsy(tmp_path, galaxy):
    # yt's tipsy frontend builds the code units from dKpcUnit and dMsolUnit
    # with its own G and Msun (velocity unit sqrt(G M / L), G = 6.67384e-8
    # in yt 4.1), ChaNGa and twmock with ChaNGa's (units.h: 6.67e-8,
    # 1.99e33; twmock's Msun the IAU one): the velocity unit differs by
    # ~1.1e-4 and the mass unit by ~3e-6. Those are the mechanisms pinned:
    # the mass and Omega_p (linear in the velocities at fixed positions)
    # differ from the native read by exactly yt's unit ratios, to 1e-5.
    gal = {"pos": np.column_stack([galaxy.x, galaxy.y, galaxy.z]).astype(np.float64),
           "vel": np.column_stack([galaxy.vx, galaxy.vy, galaxy.vz]).astype(np.float64),
           "mass": galaxy.mass.astype(np.float64)}
    path = str(tmp_path / "galaxy.00100")
    fw.write_tipsy(path, gal, kpc_unit=1.0, msol_unit=2.325e5, big_endian=True)
    param = str(tmp_path / "galaxy.param")
    fw.write_changa_param(param, 1.0, 2.325e5)
    native = twmock.read_snapshot(path)
    ds = yt.load(path, parameter_file=param)
    f_v = float((ds.length_unit / ds.time_unit).to("cm/s")) / (fw.changa_velocity_unit_kms(1.0, 2.325e5) * 1e5)
    f_m = float(ds.mass_unit.to("g")) / (2.325e5 * fw.MSUN_G)
    assert abs(f_v - 1.0) > 10 * OMEGA_TOL  # the difference is real, and larger than the bound
    s = twmock.from_yt(ds, ptype="Stars")
    s.to_disk_frame()
    assert len(s) == len(native)
    np.testing.assert_allclose(s.mass.astype(np.float64).sum() / native.mass.astype(np.float64).sum(), f_m,
                               rtol=1e-6)
    np.testing.assert_allclose(omegas(s) / omegas(native), f_v, rtol=OMEGA_TOL)


def test_arguments(tmp_path, galaxy):
    path = str(tmp_path / "g.hdf5")
    galaxy.write_hdf5(path)
    ds = yt.load(path, unit_base={"UnitLength_in_cm": fw.KPC_CM, "UnitMass_in_g": fw.MSUN_G,
                                  "UnitVelocity_in_cm_per_s": 1e5})
    with pytest.raises(ValueError, match="both centre and radius"):
        twmock.from_yt(ds, ptype="PartType2", centre=[0, 0, 0])
    with pytest.raises(ValueError, match="particle type 'Stars'"):
        twmock.from_yt(ds, ptype="Stars")
    inner = twmock.from_yt(ds, ptype="PartType2", centre=ds.arr(np.zeros(3), "kpc"), radius=(2.0, "kpc"))
    r = np.sqrt(np.asarray(inner.x, dtype=np.float64) ** 2 + np.asarray(inner.y, dtype=np.float64) ** 2 +
                np.asarray(inner.z, dtype=np.float64) ** 2)
    assert 0 < len(inner) < len(galaxy) and r.max() <= 2.0 + 1e-5
