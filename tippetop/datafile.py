"""Safe reading and writing of the book's cached data files (``book/_data/*.npz``).

A data file is a NumPy ``.npz`` archive of named arrays plus one member ``__meta__``: a JSON text
holding the caller's ``key`` (what made the data: its spec and a hash of the code), the shape and
dtype of every array, and a SHA-256 checksum of the arrays' bytes. :func:`read` returns the arrays
only when the file is a readable archive, its key is the caller's, every array of the caller's
``schema`` is there with the shape and dtype the schema says and the checksum matches; anything
else (a missing, truncated, empty or bit-flipped file, a missing member, a ``.npy`` file renamed,
another key) is a miss with a reason, never an exception. :func:`write` writes a unique temporary
file in the same directory and moves it into place with ``os.replace``, so concurrent writers
never see each other's half-written file and a reader sees the old file or the new one.

:func:`load_or_compute` is the one way the library caches a computation on disk::

    arrays, source = load_or_compute(path, key, schema, compute)

It reads the file without asking for write access (a valid cache in a read-only directory loads),
computes on a miss, and saves unless the file or its directory is read-only: then the result is
returned computed in memory, the file left as it is, and a :class:`DataFileWarning` says so.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import tempfile
import warnings
import zipfile
import zlib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["FORMAT", "DataFileWarning", "Schema", "checksum", "load_or_compute", "plain", "read", "write"]

#: the layout of the ``__meta__`` member; a file of another format is a miss
FORMAT = 1
_META = "__meta__"

#: name -> (shape, dtype kind, finite): the arrays a reader expects. ``shape`` a tuple of ints (None
#: for any length), ``kind`` a NumPy dtype kind ("f", "i", "U", ...), ``finite`` True when every
#: element must be finite
Schema = Mapping[str, tuple[tuple[int | None, ...], str, bool]]


class DataFileWarning(UserWarning):
    """A data file could not be used as a cache: it was read-only and stale, or could not be written."""


def checksum(arrays: Mapping[str, np.ndarray]) -> str:
    """SHA-256 (hex) of the arrays' names, dtypes, shapes and bytes, in name order.

    Parameters
    ----------
    arrays : collections.abc.Mapping
        name -> array.

    Returns
    -------
    str
        The hex digest.
    """
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(name.encode())
        h.update(a.dtype.str.encode())
        h.update(repr(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def plain(x: Any) -> Any:
    """``x`` with NumPy scalars and arrays made plain Python (for JSON).

    Parameters
    ----------
    x : object
        The value.

    Returns
    -------
    object
        ``x`` in plain Python types.
    """
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    return x


def _canonical(key: Any) -> str:
    return json.dumps(plain(key), sort_keys=True)


def write(path: str | Path, arrays: Mapping[str, np.ndarray], key: Any) -> None:
    """Write ``arrays`` and ``key`` (JSON-able: dicts, lists, strings, numbers) to ``path`` atomically:
    a unique temporary file in the same directory, then ``os.replace``. ``OSError`` if it cannot.

    Parameters
    ----------
    path : str or pathlib.Path
        The data file.
    arrays : collections.abc.Mapping
        name -> array.
    key : object
        What the data were made with (JSON-able).

    Raises
    ------
    ValueError
        If an array has the name of the file's own metadata member.
    OSError
        If the file cannot be written.
    """
    path = Path(path)
    arrays = {name: np.asarray(a) for name, a in arrays.items()}
    if _META in arrays:
        raise ValueError(f"{_META!r} is the data file's own member; rename that array")
    meta = {"format": FORMAT, "key": json.loads(_canonical(key)), "checksum": checksum(arrays),
            "arrays": {n: [list(a.shape), a.dtype.str] for n, a in arrays.items()}}
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez_compressed(f, **{_META: np.array(json.dumps(meta, sort_keys=True))}, **arrays)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


#: what a damaged or foreign file raises inside np.load / zipfile
_READ_ERRORS = (OSError, EOFError, ValueError, KeyError, TypeError, zipfile.BadZipFile, zlib.error,
                json.JSONDecodeError, UnicodeDecodeError, AttributeError, IndexError)


def read(path: str | Path, key: Any, schema: Schema) -> tuple[dict[str, np.ndarray] | None, str]:
    """``(arrays, '')`` if ``path`` holds a valid data file made with ``key`` whose arrays fit
    ``schema`` (see the module docstring), else ``(None, why)``. Never raises for a bad file.

    Parameters
    ----------
    path : str or pathlib.Path
        The data file.
    key : object
        What the data must have been made with.
    schema : dict
        The arrays' names, dtypes and shapes the file must have.

    Returns
    -------
    arrays : dict or None
        name -> array, or None if the file is not valid.
    why : str
        Why not, or ''.
    """
    path = Path(path)
    if not path.is_file():
        return None, f"{path.name} does not exist"
    try:
        z = np.load(path, allow_pickle=False)
        if not isinstance(z, np.lib.npyio.NpzFile):
            return None, f"{path.name} is not an .npz archive (a .npy file renamed?)"
        with z:
            if _META not in z.files:
                return None, f"{path.name} has no {_META} member (another format)"
            meta = json.loads(str(z[_META][()]))
            if not isinstance(meta, dict) or meta.get("format") != FORMAT:
                return None, f"{path.name} is of another format"
            if _canonical(meta.get("key")) != _canonical(key):
                return None, f"{path.name} was made with another spec or code"
            names = set(meta.get("arrays", {}))
            missing = (set(schema) - names) | (names - set(z.files))
            if missing:
                return None, f"{path.name} lacks the member(s) {sorted(missing)}"
            arrays = {n: z[n] for n in sorted(names)}
    except _READ_ERRORS as exc:
        return None, f"{path.name} is unreadable ({type(exc).__name__}: {exc})"[:300]
    if checksum(arrays) != meta.get("checksum"):
        return None, f"{path.name} fails its checksum (corrupted)"
    for name, (shape, kind, finite) in schema.items():
        a = arrays[name]
        if a.dtype.kind != kind or a.ndim != len(shape) or any(
                n is not None and n != m for n, m in zip(shape, a.shape, strict=True)):
            return None, f"{path.name}: {name} has shape {a.shape} and dtype {a.dtype}, not {shape} of kind {kind!r}"
        if finite and a.dtype.kind in "fc" and not np.all(np.isfinite(a)):
            return None, f"{path.name}: {name} has non-finite values"
    return arrays, ""


def _read_only(path: Path) -> bool:
    """True when ``path`` (an existing file) or the directory it would be written to may not be
    written: by the permission bits (which root ignores, so they are checked too) or by access."""
    target = path if path.exists() else path.parent
    while not target.exists() and target != target.parent:
        target = target.parent
    try:
        mode = target.stat().st_mode
    except OSError:
        return True
    if not mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH):
        return True
    if not os.access(target, os.W_OK):
        return True
    return path.exists() and not os.access(path.parent, os.W_OK)


def load_or_compute(path: str | Path, key: Any, schema: Schema,
                    compute: Callable[[], Mapping[str, np.ndarray]], *, force: bool = False,
                    what: str = "data") -> tuple[dict[str, np.ndarray], str]:
    """``(arrays, source)``: the arrays of ``path`` when :func:`read` accepts them (``source`` "cached
    in <name>"), else ``compute()`` (``source`` "computed"), saved by :func:`write` unless the file or
    its directory is read-only or the write fails, in which case a :class:`DataFileWarning` says the
    result is in memory only. ``force`` skips reading. ``what`` names the data in the warning.

    Parameters
    ----------
    path : str or pathlib.Path
        The data file.
    key : object
        What the data were made with (JSON-able); a file with another key is recomputed.
    schema : dict
        The arrays' names, dtypes and shapes the file must have.
    compute : collections.abc.Callable
        Called with no arguments to compute the arrays.
    force : bool, optional
        Compute even if the file is current.
    what : str, optional
        What the data are, for the messages.

    Returns
    -------
    arrays : dict
        name -> array.
    source : str
        "cached in <name>" or "computed".
    """
    path = Path(path)
    why = "force=True"
    if not force:
        arrays, why = read(path, key, schema)
        if arrays is not None:
            return arrays, f"cached in {path.name}"
    arrays = {n: np.asarray(a) for n, a in compute().items()}
    if _read_only(path):
        warnings.warn(f"{what}: {path} is read-only (or its directory is) and was not used ({why}); "
                      "computed in memory and not saved",
                      DataFileWarning, stacklevel=2)
        return arrays, "computed"
    try:
        write(path, arrays, key)
    except OSError as exc:
        warnings.warn(f"{what}: could not save {path} ({exc}); computed in memory", DataFileWarning, stacklevel=2)
    return arrays, "computed"
