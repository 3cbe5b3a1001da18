"""The progress callback of run() and intrinsic(): the compiled module calls
it from the calling thread with (done, total) after each step of the work
(a journaled group of tasks, a snapshot) and checks for Ctrl-C between
steps (python/src/interruptible.hpp)."""

from __future__ import annotations

import sys


class _Bar:
    """True: a tqdm bar if tqdm is importable, else one line on stderr
    redrawn in place."""

    def __init__(self, unit):
        self.unit = unit
        self.bar = None
        try:
            import tqdm  # noqa: F401  (Debian's python3-tqdm; optional)

            self.tqdm = tqdm.tqdm
        except ImportError:
            self.tqdm = None
        self.last = None

    def __call__(self, done, total):
        if self.tqdm is not None:
            if self.bar is None:
                self.bar = self.tqdm(total=total, initial=done, unit=self.unit)
            else:
                self.bar.update(done - self.bar.n)
        else:
            line = f"\r{done}/{total} {self.unit}"
            if line != self.last:
                sys.stderr.write(line)
                sys.stderr.flush()
                self.last = line

    def close(self):
        if self.bar is not None:
            self.bar.close()
        elif self.last is not None:
            sys.stderr.write("\n")
            sys.stderr.flush()


class callback:
    """A context: the callable the module calls (None for no progress), the
    bar closed at the end whatever happens."""

    def __init__(self, progress, unit, ctx):
        if progress is None or progress is False:
            self.fn, self.bar = None, None
        elif progress is True:
            self.bar = _Bar(unit)
            self.fn = self.bar
        elif callable(progress):
            self.fn, self.bar = progress, None
        else:
            raise TypeError(f"{ctx}: progress = {progress!r}: expected True, False, None or a callable (done, total)")

    def __enter__(self):
        return self.fn

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.close()
        return False
