"""Piston and con-rod kinematics with crank and pin offset (paper Eqs. 1-3).

The model: docs/model.md §Frame and signs, §Kinematics.

Frame: ``y`` up the cylinder axis, ``x`` towards thrust; crank axis at ``x = Co``,
wrist pin at ``x = Cp``; crank pin at ``(Co - rc sin(theta), rc cos(theta))`` so that
the rod's horizontal lever is

.. math:: M(\\theta) = r_c \\sin\\theta + C_p - C_o, \\qquad \\sin\\beta = M / l

and the pin height above the crank axis is ``y = rc cos(theta) + sqrt(l^2 - M^2)``.
``Y = y_TDC - y`` is the distance from TDC. With ``e = Co - Cp`` the dead centres are

.. math:: \\sin\\theta_{TDC} = e/(l + r_c), \\qquad
          \\theta_{BDC} = \\pi + \\arcsin(e/(l - r_c)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.params import CrankTrain, InputError


@dataclass(frozen=True)
class CrankGeometry:
    """Crank-train geometry of one case, after the displacement-keeping adjustment.

    rod_length ``l``, crank_radius ``rc``, crank_offset ``Co``, pin_offset ``Cp`` [m].
    """

    rod_length: float
    crank_radius: float
    crank_offset: float
    pin_offset: float
    bore: float
    compression_ratio: float

    @property
    def total_offset(self) -> float:
        """``e = Co - Cp`` [m]."""
        return self.crank_offset - self.pin_offset

    @property
    def tdc_height(self) -> float:
        """Pin height above the crank axis at TDC, rod and crank in line [m]."""
        return math.sqrt((self.rod_length + self.crank_radius) ** 2 - self.total_offset**2)

    @property
    def bdc_height(self) -> float:
        """Pin height at BDC, rod and crank folded [m]."""
        return math.sqrt((self.rod_length - self.crank_radius) ** 2 - self.total_offset**2)

    @property
    def stroke(self) -> float:
        return self.tdc_height - self.bdc_height

    @property
    def tdc(self) -> float:
        """Crank angle of TDC on the branch near 0 [rad]."""
        return math.asin(self.total_offset / (self.rod_length + self.crank_radius))

    @property
    def bdc(self) -> float:
        """Crank angle of BDC near pi [rad]."""
        return math.pi + math.asin(self.total_offset / (self.rod_length - self.crank_radius))

    @property
    def piston_area(self) -> float:
        return 0.25 * math.pi * self.bore**2

    @property
    def displacement(self) -> float:
        return self.piston_area * self.stroke

    @property
    def clearance_volume(self) -> float:
        return self.displacement / (self.compression_ratio - 1.0)


def crank_geometry(train: CrankTrain, crank_offset: float) -> CrankGeometry:
    """Rod length and crank radius for a crank offset (docs/model.md §Keeping the displacement).

    With ``keep_displacement`` the TDC and BDC pin heights of the nominal engine
    (``l0 + rc0``, ``l0 - rc0``) are kept:

    .. math:: l + r_c = \\sqrt{(l_0 + r_{c0})^2 + e^2}, \\quad
              l - r_c = \\sqrt{(l_0 - r_{c0})^2 + e^2}

    so stroke, displacement and compression ratio stay exactly the nominal ones.
    The compression ratio is kept in either case: the clearance volume follows the
    stroke actually used.
    """
    l0, rc0 = train.rod_length, train.crank_radius
    if not (rc0 > 0.0 and l0 > rc0):
        raise InputError(
            "engine.crank_train.rod_length",
            l0,
            "> crank radius {}",
            "the con-rod must be longer than the crank",
            bounds=(rc0,),
            unit="m",
        )
    rod_length, crank_radius = _adjusted_rod_and_crank(train, crank_offset)
    geom = CrankGeometry(
        rod_length=rod_length,
        crank_radius=crank_radius,
        crank_offset=crank_offset,
        pin_offset=train.pin_offset,
        bore=train.bore,
        compression_ratio=train.compression_ratio,
    )
    check_feasible(geom, train)
    return geom


def max_crank_offset(train: CrankTrain) -> float:
    """Largest ``|Co|`` [m] that leaves the big end clear of the liner's lower edge.

    The big end sweeps a circle of radius ``rc + r_be`` about the crank axis; the
    liner's lower edge stands at ``(+-B/2, h_liner)``. It clears while
    ``(B/2 - |Co|)^2 + h_liner^2 > (rc + r_be)^2``, with ``rc`` the crank radius at
    that offset. Solved by bisection because ``rc`` falls slightly with the offset.
    """
    swing = train.crank_radius + train.big_end_clearance_radius
    if train.liner_bottom_height >= swing:
        return math.inf

    def margin(co: float) -> float:
        rc = _adjusted_rod_and_crank(train, co)[1]
        reach = rc + train.big_end_clearance_radius
        return (0.5 * train.bore - co) ** 2 + train.liner_bottom_height**2 - reach**2

    lo, hi = 0.0, 0.5 * train.bore
    if margin(lo) <= 0.0:
        return 0.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if margin(mid) > 0.0 else (lo, mid)
    return lo


def _adjusted_rod_and_crank(train: CrankTrain, crank_offset: float) -> tuple[float, float]:
    """``(l, rc)`` at a crank offset: kept TDC and BDC pin heights, or as given."""
    l0, rc0 = train.rod_length, train.crank_radius
    if not train.keep_displacement:
        return l0, rc0
    e = crank_offset - train.pin_offset
    s = math.sqrt((l0 + rc0) ** 2 + e**2)
    d = math.sqrt((l0 - rc0) ** 2 + e**2)
    return 0.5 * (s + d), 0.5 * (s - d)


def check_feasible(geom: CrankGeometry, train: CrankTrain) -> None:
    """Raise :class:`InputError` if the crank cannot turn (docs/model.md §Feasibility)."""
    l, rc, e = geom.rod_length, geom.crank_radius, geom.total_offset
    if rc <= 0.0 or l <= rc:
        raise InputError(
            "engine.crank_train.rod_length",
            l,
            "> crank radius {}",
            "the con-rod must be longer than the crank",
            bounds=(rc,),
            unit="m",
        )
    # |M| = |rc sin(theta) - e| reaches rc + |e| over a cycle; it must stay below l
    if rc + abs(e) >= l:
        raise InputError(
            "crank_offset",
            geom.crank_offset,
            "|Co - Cp| < l - rc = {}",
            "the rod lever M reaches the rod length and the crank locks",
            bounds=(l - rc,),
            unit="m",
        )
    limit = max_crank_offset(train)
    if abs(geom.crank_offset) > limit:
        raise InputError(
            "crank_offset",
            geom.crank_offset,
            "|Co| <= {}",
            "the big end would strike the cylinder liner's lower edge",
            bounds=(limit,),
            unit="m",
        )


@dataclass(frozen=True)
class Kinematics:
    """Kinematic state over the crank angles ``theta`` [rad] at speed ``omega`` [rad/s].

    Y, Yd, Ydd : piston (pin) displacement from TDC and its time derivatives,
        positive away from the head [m, m/s, m/s^2]
    beta, beta_d, beta_dd : con-rod angle and its time derivatives [rad, rad/s, rad/s^2]
    lever : ``M`` [m]
    """

    theta: np.ndarray
    omega: float
    Y: np.ndarray
    Yd: np.ndarray
    Ydd: np.ndarray
    beta: np.ndarray
    beta_d: np.ndarray
    beta_dd: np.ndarray
    lever: np.ndarray


def kinematics(geom: CrankGeometry, theta: np.ndarray, omega: float) -> Kinematics:
    """Closed-form kinematics at constant crank speed (paper Eqs. 1-3).

    .. math::
        \\dot Y = r_c\\omega\\sin\\theta + \\frac{r_c\\omega M\\cos\\theta}{S},\\quad
        \\ddot Y = r_c\\omega^2\\cos\\theta
            + \\frac{(r_c\\omega\\cos\\theta)^2 - r_c\\omega^2 M\\sin\\theta}{S}
            + \\frac{(r_c\\omega M\\cos\\theta)^2}{S^3},\\quad S = \\sqrt{l^2 - M^2}
    """
    theta = np.asarray(theta, dtype=float)
    l, rc = geom.rod_length, geom.crank_radius
    s, c = np.sin(theta), np.cos(theta)
    lever = rc * s + geom.pin_offset - geom.crank_offset
    root = np.sqrt(l * l - lever * lever)
    y = rc * c + root
    Y = geom.tdc_height - y
    dM = rc * c  # dM/dtheta
    Yd = omega * (rc * s + lever * dM / root)
    Ydd = omega**2 * (rc * c + (dM * dM - lever * rc * s) / root + (lever * dM) ** 2 / root**3)
    beta = np.arcsin(lever / l)
    cb = root / l  # cos(beta)
    beta_d = omega * dM / (l * cb)
    # d/dtheta [M'/(l cos b)] = (M'' l cos b + M' l sin b b') / (l cos b)^2
    dbeta = dM / (l * cb)
    beta_dd = omega**2 * (-rc * s + dM * np.tan(beta) * dbeta) / (l * cb)
    return Kinematics(theta, omega, Y, Yd, Ydd, beta, beta_d, beta_dd, lever)


def cylinder_volume(geom: CrankGeometry, Y: np.ndarray) -> np.ndarray:
    """Cylinder volume from the distance from TDC: ``V = V_c + A Y`` [m^3]."""
    return geom.clearance_volume + geom.piston_area * np.asarray(Y)


def cylinder_volume_derivative(geom: CrankGeometry, theta: np.ndarray) -> np.ndarray:
    """``dV/dtheta = A dY/dtheta`` [m^3/rad]."""
    return geom.piston_area * kinematics(geom, theta, 1.0).Yd
