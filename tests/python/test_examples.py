"""The examples run, and the numpy-maps example recovers its analytic
pattern speed: a disk rotating rigidly at Omega_p makes every slit's TW
ratio Omega_p exactly (Tremaine & Weinberg 1984), so only float32 storage
of the maps (relative 6e-8) separates the result from the truth."""

import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run_example(name, *args):
    r = subprocess.run(
        [sys.executable, os.path.join(ROOT, "examples", name), *args], capture_output=True, text=True, timeout=600
    )
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_measure_numpy_maps_recovers_the_analytic_pattern_speed():
    out = run_example("measure_numpy_maps.py")
    found = dict(re.findall(r"^(tw_average|tw_fit)\s+Omega_p = ([0-9.]+) \(true 40.0\)\s+(?:ok|flagged)", out, re.M))
    assert set(found) == {"tw_average", "tw_fit"}, out
    for v in found.values():
        # Printed to 4 decimals (rounding <= 5e-5); float32 maps add ~1e-7
        # relative (4e-6 here): 1e-4 holds both, far below any real TW error.
        assert abs(float(v) - 40.0) < 1e-4, out
    assert re.search(r"^\d+ spaxels masked \(NaN\)", out, re.M)


def test_observe_three_views_draws_its_figure(tmp_path):
    png = tmp_path / "three.png"
    run_example("observe_three_views.py", str(png))
    assert png.stat().st_size > 50_000  # three rows of maps, not an empty canvas
