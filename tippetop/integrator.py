"""The Dormand-Prince 8(5,3) Runge-Kutta method (DOP853) as data: its Butcher tableau, the two
embedded error estimators and the 7th-order dense output, in a frozen record, :data:`DOP853`.

Source: E. Hairer, S. P. Norsett and G. Wanner, *Solving Ordinary Differential Equations I: Nonstiff
Problems*, 2nd rev. ed., Springer (1993), Chapter II (embedded methods of high order, dense output, and
the code DOP853 with its error estimator of orders "5 and 3" and dense output of order 7, Section II.10),
with the coefficients as published in the authors' Fortran code ``dop853.f`` that accompanies the book. The
decimal strings below are those of ``dop853.f`` digit for digit (30 significant digits; SciPy's
``scipy.integrate._ivp.dop853_coefficients`` transcribes the same strings), so every float here is
the double nearest to the published value and equals SciPy's array bit for bit
(``tests/test_integrator.py`` checks it, together with the order conditions).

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

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["DOP853", "RungeKuttaTableau"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RungeKuttaTableau:
    """An explicit embedded Runge-Kutta method with dense output, as read-only arrays.

    Attributes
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
