"""The library's one run cache (tippetop/cache.py): a hit is the same object, keys are the run's inputs
(so different inputs never share an entry, whatever ``id()`` a freed run had), the size is bounded, and
the simulating explorers share it."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import tippetop as tt
from tippetop.cache import RUNS, RunCache, cached_run, run_key

EX1 = tt.TippeTop.example1()
SETTINGS = {"dt_out": 1e-3, "rtol": 1e-8, "atol": 1e-10}


def test_a_hit_is_the_same_object_and_computes_nothing():
    cache, calls = RunCache(4), []

    def compute():
        calls.append(1)
        return object()

    first = cache.get(("k", 1), compute)
    assert cache.get(("k", 1), compute) is first
    assert len(calls) == 1 and (cache.hits, cache.misses) == (1, 1)


def test_the_size_is_bounded_and_the_least_recently_used_goes_first():
    cache = RunCache(3)
    for k in range(3):
        cache.get(k, lambda k=k: str(k))
    cache.get(0, lambda: "recomputed")  # 0 is now the most recently used
    for k in range(3, 10):
        cache.get(k, lambda k=k: str(k))
        assert len(cache) <= 3
    assert len(cache) == 3 and set(cache._data) == {7, 8, 9}
    cache = RunCache(3)
    for k in range(3):
        cache.get(k, lambda k=k: k)
    cache.get(0, lambda: "recomputed")
    cache.get(3, lambda: 3)
    assert 0 in cache and 1 not in cache  # 1 was the least recently used, not 0


def test_a_failed_computation_is_not_stored():
    cache = RunCache(2)

    def fail():
        raise RuntimeError("no")

    with pytest.raises(RuntimeError):
        cache.get("k", fail)
    assert "k" not in cache and len(cache) == 0


@pytest.mark.parametrize("maxsize", [0, -1, 1.5, None, True, 10**7])
def test_maxsize_is_checked(maxsize):
    with pytest.raises(ValueError, match="maxsize"):
        RunCache(maxsize)


def test_different_inputs_never_share_a_key():
    other = tt.TippeTop(m=EX1.m, R=EX1.R, alpha=EX1.alpha, I1=EX1.I1 * 1.001, I3=EX1.I3)
    base = ("gliding", EX1, 0.3, 0.1, 155.0, 1.0)
    variants = [base, ("rolling", *base[1:]), ("gliding", other, *base[2:]), (*base[:2], 0.31, *base[3:]),
                (*base[:3], 0.11, *base[4:]), (*base[:4], 156.0, base[5]), (*base[:5], 1.5)]
    keys = [run_key(*v, **SETTINGS) for v in variants]
    keys += [run_key(*base, **{**SETTINGS, name: 2 * value}) for name, value in SETTINGS.items()]
    assert len(set(keys)) == len(keys) == 10
    for a, b in itertools.combinations(keys, 2):
        assert a != b
    # keys are exact: mu = 0.1 + 0.2 is another run than mu = 0.3 (they differ in the last bit); the rolling top has no mu
    assert run_key("gliding", EX1, 0.1 + 0.2, 0.1, 155.0, 1.0, **SETTINGS) != run_key(*base, **SETTINGS)
    assert run_key("rolling", EX1, 0.3, 0.1, 155.0, 1.0, **SETTINGS) == run_key(
        "rolling", EX1, None, 0.1, 155.0, 1.0, **SETTINGS)
    with pytest.raises(ValueError, match="kind"):
        run_key("sliding", *base[1:], **SETTINGS)


def test_cached_runs_are_the_runs_of_their_inputs():
    """Each entry is the run its key names (compared with a fresh simulate, another call), for runs made
    and dropped one after another (where id()-keyed memos could hand back a freed run's successor)."""
    cache = RunCache(2)
    for mu in (0.1, 0.2, 0.3, 0.4):
        tr, msg = cached_run("gliding", EX1, mu, 0.1, 155.0, 0.05, cache=cache, **SETTINGS)
        assert msg == "" and tr.mu == mu and tr.theta[0] == 0.1 and tr.omega3[0] == 155.0
        fresh = tt.simulate(EX1, mu, 0.1, 155.0, 0.05, **SETTINGS)
        assert np.array_equal(tr.state, fresh.state)
        again, _ = cached_run("gliding", EX1, mu, 0.1, 155.0, 0.05, cache=cache, **SETTINGS)
        assert again is tr
    assert len(cache) == 2
    roll, _ = cached_run("rolling", EX1, None, 0.1, 155.0, 0.05, cache=cache, **SETTINGS)
    assert np.array_equal(roll.theta, tt.simulate_rolling(EX1, 0.1, 155.0, 0.05, **SETTINGS).theta)


def test_the_explorers_share_the_library_cache():
    from tippetop.widgets.oscillation import OscillationExplorer
    from tippetop.widgets.period import GlidingExplorer

    a = OscillationExplorer(t_end=0.2, mu=0.45)
    key = run_key("gliding", EX1, 0.45, 0.1, 155.0, 0.2, dt_out=5e-3, rtol=1e-8, atol=1e-10)
    assert key in RUNS and ("nutational_band", key) in RUNS
    b = OscillationExplorer(t_end=0.2, mu=0.45)
    assert b.last is a.last  # the second explorer ran nothing
    g = GlidingExplorer(t_end=0.05, mu=1.0)
    gkey = run_key("gliding", EX1, 1.0, 0.1, 155.0, 0.05, dt_out=2e-4, rtol=1e-9, atol=1e-11)
    rkey = run_key("rolling", EX1, None, 0.1, 155.0, 0.05, dt_out=2e-4, rtol=1e-10, atol=1e-12)
    assert {gkey, rkey, ("period_ratios", gkey, rkey), ("rolling_ratio", rkey)} <= set(RUNS._data)
    assert GlidingExplorer(t_end=0.05, mu=1.0).ratios is g.ratios
    assert len(RUNS) <= RUNS.maxsize == 64
