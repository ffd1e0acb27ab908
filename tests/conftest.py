"""Session fixtures shared by the test files: the paper's two tops and the two Fig. 3 runs."""

from __future__ import annotations

import pytest

import tippetop as tt


@pytest.fixture(scope="session")
def ex1() -> tt.TippeTop:
    """Example 1's top (Section 6)."""
    return tt.TippeTop.example1()


@pytest.fixture(scope="session")
def cohen() -> tt.TippeTop:
    """Cohen's top."""
    return tt.TippeTop.cohen()


@pytest.fixture(scope="session")
def fig3_runs() -> tuple[tt.Trajectory, tt.Trajectory]:
    """The two runs of Fig. 3 (Example 1 at 155 rad/s, Cohen at 100 rad/s; mu 0.3, theta(0) 0.1 rad)."""
    from tippetop.oscillation import figure3_runs

    return figure3_runs()
