"""ctest test_pip_install: what a user of pip does, from a fresh clone of
this repository (its last commit: uncommitted edits are not in a clone).

    git clone SOURCE W/<name>
    python3 -m venv --system-site-packages W/V
    W/V/bin/pip install --no-build-isolation --no-index W/<name>
    cd W/elsewhere && W/V/bin/python -c "import twmock; ..."   # observe + measure
    W/V/bin/pip uninstall -y twmock

The installed module's numbers must equal a one-task `twmock run` of the
same view bit for bit, and the uninstall must remove every file pip
installed. No network: --no-index, and the venv sees Debian's setuptools.
The clone's CMake build directory sits where this build's sits relative to
its sources, so a compiler launcher (ccache, base_dir) finds this build's
objects (docs/PYTHON.md, "Installing with pip").

usage: pip_install_check.py SOURCE_DIR BINARY_DIR TWMOCK_BIN WORK_DIR [LAUNCHER]"""

import csv
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

SETS = {
    "model.n_particles": 100000,
    "view.phi_bar": 30,
    "view.incl": 50,
    "observation.psf.fwhm_arcsec": 1.5,
    "tw.methods": "[tw_average, tw_fit]",
}
COLUMNS = ["method", "n_slits", "omega_p", "omega_err", "xc", "vsys", "status", "reason"]

# Run by the venv's interpreter from another directory: the installed
# package, with the results as twmock's CSV writes its cells.
USER_SCRIPT = """
import json, sys, twmock
gal = twmock.make_galaxy(n_particles=100000)
maps = twmock.observe(gal, phi_bar=30, incl=50, psf={"fwhm_arcsec": 1.5})
m = twmock.measure(maps, methods=["tw_average", "tw_fit"])
cols = json.loads(sys.argv[1])
def cell(v):
    if isinstance(v, str):
        return v
    if isinstance(v, int):
        return str(v)
    return "" if v != v else repr(float(v))
print(json.dumps({"file": twmock.__file__, "rows": [[cell(m[k][c]) for c in cols] for k in m.methods]}))
"""


def run(cmd, **kw):
    t0 = time.monotonic()
    r = subprocess.run([str(c) for c in cmd], text=True, capture_output=True, **kw)
    print(f"+ {' '.join(str(c) for c in cmd)}  [{time.monotonic() - t0:.1f} s]", flush=True)
    if r.returncode != 0:
        sys.exit(f"FAILED ({r.returncode}): {' '.join(str(c) for c in cmd)}\n{r.stdout}\n{r.stderr}")
    return r.stdout


def main():
    source, binary, twmock_bin, work = (Path(a).resolve() for a in sys.argv[1:5])
    launcher = sys.argv[5] if len(sys.argv) > 5 else ""
    if not (source / ".git").exists():
        print(f"skipped: {source} is not a git checkout (nothing to clone)")
        sys.exit(77)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # not the build tree's package
    env.update(PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_CACHE_DIR="1")

    clone = work / source.name
    run(["git", "clone", "--quiet", source, clone])
    env["TWMOCK_CMAKE_BUILD_DIR"] = str((clone / os.path.relpath(binary, source)).resolve())
    if launcher:
        env["TWMOCK_CMAKE_ARGS"] = f"-DCMAKE_CXX_COMPILER_LAUNCHER={launcher}"
    venv = work / "V"
    run([sys.executable, "-m", "venv", "--system-site-packages", venv])
    pip, python = venv / "bin" / "pip", venv / "bin" / "python"
    run([pip, "install", "--no-build-isolation", "--no-index", clone], env=env)

    elsewhere = work / "elsewhere"
    elsewhere.mkdir()
    got = json.loads(run([python, "-c", USER_SCRIPT, json.dumps(COLUMNS)], cwd=elsewhere, env=env))
    site = Path(run([python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))"], env=env).strip())
    assert Path(got["file"]).resolve().is_relative_to(site.resolve()), (got["file"], site)

    # The same view by the command line: a one-task run (its seeds are a single call's).
    (work / "empty.yaml").write_text("{}\n")
    args = [twmock_bin, "run", work / "empty.yaml", "--out", work / "cli", "--quiet"]
    for k, v in SETS.items():
        args += ["--set", f"{k}={v}"]
    run(args)
    with open(work / "cli" / "results.csv", encoding="utf-8") as f:
        want = [[r[c] for c in COLUMNS] for r in csv.DictReader(f)]
    # measure() adds tw_fit_odr beside tw_fit, which a campaign's results.csv leaves out
    mine = [r for r in got["rows"] if r[0] in {w[0] for w in want}]
    assert mine == want, f"pip-installed twmock {mine} != twmock run {want}"
    assert len(want) >= 2 and all(r[2] != "" for r in want), want  # numbers were compared, not blanks

    files = [line.strip() for line in run([pip, "show", "-f", "twmock"], env=env).splitlines()]
    installed = [site / f for f in files[files.index("Files:") + 1:] if f]
    assert any(p.name.startswith("_twmock") for p in installed), installed
    run([pip, "uninstall", "-y", "twmock"], env=env)
    left = [str(p) for p in installed if p.exists()]
    assert not left, f"pip uninstall left {left}"
    r = subprocess.run([str(python), "-c", "import twmock"], cwd=elsewhere, env=env, capture_output=True, text=True)
    assert r.returncode != 0 and "No module named 'twmock'" in r.stderr, r.stderr
    print(f"ok: {len(want)} methods equal the CLI's; {len(installed)} files installed and removed")


if __name__ == "__main__":
    main()
