"""Independent reference computations for the tests: code that shares nothing with the library."""

from __future__ import annotations

from collections.abc import Callable


def bisect(f: Callable[[float], float], lo: float, hi: float, n: int = 200) -> float:
    """Plain bisection of a sign change of f on [lo, hi] (independent of the library's root finding)."""
    flo = f(lo)
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        if (f(mid) < 0) == (flo < 0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
