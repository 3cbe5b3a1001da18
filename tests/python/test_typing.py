"""The stubs (python/twmock/__init__.pyi, py.typed) type-check the
examples with mypy (Debian: python3-mypy), and mypy does read them: a
call the stubs forbid is reported."""

import os
import subprocess
import sys

import pytest

import twmock

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGE_DIR = os.path.dirname(os.path.dirname(twmock.__file__))  # build/python, with the .pyi beside the .py


def mypy(*paths, tmp_path):
    pytest.importorskip("mypy")
    env = dict(os.environ, MYPYPATH=PACKAGE_DIR)
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--no-error-summary", "--cache-dir", str(tmp_path / "mypy"), *paths],
        capture_output=True, text=True, env=env, cwd=tmp_path,
    )


def test_stubs_are_installed_beside_the_package():
    pkg = os.path.dirname(twmock.__file__)
    assert os.path.exists(os.path.join(pkg, "py.typed")) and os.path.exists(os.path.join(pkg, "__init__.pyi"))


def test_examples_type_check(tmp_path):
    examples = [os.path.join(ROOT, "examples", f) for f in sorted(os.listdir(os.path.join(ROOT, "examples"))) if f.endswith(".py")]
    r = mypy(*examples, tmp_path=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr


def test_mypy_reads_the_stubs(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import twmock\nm = twmock.measure('not maps')\nx: str = twmock.make_galaxy().omega_true\n")
    r = mypy(str(bad), tmp_path=tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr
    assert 'Argument 1 to "measure" has incompatible type "str"; expected "Maps"' in r.stdout, r.stdout
    assert 'Incompatible types in assignment (expression has type "Optional[float]"' in r.stdout, r.stdout


def test_public_functions_have_numpydoc_sections():
    funcs = [getattr(twmock, n) for n in twmock.__all__ if callable(getattr(twmock, n)) and not isinstance(getattr(twmock, n), type)]
    funcs += [twmock.Snapshot.from_arrays, twmock.Maps.from_arrays, twmock.Maps.plot, twmock.Measurement.to_table]
    for f in funcs:
        doc = f.__doc__ or ""
        assert "Returns\n    -------" in doc or "Returns\n        -------" in doc, f.__name__
