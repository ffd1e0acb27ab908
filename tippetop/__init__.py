"""tippetop: the equations, potential and estimates of Rauch-Wojciechowski and Rutstam,
*Dynamics of an Inverting Tippe Top*, SIGMA 10 (2014) 017, as a small typed library.

Modules (data flows downwards; nothing imports a module below it in this list):
model, motion -> integrator, integrals -> dynamics -> potential, vector_model, rolling -> minimum, period, oscillation -> atlas
-> plotting -> widgets (tests/test_layers.py checks it; symbolic stands apart, beside model).
"""

from . import atlas  # noqa: F401  (sweeps; its generic names stay in tippetop.atlas)
from .checks import *
from .dynamics import *
from .integrals import *
from .minimum import *
from .model import *
from .oscillation import *
from .period import *
from .plotting.oscillation import figure3  # noqa: F401
from .potential import *
from .rolling import *
from .vector_model import *

__version__ = "0.1.0"
