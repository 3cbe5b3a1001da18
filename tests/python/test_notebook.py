"""examples/tutorial.ipynb runs top to bottom (nbclient and ipykernel,
Debian: python3-nbclient, python3-ipykernel) in under two minutes, draws
its figure, and its measurement recovers the model's pattern speed."""

import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_tutorial_runs(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("ipykernel")
    nb = nbformat.read(os.path.join(ROOT, "examples", "tutorial.ipynb"), as_version=4)
    # timeout: per cell; the whole notebook takes ~30 s on 2 shared cores.
    nbclient.NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs), "no figure"
    html = [o["data"]["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    assert any(h.startswith("<b>twmock.Measurement</b>") for h in html)
    # The campaign's printout: every row of the three inclinations has a number.
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    rows = re.findall(r"^incl\s+(\d+)\s+(tw_average|tw_fit)\s+([0-9.]+) \+- ([0-9.]+)", text, re.M)
    assert len(rows) == 6, text
    for _, _, omega, err in rows:
        # The model's 36.3 km/s/kpc: 1e5 particles give omega_err ~ 0.5 (1.4%);
        # 5% is over 3 sigma, and a unit or sign slip misses by far more.
        assert abs(float(omega) - 36.3) < 0.05 * 36.3, rows
