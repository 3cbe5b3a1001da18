"""Snapshot.ages and Snapshot.metallicities: the optional columns a reader
found (docs/SNAPSHOTS.md, "Ages and metallicities"), None when absent.
The file is a tipsy snapshot written from tipsy's documented layout by
tests/mock/snapshot_py/format_writers.py, independent of twmock."""

import os
import sys

import numpy as np
import pytest

import twmock

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "mock", "snapshot_py"))
fw = pytest.importorskip("format_writers")  # needs h5py too

KPC_PER_KMS_GYR = 1.0 / 1.0227121650537077


def test_columns_absent_are_none(galaxy):
    assert galaxy.ages is None
    assert galaxy.metallicities is None


def test_tipsy_ages_and_metallicities(tmp_path):
    rng = np.random.default_rng(11)
    n = 20000
    # Masses 0.5 Msun apart (float32 rounds them by < 2e-3): each particle is known by its mass.
    gal = {"pos": rng.normal(0.0, 3.0, (n, 3)), "vel": rng.normal(0.0, 100.0, (n, 3)),
           "mass": 1e4 + 0.5 * rng.permutation(n)}
    path = tmp_path / "small.00010"
    cols = fw.write_tipsy(str(path), gal, kpc_unit=1.0, msol_unit=2.325e5, n_dark=100, n_gas=50)
    fw.write_changa_param(str(tmp_path / "small.param"), 1.0, 2.325e5)
    s = twmock.read_snapshot(path)
    ages = (cols["time"] - cols["tform"]) * cols["time_unit_kpc_per_kms"] * KPC_PER_KMS_GYR
    assert s.ages is not None and s.ages.dtype == np.float32 and len(s.ages) == len(s) == n
    # The disk frame reorders the particles (Morton order): each keeps its own
    # age and metallicity, matched here by mass; float32 storage (rounding
    # 6e-8) bounds the tolerance.
    got = np.argsort(s.mass)
    want = np.argsort(gal["mass"])
    np.testing.assert_allclose(s.ages[got], ages[want], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(s.metallicities[got], cols["metallicity"][want], rtol=1e-6)
    np.testing.assert_allclose(s.mass[got], gal["mass"][want], rtol=1e-6)
    assert not s.ages.flags.writeable
