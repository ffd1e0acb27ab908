"""The pins install on every supported Python: each pinned distribution's Requires-Python (read from
the installed metadata) admits the lowest supported version, pyproject.toml's requires-python lower
bound (3.11.2, Debian 12's python3.11), and the highest (3.13). soupsieve 4.1.4 (>=3.11.5) once broke
Debian 12's 3.11.2; this test fails on the next pin like it. Also: the scripts and the README state the
same range, and .ci/build names the supported versions when it finds none."""

from __future__ import annotations

import importlib.metadata as md
import os
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest
from cpu_limit import cpu_limited
from packaging.requirements import Requirement
from packaging.specifiers import SpecifierSet
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parent.parent
HIGHEST = Version("3.13.0")  # the newest supported minor release, at its first patch level


def lowest_supported() -> Version:
    """The lower bound of pyproject.toml's requires-python."""
    spec = SpecifierSet(tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["requires-python"])
    lows = [Version(s.version) for s in spec if s.operator == ">="]
    assert len(lows) == 1, f"requires-python needs one '>=' lower bound, has {spec}"
    return lows[0]


def pins() -> dict[str, str]:
    """name -> version of every '==' line of requirements.txt."""
    out = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or line.startswith("-"):
            continue
        req = Requirement(line)
        (spec,) = req.specifier
        assert spec.operator == "==", f"requirements.txt pins exactly: {line}"
        out[canonicalize_name(req.name)] = spec.version
    return out


def excludes(requires_python: str | None, version: Version) -> bool:
    """Does a Requires-Python field exclude `version`? (A missing field admits every version.)"""
    return requires_python is not None and not SpecifierSet(requires_python).contains(version, prereleases=True)


def test_lowest_supported_is_debian12():
    assert lowest_supported() == Version("3.11.2")


def test_excludes_catches_the_pin_that_broke_debian12():
    """The check can fail: soupsieve 4.1.4's own field excludes 3.11.2, its replacement 2.10's does not."""
    assert excludes(">=3.11.5", Version("3.11.2"))
    assert not excludes(">=3.10", Version("3.11.2"))
    assert excludes(">=3.9,<3.13", HIGHEST)
    assert not excludes(None, Version("3.11.2"))


PINS = pins()


@pytest.mark.parametrize("name", sorted(PINS))
def test_pin_admits_every_supported_python(name):
    try:
        dist = md.distribution(name)
    except md.PackageNotFoundError:
        pytest.fail(f"{name}=={PINS[name]} is pinned but not installed: pip install -r requirements.txt")
    assert dist.version == PINS[name], (f"{name} {dist.version} is installed, {PINS[name]} is pinned: "
                                        "pip install -r requirements.txt")
    rp = dist.metadata.get("Requires-Python")
    low = lowest_supported()
    assert not excludes(rp, low), (f"{name}=={PINS[name]} has Requires-Python {rp!r}, excluding Python {low}: "
                                   f"pin an older {name}, e.g. with 'bash .ci/pins' (which resolves for {low})")
    assert not excludes(rp, HIGHEST), f"{name}=={PINS[name]} has Requires-Python {rp!r}, excluding Python {HIGHEST}"


def test_the_library_itself_is_installed_last():
    lines = [x for x in (ROOT / "requirements.txt").read_text().splitlines() if x.strip() and not x.startswith("#")]
    assert lines[-1] == "-e ."


def test_direct_needs_are_pinned():
    """Every requirement of requirements.in has its pin in requirements.txt (run 'bash .ci/pins' after editing it)."""
    names = []
    for line in (ROOT / "requirements.in").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line and not line.startswith("-"):
            names.append(canonicalize_name(Requirement(line).name))
    assert names and not [n for n in names if n not in PINS]
    for n in ("dask", "distributed", "uv"):
        assert n in names


def test_scripts_and_readme_state_the_same_range():
    low = str(lowest_supported())
    assert re.search(rf'^LOWEST={re.escape(low)}$', (ROOT / ".ci" / "pins").read_text(), re.MULTILINE)
    build = (ROOT / ".ci" / "build").read_text()
    assert f"({', '.join(low.split('.'))}) <= sys.version_info[:3]" in build
    assert "sys.version_info[:2] <= (3, 13)" in build
    readme = (ROOT / "README.md").read_text()
    assert f"Python {low} through 3.13" in readme


def _fake_python(tmp_path: Path, name: str, version: str) -> None:
    """A stand-in interpreter that reports `version` and fails the range check as that version would."""
    major, minor, micro = (int(x) for x in version.split("."))
    ok = (3, 11, 2) <= (major, minor, micro) and (major, minor) <= (3, 13)
    script = tmp_path / name
    script.write_text(f'#!/bin/sh\n[ "$1" = -V ] && {{ echo "Python {version}"; exit 0; }}\nexit {0 if ok else 1}\n')
    script.chmod(0o755)


def _tools(tmp_path: Path) -> str:
    """A directory with only the tools .ci/build needs before it picks a Python (no real Python in it)."""
    tools = tmp_path / "tools"
    tools.mkdir(exist_ok=True)
    for tool in ("cat", "dirname"):
        if not (tools / tool).exists():
            (tools / tool).symlink_to(shutil.which(tool))
    return str(tools)


def _which_python(path: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([shutil.which("bash"), str(ROOT / ".ci" / "build"), "--which-python"], check=False,
                          capture_output=True, text=True,
                          env={"PATH": path, "HOME": os.environ.get("HOME", "/tmp"), **env},
                          preexec_fn=cpu_limited(30, grace=5))


def test_build_names_the_supported_versions_when_none_fits(tmp_path):
    _fake_python(tmp_path, "python3.11", "3.11.1")
    _fake_python(tmp_path, "python3", "3.10.12")
    res = _which_python(f"{tmp_path}:{_tools(tmp_path)}")
    assert res.returncode == 1, res
    assert "python3.11 is Python 3.11.1" in res.stderr and "python3 is Python 3.10.12" in res.stderr
    assert "3.11.2 or newer, up to 3.13" in res.stderr and "apt-get install python3.11 python3.11-venv" in res.stderr


def test_build_prefers_python311_and_skips_unsupported(tmp_path):
    _fake_python(tmp_path, "python3.11", "3.11.1")  # too old (below Debian 12's 3.11.2): passed over
    _fake_python(tmp_path, "python3.12", "3.12.3")
    path = f"{tmp_path}:{_tools(tmp_path)}"
    assert _which_python(path).stdout.strip() == "python3.12"
    _fake_python(tmp_path, "python3.11", "3.11.2")
    assert _which_python(path).stdout.strip() == "python3.11"
    res = _which_python(path, PYTHON=str(tmp_path / "python3.11"))
    assert res.stdout.strip() == str(tmp_path / "python3.11")
