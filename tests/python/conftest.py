"""Shared fixtures of the Python package's tests: the twmock executable they
compare with, and one small built-in galaxy (1e5 particles: a view in
~0.2 s; the numbers compared are exact, so no statistics need more)."""

import os
import subprocess

import pytest

import twmock

N_PARTICLES = 100_000


@pytest.fixture(scope="session")
def twmock_bin():
    path = os.environ.get("TWMOCK_BIN")
    if not path or not os.path.exists(path):
        pytest.fail("TWMOCK_BIN must name the twmock executable (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def galaxy():
    return twmock.make_galaxy(n_particles=N_PARTICLES)


def cli(twmock_bin, *args, check=True):
    """Runs `twmock ARGS`; returns the CompletedProcess."""
    r = subprocess.run([twmock_bin, *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"twmock {' '.join(args)} failed: {r.stderr}")
    return r


def cli_error(twmock_bin, *args):
    """The one-line message of a failing `twmock ARGS`, without 'twmock: error: '."""
    r = cli(twmock_bin, *args, check=False)
    assert r.returncode == 1, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    prefix = "twmock: error: "
    assert lines[0].startswith(prefix), lines[0]
    return lines[0][len(prefix):]
