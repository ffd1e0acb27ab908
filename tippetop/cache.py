"""One bounded cache of runs, shared by the simulating explorers (and anything else that re-asks for
the same run): :data:`RUNS`, keyed by the run's inputs, least recently used entries dropped first.

The cache is bounded twice: by entries and by bytes (:func:`nbytes` of each value, the arrays of a run
and its dense output included), so a few long runs cannot fill the memory that 64 short ones fit in.

A key is a tuple of the inputs themselves (the top, mu, the start values, t_end and the integrator's
settings), floats as they are (exact: rtol 1e-13 and 1e-14 are two keys), compared by equality, never by ``id()``: the ``id()`` of a freed run can be reused by a new
object, so an ``id()``-keyed memo can hand back another run's result. Values derived from a run (its
nutational band, its measured periods) are cached under the run's key with a name prepended, so they
go when the cache is full like the runs do.

:func:`source_digest` is the key of the data computed from the library's code (the atlas, the scans,
the explorers' precomputed frames): a hash of the code of the modules, their docstrings, comments and
blank lines left out, so that editing the documentation does not recompute the data.
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterable
from pathlib import Path
from types import MemberDescriptorType
from typing import Any

import numpy as np

from .dynamics import SimulationError, Trajectory, simulate
from .model import TippeTop, check_top
from .rolling import RollingTrajectory, simulate_rolling
from .validate import ArgumentError, choice, integer

__all__ = ["RUNS", "RunCache", "cached_run", "nbytes", "run_key", "source_digest"]

#: the laws :func:`cached_run` runs: the gliding top of :func:`tippetop.simulate` (viscous friction
#: ``mu``) and the purely rolling top of :func:`tippetop.simulate_rolling` (``mu`` unused, None in the key)
RUN_KINDS = ("gliding", "rolling")


def _code_text(source: str) -> str:
    """The code of a Python module's source: its module, class and function docstrings, whole-line
    comments and blank lines left out, trailing whitespace stripped.

    A docstring is the first statement of the body of a module, class or (async) function when it is a
    string constant; its lines (``lineno`` to ``end_lineno`` of the ast, the same on every Python the package supports)
    are left out when it stands on lines of its own. A docstring that shares a line with code (``def
    f(): "doc"``) is kept, so that the code on its line stays in the digest. Comments after code on a
    line are kept.

    Parameters
    ----------
    source : str
        The text of the module (any line endings).

    Returns
    -------
    str
        The lines of code, joined by newlines.

    Raises
    ------
    SyntaxError
        If ``source`` is not valid Python.
    """
    lines = source.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    drop: set[int] = set()
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef) or not node.body:
            continue
        doc = node.body[0]
        if not (isinstance(doc, ast.Expr) and isinstance(doc.value, ast.Constant) and isinstance(doc.value.value, str)):
            continue
        first = lines[doc.lineno - 1].encode("utf-8")[:doc.col_offset]
        last = lines[doc.end_lineno - 1].encode("utf-8")[doc.end_col_offset:]
        if not first.strip() and not last.strip():
            drop.update(range(doc.lineno - 1, doc.end_lineno))
    kept = (line.rstrip() for i, line in enumerate(lines) if i not in drop)
    return "\n".join(line for line in kept if line and not line.lstrip().startswith("#"))


def source_digest(paths: Iterable[str | Path], root: str | Path | None = None) -> str:
    """SHA-256 (64 hex digits) of the code of the Python files ``paths``, in their order.

    Each file counts by its name (its path relative to ``root``, with ``/``, or its file name when
    ``root`` is None) and its code: its text without module, class and function docstrings, whole-line
    comments and blank lines, trailing whitespace stripped. Editing a docstring or a comment, or adding
    blank lines, leaves the digest as it is; editing the code changes it. The digest is the same on every
    Python the package supports, 3.11 to 3.13 (it hashes text, not the ast or the tokens).

    Parameters
    ----------
    paths : collections.abc.Iterable of str or pathlib.Path
        The Python files, read as UTF-8.
    root : str or pathlib.Path, optional
        The folder the files' names are relative to (every file must be below it); default: each
        file is named by its file name alone.

    Returns
    -------
    str
        The hex digest.

    Raises
    ------
    SyntaxError
        If a file is not valid Python.
    ValueError
        If a file is not below ``root``.
    """
    base = None if root is None else Path(root).resolve()
    h = hashlib.sha256()
    for path in paths:
        path = Path(path)
        if base is not None and not path.resolve().is_relative_to(base):
            raise ArgumentError("paths", f"files below root={str(base)!r}", str(path))
        name = path.name if base is None else path.resolve().relative_to(base).as_posix()
        h.update(name.encode("utf-8") + b"\0")
        h.update(_code_text(path.read_text(encoding="utf-8")).encode("utf-8") + b"\0")
    return h.hexdigest()


def _computed_on_access(cls: type, name: str) -> bool:
    """Whether the field ``name`` of the dataclass ``cls``, absent from an object's ``__dict__``, is
    computed when it is read: a descriptor of the class other than a slot (such as the integrals and
    g_n of a :class:`~tippetop.Trajectory`, computed from its states on first access)."""
    for klass in cls.__mro__:
        if name in vars(klass):
            attr = vars(klass)[name]
            return hasattr(type(attr), "__get__") and not isinstance(attr, MemberDescriptorType)
    return False


def nbytes(value: Any, _seen: set[int] | None = None, _depth: int = 0) -> int:
    """The bytes of the NumPy arrays inside ``value`` (through tuples, lists, dicts, dataclasses and
    objects' ``__dict__``, e.g. a run, its ``info`` and its dense output), each array's buffer counted
    once (a view counts its base's whole buffer, which it keeps alive), plus 64 bytes per object.

    A dataclass field that is computed on first access and has not been (a run's integrals and g_n
    before anything reads them) is not computed to be measured, and is not counted: measuring a run
    as it is stored must not cost the computing of fields no one may read. Such arrays, one float
    per sample each, are a few per cent of a run with its dense output.

    Parameters
    ----------
    value : object
        The object to measure.

    Returns
    -------
    int
        The bytes.
    """
    seen = set() if _seen is None else _seen
    if id(value) in seen or _depth > 8:
        return 0
    seen.add(id(value))
    if isinstance(value, np.ndarray):
        base = value
        while isinstance(base.base, np.ndarray):
            base = base.base
        if base is not value:
            if id(base) in seen:
                return 0
            seen.add(id(base))
        return int(base.nbytes) + 64
    if isinstance(value, str | bytes | int | float | complex | bool | type(None)):
        return 64
    if isinstance(value, dict):
        items = list(value.values())
    elif isinstance(value, list | tuple | set | frozenset):
        items = list(value)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        own = getattr(value, "__dict__", {})
        items = list(own.values())
        items += [getattr(value, f.name, None) for f in dataclasses.fields(value)
                  if f.name not in own and not _computed_on_access(type(value), f.name)]
    else:
        items = list(getattr(value, "__dict__", {}).values())
    return 64 + sum(nbytes(v, seen, _depth + 1) for v in items)


class RunCache:
    """A least-recently-used mapping from a hashable key to a computed value, bounded by entries and by
    bytes: at most ``maxsize`` entries (1 <= maxsize <= 10**6) holding at most ``maxbytes`` bytes in
    all (1 MB <= maxbytes <= 64 GB, each value measured once by :func:`nbytes` when it is stored). :meth:`get`
    returns the cached value (the same object) or computes, stores and returns it; the oldest unused
    entries are dropped until both bounds hold. A value larger than ``maxbytes`` alone is returned and
    not stored.

    Parameters
    ----------
    maxsize : int, optional
        The most entries, in [1, 10**6].
    maxbytes : int, optional
        The most bytes in all, in [2**20, 64 * 2**30].

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """

    def __init__(self, maxsize: int = 64, maxbytes: int = 512 * 2**20) -> None:
        self.maxsize = integer("maxsize", maxsize, 1, 10**6)
        self.maxbytes = integer("maxbytes", maxbytes, 2**20, 64 * 2**30)
        self._data: OrderedDict[Hashable, Any] = OrderedDict()
        self._sizes: dict[Hashable, int] = {}
        self.nbytes = 0
        self.hits = 0
        self.misses = 0

    def get(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        """The value stored under ``key``, else ``compute()`` stored under it (an exception is not stored).

        Parameters
        ----------
        key : collections.abc.Hashable
            The key.
        compute : collections.abc.Callable
            Called with no arguments on a miss.

        Returns
        -------
        object
            The value.
        """
        try:
            value = self._data[key]
        except KeyError:
            self.misses += 1
            value = compute()
            size = nbytes(value)
            if size > self.maxbytes:
                return value
            self._data[key] = value
            self._sizes[key] = size
            self.nbytes += size
            while len(self._data) > self.maxsize or self.nbytes > self.maxbytes:
                old, _ = self._data.popitem(last=False)
                self.nbytes -= self._sizes.pop(old)
            return value
        self.hits += 1
        self._data.move_to_end(key)
        return value

    def __contains__(self, key: Hashable) -> bool:
        return key in self._data

    def __len__(self) -> int:
        return len(self._data)

    def keys(self) -> list[Hashable]:
        """The keys stored, least recently used first.

        Returns
        -------
        list
            A new list of the keys.
        """
        return list(self._data)

    def discard(self, key: Hashable) -> None:
        """Drop the entry stored under ``key``, if there is one (its bytes are freed from the bound).

        Parameters
        ----------
        key : collections.abc.Hashable
            The key.
        """
        if key in self._data:
            del self._data[key]
            self.nbytes -= self._sizes.pop(key)

    def clear(self) -> None:
        """Drop every entry (and reset the hit and miss counts)."""
        self._data.clear()
        self._sizes.clear()
        self.nbytes = 0
        self.hits = self.misses = 0


#: the library's one run cache: at most 64 entries (runs and values derived from them) and 256 MiB.
#: A run's size is :func:`nbytes` (its samples, integrals and dense output); an explorer's run has at
#: most ``MAX_WIDGET_RUN_SAMPLES`` = 10**5 samples (:mod:`tippetop.widgets`).
RUNS = RunCache(64, 256 * 2**20)


def _r(x: float | None) -> float | None:
    """A float of a key, exact (as float, so 0.3 and np.float64(0.3) are one key, 1e-13 and 1e-14 two)."""
    return None if x is None else float(x)


def run_key(kind: str, top: TippeTop, mu: float | None, theta0: float, omega3_0: float, t_end: float, *,
            dt_out: float, rtol: float, atol: float) -> tuple:
    """The cache key of a run: ``(kind, top, mu, theta0, omega3_0, t_end, dt_out, rtol, atol)``, floats
    exact (their own value, not rounded), ``mu`` None for the rolling top (which has no friction).

    Parameters
    ----------
    kind : {"gliding", "rolling"}
        The law: "gliding" (:func:`tippetop.simulate`) or "rolling" (:func:`tippetop.simulate_rolling`).
    top : TippeTop
        The top.
    mu : float or None
        Viscous friction coefficient in [0, 1e6], s/m; None for the rolling top.
    theta0 : float
        Initial inclination theta(0) in (0, pi), rad.
    omega3_0 : float
        Initial spin omega3(0) in [-1e6, 1e6], rad/s.
    t_end : float
        End time in (0, 1e6], s.
    dt_out : float
        Output interval in (0, t_end], s.
    rtol : float
        Relative tolerance in [100 machine epsilons, 1e-3].
    atol : float
        Absolute tolerance in (0, 1e-3].

    Returns
    -------
    tuple
        The key.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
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
    (None if it stopped at once) with ``message`` saying when and why; else ``message`` is ''.
    ``cache`` must be None or a :class:`RunCache`.

    Parameters
    ----------
    kind : {"gliding", "rolling"}
        The law: "gliding" (:func:`tippetop.simulate`) or "rolling" (:func:`tippetop.simulate_rolling`).
    top : TippeTop
        The top.
    mu : float or None
        Viscous friction coefficient in [0, 1e6], s/m; unused (None) for the rolling top.
    theta0 : float
        Initial inclination theta(0) in (0, pi), rad.
    omega3_0 : float
        Initial spin omega3(0) in [-1e6, 1e6], rad/s.
    t_end : float
        End time in (0, 1e6], s.
    dt_out : float
        Output interval in (0, t_end], s.
    rtol : float
        Relative tolerance in [100 machine epsilons, 1e-3].
    atol : float
        Absolute tolerance in (0, 1e-3].
    cache : RunCache, optional
        The cache (default ``RUNS``).

    Returns
    -------
    run : Trajectory or RollingTrajectory or None
        The run, up to where it stopped; None if it stopped at once.
    message : str
        Why it stopped early, or ''.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    if cache is not None and not isinstance(cache, RunCache):
        raise ArgumentError("cache", "None (the library's RUNS) or a RunCache", cache)
    key = run_key(kind, top, mu, theta0, omega3_0, t_end, dt_out=dt_out, rtol=rtol, atol=atol)

    def compute() -> tuple[Trajectory | RollingTrajectory | None, str]:
        try:
            if kind == "rolling":
                return simulate_rolling(top, theta0, omega3_0, t_end, dt_out=dt_out, rtol=rtol, atol=atol), ""
            return simulate(top, mu, theta0, omega3_0, t_end, dt_out=dt_out, rtol=rtol, atol=atol), ""
        except SimulationError as exc:
            return exc.trajectory, f"stopped at t = {exc.t:.2f} s: {exc.message}"

    return (RUNS if cache is None else cache).get(key, compute)
