"""Progress of a sweep on stderr: points done, failures, rate and time left.

A tqdm bar when tqdm is installed, else one rewritten line; nothing at all when
stderr is not a terminal (logs, CI) or when asked to be quiet.
"""
from __future__ import annotations

import sys
import time


def make_progress(total, done=0, enabled=None, stream=None):
    """A progress reporter with ``update(failed)`` and ``close()``.

    Parameters
    ----------
    total : int
        Points in the sweep (those already in a resumed file included).
    done : int
        Points already done.
    enabled : bool, optional
        Default: stderr is a terminal.
    """
    stream = stream or sys.stderr
    if enabled is None:
        enabled = bool(getattr(stream, "isatty", lambda: False)())
    if not enabled:
        return _Silent()
    try:
        from tqdm import tqdm
    except ImportError:
        return _Line(total, done, stream)
    return _Tqdm(tqdm(total=total, initial=done, file=stream, unit="pt", desc="sweep",
                      dynamic_ncols=True))


class _Silent:
    def update(self, failed=False):
        pass

    def close(self):
        pass


class _Tqdm:
    def __init__(self, bar):
        self.bar, self.failed = bar, 0

    def update(self, failed=False):
        if failed:
            self.failed += 1
            self.bar.set_postfix(failed=self.failed, refresh=False)
        self.bar.update(1)

    def close(self):
        self.bar.close()


class _Line:
    def __init__(self, total, done, stream):
        self.total, self.done, self.stream = total, done, stream
        self.start_done, self.failed = done, 0
        self.t0 = self.shown = time.monotonic()

    def update(self, failed=False):
        self.done += 1
        self.failed += bool(failed)
        now = time.monotonic()
        if now - self.shown < 0.25 and self.done < self.total:
            return
        self.shown = now
        rate = (self.done - self.start_done) / max(now - self.t0, 1e-9)
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        self.stream.write(f"\rsweep: {self.done}/{self.total} points, {self.failed} failed, "
                          f"{rate:.2f} pt/s, {left:.0f} s left ")
        self.stream.flush()

    def close(self):
        self.stream.write("\n")
        self.stream.flush()
