#!/usr/bin/env bash
# The Python bindings (python/src/*.cpp: where Python's arrays are read)
# rebuilt with ASan + UBSan against a Release build's libraries, then the
# generated and hostile inputs run through them with the ASan runtime
# preloaded into Debian's python3 (docs/RELIABILITY.md, "Python under
# ASan"). The libraries below the bindings are not instrumented here (the
# ASan build, build-asan/, builds no Python module: CMakeLists.txt).
#   scripts/asan-python-bindings.sh BUILD [OUT]   # BUILD: a Release build with _twmock built
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "$1" && pwd)
out=${2:-$build/asan-python}
mkdir -p "$out/obj" "$out/python/twmock"
cp "$build"/python/twmock/*.py "$build"/python/twmock/*.pyi "$build"/python/twmock/py.typed "$out/python/twmock/"
flags="-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
# Each source's Release command (compile_commands.json), optimisation and LTO swapped for the sanitizers.
/usr/bin/python3 - "$build" "$out" "$flags" <<'PY'
import json, shlex, subprocess, sys
build, out, flags = sys.argv[1:]
jobs = []
for e in json.load(open(f"{build}/compile_commands.json")):
    if "/python/src/" not in e["file"]:
        continue
    args = [a for a in shlex.split(e["command"]) if a not in ("-O3", "-O2", "-DNDEBUG", "-flto", "-fno-fat-lto-objects")]
    o = args.index("-o")
    args[o + 1] = f"{out}/obj/" + e["file"].rsplit("/", 1)[1] + ".o"
    jobs.append(subprocess.Popen(args[:1] + flags.split() + args[1:], cwd=e["directory"]))
    if len(jobs) >= 2:
        if jobs.pop(0).wait():
            sys.exit("compile failed")
if any(j.wait() for j in jobs):
    sys.exit("compile failed")
# The module's link line, with these objects.
link = shlex.split(open(f"{build}/python/CMakeFiles/_twmock.dir/link.txt").read())
objs = [a for a in link if a.endswith(".cpp.o")]
link = [a for a in link if not a.endswith(".cpp.o") and a not in ("-O3", "-flto")]
at = link.index("-o") + 1
so = link[at].rsplit("/", 1)[1]
link[at] = f"{out}/python/twmock/{so}"
link[at + 1:at + 1] = [f"{out}/obj/" + a.rsplit("/", 1)[1] for a in objs]  # before the libraries
subprocess.run(link[:1] + flags.split() + link[1:], cwd=f"{build}/python", check=True)
PY
# libstdc++ preloaded too: python3 does not link it, and ASan's __cxa_throw
# interceptor must find the real one when it starts (else "CHECK failed:
# real___cxa_throw" at the first C++ exception).
preload="$(c++ -print-file-name=libasan.so) $(c++ -print-file-name=libstdc++.so)"
cd "$root/tests/python"
LD_PRELOAD=$preload ASAN_OPTIONS=detect_leaks=0 PYTHONPATH=$out/python OMP_NUM_THREADS=2 \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider property_arrays.py test_hostile_arrays.py "${@:3}"
