"""One layer of argument checks for every public function and widget of the library.

Each check takes the argument's name and value and returns the value in its working type (a float,
a float array, an int, ...), or raises an :class:`ArgumentError` whose message names the argument,
the value received and the valid range, in one house form::

    omega3_0 must be a finite real number in (-1e+06, 1e+06); got omega3_0=inf

:class:`ArgumentError` is both a ``TypeError`` and a ``ValueError``, so a wrong type (``None``, a
string, a complex number, a list where a scalar is expected) and a wrong value are caught by either
``except`` clause, and older callers that expected ``ValueError`` keep working.

Sizes that a user controls (output samples, quadrature nodes, grid points) are bounded by
:func:`size`, so that no call asks NumPy for more memory than a laptop has; the limit and how to
get what was wanted are in the message.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["MAX_MAGNITUDE", "MAX_RUN_SAMPLES", "MAX_SAMPLES", "MIRROR_HINT", "ArgumentError", "check_lam", "choice",
           "integer", "object_or_fields", "real", "reals", "size"]

FloatArray = NDArray[np.float64]

#: the most quadrature nodes, grid points or values one call may allocate per array (80 MB of float64
#: each; a call holds a few such arrays at once). A simulated run holds more per sample and has its own
#: bound in bytes, :data:`tippetop.dynamics.MAX_RUN_BYTES`
MAX_SAMPLES = 10_000_000

#: the most output samples of one run of the oscillation, vector-form and rolling simulators (and so of
#: the atlas): a bound below :data:`tippetop.dynamics.MAX_RUN_OUTPUT`, which the run's bytes set
MAX_RUN_SAMPLES = 1_000_000

#: the largest magnitude accepted for a dimensional quantity that enters squared or multiplied by
#: the top's parameters (D, lambda, E~, velocities, ...): a tippe top has |D|, |lambda| ~ 1e-4 in SI
#: units, and 1e50 keeps every square and product with parameters in [1e-20, 1e20] inside float64
#: (max 1.8e308), so no finite input overflows to inf
MAX_MAGNITUDE = 1e50

#: appended to a refused lambda: the potential's mirror symmetry covers a top spun the other way
MIRROR_HINT = "for a top spun the other way (lambda < 0) pass (-D, -lam): V(z, -D, -lam) = V(z, D, lam)"


class ArgumentError(TypeError, ValueError):
    """A bad argument: the message names it, the value received and what is valid.

    A subclass of both ``TypeError`` and ``ValueError``: a wrong type and a wrong value are one
    kind of mistake for the caller, and either ``except`` clause catches it.

    Parameters
    ----------
    name : str
        The argument's name.
    expected : str
        What it must be ("a finite real number in (0, 1]").
    value : object
        The value received.
    message : str, optional
        The whole message, instead of the one made from ``name``, ``expected`` and ``value``.
    hint : str, optional
        Added to the message: how to get a valid value.
    """

    def __init__(self, name: str, expected: str, value: object, message: str | None = None, hint: str = "") -> None:
        text = message or f"{name} must be {expected}; got {name}={_show(value)}"
        super().__init__(f"{text}; {hint}" if hint else text)
        self.name = name
        self.expected = expected
        self.value = value


def _show(value: object) -> str:
    """The value as the message shows it: its repr, shortened for long arrays and strings."""
    if isinstance(value, np.ndarray) and value.size > 6:
        return f"array of shape {value.shape}"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _interval(lo: float, hi: float, lo_open: bool, hi_open: bool) -> str:
    left = "(" if lo_open or lo == -math.inf else "["
    right = ")" if hi_open or hi == math.inf else "]"
    return f"{left}{lo:.6g}, {hi:.6g}{right}"


def _inside(v: float | FloatArray, lo: float, hi: float, lo_open: bool, hi_open: bool):
    above = (v > lo) if lo_open else (v >= lo)
    below = (v < hi) if hi_open else (v <= hi)
    return above & below


def real(name: str, value: object, lo: float = -math.inf, hi: float = math.inf, *,
         lo_open: bool = False, hi_open: bool = False, hint: str = "") -> float:
    """``value`` as a finite float in the interval from ``lo`` to ``hi`` (closed unless ``lo_open``
    / ``hi_open``; an infinite end is always open).

    Accepts Python and NumPy reals and 0-d or 1-element arrays of them; refuses ``bool``, ``None``,
    strings, complex numbers and sequences (``ArgumentError``), NaN, infinities and values outside
    the interval. ``hint`` is appended to the message (e.g. how to get what was wanted).

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    value : object
        The value to check.
    lo : float, optional
        Lower end of the interval.
    hi : float, optional
        Upper end of the interval.
    lo_open : bool, optional
        Exclude ``lo``.
    hi_open : bool, optional
        Exclude ``hi``.
    hint : str, optional
        Added to the message: how to get a valid value.

    Returns
    -------
    float
        ``value`` as a float.

    Raises
    ------
    ValueError
        If ``value`` is not a finite real in the interval.
    """
    expected = "a finite real number"
    if lo > -math.inf or hi < math.inf:
        expected += f" in {_interval(lo, hi, lo_open, hi_open)}"
    if isinstance(value, bool | np.bool_) or value is None or isinstance(value, str | bytes):
        raise ArgumentError(name, expected, value, hint=hint)
    if isinstance(value, np.ndarray):
        if value.size != 1 or value.dtype.kind not in "iuf":
            raise ArgumentError(name, expected, value, hint=hint)
        value = value.reshape(()).item()
    if not isinstance(value, numbers.Real):
        raise ArgumentError(name, expected, value, hint=hint)
    try:
        v = float(value)
    except (OverflowError, TypeError, ValueError):  # an int too large for a float
        raise ArgumentError(name, expected, value, hint=hint) from None
    if not (math.isfinite(v) and _inside(v, lo, hi, lo_open, hi_open)):
        raise ArgumentError(name, expected, value, hint=hint)
    return v


def reals(name: str, value: ArrayLike, lo: float = -math.inf, hi: float = math.inf, *,
          lo_open: bool = False, hi_open: bool = False, max_size: int = MAX_SAMPLES, hint: str = "") -> FloatArray:
    """``value`` as a float array (any shape, a scalar gives a 0-d array) whose every element is a
    finite real in the interval (see :func:`real`); the first bad element is named in the message.

    Refuses non-numeric and complex arrays, ragged sequences and more than ``max_size`` elements.

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    value : array_like
        The values to check (a number or an array).
    lo : float, optional
        Lower end of the interval.
    hi : float, optional
        Upper end of the interval.
    lo_open : bool, optional
        Exclude ``lo``.
    hi_open : bool, optional
        Exclude ``hi``.
    max_size : int, optional
        The most elements.
    hint : str, optional
        Added to the message: how to get a valid value.

    Returns
    -------
    numpy.ndarray
        ``value`` as a float array.

    Raises
    ------
    ValueError
        If an element is not a finite real in the interval, or there are more than ``max_size``.
    """
    expected = f"finite real number(s) in {_interval(lo, hi, lo_open, hi_open)}"
    if value is None or isinstance(value, str | bytes | bool | np.bool_):
        raise ArgumentError(name, expected, value, hint=hint)
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        raise ArgumentError(name, expected, value, hint=hint) from None
    if arr.dtype.kind not in "iuf" or arr.dtype == np.bool_:
        raise ArgumentError(name, expected, value, hint=hint)
    if arr.size > max_size:
        raise ArgumentError(name, f"at most {max_size} values", arr)
    try:
        arr = arr.astype(np.float64)
    except OverflowError:  # pragma: no cover - int arrays beyond float range do not exist in NumPy
        raise ArgumentError(name, expected, value, hint=hint) from None
    ok = np.isfinite(arr) & _inside(arr, lo, hi, lo_open, hi_open)
    if not np.all(ok):
        bad = arr[~ok] if arr.ndim else arr
        raise ArgumentError(name, expected, float(np.ravel(bad)[0]), hint=hint)
    return arr


def integer(name: str, value: object, lo: int, hi: int) -> int:
    """``value`` as a Python int in the closed range [lo, hi]; refuses bools, floats and the rest.

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    value : object
        The value to check.
    lo : int
        Smallest valid value.
    hi : int
        Largest valid value.

    Returns
    -------
    int
        ``value`` as an int.

    Raises
    ------
    ValueError
        If ``value`` is not an integer in [lo, hi].
    """
    expected = f"an integer in [{lo}, {hi}]"
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ArgumentError(name, expected, value)
    v = int(value)
    if not lo <= v <= hi:
        raise ArgumentError(name, expected, value)
    return v


def choice(name: str, value: object, choices: tuple | list) -> object:
    """``value`` if it is one of ``choices``, else an ``ArgumentError`` listing them.

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    value : object
        The value to check.
    choices : tuple or list
        The valid values.

    Returns
    -------
    object
        ``value``.

    Raises
    ------
    ValueError
        If ``value`` is not one of ``choices``.
    """
    options = tuple(choices)
    try:
        ok = value in options
    except (TypeError, ValueError):  # unhashable, or an array whose comparison has no truth value
        ok = False
    if not ok:
        raise ArgumentError(name, "one of " + ", ".join(repr(c) for c in options), value)
    return value


def size(name: str, n: float, limit: int = MAX_SAMPLES, hint: str = "") -> int:
    """The number of elements ``n`` that an argument asks for, as an int, if it is at most ``limit``;
    else an ``ArgumentError`` that says the limit and, in ``hint``, how to get what was wanted
    (for example "raise dt_out or split the run").

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    n : float
        The number of elements asked for.
    limit : int, optional
        The most elements allowed.
    hint : str, optional
        Added to the message: how to get a valid value.

    Returns
    -------
    int
        ``n`` as an int.

    Raises
    ------
    ValueError
        If ``n`` is larger than ``limit``.
    """
    if not isinstance(n, numbers.Real) or isinstance(n, bool):
        raise ArgumentError(name, f"a number of values <= {limit}", n)
    if not (math.isfinite(n) and 0 <= n <= limit):
        extra = f"; {hint}" if hint else ""
        raise ArgumentError(name, f"at most {limit} values", n,
                            f"{name} asks for {n:.3g} values, more than the limit of {limit}{extra}")
    return int(n)



def check_lam(lam: ArrayLike, *, scalar: bool = False, lam_thres: float | None = None,
              hint: str | None = None) -> float | FloatArray:
    """Jellett's integral lambda, checked: lambda > 0 (or lambda > ``lam_thres``) and at most
    ``MAX_MAGNITUDE``.

    Parameters
    ----------
    lam : float or array_like
        Jellett's integral lambda (kg m^3/s), one value or, unless ``scalar``, an array of them.
    scalar : bool, optional
        If True, ``lam`` must be one number (:func:`real`) and a float is returned; else any
        shape is accepted (:func:`reals`) and a float array is returned (0-d for a scalar).
    lam_thres : float, optional
        If given, the lower bound is this threshold instead of 0: Proposition 2 assumes
        lambda > lambda_thres (``TippeTop.lambda_thres``), and the message says so.
    hint : str, optional
        Replaces the advice appended to the message (``""`` for none). By default it is
        :data:`MIRROR_HINT`, or with ``lam_thres`` the hypothesis of Proposition 2 and the mirror
        symmetry.

    Returns
    -------
    float or numpy.ndarray
        ``lam`` as a float (``scalar``) or a float array.

    Raises
    ------
    ArgumentError
        (a ``ValueError``) naming ``lam``, the value received and the interval
        (0, 1e50] or (lam_thres, 1e50], with the hint.
    """
    if lam_thres is None:
        lo, default = 0.0, MIRROR_HINT
    else:
        lo = lam_thres
        default = (f"Proposition 2 assumes lambda > lambda_thres = {lam_thres!r}; for lambda < 0 (a top spun the "
                   "other way) use -lam and D -> -D (V(z, -D, -lam) = V(z, D, lam))")
    check = real if scalar else reals
    return check("lam", lam, lo, MAX_MAGNITUDE, lo_open=True, hint=default if hint is None else hint)


def object_or_fields(name: str, given: object, obj_type: type, spelled: Mapping[str, object],
                     required: Sequence[str] = (), make: Callable[..., object] | None = None) -> object:
    """An argument given either as an object or as its fields spelled out, never both: ``given``
    itself if it is an instance of ``obj_type``, else ``make`` (``obj_type`` by default) called with
    the values of ``spelled`` that are given. None means "not given", in ``given`` and in ``spelled``.

    The one rule of every ``start=``, ``settings=`` and ``contact=`` of the simulators, with its
    messages, for example::

        give start either as start=Start(...) or spelled out (theta0, omega3_0, ...), not both; got
        start=Start(theta0=0.1, ...) and theta0=0.1

    Parameters
    ----------
    name : str
        The name of the object's argument (``"start"``), used in the messages.
    given : object
        The object, or None to spell out its fields.
    obj_type : type
        The object's class; the messages name it by its module and name.
    spelled : dict
        The spelled-out fields, name to value (None: not given), in the order the messages list them.
    required : tuple of str, optional
        The names in ``spelled`` that must be given when ``given`` is None.
    make : collections.abc.Callable, optional
        Builds the object from the given fields as keywords (``obj_type`` if None), for defaults of the
        caller's own (a simulator's tolerances).

    Returns
    -------
    object
        ``given``, or the object made from the spelled-out fields.

    Raises
    ------
    ArgumentError
        ``given`` neither None nor an ``obj_type``; ``given`` together with a spelled-out field (the message
        names both, with their values); a field of ``required`` missing with no object given (the
        message names the first missing one). A bad field value raises what ``make`` raises.
    """
    kind = f"{obj_type.__module__}.{obj_type.__qualname__}"
    named = {k: v for k, v in spelled.items() if v is not None}
    if given is not None:
        if not isinstance(given, obj_type):
            raise ArgumentError(name, f"a {kind} or None (its fields then spelled out)", given)
        if named:
            raise ArgumentError(name, "", given, message=(
                f"give {name} either as {name}={obj_type.__name__}(...) or spelled out ({', '.join(spelled)}), not "
                f"both; got {name}={given!r} and {', '.join(f'{k}={v!r}' for k, v in named.items())}"))
        return given
    for key in required:
        if spelled[key] is None:
            needed = f" ({' and '.join(required)} are needed)" if len(required) > 1 else ""
            raise ArgumentError(key, f"given{needed}, or instead {name}={kind}({', '.join(required)}, ...)", None)
    return (obj_type if make is None else make)(**named)
