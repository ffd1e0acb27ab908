"""The Dormand-Prince 8(5,3) Runge-Kutta method (DOP853) as data: its Butcher tableau, the two
embedded error estimators and the 7th-order dense output, in a frozen record, :data:`DOP853`.

Source: E. Hairer, S. P. Norsett and G. Wanner, *Solving Ordinary Differential Equations I: Nonstiff
Problems*, 2nd rev. ed., Springer (1993), Chapter II (embedded methods of high order, dense output, and
the code DOP853 with its error estimator of orders "5 and 3" and dense output of order 7, Section II.10),
with the coefficients as published in the authors' Fortran code ``dop853.f`` that accompanies the book. The
decimal strings below are those of ``dop853.f`` digit for digit (30 significant digits; SciPy's
``scipy.integrate._ivp.dop853_coefficients`` transcribes the same strings), so every float here is
the double nearest to the published value and equals SciPy's array bit for bit
(the test suite checks it, together with the order conditions).

Layout (0-based stage indices, as SciPy's ``DOP853`` solver uses them):

- ``C`` (16,): the nodes; stages 0-11 make the step, stage 12 is the first stage of the next step
  (evaluated at the new point, "first same as last"), stages 13-15 serve only the dense output;
- ``A`` (16, 16): the strictly lower-triangular stage matrix, row i giving stage i;
- ``B`` (12,): the 8th-order weights (``B == A[12, :12]``);
- ``E3``, ``E5`` (13,): the two error estimators (weights minus an embedded 3rd-order and
  5th-order formula), combined into an error of order 7 (``error_estimator_order``);
- ``D`` (4, 16): the last four coefficient rows of the order-7 interpolant (the first three are
  made from the step's differences, as in ``dop853.f``'s ``contd8``).

:mod:`tippetop.dynamics` builds its compiled integrator from this record; nothing here depends on a
private SciPy module.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numba
import numpy as np
from numpy.typing import NDArray

from . import motion as _motion
from .motion import (
    COULOMB,
    EVENT_CONTACT,
    POLE,
    VISCOUS,
    coulomb_rhs,
    euler_from_pole,
    event_nb,
    normal_force_nb,
    pole_rhs,
    state_event_nb,
    viscous_rhs,
)

__all__ = ["DOP853", "RungeKuttaTableau"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RungeKuttaTableau:
    """An explicit embedded Runge-Kutta method with dense output, as read-only arrays.

    Parameters
    ----------
    A : numpy.ndarray
        Stage matrix, shape ``(n_stages_extended, n_stages_extended)``, strictly lower triangular.
    B : numpy.ndarray
        Weights of the propagated solution, shape ``(n_stages,)``.
    C : numpy.ndarray
        Nodes, shape ``(n_stages_extended,)``; ``C[i] == A[i].sum()``.
    E3 : numpy.ndarray
        3rd-order error estimator weights, shape ``(n_stages + 1,)``.
    E5 : numpy.ndarray
        5th-order error estimator weights, shape ``(n_stages + 1,)``.
    D : numpy.ndarray
        Dense-output coefficients, shape ``(interpolator_power - 3, n_stages_extended)``.
    order : int
        Order of the propagated solution (8).
    error_estimator_order : int
        Order of the combined error estimate (7), which sets the step-size exponent -1/8.
    n_stages : int
        Stages of one step (12), not counting the first-same-as-last stage.
    n_stages_extended : int
        Stages including the first-same-as-last one and the dense-output ones (16).
    interpolator_power : int
        Degree of the dense-output polynomial (7).
    source : str
        Where the coefficients were published.

    Raises
    ------
    ValueError
        An array is not float64, of the shape above, or is writeable.
    """

    A: FloatArray
    B: FloatArray
    C: FloatArray
    E3: FloatArray
    E5: FloatArray
    D: FloatArray
    order: int
    error_estimator_order: int
    n_stages: int
    n_stages_extended: int
    interpolator_power: int
    source: str

    def __post_init__(self) -> None:
        s, x = self.n_stages, self.n_stages_extended
        shapes = {"A": (x, x), "B": (s,), "C": (x,), "E3": (s + 1,), "E5": (s + 1,),
                  "D": (self.interpolator_power - 3, x)}
        for name, shape in shapes.items():
            arr = getattr(self, name)
            if not isinstance(arr, np.ndarray) or arr.shape != shape or arr.dtype != np.float64:
                raise ValueError(f"{name} must be a float64 array of shape {shape}, got "
                                 f"{getattr(arr, 'dtype', type(arr).__name__)} {getattr(arr, 'shape', '')}")
            if arr.flags.writeable:
                raise ValueError(f"{name} must be read-only (the tableau is shared by every run)")


# ------------------------------------------------------------------------------ the published data
# dop853.f, subroutine dp86co: c2..c16, a21..a1615, b1..b12, bhh1..bhh3, er1..er12, d41..d716.
_C = (
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
    0.1,
    0.2,
    0.777777777777777777777777777778,
)

# A[i, j] by stage i (0-based); absent entries are zero.
_A_ROWS = {
    1: {
        0: 5.26001519587677318785587544488e-2,
    },
    2: {
        0: 1.97250569845378994544595329183e-2,
        1: 5.91751709536136983633785987549e-2,
    },
    3: {
        0: 2.95875854768068491816892993775e-2,
        2: 8.87627564304205475450678981324e-2,
    },
    4: {
        0: 2.41365134159266685502369798665e-1,
        2: -8.84549479328286085344864962717e-1,
        3: 9.24834003261792003115737966543e-1,
    },
    5: {
        0: 3.7037037037037037037037037037e-2,
        3: 1.70828608729473871279604482173e-1,
        4: 1.25467687566822425016691814123e-1,
    },
    6: {
        0: 3.7109375e-2,
        3: 1.70252211019544039314978060272e-1,
        4: 6.02165389804559606850219397283e-2,
        5: -1.7578125e-2,
    },
    7: {
        0: 3.70920001185047927108779319836e-2,
        3: 1.70383925712239993810214054705e-1,
        4: 1.07262030446373284651809199168e-1,
        5: -1.53194377486244017527936158236e-2,
        6: 8.27378916381402288758473766002e-3,
    },
    8: {
        0: 6.24110958716075717114429577812e-1,
        3: -3.36089262944694129406857109825,
        4: -8.68219346841726006818189891453e-1,
        5: 2.75920996994467083049415600797e1,
        6: 2.01540675504778934086186788979e1,
        7: -4.34898841810699588477366255144e1,
    },
    9: {
        0: 4.77662536438264365890433908527e-1,
        3: -2.48811461997166764192642586468,
        4: -5.90290826836842996371446475743e-1,
        5: 2.12300514481811942347288949897e1,
        6: 1.52792336328824235832596922938e1,
        7: -3.32882109689848629194453265587e1,
        8: -2.03312017085086261358222928593e-2,
    },
    10: {
        0: -9.3714243008598732571704021658e-1,
        3: 5.18637242884406370830023853209,
        4: 1.09143734899672957818500254654,
        5: -8.14978701074692612513997267357,
        6: -1.85200656599969598641566180701e1,
        7: 2.27394870993505042818970056734e1,
        8: 2.49360555267965238987089396762,
        9: -3.0467644718982195003823669022,
    },
    11: {
        0: 2.27331014751653820792359768449,
        3: -1.05344954667372501984066689879e1,
        4: -2.00087205822486249909675718444,
        5: -1.79589318631187989172765950534e1,
        6: 2.79488845294199600508499808837e1,
        7: -2.85899827713502369474065508674,
        8: -8.87285693353062954433549289258,
        9: 1.23605671757943030647266201528e1,
        10: 6.43392746015763530355970484046e-1,
    },
    12: {
        0: 5.42937341165687622380535766363e-2,
        5: 4.45031289275240888144113950566,
        6: 1.89151789931450038304281599044,
        7: -5.8012039600105847814672114227,
        8: 3.1116436695781989440891606237e-1,
        9: -1.52160949662516078556178806805e-1,
        10: 2.01365400804030348374776537501e-1,
        11: 4.47106157277725905176885569043e-2,
    },
    13: {
        0: 5.61675022830479523392909219681e-2,
        6: 2.53500210216624811088794765333e-1,
        7: -2.46239037470802489917441475441e-1,
        8: -1.24191423263816360469010140626e-1,
        9: 1.5329179827876569731206322685e-1,
        10: 8.20105229563468988491666602057e-3,
        11: 7.56789766054569976138603589584e-3,
        12: -8.298e-3,
    },
    14: {
        0: 3.18346481635021405060768473261e-2,
        5: 2.83009096723667755288322961402e-2,
        6: 5.35419883074385676223797384372e-2,
        7: -5.49237485713909884646569340306e-2,
        10: -1.08347328697249322858509316994e-4,
        11: 3.82571090835658412954920192323e-4,
        12: -3.40465008687404560802977114492e-4,
        13: 1.41312443674632500278074618366e-1,
    },
    15: {
        0: -4.28896301583791923408573538692e-1,
        5: -4.69762141536116384314449447206,
        6: 7.68342119606259904184240953878,
        7: 4.06898981839711007970213554331,
        8: 3.56727187455281109270669543021e-1,
        12: -1.39902416515901462129418009734e-3,
        13: 2.9475147891527723389556272149,
        14: -9.15095847217987001081870187138,
    },
}

# the 3rd-order embedded weights bhh (E3 = B - bhh on stages 0, 8, 11)
_BHH = {
    0: 0.244094488188976377952755905512,
    8: 0.733846688281611857341361741547,
    11: 0.220588235294117647058823529412e-1,
}

# the 5th-order error estimator er1..er12 (0-based)
_E5 = {
    0: 0.1312004499419488073250102996e-1,
    5: -0.1225156446376204440720569753e+1,
    6: -0.4957589496572501915214079952,
    7: 0.1664377182454986536961530415e+1,
    8: -0.3503288487499736816886487290,
    9: 0.3341791187130174790297318841,
    10: 0.8192320648511571246570742613e-1,
    11: -0.2235530786388629525884427845e-1,
}

# dense output: D[k, j] = d(k+4)(j+1) of dop853.f
_D_ROWS = {
    0: {
        0: -0.84289382761090128651353491142e+1,
        5: 0.56671495351937776962531783590,
        6: -0.30689499459498916912797304727e+1,
        7: 0.23846676565120698287728149680e+1,
        8: 0.21170345824450282767155149946e+1,
        9: -0.87139158377797299206789907490,
        10: 0.22404374302607882758541771650e+1,
        11: 0.63157877876946881815570249290,
        12: -0.88990336451333310820698117400e-1,
        13: 0.18148505520854727256656404962e+2,
        14: -0.91946323924783554000451984436e+1,
        15: -0.44360363875948939664310572000e+1,
    },
    1: {
        0: 0.10427508642579134603413151009e+2,
        5: 0.24228349177525818288430175319e+3,
        6: 0.16520045171727028198505394887e+3,
        7: -0.37454675472269020279518312152e+3,
        8: -0.22113666853125306036270938578e+2,
        9: 0.77334326684722638389603898808e+1,
        10: -0.30674084731089398182061213626e+2,
        11: -0.93321305264302278729567221706e+1,
        12: 0.15697238121770843886131091075e+2,
        13: -0.31139403219565177677282850411e+2,
        14: -0.93529243588444783865713862664e+1,
        15: 0.35816841486394083752465898540e+2,
    },
    2: {
        0: 0.19985053242002433820987653617e+2,
        5: -0.38703730874935176555105901742e+3,
        6: -0.18917813819516756882830838328e+3,
        7: 0.52780815920542364900561016686e+3,
        8: -0.11573902539959630126141871134e+2,
        9: 0.68812326946963000169666922661e+1,
        10: -0.10006050966910838403183860980e+1,
        11: 0.77771377980534432092869265740,
        12: -0.27782057523535084065932004339e+1,
        13: -0.60196695231264120758267380846e+2,
        14: 0.84320405506677161018159903784e+2,
        15: 0.11992291136182789328035130030e+2,
    },
    3: {
        0: -0.25693933462703749003312586129e+2,
        5: -0.15418974869023643374053993627e+3,
        6: -0.23152937917604549567536039109e+3,
        7: 0.35763911791061412378285349910e+3,
        8: 0.93405324183624310003907691704e+2,
        9: -0.37458323136451633156875139351e+2,
        10: 0.10409964950896230045147246184e+3,
        11: 0.29840293426660503123344363579e+2,
        12: -0.43533456590011143754432175058e+2,
        13: 0.96324553959188282948394950600e+2,
        14: -0.39177261675615439165231486172e+2,
        15: -0.14972683625798562581422125276e+3,
    },
}


def _frozen(a: FloatArray) -> FloatArray:
    a = np.ascontiguousarray(a, dtype=np.float64)
    a.flags.writeable = False
    return a


def _dop853() -> RungeKuttaTableau:
    n_stages, n_ext, power = 12, 16, 7
    A = np.zeros((n_ext, n_ext))
    for i, row in _A_ROWS.items():
        for j, value in row.items():
            A[i, j] = value
    B = A[n_stages, :n_stages].copy()
    E3 = np.zeros(n_stages + 1)
    E3[:-1] = B
    for j, value in _BHH.items():
        E3[j] -= value
    E5 = np.zeros(n_stages + 1)
    for j, value in _E5.items():
        E5[j] = value
    D = np.zeros((power - 3, n_ext))
    for k, row in _D_ROWS.items():
        for j, value in row.items():
            D[k, j] = value
    return RungeKuttaTableau(
        A=_frozen(A), B=_frozen(B), C=_frozen(np.array(_C)), E3=_frozen(E3), E5=_frozen(E5), D=_frozen(D),
        order=8, error_estimator_order=7, n_stages=n_stages, n_stages_extended=n_ext, interpolator_power=power,
        source="Hairer, Norsett & Wanner, Solving Ordinary Differential Equations I, 2nd ed. (Springer 1993), "
               "Sec. II.10; coefficients of the authors' code dop853.f",
    )


DOP853: RungeKuttaTableau = _dop853()
"""Dormand-Prince 8(5,3): order 8, error estimate of order 7, dense output of degree 7, 12 stages (16 with
the first-same-as-last and dense-output stages). The tableau :func:`tippetop.simulate` integrates with."""


# ------------------------------------------------------------------------ the compiled integrator
# Small compiled kernels and one short loop, :func:`run`: SciPy's DOP853 algorithm (initial
# step, error norm, step-size control, 7th-order dense output, events located on the dense output)
# on the top's equations of :mod:`tippetop.motion`, whose friction law is an integer code (so no
# function is passed to compiled code and numba's on-disk cache holds in fresh processes).
# Events are data: arrays of event codes (:func:`tippetop.motion.event_nb`), directions (-1, 0, 1,
# as SciPy's ``find_active_events``); every event is terminal (a stick-slip switch is a restart).

_N = 7
_SAFETY, _MIN_FACTOR, _MAX_FACTOR, _ERR_EXP = 0.9, 0.2, 10.0, -1.0 / 8.0
#: step-size controllers of :func:`run`: ``STANDARD``, SciPy's rule for the next step after an accepted
#: one, h * min(10, 0.9 err^(-1/8)); ``PI``, Gustafsson's proportional-integral rule
#: h * min(10, 0.9 err^(-0.7/8) max(err_prev, 1e-4)^(0.4/8)) with err_prev the error norm of the last
#: accepted step (Hairer and Wanner, Solving Ordinary Differential Equations II, Section IV.2, the
#: coefficients alpha = 0.7/k and beta = 0.4/k recommended there, k = 8 for this error estimate; the
#: floor 1e-4 and its start value are their DOPRI5's FACOLD). After a rejection both use SciPy's rule.
STANDARD, PI = 0, 1
CONTROLLERS = {"standard": STANDARD, "pi": PI}
_PI_ALPHA, _PI_BETA, _PI_FLOOR = 0.7 / 8.0, 0.4 / 8.0, 1e-4
_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}
# The kernels of every step are inlined into the loop at numba IR level (a compiled call costs about
# 25 ns). Compile time grows with every inlined copy of the right-hand side, so the loop holds one: the
# step's stages and the dense-output stages share one call of the law's stages (:func:`_stages_for`,
# which inlines that law's right-hand side only, :func:`tippetop.motion.viscous_rhs`). What runs once per run or
# once per event calls it through :func:`rhs_once` and :func:`event_once` (below). The loop is compiled
# once per friction law, on first use (see integrate), with the law a constant of its closure (:func:`_loop`),
# so numba folds every branch on the law before it types the loop: a viscous run types and compiles no
# Coulomb or polar-chart code (a law argument made a compile-time constant by numba.literally is folded
# by LLVM only after numba has typed, and compiled the callees of, every branch; benchmarks/bench_simulate.py
# prints what a first run costs).
_KERNEL = _JIT | {"inline": "always"}

#: status codes of :func:`run` (an event stop is ``EVENT``, with the index of the event; NO_CONTACT:
#: g_n <= 0 at the start, or not a number, and no step was taken)
OK, EVENT, TOO_SMALL, TOO_MANY, NONFINITE, NO_CONTACT = 0, 1, 3, 4, 5, 6
_N_STAGES, _N_EXT = 12, 16  # DOP853.n_stages, DOP853.n_stages_extended, as compile-time constants


def _compiled(f, suffix: object):
    """``f``, a closure, compiled by numba under a qualified name of its own, ``<name>_<suffix>``: numba
    names a compiled function's symbols by its qualified name and a counter of the process that compiled
    it, so two closures of one name, compiled in two processes and loaded from the cache into a third,
    could share a symbol (seen: the second one returned an array without its type, a SystemError)."""
    f.__qualname__ = f"{f.__qualname__}_{suffix}"
    return numba.njit(**_JIT)(f)


# The right-hand side and the events as compiled calls, for what runs once per run or once per event:
# every inlined copy is compiled again, seconds each in a first run. One compiled call per law, chosen by
# a branch that folds away where the law is a constant (in the loop), so each compiles one law's code.
def _once(law: int):
    """(f(y), an event's value) under the law ``law`` as two compiled calls: closures with the law as
    their constant and qualified names of their own (:func:`_compiled`)."""

    def rhs(p, y, out):  # pragma: no cover - compiled
        if law == COULOMB:  # folded before the callee is inlined (tippetop.motion.viscous_rhs)
            return coulomb_rhs(p, y, out)
        if law == POLE:
            return pole_rhs(p, y, out)
        return viscous_rhs(p, y, out)

    def event(code, p, y):  # pragma: no cover - compiled
        return event_nb(code, law, p, y)

    return _compiled(rhs, law), _compiled(event, law)


(_rhs_viscous, _event_viscous), (_rhs_coulomb, _event_coulomb), (_rhs_pole, _event_pole) = (
    _once(law) for law in (VISCOUS, COULOMB, POLE))


@numba.njit(**_KERNEL)
def rhs_once(law, p, y, out):  # pragma: no cover - compiled
    """:func:`tippetop.motion.rhs_nb` as a compiled call, one per law (the branch on the law folds away
    before typing where the law is a constant, so that a viscous run compiles no other law's)."""
    if law == COULOMB:
        return _rhs_coulomb(p, y, out)
    if law == POLE:
        return _rhs_pole(p, y, out)
    return _rhs_viscous(p, y, out)


@numba.njit(**_KERNEL)
def event_once(code, law, p, y):  # pragma: no cover - compiled
    """:func:`tippetop.motion.event_nb` as a compiled call, one per law (as :func:`rhs_once`)."""
    if law == COULOMB:
        return _event_coulomb(code, p, y)
    if law == POLE:
        return _event_pole(code, p, y)
    return _event_viscous(code, p, y)


@numba.njit(**_KERNEL)
def initial_step(law, p, y, f, t_end, rtol, atol):  # pragma: no cover - compiled
    """SciPy's ``select_initial_step`` for order 8 (one extra right-hand side evaluation)."""
    scale = np.empty(_N)
    ytmp = np.empty(_N)
    ybuf = np.empty(_N)
    d0 = 0.0
    d1 = 0.0
    for j in range(_N):
        scale[j] = atol + abs(y[j]) * rtol
        d0 += (y[j] / scale[j]) ** 2
        d1 += (f[j] / scale[j]) ** 2
    d0 = math.sqrt(d0 / _N)
    d1 = math.sqrt(d1 / _N)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_end)
    for j in range(_N):
        ytmp[j] = y[j] + h0 * f[j]
    rhs_once(law, p, ytmp, ybuf)
    d2 = 0.0
    for j in range(_N):
        d2 += ((ybuf[j] - f[j]) / scale[j]) ** 2
    d2 = math.sqrt(d2 / _N) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 9.0)
    h_abs = min(100 * h0, h1, t_end)
    if not (h_abs > 0.0 and math.isfinite(h_abs)):  # degenerate scales (e.g. atol ~ 1e-300)
        h_abs = min(1e-6, t_end)
    return h_abs


def _stages_for(law: int):
    """The step's stages for the law ``law``, :func:`stages` below, an inlined kernel per law: a closure
    with the law its constant, which calls the law's own right-hand side under a branch on it that numba
    folds before it inlines the callee (:func:`tippetop.motion.viscous_rhs`), so that a law's loop
    inlines no other law's code. Its only closure variable is the law: numba keys a closure's cache by
    its variables' pickled bytes, and a compiled function pickles differently in every process, so a
    closure over one would be compiled again in each (qualified name ``stages_<law>``, as
    :func:`_compiled`)."""

    def stages(p, y, h, A, K, first, last, ytmp):  # pragma: no cover - compiled
        """Stages ``first`` to ``last - 1`` into the rows of ``K`` (K[0] holds f(y)); returns g_n at the
        last one (for the step's stages, at y_new: the value of the contact event there).

        Each component's sum runs over the stages q in increasing order, as SciPy's ``K[:s].T @ A[s, :s]``
        reads; the loop over q is outside the loop over the components, so that the seven sums are
        independent chains the processor runs side by side, and the zero entries of A are skipped
        (adding a zero product changes no sum)."""
        gn = 0.0
        for s in range(first, last):
            s0 = s1 = s2 = s3 = s4 = s5 = s6 = 0.0
            for q in range(s):
                a = A[s, q]
                if a != 0.0:
                    s0 += K[q, 0] * a
                    s1 += K[q, 1] * a
                    s2 += K[q, 2] * a
                    s3 += K[q, 3] * a
                    s4 += K[q, 4] * a
                    s5 += K[q, 5] * a
                    s6 += K[q, 6] * a
            ytmp[0] = y[0] + s0 * h
            ytmp[1] = y[1] + s1 * h
            ytmp[2] = y[2] + s2 * h
            ytmp[3] = y[3] + s3 * h
            ytmp[4] = y[4] + s4 * h
            ytmp[5] = y[5] + s5 * h
            ytmp[6] = y[6] + s6 * h
            if law == COULOMB:
                gn = coulomb_rhs(p, ytmp, K[s])
            elif law == POLE:
                gn = pole_rhs(p, ytmp, K[s])
            else:
                gn = viscous_rhs(p, ytmp, K[s])
        return gn

    stages.__qualname__ = f"stages_{law}"
    return numba.njit(**_KERNEL)(stages)


#: the stages of each law (:func:`_stages_for`), module globals for the loop (:func:`_loop`) to call under
#: a branch on its law, for the same reason
_stages_viscous, _stages_coulomb, _stages_pole = (_stages_for(law) for law in (VISCOUS, COULOMB, POLE))


@numba.njit(**_KERNEL)
def error_norm(K, y, y_new, h_abs, rtol, atol, E3, E5, acc):  # pragma: no cover - compiled
    """SciPy's DOP853 error norm of a step (the 5th- and 3rd-order estimators combined); ``acc`` (2, 7)
    is room for the two estimators."""
    a0 = a1 = a2 = a3 = a4 = a5 = a6 = 0.0  # the 5th-order estimator, in registers (see stages)
    b0 = b1 = b2 = b3 = b4 = b5 = b6 = 0.0  # the 3rd-order one
    for q in range(_N_STAGES + 1):
        w5, w3 = E5[q], E3[q]
        a0 += K[q, 0] * w5
        a1 += K[q, 1] * w5
        a2 += K[q, 2] * w5
        a3 += K[q, 3] * w5
        a4 += K[q, 4] * w5
        a5 += K[q, 5] * w5
        a6 += K[q, 6] * w5
        b0 += K[q, 0] * w3
        b1 += K[q, 1] * w3
        b2 += K[q, 2] * w3
        b3 += K[q, 3] * w3
        b4 += K[q, 4] * w3
        b5 += K[q, 5] * w3
        b6 += K[q, 6] * w3
    acc[0, 0], acc[0, 1], acc[0, 2], acc[0, 3], acc[0, 4], acc[0, 5], acc[0, 6] = a0, a1, a2, a3, a4, a5, a6
    acc[1, 0], acc[1, 1], acc[1, 2], acc[1, 3], acc[1, 4], acc[1, 5], acc[1, 6] = b0, b1, b2, b3, b4, b5, b6
    e5 = 0.0
    e3 = 0.0
    for j in range(_N):
        sc = atol + max(abs(y[j]), abs(y_new[j])) * rtol
        e5 += (acc[0, j] / sc) ** 2
        e3 += (acc[1, j] / sc) ** 2
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * _N)


@numba.njit(**_KERNEL)
def step_factor(err, rejected, controller, err_prev):  # pragma: no cover - compiled
    """(accepted, factor for the next step length) after a step with error norm ``err``, by the rule
    ``controller`` (STANDARD or PI; ``err_prev``: the error norm of the last accepted step)."""
    if err < 1.0:
        if err == 0.0:
            factor = _MAX_FACTOR
        elif controller == PI:
            factor = min(_MAX_FACTOR, _SAFETY * err ** -_PI_ALPHA * max(err_prev, _PI_FLOOR) ** _PI_BETA)
        else:
            factor = min(_MAX_FACTOR, _SAFETY * err**_ERR_EXP)
        if rejected:
            factor = min(1.0, factor)
        return True, factor
    if err >= 1.0:
        return False, max(_MIN_FACTOR, _SAFETY * err**_ERR_EXP)
    return False, _MIN_FACTOR  # NaN


@numba.njit(**_KERNEL)
def dense_coefficients(K, y, y_new, h, D, F, row):  # pragma: no cover - compiled
    """The step's 7th-order interpolant into F[row] (7, 7) (SciPy's ``DOP853._dense_output_impl``)
    from the stages in K, the dense-output stages 13-15 included; K[12] is f(y_new)."""
    n_fsal = _N_STAGES
    for j in range(_N):
        dy = y_new[j] - y[j]
        F[row, 0, j] = dy
        F[row, 1, j] = h * K[0, j] - dy
        F[row, 2, j] = 2 * dy - h * (K[n_fsal, j] + K[0, j])
    for r in range(4):  # sums over q in increasing order, zero entries skipped, in registers (see stages)
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = 0.0
        for q in range(_N_EXT):
            d = D[r, q]
            if d != 0.0:
                s0 += d * K[q, 0]
                s1 += d * K[q, 1]
                s2 += d * K[q, 2]
                s3 += d * K[q, 3]
                s4 += d * K[q, 4]
                s5 += d * K[q, 5]
                s6 += d * K[q, 6]
        F[row, 3 + r, 0] = h * s0
        F[row, 3 + r, 1] = h * s1
        F[row, 3 + r, 2] = h * s2
        F[row, 3 + r, 3] = h * s3
        F[row, 3 + r, 4] = h * s4
        F[row, 3 + r, 5] = h * s5
        F[row, 3 + r, 6] = h * s6


@numba.njit(**_KERNEL)
def dense_component(F, row, y_old, x, j):  # pragma: no cover - compiled
    """Component ``j`` of the DOP853 dense output at fraction x of the step whose coefficients are F[row]
    (SciPy's Dop853DenseOutput)."""
    o = 0.0
    for i in range(7):  # Horner in x and 1 - x alternately, from the highest coefficient row
        o += F[row, 6 - i, j]
        o *= x if i % 2 == 0 else 1.0 - x
    return o + y_old[j]


@numba.njit(**_KERNEL)
def dense_eval(F, row, y_old, x, out):  # pragma: no cover - compiled
    """DOP853 dense output at fraction x of the step whose coefficients are F[row] (SciPy's
    Dop853DenseOutput), a component at a time (:func:`dense_component`), which keeps the copies inlined
    into the loop short (a shorter first compile)."""
    for j in range(_N):
        out[j] = dense_component(F, row, y_old, x, j)


@numba.njit(**_JIT)
def dense_many(T0, H, Y0, F, tq, out):  # pragma: no cover - compiled
    """The states at the times ``tq`` (each in the interpolant's range) into ``out`` (7, m)."""
    n = T0.shape[0]
    buf = np.empty(_N)
    for i in range(tq.shape[0]):
        t = tq[i]
        k = np.searchsorted(T0, t, side="right") - 1
        k = min(max(k, 0), n - 1)
        dense_eval(F, k, Y0[k], (t - T0[k]) / H[k], buf)
        for j in range(_N):
            out[j, i] = buf[j]


#: max over x in [0, 1] of the factor x^a (1 - x)^b that multiplies row r of a step's interpolant in
#: :func:`dense_eval` (a = ceil((r + 1) / 2), b = floor((r + 1) / 2)): a^a b^b / (a + b)^(a + b)
_ROW_BOUND = (1.0, 1.0 / 4.0, 4.0 / 27.0, 1.0 / 16.0, 108.0 / 3125.0, 1.0 / 64.0, 6912.0 / 823543.0)


@numba.njit(**_KERNEL)
def cannot_cross(F, row, y_old, j, value):  # pragma: no cover - compiled
    """Whether component ``j`` of step ``row``'s interpolant stays on one side of ``value`` by more
    than :func:`dense_component` can err, so that a scan of the step finds no sign change: its distance
    from ``value`` where the step starts exceeds the largest change over the step that the coefficients
    allow (each row's largest factor, :data:`_ROW_BOUND`) plus a rounding allowance, 1e-14 times the
    sum of the magnitudes involved (the seven multiplications and additions of the evaluation and the
    subtraction err by at most about 16 float epsilons, 3.6e-15, times it)."""
    reach = 0.0
    scale = abs(y_old[j]) + abs(value)
    for r in range(7):
        c = abs(F[row, r, j])
        reach += c * _ROW_BOUND[r]
        scale += c
    return abs(y_old[j] - value) > reach + 1e-14 * scale


def _quantity_for(law: int):
    """Quantity ``kind`` at the state ``y`` under the law ``law``, a compiled call (as :func:`_once`): an
    Euler-angle state variable (index < 7; a polar-chart state is converted first) or, for 7, g_n."""

    def quantity(kind, p, y):  # pragma: no cover - compiled
        if kind < _N:
            if law == POLE:
                e = np.empty(_N)
                euler_from_pole(p, y, e)
                return e[kind]
            return y[kind]
        return normal_force_nb(law, p, y)

    return _compiled(quantity, law)


_quantity_viscous, _quantity_coulomb, _quantity_pole = (_quantity_for(law) for law in (VISCOUS, COULOMB, POLE))


@numba.njit(**_KERNEL)
def _quantity(kind, law, p, y):  # pragma: no cover - compiled
    """Quantity ``kind`` at the state ``y`` (:func:`_quantity_for`), one compiled call per law (the branch
    on the law folds away where the law is a constant, as in :func:`rhs_once`)."""
    if law == COULOMB:
        return _quantity_coulomb(kind, p, y)
    if law == POLE:
        return _quantity_pole(kind, p, y)
    return _quantity_viscous(kind, p, y)


@numba.njit(**_KERNEL)
def _quantity_at(component, kind, law, p, F, row, y_old, x, buf):  # pragma: no cover - compiled
    """Quantity ``kind`` (:func:`_quantity`) at fraction x of the step ``row`` of the dense output; where
    ``component`` is 1, the Euler-angle state variable ``kind`` from its own component of the interpolant
    (a seventh of the work)."""
    if component == 1:
        return dense_component(F, row, y_old, x, kind)
    dense_eval(F, row, y_old, x, buf)
    return _quantity(kind, law, p, buf)


def _root_finder(law: int | None):
    """:func:`roots` compiled for one kind of quantity, a constant of the closure (as :func:`_loop`):
    for ``law`` None it scans one component of the interpolant (an Euler-angle state variable), for a
    law the whole state under that law (g_n, or any quantity in the polar chart), so that a viscous
    run's first g_n scan compiles no other law's g_n.
    One scan loop with both branches inside it was several times slower than one with the component
    only (measured on a 200 s Coulomb run), though the other branch never ran. A state variable's scan
    passes over the steps where it cannot cross the level (:func:`cannot_cross`), which the scan would
    find free of sign changes."""

    component, law_code = (1, VISCOUS) if law is None else (0, law)

    def roots(kind, value, direction, p, T0, H, Y0, F, t_end, nsub):  # pragma: no cover - compiled
        """(times, upward) where quantity ``kind`` (a state index, or 7 for g_n) minus ``value`` changes
        sign in the direction ``direction`` (1 up, -1 down, 0 both) on the dense output; each step is
        scanned at ``nsub`` sub-intervals and each sign change bisected to float resolution in t;
        ``upward`` is 1 where the crossing is upwards, 0 where downwards."""
        cap = 64
        out = np.empty(cap)
        ups = np.empty(cap, dtype=np.int8)
        n_out = 0
        buf = np.empty(_N)
        eps4 = 4 * 2.220446049250313e-16
        for k in range(T0.shape[0]):
            h = H[k]
            xend = min(1.0, ((T0[k + 1] if k + 1 < T0.shape[0] else t_end) - T0[k]) / h)
            y_old = Y0[k]
            if component == 1 and cannot_cross(F, k, y_old, kind, value):
                continue
            fa = _quantity_at(component, kind, law_code, p, F, k, y_old, 0.0, buf) - value
            xa = 0.0
            for i in range(1, nsub + 1):
                xb = xend * i / nsub
                fb = _quantity_at(component, kind, law_code, p, F, k, y_old, xb, buf) - value
                up = fa < 0.0 and fb >= 0.0
                down = fa > 0.0 and fb <= 0.0
                if (up and direction >= 0) or (down and direction <= 0):
                    lo, hi = xa, xb
                    for _ in range(200):
                        if (hi - lo) * h <= eps4 * max(1.0, abs(T0[k])):
                            break
                        mid = 0.5 * (lo + hi)
                        fm = _quantity_at(component, kind, law_code, p, F, k, y_old, mid, buf) - value
                        if (fm < 0.0) == up:
                            lo = mid
                        else:
                            hi = mid
                    if n_out == cap:
                        bigger = np.empty(2 * cap)
                        bigger_ups = np.empty(2 * cap, dtype=np.int8)
                        for i in range(cap):
                            bigger[i] = out[i]
                            bigger_ups[i] = ups[i]
                        out, ups = bigger, bigger_ups
                        cap *= 2
                    out[n_out] = T0[k] + 0.5 * (lo + hi) * h
                    ups[n_out] = 1 if up else 0
                    n_out += 1
                fa = fb
                xa = xb
        return out[:n_out].copy(), ups[:n_out].copy()

    return _compiled(roots, "component" if law is None else f"state_{law}")


#: the scans of :func:`roots`: None on one component of the interpolant, a law's code on the whole state
_ROOTS = {law: _root_finder(law) for law in (None, VISCOUS, COULOMB, POLE)}
assert set(_ROOTS) == set(_motion.FRICTION_LAWS.values()) | {POLE, None}


def roots(kind: int, value: float, direction: int, law: int, p: FloatArray, T0: FloatArray, H: FloatArray,
          Y0: FloatArray, F: FloatArray, t_end: float, nsub: int) -> tuple[FloatArray, NDArray[np.int8]]:
    """(times, upward) where quantity ``kind`` (a state index, or 7 for g_n) minus ``value`` changes sign
    in the direction ``direction`` (1 up, -1 down, 0 both) on the dense output (T0, H, Y0, F) of a run of
    law ``law``, up to ``t_end``; each step is scanned at ``nsub`` sub-intervals and each sign change
    bisected to float resolution in t (the compiled scan of :func:`_root_finder` for the kind of
    quantity); ``upward`` is 1 at an upward crossing, 0 at a downward one."""
    return _ROOTS[None if kind < _N and law != POLE else law](kind, value, direction, p, T0, H, Y0, F, t_end, nsub)


@numba.njit(**_KERNEL)
def evaluate_events(codes, law, p, y, gn, g):  # pragma: no cover - compiled
    """The values of the events ``codes`` at the state ``y``, where g_n is ``gn``, into ``g``."""
    for i in range(codes.shape[0]):
        g[i] = gn if codes[i] == EVENT_CONTACT else state_event_nb(codes[i], law, p, y)


@numba.njit(**_KERNEL)
def is_active(g_old, g_new, direction):  # pragma: no cover - compiled
    """Whether an event went from g_old to g_new across 0 in ``direction`` (SciPy's find_active_events,
    but strict at the old end: an event that is exactly 0 where a step starts, as at the restart after
    a stick-slip switch, does not fire again)."""
    up = g_old < 0.0 and g_new >= 0.0
    down = g_old > 0.0 and g_new <= 0.0
    return (up and direction > 0) or (down and direction < 0) or ((up or down) and direction == 0)


@numba.njit(**_KERNEL)
def bisect_event(code, down, law, p, F, row, y_old, t_old, h, ybuf):  # pragma: no cover - compiled
    """Fraction of the step [t_old, t_old + h] where event ``code`` crosses 0 (downwards if
    ``down``), by bisection on the dense output to float resolution in t: the end of the bracket past
    the crossing (where the event has crossed, so a restart or a stop there is past it)."""
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (hi - lo) * abs(h) <= 4 * 2.220446049250313e-16 * max(1.0, abs(t_old)):
            break
        dense_eval(F, row, y_old, mid, ybuf)
        g = event_once(code, law, p, ybuf)
        if (g > 0) if down else (g < 0):
            lo = mid
        else:
            hi = mid
    return hi


@numba.njit(**_KERNEL)
def first_event(codes, directions, g_old, g_new, law, p, F, row, y_old, t_old, h, ybuf):  # pragma: no cover - compiled
    """(index, time, fraction of the step) of the first event crossing in the step, or
    (-1, t_old + h, 1) if none."""
    hit = -1
    x_stop = 1.0
    for i in range(codes.shape[0]):
        if is_active(g_old[i], g_new[i], directions[i]):
            down = g_old[i] > 0.0 and g_new[i] <= 0.0 and directions[i] <= 0
            xi = bisect_event(codes[i], down, law, p, F, row, y_old, t_old, h, ybuf)
            if hit < 0 or xi < x_stop:
                hit, x_stop = i, xi
    return hit, t_old + x_stop * h, x_stop


@numba.njit(**_KERNEL)
def sample(F, row, y, y_new, t, h, t_new, t_stop, t_eval, k, Y, ybuf):  # pragma: no cover - compiled
    """Write the states at the output times t_eval[k:] <= t_stop of the step into Y; the next k."""
    while k < t_eval.shape[0] and t_eval[k] <= t_stop:
        if t_eval[k] == t_new:
            for j in range(_N):
                Y[j, k] = y_new[j]
        else:
            dense_eval(F, row, y, (t_eval[k] - t) / h, ybuf)
            for j in range(_N):
                Y[j, k] = ybuf[j]
        k += 1
    return k


@numba.njit(**_JIT)
def grow_dense(DT, DH, DY, DF, nd, cap):  # pragma: no cover - compiled
    """The dense store (T0, H, Y0, F) with room for ``cap`` steps, its first ``nd`` kept (a rare call)."""
    DT2, DH2, DY2, DF2 = np.empty(cap), np.empty(cap), np.empty((cap, _N)), np.empty((cap, 7, _N))
    for i in range(nd):  # element loops: a slice assignment compiles numba's shape-error messages (seconds)
        DT2[i] = DT[i]
        DH2[i] = DH[i]
        for j in range(_N):
            DY2[i, j] = DY[i, j]
            for r in range(7):
                DF2[i, r, j] = DF[i, r, j]
    return DT2, DH2, DY2, DF2


@numba.njit(**_KERNEL)
def dense_store(dense_max, dense_cap):  # pragma: no cover - compiled
    """An empty dense store (T0, H, Y0, F) with room for min(dense_cap, dense_max) steps (1 if none
    are kept). Untouched memory costs nothing, while every page written for the first time costs a
    page fault (about 3 us here; growing 256 rows at a time by doubling made a third of a Fig. 3
    run's time)."""
    cap = max(1, min(dense_cap, dense_max)) if dense_max > 0 else 1
    return np.empty(cap), np.empty(cap), np.empty((cap, _N)), np.empty((cap, 7, _N))


@numba.njit(**_KERNEL)
def keep_dense(DT, DH, DY, nd, dense_max, t, h, y):  # pragma: no cover - compiled
    """Write the start (t, h, y) of one step into row ``nd`` of the dense store (T0, H, Y0, F), which
    has room for it unless ``nd`` = ``dense_max`` (the step writes its interpolant F[nd] itself); the
    next row, or -1 once ``dense_max`` steps are exceeded (the run is then returned without its dense
    output)."""
    if nd == dense_max:
        return -1
    DT[nd] = t
    DH[nd] = h
    for j in range(_N):
        DY[nd, j] = y[j]
    return nd + 1


@numba.njit(**_KERNEL)
def workspace(t_eval, y0, codes):  # pragma: no cover - compiled
    """The arrays of one run: the output Y, the stages K, the error sums, the states y (a copy of
    y0), y_new and a scratch state, and the event values g_old, g_new."""
    return (np.empty((_N, t_eval.shape[0])), np.empty((_N_EXT, _N)), np.empty((2, _N)),
            y0.copy(), np.empty(_N), np.empty(_N), np.empty(codes.shape[0]), np.empty(codes.shape[0]))


@numba.njit(**_KERNEL)
def sample_start(t_eval, t, y, Y):  # pragma: no cover - compiled
    """Write y into Y at the output times <= t (the start); the first output index not written."""
    k = 0
    while k < t_eval.shape[0] and t_eval[k] <= t:
        for j in range(_N):
            Y[j, k] = y[j]
        k += 1
    return k


@numba.njit(**_KERNEL)
def advance(y, y_new, K, g_old, g_new):  # pragma: no cover - compiled
    """Move to the accepted step's end: y = y_new, the first stage of the next step is the last of
    this one (first same as last), and the event values at the start are those at the end."""
    for j in range(_N):
        y[j] = y_new[j]
        K[0, j] = K[_N_STAGES, j]
    for i in range(g_old.shape[0]):
        g_old[i] = g_new[i]


@numba.njit(**_KERNEL)
def _finite(y):  # pragma: no cover - compiled
    for j in range(_N):
        if not math.isfinite(y[j]):
            return False
    return True


@numba.njit(**_KERNEL)
def first_values(law, p, y, f, codes, g):  # pragma: no cover - compiled
    """f(y) into ``f`` and the values of the events ``codes`` at y into ``g``, once per run; returns
    g_n at y."""
    gn = rhs_once(law, p, y, f)
    for i in range(codes.shape[0]):
        g[i] = event_once(codes[i], law, p, y)
    return gn


class Integration(NamedTuple):
    """What :func:`integrate` returns (the tuple of :func:`run`, by name)."""

    Y: FloatArray  #: (7, len(t_eval)); columns :n_out hold the states at t_eval[:n_out]
    n_out: int  #: the output samples reached
    status: int  #: OK, EVENT, TOO_SMALL, TOO_MANY or NONFINITE
    event: int  #: the index in ``codes`` of the event that stopped the run (-1: none)
    t_stop: float  #: where the run ended
    y_stop: FloatArray  #: the state at t_stop
    nfev: int  #: right-hand-side evaluations
    nsteps: int  #: accepted steps
    dense: tuple[FloatArray, FloatArray, FloatArray, FloatArray]  #: (T0, H, Y0, F), rows :n_dense used
    n_dense: int  #: steps of dense output kept (-1: more than dense_max, 0: none asked)


def integrate(law: int, p: FloatArray, y0: FloatArray, t0: float, t_eval: FloatArray, t_end: float, *,
              rtol: float, atol: float, max_steps: int, codes: NDArray[np.int64], directions: NDArray[np.int64],
              dense_max: int, dense_cap: int = 16384, tableau: RungeKuttaTableau = DOP853,
              controller: int = STANDARD) -> Integration:
    """:func:`run` for the friction law ``law`` (a code of :data:`tippetop.motion.FRICTION_LAWS`),
    through that law's compiled entry (:data:`_ENTRIES`), which is compiled, or loaded from numba's
    cache, on its first call: a process that runs the viscous law only never compiles the Coulomb loop.

    The arguments are :func:`run`'s, by name, with the method's coefficients as one ``tableau``; the
    compiled entries keep their flat signature of arrays and numbers (one compiled specialisation,
    no record types for numba to unpack in the loop)."""
    t = tableau
    return Integration(*_ENTRIES[law](p, y0, t0, t_eval, t_end, rtol, atol, max_steps, codes, directions,
                                      t.A, t.B, t.E3, t.E5, t.D, dense_max, dense_cap, controller))


def _loop(law: int):
    """The integration loop, :func:`run` below, compiled for the friction law ``law`` (a code of
    :data:`tippetop.motion.FRICTION_LAWS`, or :data:`tippetop.motion.POLE`): a closure, so that the
    law is a constant of its own compiled function (numba keys each closure's cache by its constant),
    under a qualified name of its own, ``_loop.<locals>.run_<law>`` (:func:`_compiled`)."""

    def run(p, y0, t0, t_eval, t_end, rtol, atol, max_steps, codes, directions,
            A, B, E3, E5, D, dense_max, dense_cap, controller):  # pragma: no cover - compiled
        """DOP853 from t = ``t0`` (state ``y0``) to ``t_end`` for friction law ``law`` with the terminal
        events ``codes`` crossing 0 in ``directions``; returns (Y, n_out, status, event index, t_stop,
        y_stop, nfev, nsteps, (T0, H, Y0, F), n_dense).

        Y[:, :n_out] are the states at t_eval[:n_out] (the times of ``t_eval`` <= t0 get y0); y_stop is
        the state at t_stop, where the run ended; status is OK, EVENT (event ``codes[index]``
        at t_stop), TOO_SMALL (step below float spacing), TOO_MANY (``max_steps``) or NONFINITE. The
        dense output of the first n_dense steps is kept for at most ``dense_max`` steps (n_dense = -1
        when the run took more, 0 when dense_max = 0), in a store with room for ``dense_cap`` steps at
        first and twice as much at each growth. ``B`` is not read: the step's weights are the
        first-same-as-last row of ``A``. ``controller`` is the step-size rule, STANDARD (SciPy's) or PI.

        The friction law ``law`` is the closure's constant: numba folds the branches on it before typing
        (a viscous loop types and compiles no Coulomb or polar-chart code), and none is left in the
        stage loop (a branch on the law there would cost 40 % of a viscous run, measured on Fig. 3's
        run)."""
        DT, DH, DY, DF = dense_store(dense_max, dense_cap)
        nd = np.int64(0)  # not a literal 0: numba would compile grow_dense for it too (0.3 s of a first run)
        n_st, n_ext = _N_STAGES, _N_EXT
        Y, K, acc, y, y_new, ytmp, g_old, g_new = workspace(t_eval, y0, codes)
        if first_values(law, p, y, K[0], codes, g_old) <= 0.0:
            return Y, 0, NO_CONTACT, -1, t0, y, 1, 0, (DT, DH, DY, DF), nd
        h_abs = initial_step(law, p, y, K[0], t_end - t0, rtol, atol)
        k = sample_start(t_eval, t0, y, Y)
        t, nfev, nsteps, gn_new, err_prev = t0, 2, 0, 0.0, _PI_FLOOR  # err_prev: the last accepted step's error norm
        while t < t_end:
            min_step = 10 * abs(np.nextafter(t, np.inf) - t)
            h_abs = max(h_abs, min_step)
            rejected, h, t_new, first = False, 0.0, t, 1  # first: stages 1-12 until accepted, then 13-15 (dense)
            while True:  # one call of stages, so that one copy of the right-hand side is compiled into it
                if first == 1:
                    if h_abs < min_step:
                        return Y, k, TOO_SMALL, -1, t, y, nfev, nsteps, (DT, DH, DY, DF), nd
                    t_new = min(t + h_abs, t_end)
                    h = t_new - t
                    h_abs = abs(h)
                last = n_st + 1 if first == 1 else n_ext
                if law == COULOMB:
                    gn = _stages_coulomb(p, y, h, A, K, first, last, ytmp)
                elif law == POLE:
                    gn = _stages_pole(p, y, h, A, K, first, last, ytmp)
                else:
                    gn = _stages_viscous(p, y, h, A, K, first, last, ytmp)
                if first > 1:
                    nfev += n_ext - n_st - 1
                    break
                nfev, gn_new = nfev + n_st, gn  # g_n at y_new: its last stage is f(y_new)
                for j in range(_N):  # y_new: the first-same-as-last stage, y + h sum_q A[12, q] K[q]
                    y_new[j] = ytmp[j]
                err = error_norm(K, y, y_new, h_abs, rtol, atol, E3, E5, acc)
                accepted, factor = step_factor(err, rejected, controller, err_prev)
                h_abs, rejected = h_abs * factor, rejected or not accepted
                if accepted:
                    err_prev, nsteps = err, nsteps + 1
                    if not _finite(y_new):
                        return Y, k, NONFINITE, -1, t, y, nfev, nsteps, (DT, DH, DY, DF), nd
                    first = n_st + 1
            if dense_max > 0 and nd >= 0:
                if nd == DT.shape[0] and nd < dense_max:  # full: twice the room (arrays stay out of tuples per step)
                    DT, DH, DY, DF = grow_dense(DT, DH, DY, DF, nd, min(2 * nd, dense_max))
                nd = keep_dense(DT, DH, DY, nd, dense_max, t, h, y)
            row = max(nd - 1, 0)  # the step's row of the store, for its interpolant (row 0: scratch when none is kept)
            dense_coefficients(K, y, y_new, h, D, DF, row)
            evaluate_events(codes, law, p, y_new, gn_new, g_new)
            hit, t_stop, x_stop = first_event(codes, directions, g_old, g_new, law, p, DF, row, y, t, h, ytmp)
            k = sample(DF, row, y, y_new, t, h, t_new, t_new if hit < 0 else t_stop, t_eval, k, Y, ytmp)
            if hit >= 0:
                dense_eval(DF, row, y, x_stop, ytmp)  # at the bisection's own point: the event has crossed there
                return Y, k, EVENT, hit, t_stop, ytmp, nfev, nsteps, (DT, DH, DY, DF), nd
            if nsteps >= max_steps:
                return Y, k, TOO_MANY, -1, t_new, y_new, nfev, nsteps, (DT, DH, DY, DF), nd
            t = t_new
            advance(y, y_new, K, g_old, g_new)
        return Y, k, OK, -1, t, y, nfev, nsteps, (DT, DH, DY, DF), nd

    return _compiled(run, law)


#: the compiled loop (:func:`run`) of each friction law (a new law adds one) and of the viscous law in
#: the polar chart (:data:`tippetop.motion.POLE`); each is compiled, or loaded from numba's cache, on
#: its first use: a viscous run compiles no Coulomb loop
_ENTRIES = {law: _loop(law) for law in (VISCOUS, COULOMB, POLE)}
assert set(_ENTRIES) == set(_motion.FRICTION_LAWS.values()) | {POLE}

assert (_N_STAGES, _N_EXT) == (DOP853.n_stages, DOP853.n_stages_extended)


def _drop_stale_cache() -> None:
    """Delete this module's numba cache files when :mod:`tippetop.motion` has changed since they
    were written. numba keys a cached function by the file it is defined in, but the integrator's
    kernels inline the right-hand side from motion.py, so an edited motion.py would otherwise run
    with the old equations from the cache (seen while adding the Coulomb law). A read-only cache is
    left alone."""
    try:
        where = Path(_ENTRIES[VISCOUS]._cache._cache_path)
        digest = hashlib.sha256(Path(_motion.__file__).read_bytes()).hexdigest()
        stamp = where / "integrator.motion.sha256"
        if stamp.is_file() and stamp.read_text() == digest:
            return
        for old in where.glob("integrator.*.nb[ic]"):
            old.unlink(missing_ok=True)
        stamp.write_text(digest)
    except (AttributeError, OSError):  # pragma: no cover - numba internals moved, or no write access
        return


_drop_stale_cache()
