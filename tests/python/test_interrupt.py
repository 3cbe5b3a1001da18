"""twmock.run() and twmock.intrinsic() from Python: a progress callback
(progress=callable or True) and Ctrl-C (issue 31 part 3, issue 29). A real
SIGINT sent to the process during the work raises KeyboardInterrupt within
a group's time, as `twmock run` on SIGINT leaves its directory: no output
written, no temporary left, the journaled groups kept; and the interpreter
goes on: resume=True then ends byte-identical to an uninterrupted run."""

import os
import signal
import sys
import threading
import time

import pytest

import twmock

from conftest import N_PARTICLES

# 33 views, one group each (one projection per view), cheap error bars:
# ~0.1 s a group, so that a signal after the first lands well before the end.
CAMPAIGN = {
    "model": {"n_particles": N_PARTICLES},
    "view": {"incl": list(range(20, 75, 5)), "phi_bar": [20, 50, 80]},
    "tw": {"methods": ["tw_fit"], "uncertainty": {"particle_groups": 0, "thin_disk_check": False}},
}
OUTPUTS = ("results.csv", "slits.csv", "resolved_config.yaml", "manifest.json", ".twmock-complete")
SAME = OUTPUTS[:3]  # manifest.json (and so the marker's sizes) records times and the command


def outputs(out):
    return {name: (out / name).read_bytes() for name in SAME}


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("whole") / "run"
    calls = []
    twmock.run(CAMPAIGN, out=out, threads=2, progress=lambda done, total: calls.append((done, total)))
    return out, calls


def test_progress_callback_sees_every_group(uninterrupted, tmp_path):
    out, calls = uninterrupted
    assert calls[0] == (0, 33) and calls[-1] == (33, 33), calls
    assert all(b[0] >= a[0] for a, b in zip(calls, calls[1:])), calls
    assert all(total == 33 for _, total in calls)
    # The callback changes no number.
    twmock.run(CAMPAIGN, out=tmp_path / "quiet", threads=2)
    assert outputs(tmp_path / "quiet") == outputs(out)


def test_progress_true_draws_a_bar_or_a_line(tmp_path, capfd, monkeypatch):
    small = {**CAMPAIGN, "view": {"incl": [40, 60]}}
    twmock.run(small, out=tmp_path / "bar", progress=True)
    err = capfd.readouterr().err
    try:
        import tqdm  # noqa: F401

        assert "2/2" in err and "tasks" in err and "it/s" not in err, err  # tqdm's bar, in tasks
    except ImportError:
        assert err.endswith("2/2 tasks\n"), err
    monkeypatch.setitem(sys.modules, "tqdm", None)  # import tqdm now raises ImportError: the plain line
    twmock.run(small, out=tmp_path / "line", progress=True)
    assert capfd.readouterr().err.endswith("\r2/2 tasks\n")


def test_progress_must_be_a_callable():
    with pytest.raises(TypeError, match=r"twmock.run: progress = 'yes': expected True, False, None or a callable"):
        twmock.run(CAMPAIGN, progress="yes")


def interrupt_after_first_group(out, **kw):
    """twmock.run with a SIGINT sent by another thread once a group is
    journaled; returns (the KeyboardInterrupt, seconds from the signal to it)."""
    first = threading.Event()
    sent = []

    def progress(done, total):
        if done > 0:
            first.set()

    def killer():
        first.wait(timeout=600)
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=killer)
    t.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            twmock.run(CAMPAIGN, out=out, threads=2, progress=progress, **kw)
        return e.value, time.perf_counter() - sent[0]
    finally:
        t.join()


def test_sigint_stops_run_and_resume_finishes_it(uninterrupted, tmp_path):
    out = tmp_path / "run"
    error, latency = interrupt_after_first_group(out)
    assert "twmock.run: interrupted; " in str(error) and "tasks are journaled in" in str(error), str(error)
    left = {p.name for p in out.iterdir()}
    assert not left & set(OUTPUTS), left  # no output written
    assert not [n for n in left if ".tmp-" in n], left  # no temporary left
    assert ".twmock-journal" in left
    # Stopped at the next safe point: within the groups then running (~1 s each here; 30 s for a loaded machine).
    assert latency < 30, latency
    # The interpreter goes on: the same run resumed ends as the uninterrupted one, byte for byte.
    twmock.run(CAMPAIGN, out=out, threads=2, resume=True)
    assert outputs(out) == outputs(uninterrupted[0])


def test_callback_exception_stops_run(uninterrupted, tmp_path):
    out = tmp_path / "run"

    def progress(done, total):
        if done > 0:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        twmock.run(CAMPAIGN, out=out, threads=2, progress=progress)
    assert not {p.name for p in out.iterdir()} & set(OUTPUTS)
    twmock.run(CAMPAIGN, out=out, threads=2, resume=True)
    assert outputs(out) == outputs(uninterrupted[0])


def test_intrinsic_progress_and_interrupt(galaxy, tmp_path):
    paths = []
    for k in range(3):
        paths.append(tmp_path / f"snap_{k}.hdf5")
        galaxy.write_hdf5(paths[-1])
    calls = []
    whole = twmock.intrinsic(paths, times_gyr=[0.0, 0.01, 0.02], progress=lambda d, t: calls.append((d, t)))
    assert calls == [(0, 3), (1, 3), (2, 3), (3, 3)], calls

    def progress(done, total):
        if done == 1:
            os.kill(os.getpid(), signal.SIGINT)  # delivered while the next snapshot is read

    with pytest.raises(KeyboardInterrupt, match=r"twmock.intrinsic: interrupted"):
        twmock.intrinsic(paths, times_gyr=[0.0, 0.01, 0.02], out=tmp_path / "out", progress=progress)
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").iterdir())
    again = twmock.intrinsic(paths, times_gyr=[0.0, 0.01, 0.02])
    for d in (whole, again):
        d.pop("command", None)
    assert again == whole
