"""A progress line while Exudyn integrates: simulated time, wall time and time to go, printed
every few seconds of wall time by a ``PreStepUserFunction`` that
:func:`~exudyn_ancf_tri.multibody.solve.solve_dynamic` installs for the call (chained to the
model's own, which it restores afterwards). A run shorter than the interval prints nothing.

    solve_dynamic: t = 0.287 s of 2 s (14 %), 5 s wall, about 30 s to go
    solve_dynamic: t = 2 s of 2 s done in 12.4 s wall

Exudyn's own ``timeIntegration.verboseMode`` stays as the settings have it (0 from
:func:`~exudyn_ancf_tri.multibody.solve.default_settings`).
"""
from __future__ import annotations

import os
import sys
import time
from contextlib import contextmanager

#: wall time [s] between progress lines of ``solve_dynamic(..., progress=True)``
PROGRESS_INTERVAL = 5.0
#: environment variable that, where set, replaces PROGRESS_INTERVAL (0: no progress lines in
#: this process; the validation studies set it in their worker processes)
PROGRESS_ENV = "EXUDYN_ANCF_TRI_PROGRESS"


def progress_interval(progress) -> float:
    """Seconds between lines for ``solve_dynamic``'s ``progress``: True -> :data:`PROGRESS_INTERVAL`
    (or the environment's :data:`PROGRESS_ENV`), a number -> that many seconds, False / None / 0 ->
    0 (off)."""
    if progress is True:
        return float(os.environ.get(PROGRESS_ENV, PROGRESS_INTERVAL))
    if not progress:
        return 0.0
    value = float(progress)
    if not value > 0:
        raise ValueError(f"progress must be True, False or a positive interval in seconds, got {progress!r}")
    return value


class ProgressLine:
    """Prints ``label: t = ... s of end s (p %), w s wall, about r s to go`` to ``stream`` (default
    stdout) when ``interval`` [s] of wall time have passed since the start or the last line.
    Call it with the simulated time t [s]; :meth:`finish` prints the closing line if any line was
    printed."""

    def __init__(self, start_time: float, end_time: float, interval: float, label: str = "solve_dynamic",
                 stream=None, clock=time.perf_counter):
        self.start_time, self.end_time, self.interval = float(start_time), float(end_time), float(interval)
        self.label, self.stream, self.clock = label, stream, clock
        self.t0 = self.last = clock()
        self.lines = 0
        self.t = float(start_time)

    def __call__(self, t: float) -> None:
        self.t = float(t)
        now = self.clock()
        if now - self.last < self.interval:
            return
        self.last = now
        wall = now - self.t0
        span = max(self.end_time - self.start_time, 1e-300)
        done = min(max((self.t - self.start_time) / span, 0.0), 1.0)
        to_go = f", about {wall * (1 - done) / done:.2g} s to go" if done > 0 else ""
        self._print(f"{self.label}: t = {self.t:.4g} s of {self.end_time:.4g} s ({100 * done:.0f} %), "
                    f"{wall:.3g} s wall{to_go}")

    def finish(self) -> None:
        if self.lines:
            self._print(f"{self.label}: t = {self.t:.4g} s of {self.end_time:.4g} s done in "
                        f"{self.clock() - self.t0:.3g} s wall")

    def _print(self, text: str) -> None:
        print(text, file=self.stream or sys.stdout, flush=True)
        self.lines += 1


@contextmanager
def progress_lines(mbs, settings, progress=True, label: str = "solve_dynamic"):
    """While the block runs (one ``mbs.SolveDynamic``), print :class:`ProgressLine` lines from a
    ``PreStepUserFunction`` chained before the model's own Python one (its return value kept);
    the model's own is restored afterwards. Nothing is installed when ``progress`` is off
    (:func:`progress_interval`) or the model's pre-step function is not a Python one (a
    symbolic user function). Yields the ProgressLine, or None."""
    interval = progress_interval(progress)
    previous = mbs.GetPreStepUserFunction()
    own = previous if callable(previous) else None
    if isinstance(previous, dict):
        own = previous.get("function") if previous.get("type") == "Python" else None
    if previous not in (0, None) and own is None or interval <= 0:
        yield None
        return
    ti = settings.timeIntegration
    line = ProgressLine(ti.startTime, ti.endTime, interval, label)

    def pre_step(mbs_, t):
        line(t)
        return True if own is None else own(mbs_, t)
    mbs.SetPreStepUserFunction(pre_step)
    try:
        yield line
        line.finish()
    finally:
        mbs.SetPreStepUserFunction(own if own is not None else 0)
