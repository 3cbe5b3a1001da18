"""The stubs (python/twmock/__init__.pyi, py.typed) type-check the
examples and the tutorial's code with mypy (Debian: python3-mypy), and
mypy does read them: a call the stubs forbid is reported. Public
functions have numpydoc docstrings."""

import os
import subprocess
import sys

import pytest

import twmock

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGE_DIR = os.path.dirname(os.path.dirname(twmock.__file__))  # build/python, with the .pyi beside the .py


@pytest.fixture(scope="module")
def mypy(tmp_path_factory):
    pytest.importorskip("mypy")
    cache = tmp_path_factory.mktemp("mypy_cache")  # one cache: the second run reuses numpy's analysis

    def run(*paths):
        env = dict(os.environ, MYPYPATH=PACKAGE_DIR)
        cmd = [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--no-error-summary", "--cache-dir", str(cache)]
        return subprocess.run([*cmd, *paths], capture_output=True, text=True, env=env, cwd=cache)

    return run


def test_stubs_are_installed_beside_the_package():
    pkg = os.path.dirname(twmock.__file__)
    assert os.path.exists(os.path.join(pkg, "py.typed")) and os.path.exists(os.path.join(pkg, "__init__.pyi"))


def test_examples_and_tutorial_type_check(mypy, tmp_path):
    nbformat = pytest.importorskip("nbformat")
    examples = [os.path.join(ROOT, "examples", f) for f in sorted(os.listdir(os.path.join(ROOT, "examples"))) if f.endswith(".py")]
    nb = nbformat.read(os.path.join(ROOT, "examples", "tutorial.ipynb"), as_version=4)
    code = "\n".join(
        line for c in nb.cells if c.cell_type == "code" for line in c.source.splitlines() + [""] if not line.startswith("%")
    )
    (tmp_path / "tutorial.py").write_text(code)
    r = mypy(*examples, str(tmp_path / "tutorial.py"))
    assert r.returncode == 0, r.stdout + r.stderr


def test_mypy_reads_the_stubs(mypy, tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import twmock\nm = twmock.measure('not maps')\nx: str = twmock.make_galaxy().omega_true\n")
    r = mypy(str(bad))
    assert r.returncode == 1, r.stdout + r.stderr
    assert 'Argument 1 to "measure" has incompatible type "str"; expected "Maps"' in r.stdout, r.stdout
    assert 'Incompatible types in assignment (expression has type "Optional[float]"' in r.stdout, r.stdout


def test_public_functions_have_numpydoc_sections():
    funcs = [getattr(twmock, n) for n in twmock.__all__ if callable(getattr(twmock, n)) and not isinstance(getattr(twmock, n), type)]
    funcs += [twmock.Snapshot.from_arrays, twmock.Maps.from_arrays, twmock.Maps.plot, twmock.Measurement.to_table]
    for f in funcs:
        doc = f.__doc__ or ""
        assert "Returns\n    -------" in doc or "Returns\n        -------" in doc, f.__name__
