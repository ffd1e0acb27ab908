"""One bounded cache of runs, shared by the simulating explorers (and anything else that re-asks for
the same run): :data:`RUNS`, keyed by the run's inputs, least recently used entries dropped first.

A key is a tuple of the inputs themselves (the top, mu, the start values, t_end and the integrator's
settings), compared by equality, never by ``id()``: the ``id()`` of a freed run can be reused by a new
object, so an ``id()``-keyed memo can hand back another run's result. Values derived from a run (its
nutational band, its measured periods) are cached under the run's key with a name prepended, so they
go when the cache is full like the runs do.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Any

from .dynamics import SimulationError, Trajectory, simulate
from .model import TippeTop, check_top
from .rolling import RollingTrajectory, simulate_rolling
from .validate import choice, integer

__all__ = ["RUNS", "RunCache", "cached_run", "run_key"]

#: the laws :func:`cached_run` runs: the gliding top of :func:`tippetop.simulate` (viscous friction
#: ``mu``) and the purely rolling top of :func:`tippetop.simulate_rolling` (``mu`` unused, None in the key)
RUN_KINDS = ("gliding", "rolling")

#: digits the float inputs of a key are rounded to, so that a slider's 0.30000000000000004 and 0.3
#: are one run (the explorers keyed their memos so before)
KEY_DIGITS = 12


class RunCache:
    """A least-recently-used mapping from a hashable key to a computed value, at most ``maxsize``
    entries (1 <= maxsize <= 10**6). :meth:`get` returns the cached value (the same object) or computes,
    stores and returns it; the oldest unused entry is dropped when the cache is full."""

    def __init__(self, maxsize: int = 64) -> None:
        self.maxsize = integer("maxsize", maxsize, 1, 10**6)
        self._data: OrderedDict[Hashable, Any] = OrderedDict()
        self.hits = 0
        self.misses = 0

    def get(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        """The value stored under ``key``, else ``compute()`` stored under it (an exception is not stored)."""
        try:
            value = self._data[key]
        except KeyError:
            self.misses += 1
            value = compute()
            self._data[key] = value
            while len(self._data) > self.maxsize:
                self._data.popitem(last=False)
            return value
        self.hits += 1
        self._data.move_to_end(key)
        return value

    def __contains__(self, key: Hashable) -> bool:
        return key in self._data

    def __len__(self) -> int:
        return len(self._data)

    def clear(self) -> None:
        """Drop every entry (and reset the hit and miss counts)."""
        self._data.clear()
        self.hits = self.misses = 0


#: the library's one run cache: 64 entries (runs and values derived from them). An explorer's run has at
#: most MAX_RUN_SAMPLES = 10**5 samples, so the cache holds at most 64 such runs.
RUNS = RunCache(64)


def _r(x: float | None) -> float | None:
    return None if x is None else round(float(x), KEY_DIGITS)


def run_key(kind: str, top: TippeTop, mu: float | None, theta0: float, omega3_0: float, t_end: float, *,
            dt_out: float, rtol: float, atol: float) -> tuple:
    """The cache key of a run: ``(kind, top, mu, theta0, omega3_0, t_end, dt_out, rtol, atol)``, floats
    rounded to ``KEY_DIGITS`` = 12 digits, ``mu`` None for the rolling top (which has no friction)."""
    kind = choice("kind", kind, RUN_KINDS)
    return (kind, check_top(top), None if kind == "rolling" else _r(mu), _r(theta0), _r(omega3_0), _r(t_end),
            _r(dt_out), _r(rtol), _r(atol))


def cached_run(kind: str, top: TippeTop, mu: float | None, theta0: float, omega3_0: float, t_end: float, *,
               dt_out: float, rtol: float, atol: float,
               cache: RunCache | None = None) -> tuple[Trajectory | RollingTrajectory | None, str]:
    """``(run, message)`` from ``cache`` (default :data:`RUNS`): the gliding run of :func:`tippetop.simulate`
    or the rolling run of :func:`tippetop.simulate_rolling` from theta(0) = ``theta0``, omega3(0) =
    ``omega3_0`` (the other start values 0), over ``t_end`` s with the given settings, computed on a miss.
    A run that stops early (:class:`tippetop.SimulationError`) is cached as its trajectory up to there
    (None if it stopped at once) with ``message`` saying when and why; else ``message`` is ''."""
    key = run_key(kind, top, mu, theta0, omega3_0, t_end, dt_out=dt_out, rtol=rtol, atol=atol)

    def compute() -> tuple[Trajectory | RollingTrajectory | None, str]:
        try:
            if kind == "rolling":
                return simulate_rolling(top, theta0, omega3_0, t_end, dt_out=dt_out, rtol=rtol, atol=atol), ""
            return simulate(top, mu, theta0, omega3_0, t_end, dt_out=dt_out, rtol=rtol, atol=atol), ""
        except SimulationError as exc:
            return exc.trajectory, f"stopped at t = {exc.t:.2f} s: {exc.message}"

    return (RUNS if cache is None else cache).get(key, compute)
