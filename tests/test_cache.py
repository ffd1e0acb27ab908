"""The library's one run cache (tippetop/cache.py): a hit is the same object, keys are the run's inputs
(so different inputs never share an entry, whatever ``id()`` a freed run had), the size is bounded, and
the simulating explorers share it. And the key of the data computed from the code
(``source_digest``): docstring, comment and blank-line edits keep it, a code edit changes it, and it is
the same on each Python the machine has."""

from __future__ import annotations

import glob
import inspect
import itertools
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from cpu_limit import cpu_limited

import tippetop as tt
from tippetop import cache
from tippetop.cache import RUNS, RunCache, cached_run, run_key, source_digest

PACKAGE = Path(tt.__file__).resolve().parent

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


def test_a_discarded_entry_is_computed_again_and_frees_its_bytes():
    cache = RunCache(4)
    cache.get("b", lambda: np.zeros(10))
    only_b = cache.nbytes
    cache.get("a", lambda: np.zeros(1000))
    assert cache.keys() == ["b", "a"] and cache.nbytes >= only_b + 8000
    cache.discard("a")
    cache.discard("missing")  # no entry: nothing happens
    assert cache.keys() == ["b"] and cache.nbytes == only_b
    assert cache.get("a", lambda: "recomputed") == "recomputed" and cache.keys() == ["b", "a"]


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


MODULE = '''"""A module.

Its docstring has lines."""

# a comment on a line of its own
import math


class Top:
    """A class."""

    def spin(self, w):
        """A method,
        on two lines."""
        x = w * 2  # a comment after code
        "a string that is not a docstring"
        return math.sqrt(x)


async def later():
    r"""An async function."""
    return 1
'''


def _digest(tmp_path, text, name="m.py"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return source_digest([path])


@pytest.mark.parametrize(("old", "new"), [
    ("Its docstring has lines.", "Its docstring has\nmore lines, (ddth3) cited."),  # module docstring
    ('"""A class."""', '"""A class\n    whose docstring grew."""'),
    ("on two lines.", "on three\n        lines."),  # method docstring
    ('r"""An async function."""', "'An async function, quoted otherwise.'"),
    ("# a comment on a line of its own", "#: another comment\n    # indented"),
    ("\n\nclass Top", "\n\n\n\nclass Top"),  # blank lines
    ("return 1\n", "return 1   \n"),  # trailing whitespace
])
def test_docstring_comment_and_blank_line_edits_keep_the_digest(tmp_path, old, new):
    assert old in MODULE
    assert _digest(tmp_path, MODULE.replace(old, new, 1)) == _digest(tmp_path, MODULE)


@pytest.mark.parametrize(("old", "new"), [
    ("w * 2", "w * 3"),
    ("a string that is not a docstring", "a string that is not a docstrinG"),
    ("# a comment after code", "# a comment after code!"),
    ("    return 1", "    return 1;"),
])
def test_a_one_character_code_edit_changes_the_digest(tmp_path, old, new):
    assert old in MODULE
    assert _digest(tmp_path, MODULE.replace(old, new, 1)) != _digest(tmp_path, MODULE)


def test_a_docstring_sharing_its_line_with_code_is_kept(tmp_path):
    one_line = "def f(): 'doc'; return 1\n"
    assert _digest(tmp_path, one_line) != _digest(tmp_path, one_line.replace("return 1", "return 2"))
    assert _digest(tmp_path, one_line) != _digest(tmp_path, one_line.replace("'doc'", "'Doc'"))


def test_the_digest_of_a_real_module_ignores_its_docstrings(tmp_path):
    text = (PACKAGE / "atlas.py").read_text(encoding="utf-8")
    doc = '"""SHA-256 (first 16 hex digits) of the code of the modules that compute the atlas.'
    assert doc in text
    edited = text.replace(doc, doc + '\n\n    A paragraph more.\n', 1).replace("\n# ", "\n#  ", 1)
    assert _digest(tmp_path, edited, "atlas.py") == source_digest([PACKAGE / "atlas.py"])
    assert _digest(tmp_path, text.replace("[:16]", "[:15]", 1), "atlas.py") != source_digest([PACKAGE / "atlas.py"])


def test_a_file_is_named_by_its_path_below_root(tmp_path):
    (tmp_path / "sub").mkdir()
    for name in ("a.py", "sub/a.py"):
        (tmp_path / name).write_text("x = 1\n", encoding="utf-8")
    assert source_digest([tmp_path / "a.py"]) == source_digest([tmp_path / "sub" / "a.py"])
    assert (source_digest([tmp_path / "a.py"], tmp_path) != source_digest([tmp_path / "sub" / "a.py"], tmp_path))
    with pytest.raises(ValueError, match="paths"):
        source_digest([tmp_path / "a.py"], tmp_path / "sub")


def test_the_code_versions_are_16_hex_digits_of_the_digest():
    from tippetop import atlas, laws
    from tippetop.widgets import static

    assert atlas.code_version() == source_digest(PACKAGE / f"{m}.py" for m in atlas._CODE_MODULES)[:16]
    assert laws.scan_code_version() == source_digest(PACKAGE / m for m in laws._CODE_FILES)[:16]
    assert static.code_version() == source_digest(sorted(PACKAGE.rglob("*.py")), PACKAGE)[:16]
    for version in (atlas.code_version(), laws.scan_code_version(), static.code_version()):
        assert re.fullmatch(r"[0-9a-f]{16}", version)


#: other Pythons the package supports, where the machine has them
OTHER_PYTHONS = [p for p in ["/usr/bin/python3.11", *sorted(glob.glob("/root/.pyenv/versions/3.1[1-9]*/bin/python"))]
                 if Path(p).exists()]


def _standalone() -> str:
    """The digest's code alone (no NumPy, no package), for a Python without the package's dependencies."""
    prelude = ("from __future__ import annotations\nimport ast, hashlib, sys\nfrom collections.abc import Iterable\n"
               "from pathlib import Path\n\n\nclass ArgumentError(ValueError):\n"
               "    def __init__(self, *args):\n        super().__init__(*args)\n\n\n")
    main = ("\n\nroot = Path(sys.argv[1])\nprint(sys.version_info[:2], source_digest(sorted(root.rglob('*.py')), root),"
            " source_digest([root / 'atlas.py', root / 'model.py']))\n")
    return prelude + inspect.getsource(cache._code_text) + "\n\n" + inspect.getsource(source_digest) + main


@pytest.mark.skipif(not OTHER_PYTHONS, reason="no other Python on this machine")
@pytest.mark.parametrize("python", OTHER_PYTHONS)
def test_the_digest_of_the_package_is_the_same_on_other_pythons(tmp_path, python):
    script = tmp_path / "digest.py"
    script.write_text(_standalone(), encoding="utf-8")
    out = subprocess.run([python, "-I", str(script), str(PACKAGE)], capture_output=True, text=True,
                         preexec_fn=cpu_limited(120, grace=5), check=True).stdout.split()
    here = [source_digest(sorted(PACKAGE.rglob("*.py")), PACKAGE), source_digest([PACKAGE / "atlas.py",
                                                                                  PACKAGE / "model.py"])]
    assert out[-2:] == here, f"{python} ({' '.join(out[:-2])}) gives another digest"
