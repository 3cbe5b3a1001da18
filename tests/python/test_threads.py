"""The GIL is released while the libraries work: another Python thread
keeps running during observe() calls (impossible with the GIL held), and two
threads observing at once (sharing the process's PSF convolver) get the
numbers of a serial run. No speed is asserted (the machine is shared): the
two-thread speed-up is measured by tests/python/bench_python.py and
recorded in docs/PERFORMANCE.md."""

import threading
import time

import numpy as np

import twmock

# A 20 pc fine pixel: 4x the pixels of the default, ~0.5 s a call, so that a
# call is long against the ticker's scheduling delays on a loaded machine.
VIEW = dict(phi_bar=30, incl=60, psf={"fwhm_arcsec": 2.0}, noise={"enabled": False}, fine_pixel_pc=20)


def test_other_threads_run_during_observe(galaxy):
    t0 = time.perf_counter()
    twmock.observe(galaxy, threads=1, **VIEW)
    call = time.perf_counter() - t0
    inside = threading.Event()
    done = threading.Event()
    ticks = []

    def worker():
        inside.set()
        for _ in range(3):
            twmock.observe(galaxy, threads=1, **VIEW)
        done.set()

    t = threading.Thread(target=worker)
    t.start()
    inside.wait()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    # With the GIL held through each call this loop would stall for whole
    # calls: the longest gap between two ticks would be at least a call.
    gaps = np.diff(ticks)
    assert len(ticks) > 20
    assert gaps.max() < 0.5 * call, (gaps.max(), call)


def test_two_threads_observing_get_the_serial_numbers(galaxy):
    views = [dict(VIEW, phi_bar=p) for p in (30, 75)]
    serial = [twmock.observe(galaxy, threads=1, **v) for v in views]
    barrier = threading.Barrier(2)
    maps = {}

    def worker(k):
        barrier.wait()
        maps[k] = [twmock.observe(galaxy, threads=1, **views[k]) for _ in range(2)]

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(2):
        for m in maps[k]:
            np.testing.assert_array_equal(m.flux, serial[k].flux)
            np.testing.assert_array_equal(m.vel, serial[k].vel)
