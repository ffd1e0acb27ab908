"""The cached data files under faults: damaged, foreign, read-only and concurrently written files.

The atlas's computation is replaced by a fake that fills the spec's arrays in a millisecond, so each
case tests the cache, not the sweeps (tests/test_atlas.py runs the real ones)."""

from __future__ import annotations

import io
import json
import multiprocessing as mp
import os
import stat
import warnings
import zipfile

import numpy as np
import pytest

import tippetop.atlas as atlas_mod
from tippetop import datafile
from tippetop.atlas import DEFAULT_SPEC, FIELDS, Atlas, load_or_compute

SPEC = json.loads(json.dumps(DEFAULT_SPEC))
SPEC["mu_omega"] = {"mu": [0.3, 0.6, 2], "omega3_0": [60.0, 155.0, 3]}
SPEC["alpha_gamma"].update(alpha=[0.2, 0.3, 2], s=[-0.5, 0.5, 2])
SPEC["rational"].update(alpha=[0.2, 0.3, 2])
CALLS: list[dict] = []


def _fake_compute_atlas(spec, *, n_jobs=-1, progress=True):
    """An Atlas of the right shapes whose values depend only on the spec."""
    CALLS.append(spec)
    arrays = {}
    for k, (shape, kind, _) in atlas_mod._schema(spec).items():
        n = int(np.prod(shape))
        arrays[k] = (np.arange(n, dtype=float).reshape(shape) + spec["theta0"]) if kind == "f" else np.array(n)
    return Atlas(spec=spec, version=atlas_mod.code_version(), seconds=float(arrays.pop("seconds")),
                 n_runs=int(arrays.pop("n_runs")), **arrays)


@pytest.fixture(autouse=True)
def fake(monkeypatch):
    monkeypatch.setattr(atlas_mod, "compute_atlas", _fake_compute_atlas)
    CALLS.clear()


def _rewrite_zip(path, change):
    """Rewrite the .npz at ``path`` with ``change(name, bytes) -> bytes | None`` (None drops the member)."""
    with zipfile.ZipFile(path) as z:
        members = {n: z.read(n) for n in z.namelist()}
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for n, data in members.items():
            new = change(n, data)
            if new is not None:
                z.writestr(n, new)
    path.write_bytes(buf.getvalue())


def _npy(a) -> bytes:
    buf = io.BytesIO()
    np.save(buf, a)
    return buf.getvalue()


def _flip(offset):
    def damage(path):
        data = bytearray(path.read_bytes())
        data[offset % len(data)] ^= 0x55
        path.write_bytes(bytes(data))
    return damage


CORRUPTIONS = {
    "zero-length": lambda p: p.write_bytes(b""),
    "truncated to half": lambda p: p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2]),
    "truncated by one byte": lambda p: p.write_bytes(p.read_bytes()[:-1]),
    "bit flip at 40": _flip(40),
    "bit flip in the middle": lambda p: _flip(len(p.read_bytes()) // 2)(p),
    "bit flip near the end": _flip(-30),
    "text file": lambda p: p.write_text("not an archive"),
    ".npy renamed to .npz": lambda p: p.write_bytes(_npy(np.arange(5.0))),
    "missing member": lambda p: _rewrite_zip(p, lambda n, d: None if n == "mu_omega.npy" else d),
    "missing meta": lambda p: _rewrite_zip(p, lambda n, d: None if n == "__meta__.npy" else d),
    "meta not JSON": lambda p: _rewrite_zip(p, lambda n, d: _npy(np.array("{")) if n == "__meta__.npy" else d),
    "meta of another type": lambda p: _rewrite_zip(p, lambda n, d: _npy(np.arange(3)) if n == "__meta__.npy" else d),
    "array changed (checksum)": lambda p: _rewrite_zip(
        p, lambda n, d: _npy(np.full((2, 3, len(FIELDS)), 7.0)) if n == "mu_omega.npy" else d),
    "old format (no meta)": lambda p: np.savez(p, spec=np.array(json.dumps(SPEC)), version=np.array("x")),
}


@pytest.mark.parametrize("damage", list(CORRUPTIONS), ids=list(CORRUPTIONS))
def test_a_damaged_atlas_file_is_recomputed(tmp_path, damage):
    path = tmp_path / "atlas.npz"
    good = load_or_compute(path, SPEC, n_jobs=1, progress=False)
    CORRUPTIONS[damage](path)
    again = load_or_compute(path, SPEC, n_jobs=1, progress=False)
    # recomputed, or (a flipped bit in a zip header field that nothing reads) read with every array intact
    assert again.source == "computed" or damage.startswith("bit flip"), again.source
    for name in atlas_mod._ARRAYS:
        np.testing.assert_array_equal(getattr(again, name), getattr(good, name))
    third = load_or_compute(path, SPEC, n_jobs=1, progress=False)  # the repaired file is read
    assert third.source.startswith("cached") and len(CALLS) == 1 + (again.source == "computed")


def test_wrong_shapes_dtypes_and_non_finite_grids_are_refused(tmp_path):
    """A file whose key matches but whose arrays are not those of the spec is a miss with a reason."""
    path = tmp_path / "d.npz"
    schema = {"x": ((3,), "f", True), "y": ((2, None), "f", False)}
    key = {"spec": 1}
    for arrays, why in [({"x": np.zeros(4), "y": np.zeros((2, 5))}, "shape"),
                        ({"x": np.zeros(3, dtype=int), "y": np.zeros((2, 5))}, "dtype"),
                        ({"x": np.array([0.0, np.nan, 1.0]), "y": np.zeros((2, 5))}, "non-finite"),
                        ({"x": np.zeros(3)}, "lacks")]:
        datafile.write(path, arrays, key)
        got, reason = datafile.read(path, key, schema)
        assert got is None and why in reason, reason
    datafile.write(path, {"x": np.zeros(3), "y": np.full((2, 5), np.nan)}, key)
    got, reason = datafile.read(path, key, schema)
    assert reason == "" and got["y"].shape == (2, 5)
    assert datafile.read(path, {"spec": 2}, schema)[1].endswith("another spec or code")


def test_a_valid_cache_in_a_read_only_directory_loads(tmp_path, monkeypatch):
    path = tmp_path / "atlas.npz"
    load_or_compute(path, SPEC, n_jobs=1, progress=False)
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **kw: False if mode & os.W_OK else real_access(p, mode, **kw))
    tmp_path.chmod(0o555)
    try:
        a = load_or_compute(path, SPEC, n_jobs=1, progress=False)
    finally:
        tmp_path.chmod(0o755)
    assert a.source.startswith("cached") and len(CALLS) == 1


def test_a_read_only_stale_file_is_not_replaced(tmp_path):
    path = tmp_path / "atlas.npz"
    load_or_compute(path, SPEC, n_jobs=1, progress=False)
    before = path.read_bytes()
    path.chmod(stat.S_IRUSR | stat.S_IRGRP | stat.S_IROTH)
    other = json.loads(json.dumps(SPEC))
    other["theta0"] = 0.12
    with pytest.warns(datafile.DataFileWarning, match="read-only"):
        a = load_or_compute(path, other, n_jobs=1, progress=False)
    assert a.source == "computed" and a.spec["theta0"] == 0.12
    assert path.read_bytes() == before


def test_a_file_that_cannot_be_written_warns(tmp_path, monkeypatch):
    def fail(*args, **kwargs):
        raise OSError("disk full")
    monkeypatch.setattr(datafile, "write", fail)
    with pytest.warns(datafile.DataFileWarning, match="disk full"):
        a = load_or_compute(tmp_path / "atlas.npz", SPEC, n_jobs=1, progress=False)
    assert a.source == "computed" and not (tmp_path / "atlas.npz").exists()
    assert list(tmp_path.iterdir()) == []


def _writer(path, theta0, n, conn):
    try:
        spec = json.loads(json.dumps(SPEC))
        spec["theta0"] = theta0
        for _ in range(n):
            load_or_compute(path, spec, n_jobs=1, progress=False, force=True)
            got, why = datafile.read(path, atlas_mod._key(spec), atlas_mod._schema(spec))
            # a reader sees a whole file: the writer's own or another writer's, never a torn one
            assert got is not None or "another spec" in why, why
        conn.send("ok")
    except BaseException as exc:  # noqa: BLE001 - reported to the parent
        conn.send(f"{type(exc).__name__}: {exc}")


def test_three_concurrent_writers(tmp_path):
    """Three processes rewrite one atlas file 15 times each: none fails, the file is whole at the
    end, and no temporary file is left behind."""
    path = tmp_path / "atlas.npz"
    ctx = mp.get_context("fork")
    pipes, procs = [], []
    for k in range(3):
        recv, send = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_writer, args=(path, 0.1 + 0.01 * k, 15, send))
        proc.start()
        pipes.append(recv)
        procs.append(proc)
    answers = [r.recv() if r.poll(120) else "no answer" for r in pipes]
    for proc in procs:
        proc.join(10)
    assert answers == ["ok"] * 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["atlas.npz"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert datafile.read(path, {"x": 1}, {})[1].endswith("another spec or code")


def test_the_books_atlas_file_is_a_valid_data_file():
    """book/_data/atlas.npz is in the checked format, with every array of DEFAULT_SPEC's shapes."""
    spec = atlas_mod.check_spec(DEFAULT_SPEC)
    got, why = datafile.read(atlas_mod.ATLAS_PATH, atlas_mod._key(spec), atlas_mod._schema(spec))
    assert got is not None, why


@pytest.mark.parametrize("damage", ["zero-length", "truncated to half", "missing member", ".npy renamed to .npz"])
def test_a_damaged_scan_file_is_recomputed(tmp_path, monkeypatch, damage):
    """The Coulomb scans of the Beyond chapter go through the same loader."""
    import tippetop.laws as bp

    spec = {**bp.SCAN_SPEC, "mu": [0.3, 0.5], "omega3_0": [155.0]}
    monkeypatch.setattr(bp, "SCAN_SPEC", spec)
    made = []

    def fake_scan(top, friction, mus, omegas, start, **kw):
        made.append(start)
        shape = (len(mus), len(omegas))
        f = {a: np.full(shape, 1.5) for a in bp._ARRAYS if a not in ("mu", "omega3_0", "outcome")}
        return bp.LawScan(friction, start, kw["t_max"], np.asarray(mus, float), np.asarray(omegas, float),
                          np.zeros(shape, dtype=int), **f)

    monkeypatch.setattr(bp, "law_scan", fake_scan)
    path = tmp_path / "scans.npz"
    bp.load_or_compute_scans(path=path)
    n = len(made)
    name = "rolling/T_inv.npy" if damage == "missing member" else None
    if name:
        _rewrite_zip(path, lambda m, d: None if m == name else d)
    else:
        CORRUPTIONS[damage](path)
    again = bp.load_or_compute_scans(path=path)
    assert len(made) == 2 * n and again["rolling"].T_inv.shape == (2, 1)
    bp.load_or_compute_scans(path=path)
    assert len(made) == 2 * n
