"""The CPU-time limit the tests put on their child processes (tests/cpu_limit.py): a child that computes
past its limit is killed by the kernel, one within it exits normally, and a bad limit is refused by name.

Each child spins on its own CPU clock (``time.process_time``) and stops by itself after a bounded amount of
CPU, so nothing here depends on wall time: a child that the limit did not stop exits 0 and fails the test.
"""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import pytest
from cpu_limit import cpu_limited

#: a child that spins until it has used argv[1] CPU seconds, then exits 0; with argv[2] == "ignore" it
#: ignores SIGXCPU (so only the hard limit's SIGKILL stops it)
SPIN = """
import signal, sys, time
if sys.argv[2] == "ignore":
    signal.signal(signal.SIGXCPU, signal.SIG_IGN)
end = float(sys.argv[1])
while time.process_time() < end:
    pass
"""


def _spin(cpu_seconds: float, preexec_fn, ignore_sigxcpu: bool = False) -> subprocess.CompletedProcess:
    args = [sys.executable, "-I", "-S", "-c", SPIN, str(cpu_seconds), "ignore" if ignore_sigxcpu else "default"]
    return subprocess.run(args, capture_output=True, text=True, check=False, preexec_fn=preexec_fn)


def test_a_child_spinning_past_its_limit_is_killed_by_sigxcpu():
    done = _spin(20.0, cpu_limited(1))
    assert done.returncode == -signal.SIGXCPU, (done.returncode, done.stderr[-500:])


def test_a_child_that_ignores_sigxcpu_is_killed_at_the_hard_limit():
    done = _spin(20.0, cpu_limited(1, grace=1), ignore_sigxcpu=True)
    assert done.returncode == -signal.SIGKILL, (done.returncode, done.stderr[-500:])


def test_a_process_that_limits_itself_is_killed_by_sigxcpu():
    """limit_cpu, called in the process itself (as a forked worker does), stops it at its limit."""
    code = f"import sys; sys.path.insert(0, {str(Path(__file__).resolve().parent)!r}); "\
           "from cpu_limit import limit_cpu; limit_cpu(1); exec(sys.argv[3])"
    done = subprocess.run([sys.executable, "-I", "-S", "-c", code, "20.0", "default", SPIN], capture_output=True,
                          text=True, check=False)
    assert done.returncode == -signal.SIGXCPU, (done.returncode, done.stderr[-500:])


def test_a_child_within_its_limit_exits_normally():
    done = _spin(0.2, cpu_limited(1))
    assert done.returncode == 0, (done.returncode, done.stderr[-500:])


def test_the_limit_is_the_one_asked_for():
    """The soft and hard limits the child sees are ``seconds`` and ``seconds + grace``."""
    code = "import resource; print(*resource.getrlimit(resource.RLIMIT_CPU))"
    for seconds, grace, expected in ((30, 5, "30 35"), (30, 1, "30 31"), (900, 0, "900 900")):
        done = subprocess.run([sys.executable, "-I", "-S", "-c", code], capture_output=True, text=True, check=True,
                              preexec_fn=cpu_limited(seconds, grace=grace))
        assert done.stdout.split() == expected.split(), (seconds, grace, done.stdout)


@pytest.mark.parametrize(("kwargs", "name"), [({"seconds": 0}, "seconds"), ({"seconds": 1.5}, "seconds"),
                                              ({"seconds": True}, "seconds"), ({"seconds": "1"}, "seconds"),
                                              ({"seconds": 1, "grace": -1}, "grace"),
                                              ({"seconds": 1, "grace": 0.5}, "grace")])
def test_a_bad_limit_is_refused_by_name_before_any_child_starts(kwargs, name):
    """Refused in the parent (limit_cpu shares the check; it is not called here, where it would limit pytest)."""
    with pytest.raises(ValueError, match=rf"^{name} must be an integer >= \d .*; got {name}="):
        cpu_limited(**kwargs)
