#!/usr/bin/env python3
"""Per-view cost through Python against the same C++ work (docs/PERFORMANCE.md,
"Python"): the least wall time of REPS observe() calls, and of REPS views made
by the module's C++ loop (_bench_observe: the same stages, no Python between
them), on the same particles and options; then two Python threads observing
at once against one.

    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_python.py [N_PARTICLES] [REPS]
"""

import sys
import threading
import time

import twmock
from twmock import _twmock

n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 9
gal = twmock.make_galaxy(n_particles=n)
view = dict(phi_bar=45, incl=45)  # the paper's defaults otherwise: 2" Gaussian PSF, noise on
sets = twmock._overrides(["view", "observation"], view, "bench")
print(f"{n:.0e} particles, {reps} views each, FFTW_ESTIMATE plans, 1 thread per view")


def stats(ts):
    ts = sorted(ts)
    return f"best {1e3 * ts[0]:7.1f} ms, median {1e3 * ts[len(ts) // 2]:7.1f} ms"


# Interleaved, one view each turn, so that the machine's load (shared) falls
# on both alike; the C++ time is the inner view alone (no config resolution).
twmock.observe(gal, threads=1, **view)  # warm-up: plans, kernel transforms, page faults
py, cpp = [], []
for _ in range(reps):
    t0 = time.perf_counter()
    twmock.observe(gal, threads=1, **view)
    py.append(time.perf_counter() - t0)
    cpp.append(_twmock._bench_observe(gal, sets, 1, 1))
print(f"observe() through Python: {stats(py)}")
print(f"the same view in C++:     {stats(cpp)}")
print(f"Python / C++:             best {min(py) / min(cpp):.3f}, median {sorted(py)[reps // 2] / sorted(cpp)[reps // 2]:.3f}")
res = []
for _ in range(reps):
    t0 = time.perf_counter()
    twmock._overrides(["view", "observation"], view, "bench")
    _twmock._resolved(sets, "bench")
    res.append(time.perf_counter() - t0)
print(f"the binding's own work per call (keywords -> checked config): {stats(res)}")


def pair():
    ts = [threading.Thread(target=lambda: twmock.observe(gal, threads=1, **view)) for _ in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()


two = []
for _ in range(max(3, reps // 3)):
    t0 = time.perf_counter()
    pair()
    two.append(time.perf_counter() - t0)
print(f"two threads, one view each: {stats(two)} ({2 * min(py) / min(two):.2f}x one thread's throughput)")
