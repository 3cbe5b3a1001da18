"""The compiled half of `pip install .`: CMake builds the target _twmock
for the interpreter running pip (-DPython_EXECUTABLE=sys.executable), and
setuptools puts the module beside python/twmock/ in the wheel
(pyproject.toml; docs/PYTHON.md, "Installing with pip").

Environment: TWMOCK_CMAKE_ARGS, extra configure arguments (shell words,
e.g. "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"); TWMOCK_CMAKE_BUILD_DIR, the
CMake build directory (default: under setuptools' build_temp);
CMAKE_BUILD_PARALLEL_LEVEL, CMake's own, the build's jobs (default 2)."""

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def version():
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"project\(twmock VERSION ([0-9.]+)", text)
    if not m:
        sys.exit("setup.py: CMakeLists.txt: no 'project(twmock VERSION x.y.z)' line")
    return m.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        target = Path(self.get_ext_fullpath(ext.name)).resolve()
        build_dir = Path(os.environ.get("TWMOCK_CMAKE_BUILD_DIR") or Path(self.build_temp) / "cmake").resolve()
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir),
            "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython_EXECUTABLE={sys.executable}",
            "-DTWMOCK_WITH_PYTHON=ON", "-DTWMOCK_BUILD_TESTS=OFF", "-DTWMOCK_BUILD_BENCH=OFF",
        ] + shlex.split(os.environ.get("TWMOCK_CMAKE_ARGS", ""))
        env = dict(os.environ)
        env.setdefault("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(configure, check=True, env=env)
        built = build_dir / "python" / "twmock" / target.name
        if subprocess.run(["cmake", "--build", str(build_dir), "--target", "_twmock"], env=env).returncode != 0:
            sys.exit(
                "setup.py: cmake --build --target _twmock failed (see above; if the target is unknown, "
                "CMake found no pybind11 or no Python development files for " + sys.executable + ")"
            )
        if not built.exists():
            sys.exit(f"setup.py: the build made no {built} (a module for another interpreter?)")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(
    version=version(),
    ext_modules=[Extension("twmock._twmock", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
)
