"""The CPU-time limit of the child processes the tests start: one helper, so every test limits alike.

A child is limited in its own CPU seconds (``RLIMIT_CPU``), not in wall-clock time: the machines the
tests run on are shared, and a child that waits for a CPU on a loaded machine has used no CPU, so a
wall-clock limit would fail a correct test there. The limit only stops a child that runs away (an
endless loop, a compilation that never ends); it is not a measurement, and no test may time things.
"""

from __future__ import annotations

import functools
import resource
from collections.abc import Callable


def _check_seconds(seconds: object, grace: object) -> None:
    """Refuse a limit that is not a positive whole number of seconds, or a grace that is negative."""
    if isinstance(seconds, bool) or not isinstance(seconds, int) or seconds < 1:
        raise ValueError(f"seconds must be an integer >= 1 (CPU seconds); got seconds={seconds!r}")
    if isinstance(grace, bool) or not isinstance(grace, int) or grace < 0:
        raise ValueError(f"grace must be an integer >= 0 (CPU seconds); got grace={grace!r}")


def limit_cpu(seconds: int, grace: int = 5) -> None:
    """Limit the CPU time of this process, from now on: SIGXCPU at ``seconds``, SIGKILL ``grace`` seconds later.

    For a process that is already the child (a forked ``multiprocessing`` worker); for a child that
    ``subprocess`` starts, pass :func:`cpu_limited` as its ``preexec_fn``. CPU time, not wall time:
    the machines are shared, and a child that waits for a CPU must not fail (see the module docstring).

    Parameters
    ----------
    seconds : int
        The soft limit, CPU seconds (>= 1): the kernel sends SIGXCPU when the process has used them.
    grace : int, optional
        CPU seconds after that until the hard limit, where the kernel sends SIGKILL (>= 0, default 5;
        0: SIGKILL at ``seconds``).

    Raises
    ------
    ValueError
        ``seconds`` or ``grace`` outside its range.
    """
    _check_seconds(seconds, grace)
    resource.setrlimit(resource.RLIMIT_CPU, (seconds, seconds + grace))


def cpu_limited(seconds: int, grace: int = 5) -> Callable[[], None]:
    """A ``preexec_fn`` for :func:`subprocess.run` that limits the child's CPU time (:func:`limit_cpu`).

    The arguments are checked here, in the parent, so a bad limit is refused before any child starts.
    CPU time, not wall time: the machines are shared, and a test must never time things.

    Parameters
    ----------
    seconds : int
        The soft limit, CPU seconds (>= 1): SIGXCPU.
    grace : int, optional
        CPU seconds after that until SIGKILL (>= 0, default 5).

    Returns
    -------
    collections.abc.Callable
        A function of no arguments that sets the limit in the process that calls it (the child).

    Raises
    ------
    ValueError
        ``seconds`` or ``grace`` outside its range.
    """
    _check_seconds(seconds, grace)
    return functools.partial(resource.setrlimit, resource.RLIMIT_CPU, (seconds, seconds + grace))
