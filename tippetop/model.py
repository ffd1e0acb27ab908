"""The tippe top's parameters (Section 2 of the paper) and the thresholds built from them.

Units are SI throughout: kilograms, metres, seconds, radians; moments of inertia in kg m^2,
Jellett's integral lambda in kg m^3 s^-1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .validate import ArgumentError, real

__all__ = ["PARAMETER_RANGE", "TippeTop", "check_finite", "check_open_interval", "check_positive", "check_rigid_body",
           "check_top"]


#: the range accepted for each dimensional parameter of a top (m, R, I1, I3, g, in SI units): wide
#: enough for any top from a molecule to a planet, narrow enough that the products the formulas
#: form (sigma lambda^2, m g R^3 I3, ...) stay inside float64 for |D|, |lambda| <= MAX_MAGNITUDE
PARAMETER_RANGE = (1e-20, 1e20)


def check_positive(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise ``ArgumentError`` (a ``ValueError``) unless it is a real
    number, finite and > 0 (:func:`tippetop.validate.real`).

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    value : float
        The value to check.

    Returns
    -------
    float
        ``value`` as a float.

    Raises
    ------
    ValueError
        If ``value`` is not a finite real number > 0.
    """
    return real(name, value, 0.0, math.inf, lo_open=True)


def check_finite(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise ``ArgumentError`` unless it is a finite real number.

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    value : float
        The value to check.

    Returns
    -------
    float
        ``value`` as a float.

    Raises
    ------
    ValueError
        If ``value`` is not a finite real number.
    """
    return real(name, value)


def check_open_interval(name: str, value: float, lo: float, hi: float) -> float:
    """Return ``value`` as a float, or raise ``ArgumentError`` unless it is real and lo < value < hi.

    Parameters
    ----------
    name : str
        The argument's name, used in the message.
    value : float
        The value to check.
    lo : float
        Lower end, excluded.
    hi : float
        Upper end, excluded.

    Returns
    -------
    float
        ``value`` as a float.

    Raises
    ------
    ValueError
        If ``value`` is not a real number in (lo, hi).
    """
    return real(name, value, lo, hi, lo_open=True, hi_open=True)


def check_top(top: object, name: str = "top") -> TippeTop:
    """``top`` if it is a :class:`TippeTop`, else an ``ArgumentError`` naming the argument.

    Parameters
    ----------
    top : object
        The value to check.
    name : str, optional
        The argument's name, used in the message.

    Returns
    -------
    TippeTop
        ``top``.

    Raises
    ------
    ValueError
        If ``top`` is not a TippeTop.
    """
    if not isinstance(top, TippeTop):
        raise ArgumentError(name, "a TippeTop (e.g. TippeTop.example1())", top)
    return top


def check_rigid_body(top: object, name: str = "top") -> TippeTop:
    """``top`` if it is a :class:`TippeTop` whose moments a rigid body can have (:attr:`TippeTop.is_rigid_body`),
    else an ``ArgumentError`` saying why: the simulators (the physics) need one; the formulas do not.

    Parameters
    ----------
    top : object
        The value to check.
    name : str, optional
        The argument's name, used in the message.

    Returns
    -------
    TippeTop
        ``top``.

    Raises
    ------
    ValueError
        If ``top`` is not a TippeTop or no rigid body has its moments.
    """
    top = check_top(top, name)
    if not top.is_rigid_body:
        raise ArgumentError(name, "a top with I3 <= 2 I1 (gamma = I1/I3 >= 1/2)", top,
                            f"{name} has I3 = {top.I3!r} > 2 I1 = {2 * top.I1!r} (gamma = {top.gamma:.6g} < 1/2): the "
                            "principal moments of a rigid body satisfy the triangle inequality I3 <= I1 + I2 = 2 I1, "
                            "so no body moves like this; such tops are mathematical cases of the formulas only")
    return top


def _check_parameter(name: str, value: float) -> float:
    lo, hi = PARAMETER_RANGE
    return real(name, value, lo, hi)


@dataclass(frozen=True)
class TippeTop:
    """An axisymmetric spherical top (Section 2): mass ``m``, radius ``R``, centre-of-mass offset
    ``alpha`` (CM sits ``alpha*R`` from the geometric centre along the symmetry axis), principal
    moments ``I1 = I2`` and ``I3`` about the CM, gravity ``g``. SI units.

    All values are checked on construction: ``m, R, I1, I3, g`` in ``PARAMETER_RANGE`` = [1e-20, 1e20]
    (SI units) and ``0 < alpha < 1``; anything else is an ``ArgumentError`` naming the parameter.
    A top outside ``1 - alpha < gamma < 1 + alpha`` is a valid object but cannot fully invert;
    :attr:`can_invert` says which, and functions that need inversion raise.

    Mathematical cases: the formulas (potential, Propositions 1-4) hold for any positive moments, and
    the book's sweeps over (alpha, gamma, sigma) use them as such, so the object accepts moments that
    no body has. A rigid body's principal moments satisfy I3 <= I1 + I2 = 2 I1 (gamma >= 1/2,
    :attr:`is_rigid_body`); the simulators refuse a top that does not (:func:`check_rigid_body`). A top
    with I3 > m R^2 (sigma < 1, e.g. I3 = 1e3 m R^2) has mass farther than R from its axis, which
    would touch the plane when the axis lies flat (theta = pi/2): it is a mathematical case for an
    inverting top (:attr:`rolls_on_its_sphere` says so), simulated as the model's equations say.

    Parameters
    ----------
    m : float
        Mass (kg); a finite real number in [1e-20, 1e20].
    R : float
        Radius (m); a finite real number in [1e-20, 1e20].
    alpha : float
        Centre-of-mass offset: the CM is alpha R from the centre; a finite real number in (0, 1).
    I1 : float
        Principal moment I1 = I2 about the CM (kg m^2); a finite real number in [1e-20, 1e20].
    I3 : float
        Principal moment I3 about the CM (kg m^2); a finite real number in [1e-20, 1e20].
    g : float, optional
        Gravitational acceleration (m/s^2); a finite real number in [1e-20, 1e20].

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """

    m: float
    R: float
    alpha: float
    I1: float
    I3: float
    g: float = 9.81

    def __post_init__(self) -> None:
        for name in ("m", "R", "I1", "I3", "g"):
            object.__setattr__(self, name, _check_parameter(name, getattr(self, name)))
        object.__setattr__(self, "alpha", check_open_interval("alpha", self.alpha, 0.0, 1.0))

    # ----------------------------------------------------------------- presets
    @classmethod
    def rational(cls, m: float, R: float, alpha: float, I3: float, g: float = 9.81) -> TippeTop:
        """The top whose I1 makes the effective potential rational (Section 3.1):
        ``I1 = (I3**2 + m R**2 I3 (1 - alpha**2)) / (I3 + m R**2)``, i.e.
        ``sigma = (1 - gamma)/(gamma + alpha**2 - 1)``.

        Parameters
        ----------
        m : float
            Mass (kg), in [1e-20, 1e20].
        R : float
            Radius (m), in [1e-20, 1e20].
        alpha : float
            Centre-of-mass offset, in (0, 1).
        I3 : float
            Principal moment I3 (kg m^2), in [1e-20, 1e20].
        g : float, optional
            Gravitational acceleration (m/s^2), in [1e-20, 1e20].

        Returns
        -------
        TippeTop
            The rational top.

        Raises
        ------
        ValueError
            If an argument is out of its range; the message names it, its value and the valid range.
        """
        m = _check_parameter("m", m)
        R = _check_parameter("R", R)
        I3 = _check_parameter("I3", I3)
        alpha = check_open_interval("alpha", alpha, 0.0, 1.0)
        mR2 = m * R * R
        I1 = (I3 * I3 + mR2 * I3 * (1.0 - alpha * alpha)) / (I3 + mR2)
        return cls(m=m, R=R, alpha=alpha, I1=I1, I3=I3, g=g)

    @classmethod
    def example1(cls) -> TippeTop:
        """Example 1 (main_example): m = 0.02 kg, R = 0.02 m, alpha = 0.3, I3 = 2/5 m R^2,
        I1 chosen so that the potential is rational (gamma = 131/140).

        Returns
        -------
        TippeTop
            Example 1's top.
        """
        m, R = 0.02, 0.02
        return cls.rational(m=m, R=R, alpha=0.3, I3=0.4 * m * R * R)

    @classmethod
    def cohen(cls) -> TippeTop:
        """Cohen's parameters, Fig. 3 c-d (quadplot): m = 0.015 kg, R = 0.025 m, alpha = 0.2,
        I1 = I3 = 2/5 m R^2 (an algebraic, not rational, potential).

        Returns
        -------
        TippeTop
            Cohen's top.
        """
        m, R = 0.015, 0.025
        I = 0.4 * m * R * R
        return cls(m=m, R=R, alpha=0.2, I1=I, I3=I)

    @classmethod
    def leine_glocker(cls) -> TippeTop:
        """The tippe top of Leine & Glocker (2003, Eur. J. Mech. A/Solids 22): m = 0.006 kg, R = 0.015 m,
        alpha = 0.2 (CM 3 mm from the centre), I1 = 8e-7 kg m^2, I3 = 7e-7 kg m^2 (gamma = 8/7, not
        rational; 1 - alpha < gamma < 1 + alpha, so it can invert).

        Returns
        -------
        TippeTop
            Leine and Glocker's top.
        """
        return cls(m=0.006, R=0.015, alpha=0.2, I1=8e-7, I3=7e-7)

    # ------------------------------------------------------------ derived values
    @property
    def gamma(self) -> float:
        """gamma = I1/I3."""
        return self.I1 / self.I3

    @property
    def sigma(self) -> float:
        """sigma = m R^2 / I3."""
        return self.m * self.R**2 / self.I3

    @property
    def can_invert(self) -> bool:
        """True when 1 - alpha < gamma < 1 + alpha, the range where complete inversion is possible."""
        return 1.0 - self.alpha < self.gamma < 1.0 + self.alpha

    @property
    def is_rigid_body(self) -> bool:
        """True when I3 <= 2 I1 (to 1e-12 relative), the triangle inequality I3 <= I1 + I2 of a rigid
        body's principal moments (the other two, I1 <= I1 + I3, always hold)."""
        return self.I3 <= 2.0 * self.I1 * (1.0 + 1e-12)

    @property
    def rolls_on_its_sphere(self) -> bool:
        """True when I3 <= m R^2 (sigma >= 1): no mass needs to lie farther than R from the symmetry
        axis, so the body can pass theta = pi/2 touching the plane with its sphere only."""
        return self.I3 <= self.m * self.R**2 * (1.0 + 1e-12)

    @property
    def in_rational_range(self) -> bool:
        """True when 1 - alpha^2 < gamma < 1, the range where a rational potential is possible."""
        return 1.0 - self.alpha**2 < self.gamma < 1.0

    @property
    def is_rational(self) -> bool:
        """True when sigma = (1 - gamma)/(gamma + alpha^2 - 1) with 1 - alpha^2 < gamma < 1
        (Section 3.1). Compared as sigma (gamma + alpha^2 - 1) = 1 - gamma to 1e-12 (1 + sigma)
        absolute: gamma + alpha^2 - 1 loses digits to cancellation when it is small, so a relative
        test on sigma would reject tops that ``TippeTop.rational`` built."""
        if not self.in_rational_range:
            return False
        lhs = self.sigma * (self.gamma + self.alpha**2 - 1.0)
        return abs(lhs - (1.0 - self.gamma)) <= 1e-12 * (1.0 + self.sigma)

    @property
    def kappa(self) -> float:
        """gamma + alpha^2 - 1, the quantity under the square roots of Sections 3.1-5."""
        return self.gamma + self.alpha**2 - 1.0

    @property
    def lambda_thres(self) -> float:
        """lambda_thres = sqrt(m g R^3 I3 alpha) (1 + alpha)^2 / sqrt(1 + alpha - gamma) (abstract,
        Proposition 2). Raises ``ValueError`` when gamma >= 1 + alpha, where it is undefined."""
        if not self.gamma < 1.0 + self.alpha:
            raise ValueError(
                f"lambda_thres needs gamma < 1 + alpha; got gamma={self.gamma!r}, "
                f"1 + alpha={1.0 + self.alpha!r}"
            )
        m, g, R, I3, a = self.m, self.g, self.R, self.I3, self.alpha
        return math.sqrt(m * g * R**3 * I3 * a) * (1.0 + a) ** 2 / math.sqrt(1.0 + a - self.gamma)

    def require_rational(self, what: str = "this formula") -> None:
        """Raise ``ValueError`` unless the top is rational (Section 3.1).

        Parameters
        ----------
        what : str, optional
            What needs it, for the message.

        Raises
        ------
        ValueError
            If the top is not rational.
        """
        if not self.is_rational:
            raise ValueError(
                f"{what} needs a rational top, sigma = (1-gamma)/(gamma+alpha^2-1) with "
                f"1-alpha^2 < gamma < 1; got gamma={self.gamma!r}, alpha={self.alpha!r}, "
                f"sigma={self.sigma!r} (use TippeTop.rational)"
            )

    def require_invertible(self, what: str = "this") -> None:
        """Raise ``ValueError`` unless 1 - alpha < gamma < 1 + alpha.

        Parameters
        ----------
        what : str, optional
            What needs it, for the message.

        Raises
        ------
        ValueError
            If gamma is outside (1 - alpha, 1 + alpha).
        """
        if not self.can_invert:
            raise ValueError(
                f"{what} needs a top that can invert, 1-alpha < gamma < 1+alpha = "
                f"({1 - self.alpha!r}, {1 + self.alpha!r}); got gamma={self.gamma!r}"
            )
