"""The top-level namespace: every public name of the star-imported modules reaches tippetop
unshadowed (two modules may export the same name only if it is the same object)."""

import importlib

import tippetop

MODULES = ["checks", "dynamics", "integrals", "mett", "minimum", "model", "oscillation", "period", "rolling",
           "vector_model"]


def test_no_public_name_is_shadowed():
    owner: dict[str, tuple[str, object]] = {}
    clashes = []
    for name in MODULES:
        mod = importlib.import_module(f"tippetop.{name}")
        for public in mod.__all__:
            obj = getattr(mod, public)
            if public in owner and owner[public][1] is not obj:
                clashes.append((public, owner[public][0], name))
            owner.setdefault(public, (name, obj))
    assert clashes == []
    for public, (_, obj) in owner.items():
        assert getattr(tippetop, public) is obj, public


def test_issue_names_exist():
    for name in ["TippeTop", "simulate", "Trajectory", "SimulationError", "potential", "rational_potential", "z_min",
                 "turning_points", "boundary_values", "delta_minus", "delta_plus", "nutation_period", "T_max", "T_upp",
                 "figure3", "simulate_vector", "simulate_rolling", "jellett", "routh", "energy", "modified_energy"]:
        assert callable(getattr(tippetop, name)), name
