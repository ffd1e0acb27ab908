"""tippetop: the equations, potential and estimates of Rauch-Wojciechowski and Rutstam,
*Dynamics of an Inverting Tippe Top*, SIGMA 10 (2014) 017, as a small typed library.

Its modules form layers and data flows one way: a module imports only modules of its own layer or
a lower one, so the equations never depend on a figure. The layers, lowest first (``_LAYERS`` is
the table a test enforces):

validate, model, motion, checks, ledger, datafile, symbolic, _numba_cache -> integrator, integrals,
notebook, runs -> dynamics -> mett, vector_model, rolling, engine -> minimum, period, oscillation,
diagnostics, cache -> atlas, laws -> plotting -> widgets
"""

from . import _numba_cache

_numba_cache.ensure_numba_cache()  # before the first compiled function is defined: a read-only install imports

from .checks import *
from .diagnostics import *
from .dynamics import *
from .integrals import *
from .mett import *
from .minimum import *
from .model import *
from .oscillation import *
from .period import *
from .rolling import *
from .vector_model import *

__version__ = "0.1.0"

#: the package's layers, lowest first: each module or subpackage may import its own layer or a lower one
_LAYERS = (
    ("validate", "model", "motion", "checks", "ledger", "datafile", "symbolic", "_numba_cache"),
    ("integrator", "integrals", "notebook", "runs"),  # notebook reads the integrator's numba cache
    ("dynamics",),
    ("mett", "vector_model", "rolling", "engine"),
    ("minimum", "period", "oscillation", "diagnostics", "cache"),
    ("atlas", "laws"),
    ("plotting",),
    ("widgets",),
)

# loaded on first use, so that ``import tippetop`` loads neither matplotlib nor joblib
_LAZY = {"atlas": ("tippetop.atlas", None), "laws": ("tippetop.laws", None),
         "figure3": ("tippetop.plotting.oscillation", "figure3")}


def __getattr__(name: str):
    """``tippetop.atlas`` (the sweeps module), ``tippetop.laws`` (the friction laws' runs and scans) and
    ``tippetop.figure3`` (Fig. 3), imported on first use."""
    if name not in _LAZY:
        raise AttributeError(f"module 'tippetop' has no attribute {name!r}")
    import importlib

    module, attr = _LAZY[name]
    value = importlib.import_module(module)
    value = value if attr is None else getattr(value, attr)
    globals()[name] = value
    return value
