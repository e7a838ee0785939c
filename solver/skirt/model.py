"""Piston skirt: secondary motion in mixed lubrication over the cycle (paper Eq. 4).

The model: docs/model.md §Piston skirt.

Two degrees of freedom, the lateral eccentricities of the skirt top and bottom
``e_t``, ``e_b`` (positive towards thrust, docs/model.md §Frame and signs). Two lands, thrust and
anti-thrust, each an arc ``alpha`` of the skirt about its axis, unrolled into a
``(arc length x, height z)`` grid with ``z`` from the skirt top towards the crank.
The gap of a land is

.. math:: h = C + f(z) + g(\\vartheta) + s\\,[e_t + (e_b - e_t) z/L]\\cos\\vartheta,
          \\qquad s = -1 \\text{ (thrust)},\\ +1 \\text{ (anti-thrust)}

with ``f`` the barrel profile, ``g = (ovality/4)(1 - cos 2 th)`` and ``th`` the
angle from the land's own axis. On each land the average Reynolds equation
(:mod:`solver.lubrication.reynolds`, Patir–Cheng factors of
:mod:`solver.lubrication.roughness`) is solved in the skirt's frame, where the
gap is steady and the liner slides past at ``U = -dY/dt`` along ``+z`` (``Y``
from TDC towards the crank, so the skirt moves at ``+dY/dt`` along ``z``
relative to the liner). The squeeze is ``dh_T/dt = (dh_T/dh) dh/dt`` from
``de_t/dt``, ``de_b/dt``. All four edges are at the crankcase pressure (gauge 0),
Reynolds cavitation at gauge 0. Asperity contact by Greenwood–Tripp.

Forces on the skirt (fluid plus contact), lateral ``F`` (+ towards thrust) and
moment ``M`` about the pin (counter-clockwise seen with ``x`` to the right and
``y`` up: a positive ``M`` turns the skirt bottom towards thrust)::

    F = s  sum (p + P_c) cos(th) dA         M = -s sum (p + P_c) (a - z) cos(th) dA

Friction on the skirt along ``+z`` (towards the crank, the sense of
``skirt_friction`` in :func:`solver.crank_train.dynamics.cylinder_forces`): the Patir–Cheng
shear stress of :func:`solver.lubrication.reynolds.shear_stress` on the skirt,
which moves at ``+dY/dt`` relative to the liner, plus boundary friction
``-mu_f P_c sign(dY/dt)``; its moment about the pin has the arm
``s R cos(th) + C_p``.

Equation of motion, from the free-body diagram of piston and pin in the frame of
docs/model.md §Frame and signs: lateral forces on both, moments about the pin of the piston alone
(``x_P``, ``x_G`` the pin's and the centre of gravity's lateral positions,
``psi = (e_b - e_t)/L`` the tilt, counter-clockwise; the rod's axial push on the
pin is ``F_f + F_gas + F_pis,y + F_pin,y``, its lateral part that times
``tan(beta)``; gas acts on the piston axis, ``C_p`` beside the pin; the piston's
inertia ``-m_pis Y''`` acts at the centre of gravity, ``C_g`` beside it)::

    m_pin x_P'' + m_pis x_G''            = F + (F_f + F_gas + F_pis,y + F_pin,y) tan(beta)
    I_pis psi'' - m_pis (a - b) x_G''    = M + M_f + F_gas C_p - F_pis,y C_g

that is, in ``e_t, e_b`` (:func:`mass_matrix`)::

    | m_pin(1-a/L) + m_pis(1-b/L)     m_pin a/L + m_pis b/L  | |e_t''|   | F + (...) tan(beta) |
    | -I/L - m_pis(a-b)(1-b/L)        I/L - m_pis(a-b) b/L   | |e_b''| = | M + M_f + ...       |

The paper's printed Eq. 4 is this system with ``e_t, e_b -> -e_t, -e_b`` and
``F -> -F``: its eccentricities and its ``F`` (Eq. 12, the thrust land's film
pushing the skirt away) count towards the anti-thrust side, while its moment
(Eq. 13), ``C_p``, ``C_g`` and ``beta`` keep our senses. ``F_gas`` pushes towards
the crank, ``F_pis,y = -m_pis Y''``, ``F_pin,y = -m_pin Y''``; ``beta > 0`` leans
the rod to thrust (:mod:`solver.crank_train.kinematics`). The mirror and zero-load tests of
``tests/solver/skirt/test_skirt.py`` hold these signs.

Time integration: BDF2 (backward Euler on the very first step), implicit. At
each crank step Newton on the eccentricity velocities (:class:`_Stepper`): the
Jacobian by superposition on the cavitated set (pressure per unit squeeze
velocity, and per unit eccentricity through the change of the discrete equation
with the gap), the asperity stiffness analytically, Broyden updates between
fresh ones; a step that fails is retried in substeps. From rest, a warm-up pass
(the cycle at a coarse step, its end at the case's step) brings the skirt near
its periodic motion; then whole cycles are repeated until the eccentricity trace
changes by less than ``cycle_tol * C`` (the first cycle's end against the
warm-up's: one cycle where the warm-up has already found the periodic state); the
result reports the cycles and that change.

The film of a land, its PSOR solve (the average Reynolds equation of
:mod:`solver.lubrication.reynolds`, discretised the same way), its integrals
and its Jacobian are the compiled kernels of :mod:`solver.skirt.kernels`, each
beside its numpy reference; call
:func:`warm` once per process to compile (or load) them.

Piston slap (:func:`slap_energy`): at each side change (the pin crossing the
bore axis) the largest lateral kinetic energy before the next change
``(m_pis x_G'^2 + m_pin x_P'^2 + I_pis psi'^2)/2`` is taken as dissipated on
arrival; summed per cycle.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from solver.components import ComponentResult, ConvergenceError, CrankTrainState, check_time
from solver.crank_train.state import crank_train_state
from solver.extras import FilmOil, FixedViscosity, LandDeflection, SkirtExtras, Span
from solver.lubrication import oil as lube
from solver.lubrication import reynolds as rey
from solver.lubrication import roughness as rough
from solver.lubrication.kernels import OK, STATUS_TEXT
from solver.lubrication.liner import LinerOil
from solver.params import Case, InputError, OilEffects, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from solver.skirt import kernels as kern

__all__ = [
    "PAPER_L4_SKIRT",
    "FilmForces",
    "LandForces",
    "Lubricant",
    "PistonInertia",
    "SkirtGeometry",
    "SkirtNumerics",
    "SkirtParams",
    "SkirtSurfaces",
    "barrel_parabola",
    "film_forces",
    "mass_matrix",
    "skirt_component",
    "slap_energy",
    "solve_skirt",
    "warm",
    "with_changes",
]

H_FLOOR = 0.5
"""Film ratio below which the fluid terms are held (the lower end of every
Patir–Cheng fit, :data:`solver.lubrication.roughness.PC_H_MIN`); the asperity
pressure and the mean gap use the true ratio."""


# --------------------------------------------------------------------------- #
# Inputs
# --------------------------------------------------------------------------- #


def barrel_parabola(
    length: float, drop: float, crown: float, n: int = 41
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """A parabolic barrel profile as a table ``(z, drop)``.

    .. math:: f(z) = d\\,\\Big(\\frac{z - z_c}{\\max(z_c, L - z_c)}\\Big)^2

    length : skirt length ``L`` [m]
    drop : radial drop at the skirt end farther from the crown ``d`` [m]
    crown : height of the crown (largest diameter) from the skirt top over ``L`` [-]
    n : table points [-]
    """
    if not (length > 0.0 and drop >= 0.0 and 0.0 <= crown <= 1.0 and n >= 2):
        raise InputError("barrel_parabola", (length, drop, crown, n), "L > 0, d >= 0, 0..1")
    z = np.linspace(0.0, length, n)
    zc = crown * length
    f = drop * ((z - zc) / max(zc, length - zc)) ** 2
    return tuple(float(v) for v in z), tuple(float(v) for v in f)


def _positive(name: str, value: float, upper: float = math.inf) -> None:
    if not (math.isfinite(value) and 0.0 < value < upper):
        if math.isfinite(upper):
            raise InputError(name, value, "> 0 and < {}", bounds=(upper,))
        raise InputError(name, value, "> 0")


@dataclass(frozen=True)
class SkirtGeometry:
    """Skirt geometry, built once per engine.

    length : skirt length ``L`` [m]
    radius : nominal skirt radius ``R`` [m]
    clearance : radial clearance ``C`` at the barrel crown on the thrust axis [m]
    arc_deg : angular width ``alpha`` of each land (thrust and anti-thrust) [deg]
    profile_z, profile_drop : barrel profile ``f``, radial drop against the height
        from the skirt top, linear between points, held beyond [m]
    ovality : diametral ovality ``D_thrust - D_pin``; radial drop
        ``g = (ovality/4)(1 - cos 2 th)`` at ``th`` from the thrust axis [m]
    pin_height : ``a``, pin axis below the skirt top [m]
    cg_height : ``b``, centre of gravity below the skirt top [m] (negative: above)
    cg_offset : ``C_g``, lateral offset of the centre of gravity from the pin,
        + towards thrust [m]
    land_stiffness : ``K``, generalised stiffness of each land's first flexible mode
        [N/m]: the land gives way by ``q phi`` with ``phi = (z/L)^2`` (the skirt's open
        lower edge moves ``q``, the ring belt above holds), ``K q = sum (p + P_c) phi
        dA`` (docs/model.md §Skirt compliance); ``None``: a rigid skirt
    """

    length: float
    radius: float
    clearance: float
    arc_deg: float
    profile_z: tuple[float, ...]
    profile_drop: tuple[float, ...]
    ovality: float
    pin_height: float
    cg_height: float
    cg_offset: float = 0.0
    land_stiffness: float | None = None

    def __post_init__(self) -> None:
        _positive("geometry.length", self.length)
        _positive("geometry.radius", self.radius)
        _positive("geometry.clearance", self.clearance, 1e-3)
        _positive("geometry.arc_deg", self.arc_deg, 180.0)
        z = np.asarray(self.profile_z, float)
        d = np.asarray(self.profile_drop, float)
        if z.ndim != 1 or z.shape != d.shape or z.size < 2 or not np.all(np.diff(z) > 0.0):
            raise InputError(
                "geometry.profile_z", self.profile_z, "increasing, as long as the drops"
            )
        if not (np.all(np.isfinite(d)) and np.all(d >= 0.0)):
            raise InputError("geometry.profile_drop", self.profile_drop, ">= 0")
        if not (math.isfinite(self.ovality) and self.ovality >= 0.0):
            raise InputError("geometry.ovality", self.ovality, ">= 0")
        for name in ("pin_height", "cg_height", "cg_offset"):
            if not math.isfinite(getattr(self, name)):
                raise InputError(f"geometry.{name}", getattr(self, name), "finite")
        if self.land_stiffness is not None:
            _positive("geometry.land_stiffness", self.land_stiffness, 1e12)

    def drop(self, z: np.ndarray) -> np.ndarray:
        """Barrel drop ``f(z)`` [m]."""
        return np.interp(z, self.profile_z, self.profile_drop)


@dataclass(frozen=True)
class PistonInertia:
    """Masses of the secondary motion (paper Eq. 4).

    piston_mass : ``m_pis``, piston with rings, without the pin [kg]
    pin_mass : ``m_pin`` [kg]
    piston_inertia : ``I_pis``, about the centre of gravity and the pin direction [kg m^2]
    """

    piston_mass: float
    pin_mass: float
    piston_inertia: float

    def __post_init__(self) -> None:
        _positive("inertia.piston_mass", self.piston_mass)
        _positive("inertia.pin_mass", self.pin_mass)
        _positive("inertia.piston_inertia", self.piston_inertia)


@dataclass(frozen=True)
class SkirtSurfaces:
    """Skirt and liner surfaces: roughness, asperities, boundary friction.

    sigma_skirt, sigma_liner : RMS roughness of each surface [m]
    gamma : Peklenik surface-pattern parameter of both [-], 1/3 to 9 (below 1/3 the
        Patir–Cheng pressure factor vanishes inside the fits' range)
    n_beta_sigma : asperity group ``n beta sigma`` [-]
    sigma_over_beta : ``sigma / beta`` [-]
    composite_modulus : ``E'`` with ``2/E' = (1-nu1^2)/E1 + (1-nu2^2)/E2`` [Pa]
    boundary_friction : ``mu_f`` on the asperity load [-]
    """

    sigma_skirt: float
    sigma_liner: float
    gamma: float
    n_beta_sigma: float
    sigma_over_beta: float
    composite_modulus: float
    boundary_friction: float

    def __post_init__(self) -> None:
        _positive("surfaces.sigma_skirt", self.sigma_skirt, 1e-5)
        _positive("surfaces.sigma_liner", self.sigma_liner, 1e-5)
        if not (1.0 / 3.0 - 1e-12 <= self.gamma <= 9.0):
            raise InputError("surfaces.gamma", self.gamma, "1/3 .. 9")
        _positive("surfaces.n_beta_sigma", self.n_beta_sigma, 1.0)
        _positive("surfaces.sigma_over_beta", self.sigma_over_beta, 1.0)
        _positive("surfaces.composite_modulus", self.composite_modulus)
        if not (math.isfinite(self.boundary_friction) and 0.0 <= self.boundary_friction < 1.0):
            raise InputError("surfaces.boundary_friction", self.boundary_friction, "0 .. 1")

    @property
    def sigma(self) -> float:
        """Composite RMS roughness [m]."""
        return rough.combined_roughness(self.sigma_skirt, self.sigma_liner)

    def asperities(self) -> rough.AsperityParams:
        return rough.AsperityParams.from_roughness(
            self.sigma, self.composite_modulus, self.n_beta_sigma, self.sigma_over_beta
        )


@dataclass(frozen=True)
class Lubricant:
    """Oil in the skirt clearance and where it comes from.

    viscosity : dynamic viscosity at the liner temperature [Pa s]
    film : ``"mass_conserving"``: the Elrod–Adams film of
        :func:`solver.skirt.kernels.skirt_mc_solve`, a film fraction carried
        from step to step, fed at the leading edge by the oil on the liner
        (:class:`LinerOil`): below the skirt the film ``lower_liner_film`` that the
        oil thrown off the crank keeps there, above it the film the oil-control ring
        leaves on its up-stroke. ``"reynolds"`` (the default): a film that ruptures
        at 0 gauge (Reynolds / Swift–Stieber) without transport, flooded unless
        ``oil_film`` is given
    oil_film : ``"reynolds"`` only: available oil film on the liner [m]; ``None``
        fully flooded. With a film ``h_oil`` the liner carries the flow ``U h_oil``
        into the clearance, which fills a gap of mean height ``h_T`` only to the
        fraction ``theta = min(1, 2 h_oil / h_T)``: a static fill, without transport
    lower_liner_film : mass-conserving film: the oil film on the liner below the
        skirt's lower edge, kept there by the oil thrown off the crank [m]; each
        down-stroke's inlet
    ring_film : mass-conserving film: the film the oil-control ring leaves below it on
        its up-stroke when the case does not solve the rings [m] (with the rings,
        the film the oil ring leaves at each instant, its exit flux over the liner's
        speed: :attr:`solver.rings.RingFilm.left_film`)
    ring_distance : mass-conserving film: from the oil-control ring's lower edge down
        to the skirt top [m]
    rings_read_liner : mass-conserving film, with the rings in the case: the
        oil-control ring reads the oil this film's liner map holds below it on its
        down-stroke, the rings and the skirt solved in turn
        (:func:`solver.case.share_liner_oil`); ``False``: the ring pack's own
        ``oil_film`` there
    """

    viscosity: float
    oil_film: float | None = None
    film: Literal["mass_conserving", "reynolds"] = "reynolds"
    lower_liner_film: float = 5e-6
    ring_film: float = 0.5e-6
    ring_distance: float = 3e-3
    rings_read_liner: bool = True

    def __post_init__(self) -> None:
        _positive("lubricant.viscosity", self.viscosity, 10.0)
        if self.oil_film is not None:
            _positive("lubricant.oil_film", self.oil_film, 1e-3)
        if self.film not in ("mass_conserving", "reynolds"):
            raise InputError("lubricant.film", self.film, "mass_conserving | reynolds")
        if self.film == "mass_conserving" and self.oil_film is not None:
            raise InputError(
                "lubricant.oil_film", self.oil_film, "None with the mass-conserving film",
                "the mass-conserving film takes its oil from lower_liner_film and the "
                "oil-control ring; a static oil_film goes with film = reynolds",
            )  # fmt: skip
        _positive("lubricant.lower_liner_film", self.lower_liner_film, 1e-3)
        _positive("lubricant.ring_film", self.ring_film, 1e-3)
        if not (math.isfinite(self.ring_distance) and 0.0 <= self.ring_distance < 0.1):
            raise InputError(
                "lubricant.ring_distance", self.ring_distance, "0 .. {}", bounds=(0.1,), unit="m"
            )

    @property
    def mass_conserving(self) -> bool:
        return self.film == "mass_conserving"


@dataclass(frozen=True)
class SkirtParams:
    """Everything the skirt model needs of an engine."""

    geometry: SkirtGeometry
    inertia: PistonInertia
    surfaces: SkirtSurfaces
    lubricant: Lubricant


@dataclass(frozen=True)
class SkirtNumerics:
    """Solver settings of the skirt.

    n_circumferential, n_axial : nodes of each land across (arc) and along the
        sliding (height) [-]; the power hangs on the height's nodes, hardly on the
        arc's (1 deg, against 60 x 40: 24 x 40 within 0.1 % at 2000 rpm full load,
        1500 rpm part load and 4000 rpm full load; 40 x 24 up to 1.6 % off)
    cycle_tol : cycles repeat until the largest change of ``e_t``, ``e_b`` between two
        cycles is at most ``cycle_tol * C`` [-]; after a warm-up (the Reynolds film)
        the first cycle's last 10 deg of eccentricities and deflections are held
        against the warm-up's: the cycle that ends where it started is the periodic
        one, and is kept (74 operating points, 1000-5500 rpm, both loads, 0-25 mm:
        every one ended within 4.6e-4 C of the warm-up, and its power within 1.6e-4
        of the third cycle's; 16 with compliant lands of 10 and 30 N/um: 2.7e-4 C,
        6e-6); otherwise whole cycles are compared
    max_cycles : cycles allowed before :class:`ConvergenceError` [-]
    newton_tol : a crank step is converged when the Newton correction moves the
        eccentricities by at most ``newton_tol * C`` [-], and that last correction is
        taken (the Reynolds film); the tilt is nearly free at low load and step errors
        add up: at 1e-4 the trace still changed by 3e-3 C from cycle to cycle after
        eight cycles. 5e-6 with the last correction taken against 1e-5 without it, on
        42 points (1000-5500 rpm, both loads, 0-25 mm, starved, compliant) held against
        1e-7: power within 6.4e-5 (was 1.3e-4), trace within 6.1e-4 C (was 1.2e-3 C),
        1.68 iterations a step (was 1.91). The mass-conserving film keeps its last
        iterate (its stored oil is that gap's) at the same tolerance
    max_newton : Newton iterations allowed per crank step (and per substep) [-]
    reynolds_rtol : PSOR tolerance: estimated error over the higher of the two lands'
        last peak pressures (the land with the lower peak is solved to the same
        absolute error, up to a relative 1e-3) [-]; 1e-5 puts the force error at
        centinewtons, against the newtons that ``newton_tol`` allows (the mean power
        moves by 3e-5 from 1e-6, at a third fewer sweeps)
    refresh_ratio : a fresh superposition Jacobian is taken when the least film of a
        land has changed by more than this factor since the last one [-]
    scheme : "bdf2" (second order) or "euler" (backward Euler); ``None`` (the default):
        BDF2 for the Reynolds film, backward Euler for the mass-conserving film, whose
        storage ``theta h_T`` is backward Euler: under BDF2 its squeeze sees
        ``(e - e_n)/dt = (e_n - e_{n-1})/(3 dt) + 2 v/3``, a lagged velocity, and at
        part load its motion varied from cycle to cycle and its power by 2-3.5 % a
        step halving, where backward Euler repeats and moves by 0.1 %
        (docs/validation.md, The skirt's oil supply)
    content_flux : the mass-conserving film's Couette flux through the faces inside a
        land: ``"limited"`` carries van Albada's limited face fraction (second order
        where the fraction is smooth, as in a ruptured film, and smooth in it, so the
        motion's Newton iteration sees no kink; the inlet and trailing faces stay
        upwind), ``"upwind"`` its upwind node's (first order). The skirt alone at 2000
        rpm, 0 mm, refined in step and grid together from 2 deg and 24 x 20 to 0.25 deg
        and 24 x 160: full load +4.9, +2.7, +0.2 % (upwind +3.3, +4.0, +1.6 %), part
        load +0.2, -6.1, -0.1 %; at the defaults 2.8 % under the limit at full load
        where upwind is 5.4 %, and at part load 6.6 % over it (upwind 7.4 %), an
        under-resolved rub late in compression that a 0.5 deg step mostly resolves
        (docs/validation.md, The mass-conserving film on finer grids). The warm-up's
        coarse pass runs on upwind faces: with the rings in the case at 1000 rpm part
        load the motion's Newton iteration stalled on limited ones there (2.8e-5 C
        against 5e-6 C). Not the default: it costs 1.3-1.7 times upwind's time, and its
        Newton iteration needs more substeps on coarse grids
    warmup_step_deg : crank step of a first pass over the cycle from rest, before the
        cycles that are compared [deg]; skipped unless at least twice the case's
        step. From rest the first cycle differs from the periodic one by 0.1-0.5 C
        and its end by far less (the films damp the transient within the cycle),
        so with the warm-up one cycle at the case's step usually ends where it
        started, where three were needed from rest. A coarse pass that fails starts
        again from rest at half its step, while that is at least twice the case's
        (``warmup_retries`` in the convergence)
    warmup_tail_deg : the warm-up's last part, before the cycle's end, at the
        case's step [deg]: the coarse pass is off the periodic motion by its own
        step error (at 4 deg, 3e-3 C at its end), which this much of the case's step
        damps (to 1e-4 - 3e-4 C at 2000 and 4000 rpm full, 1500 rpm part load,
        starved; 120 deg left 2e-3 C); the warm-up costs about 0.4 cycle
    power_tol : the mass-conserving film's cycles are also done when the cycle's
        friction power has changed by at most ``power_tol`` (relative) three times
        running, whatever the trace does [-]: its path can take one of two ways over
        part of the cycle while the power repeats (the skirt alone at 2000 rpm, 1 deg:
        part load ends at cycle 6, full load at 5, 6.5e-5 off the power it settles to
        by cycle 11). Three, not two: in a full case at part load the power wanders by
        up to 1 % from cycle to cycle, and once changed by 1.1e-3 and 1.0e-3 in a row
    average_cycles, mean_tol : the mass-conserving film's motion can vary from cycle
        to cycle for good (under BDF2 its power by 0.3-1 % at 2000 rpm; under backward
        Euler the skirt alone at part load and 1 deg, its cycles within 0.6 %). Where
        neither the trace nor the power repeats, its result is
        the mean of the last ``average_cycles`` cycles, phase by phase, once the
        standard error of their mean power is at most ``mean_tol`` (relative), the
        first ``_BURN_IN`` cycles left out [-]; the result names the cycles averaged,
        their spread and that error
    """

    n_circumferential: int = 24
    n_axial: int = 40
    cycle_tol: float = 1e-3
    max_cycles: int = 12
    newton_tol: float = 5e-6
    max_newton: int = 40
    reynolds_rtol: float = 1e-5
    refresh_ratio: float = 1.25
    scheme: Literal["bdf2", "euler"] | None = None
    content_flux: Literal["limited", "upwind"] = "upwind"
    warmup_step_deg: float = 4.0
    warmup_tail_deg: float = 180.0
    power_tol: float = 1e-3
    average_cycles: int = 8
    mean_tol: float = 5e-3

    def __post_init__(self) -> None:
        if self.n_circumferential < 4 or self.n_axial < 4:
            raise InputError("skirt.grid", (self.n_circumferential, self.n_axial), ">= 4 x 4")
        _positive("skirt.cycle_tol", self.cycle_tol, 1.0)
        _positive("skirt.newton_tol", self.newton_tol, 1.0)
        _positive("skirt.power_tol", self.power_tol, 1.0)
        _positive("skirt.mean_tol", self.mean_tol, 1.0)
        if self.average_cycles < 3:
            raise InputError("skirt.average_cycles", self.average_cycles, ">= 3")
        if self.max_cycles < 2 or self.max_newton < 2:
            raise InputError("skirt.max_cycles", self.max_cycles, ">= 2")
        if self.scheme not in ("bdf2", "euler", None):
            raise InputError("skirt.scheme", self.scheme, "bdf2 | euler | None")
        if self.content_flux not in ("limited", "upwind"):
            raise InputError("skirt.content_flux", self.content_flux, "limited | upwind")
        if not self.refresh_ratio > 1.0:
            raise InputError("skirt.refresh_ratio", self.refresh_ratio, "> 1")
        for name in ("warmup_step_deg", "warmup_tail_deg"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InputError(f"skirt.{name}", value, ">= 0")


# --------------------------------------------------------------------------- #
# Defaults of the paper engine
# --------------------------------------------------------------------------- #

_BORE = PAPER_L4.crank_train.bore
_LENGTH = 0.028
PAPER_L4_SKIRT = SkirtParams(
    geometry=SkirtGeometry(
        length=_LENGTH,
        radius=0.5 * _BORE,
        clearance=25e-6,
        arc_deg=60.0,
        profile_z=barrel_parabola(_LENGTH, 20e-6, 0.6)[0],
        profile_drop=barrel_parabola(_LENGTH, 20e-6, 0.6)[1],
        ovality=0.10e-3,
        pin_height=0.011,
        cg_height=0.006,
        cg_offset=0.0,
    ),
    inertia=PistonInertia(
        piston_mass=PAPER_L4.masses.piston,
        pin_mass=PAPER_L4.masses.pin,
        piston_inertia=1.3e-4,
    ),
    surfaces=SkirtSurfaces(
        sigma_skirt=0.4e-6,
        sigma_liner=0.3e-6,
        gamma=1.0,
        n_beta_sigma=0.04,
        sigma_over_beta=1e-3,
        composite_modulus=rough.composite_modulus(75e9, 0.33, 110e9, 0.26),
        boundary_friction=0.1,
    ),
    lubricant=Lubricant(viscosity=6.8e-3, oil_film=None),
)


# --------------------------------------------------------------------------- #
# One land
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class LandForces:
    """Film integrals of one land on the skirt.

    hydro_force, contact_force : lateral, + towards thrust [N]
    hydro_moment, contact_moment : about the pin, counter-clockwise [N m]
    friction, friction_moment : hydrodynamic shear plus boundary friction along the
        skirt axis, + towards the crank [N], and its moment about the pin [N m]
    hydro_friction : the shear part of ``friction`` [N]
    min_film : least nominal gap [m]
    """

    hydro_force: float
    hydro_moment: float
    contact_force: float
    contact_moment: float
    friction: float
    friction_moment: float
    hydro_friction: float
    min_film: float


@dataclass(frozen=True)
class FilmForces:
    """Both lands at one instant (:func:`film_forces`)."""

    thrust: LandForces
    antithrust: LandForces


def sor_omega(nx: int, nz: int) -> float:
    """Fixed PSOR factor for a land of ``nx x nz`` nodes.

    Young's optimum ``2/(1 + sqrt(1 - rho^2))`` for the 5-point operator whose Jacobi
    radius is ``rho = 1 - (pi^2/4)(1/mx^2 + 1/mz^2)``, on a pressurised zone of the
    land's whole width and two thirds of its height (``mx = nx - 1``,
    ``mz = 2(nz-1)/3``): the cavitated part, downstream, is pinned. Measured over
    a converged solve at 24 x 40 (each solve from a neighbouring state, rtol 1e-5):
    22-24 sweeps a solve at 1.75-1.8 (this factor: 1.77), 27 at 1.71, 33 at 1.85,
    39 at 1.6; at 60 x 40 it gives 1.83 where 1.81 was measured best (65-110
    sweeps at rtol 1e-6), against about 300 at the 1.95-1.99 that the adaptive
    factor of :func:`solver.lubrication.reynolds.solve` reaches on these films.
    """
    mx, mz = nx - 1.0, 2.0 * (nz - 1) / 3.0
    rho = 1.0 - 0.25 * math.pi**2 * (1.0 / mx**2 + 1.0 / mz**2)
    return 2.0 / (1.0 + math.sqrt(max(1.0 - rho * rho, 1e-12)))


_H_CONTACT = 8.0
"""Above this film ratio the asperity pressure (below 1e-16 of its value at H = 0),
``h_T - h`` and ``1 - dh_T/dh`` (below 1e-15) are taken as zero and not evaluated."""
_MAX_BACKTRACKS = 6
"""Step halvings allowed per crank step when a Newton step raises the residual."""
_H_FS = 7.0
"""Above this ratio the Patir–Cheng roughness shear factor is zero as published."""
_MAX_SWEEPS = 50_000
"""PSOR sweep limit (that of :class:`solver.lubrication.reynolds.ReynoldsSettings`)."""
_CHECK_EVERY = 5
"""PSOR sweeps between convergence measurements."""
_FD_STEP = 1e-3
"""Forward-difference step of the mass-conserving Jacobian, over the least film
(or sigma, whichever is larger) [-]."""

_SECANT_TRIES = 4
"""Secant steps tried for a compliant land's deflection before it is bracketed."""
_MAX_DEFLECTION_ITERATIONS = 60
"""Film solves allowed to settle a compliant land's deflection at one state; it takes
two or three (docs/model.md §Skirt compliance)."""
_THETA_TOL = 1e-9
"""Largest change of a film fraction in the last measured sweep of a converged
mass-conserving solve [-]."""
_BOW = 0.125
"""The length over which the liner strip takes the oil an edge pushes ahead of it (and
a reversing edge's outflow), over the skirt's axial spacing [-]."""


class _Eval:
    """One land solved at one state: its forces and what the Jacobian needs."""

    __slots__ = (
        "H",
        "cond_x",
        "cond_z",
        "content",
        "couette",
        "deflection",
        "dhdt",
        "dp",
        "eta_z",
        "fill",
        "flows",
        "forces",
        "h",
        "ht",
        "hx",
        "hz",
        "p",
        "pc",
        "poiseuille",
        "slope",
        "speed",
        "state",
        "sweeps",
        "theta",
    )


@dataclass
class _Timer:
    film: float = 0.0
    psor: float = 0.0
    jacobian: float = 0.0


class _Land:
    """A land's grid and the parts of its film that do not move; the film, the
    PSOR solve and the integrals are the compiled kernels of
    :mod:`solver.skirt.kernels` (``skirt_film``, ``skirt_psor``,
    ``skirt_forces``, ``skirt_jacobian``)."""

    def __init__(
        self, side: float, params: SkirtParams, numerics: SkirtNumerics, cp: float, timer: _Timer
    ):
        g = params.geometry
        s = params.surfaces
        self.side = side
        self.sigma = s.sigma
        # Reynolds in the skirt's frame: the liner moves (surface 1 of phi_s); the shear
        # on the skirt: the skirt moves relative to the liner (surface 1 of phi_fs)
        v_liner = s.sigma_liner**2 / (s.sigma_liner**2 + s.sigma_skirt**2)
        v_skirt = s.sigma_skirt**2 / (s.sigma_liner**2 + s.sigma_skirt**2)
        self.shares_s = (v_liner, v_skirt)
        self.shares_fs = (v_skirt, v_liner)
        self.rows_x = kern.skirt_rows(1.0 / s.gamma)  # phi_x(gamma) = phi_z(1/gamma)
        self.rows_z = kern.skirt_rows(s.gamma)
        self.table = kern.skirt_gt_table()
        self.fits = kern.skirt_fit_table(self.rows_x, self.rows_z)
        # the oil at this instant, (eta0, eta_inf, rate_c, m, thin) as the kernels take
        # it (solver.lubrication.oil.FilmViscosity); the lubricant's fixed one to start
        eta = params.lubricant.viscosity
        self.vis = np.array([eta, eta, 1.0, 1.0, 0.0])
        oil = params.lubricant.oil_film
        self.oil = -1.0 if oil is None else oil
        self.mc = params.lubricant.mass_conserving
        self.mu = s.boundary_friction
        asp = s.asperities()
        self.kpc = asp.pressure_coefficient * asp.composite_modulus
        half = 0.5 * g.radius * math.radians(g.arc_deg)
        nx, nz = numerics.n_circumferential, numerics.n_axial
        self.shape = (nx, nz)
        self.grid = rey.Grid2D(
            rey.Grid1D.uniform(2.0 * half, nx, start=-half), rey.Grid1D.uniform(g.length, nz)
        )
        th = self.grid.x.nodes / g.radius
        z = self.grid.z.nodes
        self.cos = np.ascontiguousarray(np.cos(th))
        self.cos_max = float(self.cos.max())
        ovality = 0.25 * g.ovality * (1.0 - np.cos(2.0 * th))
        self.h0 = np.ascontiguousarray(g.clearance + g.drop(z)[None, :] + ovality[:, None])
        self.dh = tuple(
            np.ascontiguousarray(side * self.cos[:, None] * n[None, :])
            for n in (1.0 - z / g.length, z / g.length)
        )  # dh/de_t, dh/de_b
        self.arm = np.ascontiguousarray(g.pin_height - z)
        self.dz = np.array(self.grid.z.spacing)
        self.dx = np.array(self.grid.x.spacing)
        self.wx = np.array(self.grid.x.widths)
        self.wz = np.array(self.grid.z.widths)
        self.farm = side * g.radius * self.cos + cp  # arm of an axial force about the pin
        self.rtol = numerics.reynolds_rtol
        self.limited = numerics.content_flux == "limited"
        self.omega = sor_omega(nx, nz)
        self.timer = timer
        self.last: _Eval | None = None
        self._peak = 0.0
        self.units: np.ndarray | None = None  # pressure per unit (U, v_t, v_b, e_t, e_b)
        self.accepted: tuple[np.ndarray, ...] = ()  # the last three steps', oldest first
        self.first = False
        # the mass-conserving film's state: the fraction and mean gap of the last
        # accepted (sub)step, the liner's film ahead of each column's inlet for this
        # step, the oil flows of the (sub)steps since the last liner update
        self.theta_old = np.ones((nx, nz))
        self.ht_old = np.ascontiguousarray(self.h0.copy())
        self.h_in = np.zeros(nx)
        self.h_in_step = np.zeros(nx)
        self.step_flows = np.zeros((kern.SKIRT_FLOWS, nx))
        self.stored = 0.0  # oil in the clearance at the last accepted (sub)step [m^3]
        # the compliant land (docs/model.md §Skirt compliance): its mode, the
        # deflection of the last evaluation and of the last accepted (sub)step
        self.stiffness = g.land_stiffness
        self.mode = np.ascontiguousarray(np.broadcast_to((z / g.length) ** 2, (nx, nz)))
        self.node_area = np.outer(self.wx, self.wz)
        self.mode_area = self.mode * self.node_area
        self.deflection = 0.0
        self.deflection_old = 0.0
        self.deflection_older = 0.0  # of the (sub)step before
        self.deflection_slope = g.land_stiffness or 1.0  # d(K q - Q)/dq, last settled
        self.dt = 0.0  # the time step of the last evaluation (the deflection's squeeze)
        # crank steps accepted, and the face viscosities of this step's first film solve
        self.step = 0
        self._eta_step: tuple[int, bytes, np.ndarray, np.ndarray] | None = None
        # (state, deflection, old deflection, d deflection / d state) of the last
        # Jacobian: the start of the next evaluations within its (sub)step
        self.predictor: tuple[np.ndarray, float, float, np.ndarray] | None = None

    def accept(self) -> None:
        """The last evaluation ends a crank step: keep its pressure for the next start."""
        assert self.last is not None
        self.accepted = (*self.accepted[-2:], self.last.p)
        self.first = True
        self.step += 1

    def accept_film(self, dt: float) -> None:
        """The last evaluation ends a (sub)step of ``dt``: its film fraction and mean
        gap are the next one's old state, its oil flows join the step's."""
        ev = self.last
        assert ev is not None
        self.theta_old = ev.theta.copy()
        self.ht_old = ev.ht.copy()
        self.step_flows += dt * ev.flows
        self.stored = self.content_volume(ev)

    def content_volume(self, ev: _Eval) -> float:
        """Oil held in the interior of the land's clearance, ``sum theta h_T dA`` [m^3]."""
        area = self.node_area[1:-1, 1:-1]
        return float(np.sum(ev.theta[1:-1, 1:-1] * ev.ht[1:-1, 1:-1] * area))

    def accept_deflection(self) -> None:
        """The last evaluation ends a (sub)step: its deflection is the next one's old."""
        assert self.last is not None
        self.deflection_older = self.deflection_old
        self.deflection_old = self.last.deflection

    def film_state(self) -> tuple:
        flows = self.step_flows.copy()
        deflections = (self.deflection_old, self.deflection_older)
        return (self.theta_old, self.ht_old, flows, self.stored, deflections)

    def restore_film(self, saved: tuple) -> None:
        self.theta_old, self.ht_old, flows, self.stored, deflections = saved
        self.deflection_old, self.deflection_older = deflections
        self.step_flows = flows.copy()

    def _warm(self, state: np.ndarray) -> np.ndarray:
        """A start for PSOR: at a step's first iteration the pressures of the last three
        steps extrapolated in time (quadratically; 11 % fewer sweeps than from two,
        and fewer than the unit fields give); then the last pressure moved along the
        unit fields of the last Jacobian by the change of state; zero before the
        first solve."""
        last = self.last
        if last is None:
            return np.zeros(self.shape)
        acc = self.accepted
        if self.first and len(acc) == 3:
            p = np.maximum(3.0 * acc[2] - 3.0 * acc[1] + acc[0], 0.0)
        elif self.first and len(acc) == 2:
            p = np.maximum(2.0 * acc[1] - acc[0], 0.0)
        elif self.units is not None:
            ds = state - last.state
            p = np.maximum(last.p + (ds @ self.units.reshape(5, -1)).reshape(self.shape), 0.0)
        else:
            p = last.p
        self.first = False
        return p

    @property
    def peak(self) -> float:
        """Peak film pressure of the last solve [Pa] (0 before the first)."""
        return self._peak

    def tolerance(self, p_ref: float) -> float:
        """PSOR tolerance for an absolute error of ``reynolds_rtol * p_ref``."""
        peak = self.peak
        rtol = self.rtol if peak <= 0.0 else self.rtol * max(p_ref / peak, 1.0)
        if peak <= 0.0 and p_ref > 0.0:
            rtol = 1e-3
        return min(rtol, max(self.rtol, 1e-3))

    def evaluate(
        self,
        e: np.ndarray,
        v: np.ndarray,
        piston_speed: float,
        warm: bool = True,
        p_ref: float = 0.0,
        dt: float = 0.0,
    ) -> _Eval:
        """The land's film at ``e``, ``v`` and the piston speed (:meth:`film`); a
        compliant land at the deflection ``q`` of its mode where

        .. math:: K q = \\sum (p + P_c)\\,\\phi\\,dA, \\qquad
                  h = h_{rigid} + q\\phi, \\qquad
                  \\partial h/\\partial t \\mathrel{+}= \\phi\\,(q - q_{old})/\\Delta t

        (docs/model.md §Skirt compliance; the mass-conserving film takes the
        deflection's rate through its storage, the gap stepped from the accepted one,
        deflection and all). The residual ``r(q) = K q - Q(q)`` rises
        with ``q`` (the deflection's squeeze resists it, ``~1/dt``): its root is
        sought by the secant from the last one with the last slope, and where that
        does not settle in a few steps bracketed by steps of ``-r/K``, doubled until
        the sign changes, and found by the Illinois secant; to a deflection error of
        ``3 reynolds_rtol`` of ``q`` (the film's own accuracy) plus 1e-6 of the least
        rigid gap."""
        k = self.stiffness
        if k is None:
            out = self.film(self.h0, e, v, piston_speed, warm, p_ref, dt)
            out.deflection = 0.0
            return out
        q_old = self.deflection_old
        self.dt = dt

        def residual(q: float) -> tuple[float, _Eval]:
            rate = (q - q_old) / dt if dt > 0.0 else 0.0
            ev = self.film(self.h0 + q * self.mode, e, v, piston_speed, warm, p_ref, dt, rate)
            ev.deflection = q
            return k * q - float(np.sum((ev.p + ev.pc) * self.mode_area)), ev

        if self.predictor is not None and self.predictor[2] == q_old:
            x_ref, q_ref, _, dq_dx = self.predictor
            x = np.concatenate([v, e])
            qa = max(q_ref + float(dq_dx @ (x - x_ref)), 0.0)
        elif self.deflection == q_old:  # a step's first evaluation: extrapolated in time
            qa = max(2.0 * q_old - self.deflection_older, 0.0)
        else:
            qa = self.deflection
        ra, best = residual(qa)
        h_least = float(self.h0.min())
        tol = 1e-6 * k * h_least + 3.0 * self.rtol * abs(k * qa - ra)
        if abs(ra) > tol:
            # first the secant from the last settled slope (the film's stiffness moves
            # slowly from one evaluation to the next): two or three solves
            slope, q1, r1 = self.deflection_slope, qa, ra
            for _ in range(_SECANT_TRIES):
                q0, r0 = q1, r1
                q1 = max(q0 - r0 / slope, 0.0)
                r1, ev = residual(q1)
                if abs(r1) < abs(ra):
                    qa, ra, best = q1, r1, ev
                if abs(r1) <= tol or q1 == q0 or r1 == r0:
                    break
                slope = (r1 - r0) / (q1 - q0)
                if slope <= 0.0:  # not monotone here: bracket instead
                    break
            if slope > 0.0:
                self.deflection_slope = max(slope, k)
        if abs(ra) > tol:
            grow = 1.0
            qb = max(qa - ra / k, 0.0)
            rb, best = residual(qb)
            while rb * ra > 0.0:  # the film's wedge gains faster than K: step farther
                grow *= 2.0
                if grow > 1024.0:
                    raise rey.ConvergenceError(
                        f"skirt compliance: no deflection balances the film near {qb:.3e} m"
                    )
                qa, ra = qb, rb
                qb = max(qa - grow * ra / k, 0.0)
                rb, best = residual(qb)
            lo, r_lo, hi, r_hi = (qa, ra, qb, rb) if ra < 0.0 else (qb, rb, qa, ra)
            r, side = rb, 0
            # the bracket is done at the deflection's own tolerance: on the
            # mass-conserving film the root can sit on a jump (a fill front crossing a
            # node), where the residual never comes within tol, and the secant crawls
            # at a jump: the bracket is halved when it did not halve in two solves
            q_tol = 1e-6 * h_least + 3.0 * self.rtol * hi
            widths = [math.inf, math.inf]
            for _ in range(_MAX_DEFLECTION_ITERATIONS):
                if abs(r) <= tol or hi - lo <= q_tol:
                    break
                if hi - lo > 0.5 * widths[0]:
                    q = 0.5 * (lo + hi)
                else:
                    q = hi - r_hi * (hi - lo) / (r_hi - r_lo)
                widths = [widths[1], hi - lo]
                r, best = residual(q)
                if r > 0.0:
                    hi, r_hi = q, r
                    if side == 1:
                        r_lo *= 0.5  # Illinois: the stale end's weight halved
                    side = 1
                else:
                    lo, r_lo = q, r
                    if side == -1:
                        r_hi *= 0.5
                    side = -1
            else:
                raise rey.ConvergenceError(
                    f"skirt compliance: the deflection did not settle in "
                    f"{_MAX_DEFLECTION_ITERATIONS} film solves (bracket {lo:.3e}-{hi:.3e} m)"
                )
        # the settled evaluation is the land's last (the step's start, its accepted
        # deflection), whichever trial came last
        self.last, self._peak = best, float(best.p.max())
        self.deflection = best.deflection
        return best

    def film(
        self,
        h0: np.ndarray,
        e: np.ndarray,
        v: np.ndarray,
        piston_speed: float,
        warm: bool = True,
        p_ref: float = 0.0,
        dt: float = 0.0,
        deflection_rate: float = 0.0,
    ) -> _Eval:
        """Solve the land of undeflected gap ``h0`` at eccentricities ``e``, their
        rates ``v`` [m, m/s] and the piston speed ``dY/dt`` [m/s], the mode deflecting
        at ``deflection_rate`` [m/s] (its squeeze); ``p_ref`` sets the PSOR tolerance
        (:meth:`tolerance`), 0 for ``reynolds_rtol`` itself. The mass-conserving film
        steps ``dt`` [s] from the accepted state (``dt = 0``: steady, the fraction
        transported only)."""
        t0 = time.perf_counter()
        nx, nz = self.shape
        speed = -piston_speed  # the liner, in the skirt's frame
        state = np.array([speed, v[0], v[1], e[0], e[1]])
        e = np.ascontiguousarray(e, dtype=float)
        v = np.ascontiguousarray(v, dtype=float)
        out = _Eval()
        out.speed, out.state = speed, state
        # one block per shape: node fields, x-face fields, z-face fields, PSOR fields
        out.h, out.H, out.ht, out.slope, out.fill, out.dhdt, out.pc = np.empty((7, nx, nz))
        out.hx, out.cond_x = np.empty((2, nx - 1, nz))
        zf = np.empty((7, nx, nz - 1))
        out.hz, out.cond_z, out.content, out.eta_z, out.couette, out.poiseuille, out.dp = zf
        st = np.empty((7, nx, nz))
        p_start = self._warm(state) if warm else np.zeros((nx, nz))
        sig = self.sigma
        vis, eta_x = self._face_viscosities(out)
        kern.skirt_film(
            h0, self.dh[0], self.dh[1], e, v, speed, sig, vis,
            -1.0 if self.mc else self.oil,
            *self.shares_s, self.rows_x, self.rows_z, self.table, self.fits, self.kpc, H_FLOOR,
            _H_CONTACT, self.dx, self.dz, self.wx, self.wz, p_start,
            out.h, out.H, out.ht, out.slope, out.fill, out.dhdt, out.pc, out.hx, out.hz,
            out.cond_x, out.cond_z, out.content, out.eta_z, st, eta_x,
        )  # fmt: skip
        if 0.0 < vis[4] < 1.5:  # the Cross law evaluated: this step's later solves reuse it
            self._eta_step = (self.step, vis.tobytes(), eta_x, out.eta_z.copy())
        if deflection_rate != 0.0 and not self.mc:
            # the squeeze of the deflecting land, as skirt_film's (the mass-conserving
            # film's storage steps the gap, deflection and all, from the accepted one)
            squeeze = deflection_rate * self.mode
            st[5, 1:-1, 1:-1] -= (out.fill * out.slope * squeeze * self.node_area)[1:-1, 1:-1]
            out.dhdt += squeeze
        t1 = time.perf_counter()
        if self.mc:
            self._solve_mc(out, st, warm, p_ref, dt)
        else:
            sweeps, _, rel, status = kern.skirt_psor(
                st[6], st[0], st[1], st[2], st[3], st[4], st[5],
                self.omega, self.tolerance(p_ref), 0.0, _MAX_SWEEPS, _CHECK_EVERY,
            )  # fmt: skip
            if status != OK:
                raise rey.ConvergenceError(
                    f"2-D Reynolds cavitation (PSOR): {STATUS_TEXT.get(status, status)} "
                    f"after {sweeps} sweeps; estimated error {rel:.2e} of the peak"
                )
            out.p = st[6]
        t2 = time.perf_counter()
        f = kern.skirt_forces(
            out.p, out.h, out.H, out.hz, out.fill, out.pc, piston_speed, sig, out.eta_z,
            self.oil < 0.0 and not self.mc, *self.shares_fs, self.rows_z, self.fits, _H_FS,
            self.mu, self.side, self.cos, self.arm, self.farm, self.dz, self.wx, self.wz,
            out.couette, out.poiseuille, out.dp,
        )  # fmt: skip
        out.forces = LandForces(*f)
        self.last = out
        self._peak = float(out.p.max())
        self.timer.film += (t1 - t0) + (time.perf_counter() - t2)
        self.timer.psor += t2 - t1
        return out

    def _face_viscosities(self, out: _Eval) -> tuple[np.ndarray, np.ndarray]:
        """The oil for :func:`solver.skirt.kernels.skirt_film` and its x-faces' array:
        with shear thinning, a crank step's first film solve evaluates the Cross law at
        each node's ``|U|/h`` and the step's later solves (Newton's iterates, a
        compliant land's deflections) take those face viscosities as they are (``thin
        = 2``): the gap moves by a small part of itself within a step, and the law's
        power is most of the film's cost on the oil (measured: the skirt on 5W-30 at
        2000 rpm full load, 12 mm, within 5e-6 of its power either way)."""
        nx, nz = self.shape
        cached = self._eta_step
        if self.vis[4] > 0.0 and cached is not None and cached[0] == self.step:
            if cached[1] == self.vis.tobytes():
                out.eta_z[:] = cached[3]
                vis = self.vis.copy()
                vis[4] = 2.0
                return vis, cached[2]  # read, not written, by the kernel
        return self.vis, np.empty((nx - 1, nz))

    def _solve_mc(self, out: _Eval, st: np.ndarray, warm: bool, p_ref: float, dt: float):
        """The mass-conserving film (:func:`solver.skirt.kernels.skirt_mc_solve`)
        from the last evaluation's pressure and fraction; ``out.fill`` becomes the
        fraction (the shear and the Jacobian read it there), the squeeze rate zero
        (the film's storage term carries it, through the gap)."""
        last = self.last
        p = st[6]
        if not warm or last is None:
            p[:] = 0.0
            theta = self.theta_old.copy()
        else:
            theta = last.theta.copy()
        flows = np.empty((kern.SKIRT_FLOWS, self.shape[0]))
        # a full film's Couette content h_T + sigma phi_s, kept positive: the shear flow
        # factor's term can pass h_T where the gap closes onto the asperities
        out.content = np.maximum(out.content, 0.5 * out.hz)
        inv_dt = 1.0 / dt if dt > 0.0 else 0.0
        sweeps, rel, status = kern.skirt_mc_solve(
            p, theta, st[0], st[1], st[2], st[3], st[4], out.content, out.ht,
            self.theta_old, self.ht_old, inv_dt, out.speed, self.h_in, self.wx, self.wz,
            self.omega, self.tolerance(p_ref), _THETA_TOL, _MAX_SWEEPS, _CHECK_EVERY, flows,
            self.limited,
        )  # fmt: skip
        if status != OK:
            raise rey.ConvergenceError(
                f"mass-conserving skirt film: {STATUS_TEXT.get(status, status)} after "
                f"{sweeps} sweeps; estimated error {rel:.2e} of the peak"
            )
        out.p = p
        out.theta = theta
        out.fill = theta
        out.flows = flows
        out.sweeps = sweeps
        out.dhdt = np.zeros_like(out.dhdt)

    def jacobian(self, ev: _Eval) -> np.ndarray:
        """d(F, M, F_f, M_f)/d(v_t, v_b, e_t, e_b), shape (4, 4).

        The fluid part by superposition on the cavitated set of ``ev``
        (:func:`solver.skirt.kernels.skirt_jacobian`): unit inputs for the two
        squeeze velocities and, for the two eccentricities, the change of the
        discrete equation with the gap at the present pressure (conductances
        ``h^3``, Couette content ``h_T``, the squeeze factor ``dh_T/dh``; the flow
        factors' own slopes are left out); the asperities analytically
        (``dF_5/2/dH = -5/2 F_3/2``); a compliant land's give added (:meth:`_give`).
        """
        jac, self.units = self._superpose(ev, self.dh, self.cos, self.arm)
        if self.stiffness is None:
            return jac
        return jac + self._give(ev)

    def _give(self, ev: _Eval) -> np.ndarray:
        """What a compliant land's give adds to its Jacobian: with ``R = K q - G(x, q)
        = 0`` (``G = sum (p + P_c) phi dA``, ``x = (v_t, v_b, e_t, e_b)``) the forces
        ``Q(x, q)`` change by ``Q_q dq/dx``, ``dq/dx = G_x / (K - G_q)``, where ``q``
        enters both the gap (``phi``) and the squeeze (``phi/dt``). Each part is the
        superposition of :func:`solver.skirt.kernels.skirt_jacobian` with the mode for
        the gap's change, or ``phi`` (which varies along ``z`` alone) for the arm of
        the moment row, ``cos = 1``: that row is then ``-s G``."""
        ones = np.ones_like(self.cos)
        arm_g = np.ascontiguousarray(self.mode[0])
        modes = (self.mode, self.mode)
        g_x = -self.side * self._superpose(ev, self.dh, ones, arm_g)[0][1]
        q_jac = self._superpose(ev, modes, self.cos, self.arm)[0]
        g_jac = self._superpose(ev, modes, ones, arm_g)[0]
        rate = 1.0 / self.dt if self.dt > 0.0 else 0.0
        q_q = q_jac[:, 2] + rate * q_jac[:, 0]
        g_q = -self.side * (g_jac[1, 2] + rate * g_jac[1, 0])
        assert self.stiffness is not None
        dq_dx = g_x / (self.stiffness - g_q)
        # the deflection's slope, for the next evaluations' start in this (sub)step
        self.predictor = (ev.state[1:5].copy(), ev.deflection, self.deflection_old, dq_dx)
        return np.outer(q_q, dq_dx)

    def _superpose(
        self, ev: _Eval, dh: tuple[np.ndarray, np.ndarray], cos: np.ndarray, arm: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """:func:`solver.skirt.kernels.skirt_jacobian` at ``ev`` for the gap's
        changes ``dh`` and the weights ``cos`` (across) and ``arm`` (along): the
        (4, 4) Jacobian and the unit pressure fields."""
        t0 = time.perf_counter()
        nx, nz = self.shape
        units = np.empty((5, nx, nz))
        jac = np.empty((4, 4))
        status = kern.skirt_jacobian(
            ev.p, ev.H, ev.fill, ev.slope, ev.dhdt, dh[0], dh[1], ev.hx, ev.hz,
            ev.cond_x, ev.cond_z, ev.content, ev.speed, self.sigma, self.table, self.kpc,
            self.mu, self.side, H_FLOOR, _H_CONTACT, cos, arm, self.farm,
            self.dx, self.dz, self.wx, self.wz, ev.couette, ev.poiseuille, ev.dp, units, jac,
        )  # fmt: skip
        if status != OK:
            raise rey.ConvergenceError("superposition: the free nodes' matrix is not SPD")
        self.timer.jacobian += time.perf_counter() - t0
        return jac, units


# --------------------------------------------------------------------------- #
# The cycle
# --------------------------------------------------------------------------- #


@dataclass
class _Stats:
    evaluations: int = 0
    jacobians: int = 0
    newton: int = 0
    steps: int = 0
    max_newton: int = 0
    substeps: int = 0
    t_total: float = 0.0
    timer: _Timer = field(default_factory=_Timer)
    iterations: list[int] = field(default_factory=list)


OIL_BOOKS = ("inflow", "backflow", "outflow", "side", "stored", "supply", "ring_in", "ring_out",
             "liner")  # fmt: skip
"""The oil books of a mass-conserving cycle, per land [m^3]: the gap's inflow at the
leading edge, backflow out through it, outflow at the trailing edge, leakage at the
sides and the change of the oil it holds; the strip's oil from the crank, from the
oil-control ring and scraped by it, and the change of the oil on it."""


class _Model:
    """Both lands of one solve, the liner's oil under each (mass-conserving film), and
    the counters."""

    def __init__(self, params: SkirtParams, numerics: SkirtNumerics, cp: float):
        self.stats = _Stats()
        self.lands = (
            _Land(-1.0, params, numerics, cp, self.stats.timer),
            _Land(1.0, params, numerics, cp, self.stats.timer),
        )
        self.lub = params.lubricant
        self.mc = self.lub.mass_conserving
        self.compliant = params.geometry.land_stiffness is not None
        self.length = params.geometry.length
        self.dt = 0.0
        self.liners: tuple[LinerOil, ...] = ()
        # the liner between the lands, which no land wipes: the oil ring lays and
        # scrapes it and the crank wets it, as under the lands
        self.off_land: LinerOil | None = None
        circumference = 2.0 * math.pi * params.geometry.radius
        self.off_width = max(circumference - sum(float(x.wx.sum()) for x in self.lands), 0.0)
        self.circumference = circumference
        self.below_ring = 0.0  # the film just below the oil ring at the last step [m]
        self.books = np.zeros((2, len(OIL_BOOKS)))
        self._sweep: list[tuple[float, float, np.ndarray, bool]] = []

    def lay_liner(self, y: np.ndarray) -> None:
        """The liner strips under both lands for piston positions ``y`` [m], wet with
        ``lower_liner_film`` to start."""
        g = self.lands[0].grid.z
        spread = _BOW * float(g.nodes[1] - g.nodes[0])
        s_min = float(np.min(y)) - self.lub.ring_distance - 3.0 * spread
        s_max = float(np.max(y)) + self.length + 3.0 * spread
        nx = self.lands[0].shape[0]
        film = self.lub.lower_liner_film
        self.liners = tuple(LinerOil(nx, s_min, s_max, spread, film) for _ in self.lands)
        self.off_land = LinerOil(1, s_min, s_max, spread, film)
        for land in self.lands:
            land.theta_old[:] = np.minimum(1.0, 2.0 * film / land.h0)

    def evaluate(self, e: np.ndarray, v: np.ndarray, piston_speed: float) -> list[_Eval]:
        self.stats.evaluations += 1
        p_ref = max(land.peak for land in self.lands)
        dt = self.dt
        return [land.evaluate(e, v, piston_speed, p_ref=p_ref, dt=dt) for land in self.lands]

    def accept(self) -> None:
        for land in self.lands:
            land.accept()

    def accept_film(self, dt: float) -> None:
        if self.mc:
            for land in self.lands:
                land.accept_film(dt)
        if self.compliant:
            for land in self.lands:
                land.accept_deflection()

    def film_state(self) -> list[tuple]:
        return [land.film_state() for land in self.lands]

    def restore_film(self, saved: list[tuple]) -> None:
        for land, state in zip(self.lands, saved, strict=True):
            land.restore_film(state)

    def begin_step(self, y_prev: float, y_now: float, piston_speed: float, dt: float) -> None:
        """Before the step from ``y_prev`` to ``y_now`` [m]: each land's inlet film, the
        oil its leading edge sweeps over the step spread over ``|U| dt``."""
        self.dt = dt
        if not self.mc:
            return
        up = y_now < y_prev  # the top edge leads
        a, b = (y_prev, y_now) if up else (y_prev + self.length, y_now + self.length)
        match = (piston_speed < 0.0) == up and piston_speed != 0.0 and y_now != y_prev
        self._sweep = []
        for land, liner in zip(self.lands, self.liners, strict=True):
            avail = liner.available(a, b)
            land.h_in = avail / (abs(piston_speed) * dt) if match else np.zeros_like(avail)
            land.h_in_step = land.h_in.copy()
            self._sweep.append((a, b, avail, match))
            land.step_flows[:] = 0.0

    def substep_inlets(self, speeds: np.ndarray) -> None:
        """Substeps at the piston speeds ``speeds`` share the step's inlet oil: each
        inlet film over the substeps' mean speed rather than the step end's, so the
        substeps together take at most what the leading edge swept."""
        if not self.mc:
            return
        mean = float(np.mean(np.abs(speeds)))
        for land in self.lands:
            end = abs(float(speeds[-1]))
            land.h_in = land.h_in_step * (end / mean if mean > 0.0 else 0.0)

    def _oil_ring(
        self, liner: LinerOil, y_prev: float, y_now: float, ring_film: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The oil-control ring over the step on one strip: on its up-stroke it lays its
        film; on its down-stroke it meets the film below it, passes its own film on
        under it (at most what it met) and scrapes the rest into the chamfer above the
        skirt top, which gives it back to the skirt's top edge on the up-stroke (Bai
        2012): pushed along below the ring. Returns the oil the ring took off the strip,
        the oil it laid and the oil it met per column [m^2]."""
        d = self.lub.ring_distance
        if y_now < y_prev:
            out, laid = liner.lay(y_now - d, y_prev - d, ring_film)
            return out, laid, np.zeros_like(out)
        met = liner.empty(y_prev - d, y_now - d)
        passed = np.minimum(met, ring_film * (y_now - y_prev))
        liner.deposit(y_now - d, y_now - d + liner.spread, met - passed)
        return passed, np.zeros_like(met), met

    def end_step(self, y_prev: float, y_now: float, ring_film: float) -> None:
        """After the step: the liner under each land takes what the leading edge left
        (pushed ahead of it), what the trailing edge laid down, the oil-control ring's
        film on its up-stroke (on its down-stroke the ring passes its own film on under
        it and pushes the rest along, :meth:`_oil_ring`) and the crank's oil below the
        skirt; the books add up; the film just below the ring, round the bore, is
        :attr:`below_ring`."""
        if not self.mc:
            return
        up = y_now < y_prev
        length = self.length
        ahead = -1.0 if up else 1.0
        met_total = 0.0
        for k, (land, liner) in enumerate(zip(self.lands, self.liners, strict=True)):
            a, b, avail, match = self._sweep[k]
            wx = land.wx
            before = liner.total(wx)
            fl = land.step_flows / wx  # per column, film x length [m^2]
            taken = fl[0] if match else np.zeros_like(avail)
            liner.empty(a, b)
            # what the inlet could not take, and the film's pressure backflow, is pushed
            # along in front of the leading edge
            liner.deposit(b, b + ahead * liner.spread, np.maximum(avail - taken, 0.0) + fl[1])
            if match:
                ta, tb = (y_prev + length, y_now + length) if up else (y_prev, y_now)
            else:  # a reversal inside the step: behind the film's own trailing edge
                ta = y_now + length if up else y_now
                tb = ta - ahead * liner.spread
            liner.deposit(ta, tb, fl[2])
            ring_out, ring_in, met = self._oil_ring(liner, y_prev, y_now, ring_film)
            met_total += float(wx @ met)
            # below the bow of the bottom edge (the oil it pushes down or just laid)
            supply = liner.set_below(y_now + length + liner.spread, self.lub.lower_liner_film)
            liner.merge()
            after = liner.total(wx)
            books = self.books[k]
            books[:5] += land.step_flows.sum(axis=1)
            books[5] += float(wx @ supply)
            books[6] += float(wx @ ring_in)
            books[7] += float(wx @ ring_out)
            books[8] += after - before
        assert self.off_land is not None
        off = self.off_land
        met_total += self.off_width * float(self._oil_ring(off, y_prev, y_now, ring_film)[2][0])
        off.set_below(y_now + length + off.spread, self.lub.lower_liner_film)
        off.merge()
        travel = y_now - y_prev
        # per unit of the ring's travel on its down-stroke; what it leaves on its up-stroke
        self.below_ring = met_total / (self.circumference * travel) if travel > 0.0 else ring_film

    def balances(self) -> dict[str, float]:
        """The oil balances of the books since they were cleared: the gap's
        ``(in - back - out - side - stored) / in`` and the strip's whole (gap and
        liner) over the oil that came in, worst land."""
        gap = strip = 0.0
        throughput = 0.0
        for b in self.books:
            inflow, back, out, side, stored, supply, r_in, r_out, liner = b
            throughput = max(throughput, inflow)
            gap = max(gap, abs(inflow - back - out - side - stored) / max(inflow, 1e-300))
            source = supply + r_in
            strip = max(strip, abs(source - r_out - side - stored - liner) / max(source, 1e-300))
        return {"oil_balance_gap": gap, "oil_balance_strip": strip, "oil_throughput": throughput}

    def jacobian(self, evals: list[_Eval]) -> np.ndarray:
        """d(F, M, F_f, M_f)/d(v_t, v_b, e_t, e_b) of both lands at ``evals``: by
        superposition for the Reynolds film (with a compliant land's give,
        :meth:`_Land.jacobian`); for the mass-conserving film, whose
        forces hang on the eccentricities alone (its storage steps the gap), by
        forward differences in ``e_t``, ``e_b`` (two more film solves, each from the
        solved state), which follow the film's fill and rupture where superposition
        on a fixed pressurised set does not."""
        self.stats.jacobians += 1
        if not self.mc:
            return sum(
                (land.jacobian(ev) for land, ev in zip(self.lands, evals, strict=True)),
                np.zeros((4, 4)),
            )
        state = evals[0].state
        e, v, speed = state[3:5].copy(), state[1:3].copy(), -state[0]
        base = _sum_forces(evals)
        lasts = [land.last for land in self.lands]
        film = min(ev.forces.min_film for ev in evals)
        step = _FD_STEP * max(film, self.lands[0].sigma)
        jac = np.zeros((4, 4))
        for k in range(2):
            de = e.copy()
            de[k] += step
            self.stats.evaluations += 1
            moved = [land.evaluate(de, v, speed, dt=self.dt) for land in self.lands]
            jac[:, 2 + k] = (_sum_forces(moved) - base) / step
            for land, last in zip(self.lands, lasts, strict=True):
                land.last = last  # the next start is the solved state, not the probe
                land.deflection = last.deflection
        return jac


def _sum_forces(evals: list[_Eval]) -> np.ndarray:
    """(F, M, F_f, M_f) of both lands, fluid plus contact."""
    f = np.zeros(4)
    for ev in evals:
        lf = ev.forces
        f += (
            lf.hydro_force + lf.contact_force,
            lf.hydro_moment + lf.contact_moment,
            lf.friction,
            lf.friction_moment,
        )
    return f


def mass_matrix(params: SkirtParams) -> np.ndarray:
    """Left side of the equation of motion in ``e_t''``, ``e_b''`` [kg, kg m]."""
    g, m = params.geometry, params.inertia
    L, a, b = g.length, g.pin_height, g.cg_height
    mp, mn, inertia = m.piston_mass, m.pin_mass, m.piston_inertia
    return np.array(
        [
            [mn * (1 - a / L) + mp * (1 - b / L), mn * a / L + mp * b / L],
            [-inertia / L - mp * (a - b) * (1 - b / L), inertia / L - mp * (a - b) * b / L],
        ]
    )


def film_forces(
    e_top: float,
    e_bottom: float,
    de_top: float = 0.0,
    de_bottom: float = 0.0,
    piston_speed: float = 0.0,
    params: SkirtParams = PAPER_L4_SKIRT,
    numerics: SkirtNumerics | None = None,
    pin_offset: float = 0.0,
) -> FilmForces:
    """Film and contact forces of both lands at one state, solved from nothing.

    e_top, e_bottom : eccentricities, + towards thrust [m]
    de_top, de_bottom : their rates [m/s]
    piston_speed : ``dY/dt``, + towards the crank [m/s]
    pin_offset : ``C_p`` for the friction moment arm [m]
    """
    model = _Model(params, numerics or SkirtNumerics(), pin_offset)
    for land in model.lands:  # the mass-conserving film: a steady inlet film
        land.h_in[:] = params.lubricant.lower_liner_film
    e = np.array([e_top, e_bottom], float)
    v = np.array([de_top, de_bottom], float)
    thrust, anti = (land.evaluate(e, v, piston_speed, warm=False) for land in model.lands)
    return FilmForces(thrust.forces, anti.forces)


def _history(scheme: str, e, e_prev, v, v_prev):
    """BDF coefficients: ``e = e_hist + beta dt v``, ``e'' = (alpha v - a_hist)/dt``."""
    if scheme == "euler" or e_prev is None:
        return 1.0, v.copy(), e.copy(), 1.0
    return 1.5, 0.5 * (4.0 * v - v_prev), (4.0 * e - e_prev) / 3.0, 2.0 / 3.0


def _guarded(fn, args, deg: float, cycle: int):
    """Run a film solve; a kernel that fails (or is handed a diverged state) becomes
    the component's :class:`ConvergenceError`, with where it happened."""
    try:
        return fn(*args)
    except (rey.ConvergenceError, InputError, np.linalg.LinAlgError) as exc:
        raise ConvergenceError(
            f"skirt: film solve failed at {deg:g} deg in cycle {cycle}: {exc}"
        ) from exc


def _limit(model: _Model, de: np.ndarray, evals: list[_Eval]) -> float:
    """Largest fraction of a Newton step that closes no land's gap by more than half
    of its least film (or of sigma, whichever is larger)."""
    lam = 1.0
    for land, ev in zip(model.lands, evals, strict=True):
        # dh = s cos(th) [de_t (1 - z/L) + de_b z/L]: cos > 0 on the land and the
        # bracket is linear in z, so the most closing node is at an end, nearest th = 0
        closing = land.cos_max * max(-land.side * de[0], -land.side * de[1])
        if closing > 0.0:
            lam = min(lam, 0.5 * max(ev.forces.min_film, land.sigma) / closing)
    return lam


def _solve2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a^-1 b`` for a 2 x 2 ``a`` (Cramer's rule; numpy's solver costs more than the
    arithmetic here). Raises ``LinAlgError`` when ``a`` is singular."""
    det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    if not (math.isfinite(det) and det != 0.0):
        raise np.linalg.LinAlgError("singular Newton Jacobian")
    return np.array(
        [(a[1, 1] * b[0] - a[0, 1] * b[1]) / det, (a[0, 0] * b[1] - a[1, 0] * b[0]) / det]
    )


class _StepFailed(Exception):
    """Newton did not converge on one (sub)step: ``correction`` is its last [m]."""

    def __init__(self, correction: float):
        self.correction = correction


class _Stepper:
    """Newton on the eccentricity velocities for one implicit step (docs/model.md §Newton).

    The residual of the equation of motion at the step's end,
    ``r(v) = mass (alpha v - a_hist)/dt - Q(e_hist + beta dt v, v)``, with the
    Jacobian ``mass alpha/dt - dQ/dv - beta dt dQ/de`` from
    :meth:`_Model.jacobian`, kept between steps and updated by Broyden's rule;
    a fresh one when the least films have drifted by ``refresh_ratio`` since the
    last, when the previous step took more than two iterations, or when an
    iteration does not halve the residual. A step that raises the residual is
    halved (up to ``_MAX_BACKTRACKS`` times); no step closes a gap by more than
    half its least film (:func:`_limit`).
    """

    def __init__(self, model: _Model, params: SkirtParams, numerics: SkirtNumerics, cp: float):
        self.model = model
        self.num = numerics
        self.mass = mass_matrix(params)
        self.length = params.geometry.length
        self.tol = numerics.newton_tol * params.geometry.clearance
        self.cp, self.cg = cp, params.geometry.cg_offset
        self.jac: np.ndarray | None = None
        self.jac_films = (1.0, 1.0)
        self.last_iters = 0

    def solve(self, hist, dt: float, v0: np.ndarray, load, where: tuple[float, int]):
        """One step to the instant of ``load = (F_gas + F_pis + F_pin, C_p F_gas -
        C_g F_pis, tan beta, dY/dt)``; ``hist = (alpha, a_hist, e_hist, beta)``.
        Returns ``(e, v, evals, forces)``; raises :class:`_StepFailed`."""
        alpha, a_hist, e_hist, beta = hist
        axial, moment, tanb, yd = load[:4]
        model, num, mass = self.model, self.num, self.mass
        model.dt = dt
        for land in model.lands:  # the oil at this instant (rows 6-10 of the loads)
            land.vis[:] = load[6:11]
        # the mass-conserving film's storage steps the gap, h(e) - h_old, so its
        # squeeze answers v only through e = e_hist + beta dt v
        squeeze = beta if model.mc else 1.0
        bdt = beta * dt
        vk = v0.copy()
        if model.mc and model.lands[0].last is not None:
            # the mass-conserving film is a wall where a partly filled gap fills: start
            # from a guess that closes no gap by more than half its last least film
            last = [land.last for land in model.lands]
            e_last = last[0].state[3:5]
            lam = _limit(model, e_hist + bdt * vk - e_last, last)
            if lam < 1.0:
                v_last = last[0].state[1:3]
                vk = v_last + lam * (vk - v_last)
        fresh_at = -2
        backtracks = 0
        prev_r = prev_v = None
        r_prev = math.inf
        correction = math.inf
        for it in range(num.max_newton):
            ek = e_hist + bdt * vk
            evals = _guarded(model.evaluate, (ek, vk, yd), *where)
            f = _sum_forces(evals)
            q = np.array([f[0] + (f[2] + axial) * tanb, f[1] + f[3] + moment])
            r = mass @ (alpha * vk - a_hist) / dt - q
            r_norm = math.hypot(r[0], r[1] / self.length)
            if prev_v is not None and r_norm > r_prev and backtracks < _MAX_BACKTRACKS:
                backtracks += 1  # the step made it worse: halve it
                vk = prev_v + 0.5 * (vk - prev_v)
                continue
            sig = model.lands[0].sigma
            films = tuple(max(ev.forces.min_film, sig) for ev in evals)
            drift = max(max(a / b, b / a) for a, b in zip(films, self.jac_films, strict=True))
            stale = self.jac is None or (
                (it == 0 and (self.last_iters > 2 or drift > num.refresh_ratio))
                or (it > 0 and r_norm > 0.5 * r_prev and it - fresh_at > 1)
            )
            if stale:
                jq = _guarded(model.jacobian, (evals,), *where)
                dq = np.array([jq[0] + tanb * jq[2], jq[1] + jq[3]])
                self.jac = mass * alpha / dt - squeeze * dq[:, :2] - bdt * dq[:, 2:]
                self.jac_films = films
                fresh_at = it
            elif prev_r is not None and prev_v is not None:
                dv = vk - prev_v
                self.jac = self.jac + np.outer(r - prev_r - self.jac @ dv, dv) / float(dv @ dv)
            assert self.jac is not None
            step = -_solve2(self.jac, r)
            correction = bdt * float(np.max(np.abs(step)))
            if correction <= self.tol:
                self.last_iters = it + 1
                model.stats.newton += it + 1
                model.stats.max_newton = max(model.stats.max_newton, it + 1)
                if model.mc:  # its stored oil belongs to the gap it was solved on
                    return ek, vk, evals, f
                # the last correction taken: the state carried on is off the step's
                # solution by about the square of it, and so the next step's
                # extrapolated start is good enough for one iteration more often
                # (the forces are those at ek, within the tolerance of it)
                vk = vk + step
                return e_hist + bdt * vk, vk, evals, f
            lam = _limit(model, bdt * step, evals)
            prev_r, prev_v, r_prev = r, vk, r_norm
            vk = vk + lam * step
        self.last_iters = num.max_newton
        model.stats.newton += num.max_newton
        raise _StepFailed(correction)


_MAX_SUBSTEPS = 16
"""A crank step whose Newton iteration fails is retried as 2, 4, ... this many
backward-Euler substeps, the load interpolated linearly across the step."""


class SkirtMarch:
    """Where a mass-conserving skirt solve ended, to go on from: its lands, the liner's
    oil under them and its march (state and history) at the end of its last cycle.

    :func:`solve_skirt` given one fills it; given it again, for the same skirt, grid
    and crank step, it goes on from there rather than from rest: no warm-up, and the
    cycles compared from the first. ``solver.case.share_liner_oil`` resumes each
    round's skirt from the last round's, whose loads differ only by the rings'
    friction and film. It lives in one process and in no result.
    """

    def __init__(self) -> None:
        self.march: _March | None = None
        self.key: tuple = ()

    def resumes(self, key: tuple) -> _March | None:
        """The march to go on from, if it was of the same (identical) skirt, numerics,
        crank step and cycle; else ``None``."""
        same = len(key) == len(self.key) and all(a is b for a, b in zip(key, self.key, strict=True))
        return self.march if self.march is not None and same else None


def solve_skirt(
    state: CrankTrainState,
    params: SkirtParams = PAPER_L4_SKIRT,
    numerics: SkirtNumerics | None = None,
    viscosity: lube.FilmViscosity | None = None,
    march: SkirtMarch | None = None,
) -> ComponentResult:
    """Secondary motion and friction of the skirt over the cycle
    (docs/model.md §Skirt equation of motion).

    state : the crank train of the case (kinematics, gas force, rod angle, ``C_p``)
    params : skirt, piston and surfaces; numerics : grid and tolerances
    viscosity : the film's oil at each crank step, thinned at each node's ``|U|/h``
        (the engine's oil at the liner under the skirt, :func:`skirt_viscosity`);
        ``None``: the lubricant's fixed ``viscosity`` throughout
    march : the mass-conserving film's end state, filled for a later solve, or taken
        up from an earlier one of the same skirt, grid and step (:class:`SkirtMarch`)

    From rest, a first pass over the cycle at ``warmup_step_deg`` (when that is at
    least twice the case's step), its last ``warmup_tail_deg`` at the case's step,
    brings the skirt near its periodic motion; then
    whole cycles at the case's step until two in a row agree, or (the Reynolds film)
    the first ends as the warm-up did: its last ``_END_WINDOW_DEG`` of eccentricities
    and deflections within ``cycle_tol * C`` of the warm-up's; the mass-conserving
    film also when its power repeats, or else as the mean of its last
    ``average_cycles`` cycles (:class:`SkirtNumerics`). Returns the series of
    :data:`solver.result.SERIES` (``skirt_*``), the cycle-mean friction power
    ``|F_f dY/dt|`` and the friction work per cycle, the slap energy in ``extras``
    and the cycle count (the compared cycles; the warm-up apart) and residual in
    ``convergence``. Raises :class:`ConvergenceError` when a crank step does not
    converge even in ``_MAX_SUBSTEPS`` substeps, or the cycle does not repeat in
    ``max_cycles``.
    """
    num = numerics or SkirtNumerics()
    t_start = time.perf_counter()
    n = state.crank_deg.size
    key = (params, numerics, state.crank_deg)  # the viscosity comes with the loads
    params = with_small_end(params, state)
    m = params.inertia
    cp, cg = state.geom.pin_offset, params.geometry.cg_offset
    resumed = march.resumes(key) if march is not None else None
    kin = state.kin
    if resumed is None:
        marcher = _from_rest(params, num, cp, np.asarray(kin.Y, float))
    else:
        marcher = resumed
        stats = marcher.stepper.model.stats
        marcher.stepper.model.stats = _Stats(timer=stats.timer)  # this solve's counters alone
        stats.timer.film = stats.timer.psor = stats.timer.jacobian = 0.0
    model = marcher.stepper.model
    dt = state.step / kin.omega
    fgas = np.asarray(state.forces.gas_force, float)
    fpis = -m.piston_mass * np.asarray(kin.Ydd, float)
    fpin = -m.pin_mass * np.asarray(kin.Ydd, float)
    # the rings' friction is in the piston's axial balance (paper Eq. 4's F_f is the
    # piston's whole friction), and so in the side force the skirt carries
    f_rings = np.zeros(n) if state.ring_friction is None else state.ring_friction
    ring_film = (
        np.full(n, params.lubricant.ring_film)
        if state.oil_ring_film is None
        else np.asarray(state.oil_ring_film, float)
    )
    vis = viscosity or lube.FilmViscosity.fixed(params.lubricant.viscosity, n)
    if vis.eta0.shape != (n,) or not np.all(np.isfinite(vis.eta0) & (vis.eta0 > 0.0)):
        raise InputError("skirt.viscosity", viscosity, f"{n} positive viscosities, one a step")
    loads = np.array([
        fgas + fpis + fpin + f_rings, cp * fgas - cg * fpis, np.tan(kin.beta), kin.Yd,
        kin.Y, ring_film, vis.eta0, vis.eta_inf, vis.rate_c, np.full(n, vis.exponent),
        np.full(n, 1.0 if vis.thinning else 0.0),
    ])  # fmt: skip
    clear = params.geometry.clearance
    crank = np.asarray(state.crank_deg, float)
    stride = round(num.warmup_step_deg / math.degrees(state.step))
    tail = min(n, round(num.warmup_tail_deg / math.degrees(state.step)))
    warmup = 0
    tail_end: np.ndarray | None = None
    warmup_retries = 0
    if resumed is None and stride >= 2 and n - tail >= 4 * stride:
        while True:
            # every stride-th instant, ending where the tail at the case's step begins
            idx = np.arange((n - tail - 1) % stride, n - tail, stride)
            # the coarse pass on upwind faces: it only finds a start, and on the limited
            # faces its Newton iteration can stall (1000 rpm part load with the rings)
            for land in model.lands:
                land.limited = False
            try:
                marcher.cycle(crank[idx], loads[:, idx], stride * dt, 0)
                break
            except ConvergenceError:
                # it only finds a start: where its steps are too long for the motion's
                # Newton iteration (the compliant mass-conserving film at 2000 rpm part
                # load, 25 mm, 4 deg), from rest again at half of them
                if stride < 4:
                    raise
                stride //= 2
                warmup_retries += 1
                marcher = _from_rest(params, num, cp, np.asarray(kin.Y, float))
                model = marcher.stepper.model
        for land in model.lands:
            land.limited = num.content_flux == "limited"
        marcher.restart()
        tail_tr = marcher.cycle(crank[n - tail :], loads[:, n - tail :], dt, 0)
        warmup = 1
        if tail >= 2 and not model.mc:
            tail_end = _end_state(tail_tr, _end_window(state.step, tail))
    previous: np.ndarray | None = None
    residual = math.inf
    cycles = 0
    tr: dict[str, np.ndarray] = {}
    powers: list[float] = []  # each cycle's mean friction power
    kept: list[dict[str, np.ndarray]] = []  # the mass-conserving film's last cycles
    averaged = 0
    for cycles in range(1, num.max_cycles + 1):
        model.books[:] = 0.0
        tr = marcher.cycle(crank, loads, dt, cycles)
        tr["power"] = friction_power(tr["ff"], loads[3])
        powers.append(float(np.mean(tr["power"])))
        if model.mc:
            kept = [*kept[1 - num.average_cycles :], tr]
        if previous is not None:
            residual = float(np.max(np.abs(tr["e"] - previous))) / clear
            if residual <= num.cycle_tol:
                break
            if model.mc and len(powers) >= 4 and max(_changes(powers[-4:])) <= num.power_tol:
                break  # the power repeats, three times running, where the path need not
            if (
                model.mc
                and cycles - _BURN_IN >= num.average_cycles
                and _standard_error(powers[-num.average_cycles :]) <= num.mean_tol
            ):
                averaged = num.average_cycles  # a motion that varies from cycle to cycle
                tr = _phase_mean(kept)
                break
        elif tail_end is not None:
            # the first cycle after the warm-up: its end against the warm-up's, the
            # state the cycle started from (docs/model.md §Cycle iteration)
            end = _end_state(tr, tail_end.shape[0])
            residual = float(np.max(np.abs(end - tail_end))) / clear
            if residual <= num.cycle_tol:
                break
        previous = tr["e"]
    else:
        power = ""
        if model.mc and len(powers) >= 2:
            power = (
                f"; its power changed by {_changes(powers[-2:])[0]:.1e}, tolerance "
                f"{num.power_tol:.1e} three times running"
            )
        if model.mc and num.max_cycles - _BURN_IN >= num.average_cycles:
            window = powers[-num.average_cycles :]
            power += (
                f"; the mean power of its last {len(window)} cycles has a standard error "
                f"of {_standard_error(window):.1e}, tolerance {num.mean_tol:.1e}"
            )
        raise ConvergenceError(
            f"skirt: the cycle did not repeat within {num.max_cycles} cycles (last change "
            f"{residual:.2e} C, tolerance {num.cycle_tol:.1e} C{power})"
        )
    model.stats.t_total = time.perf_counter() - t_start
    if march is not None and model.mc:
        march.march, march.key = marcher, key
    balances = model.balances() if model.mc else {}
    if resumed is not None:
        balances = {**balances, "resumed": 1.0}
    if warmup_retries:
        balances = {**balances, "warmup_retries": float(warmup_retries)}
    if len(powers) >= 2:  # the cycle's power against the one before
        balances = {**balances, "power_change": _changes(powers[-2:])[0]}
    if averaged:
        window = np.array(powers[-averaged:])
        balances |= {
            "cycles_averaged": float(averaged),
            "power_spread": float(np.ptp(window) / np.mean(window)),
            "power_std_error": _standard_error(list(window)),
        }
    return _result(state, params, tr, cycles, residual, model.stats, warmup, balances)


def _from_rest(params: SkirtParams, num: SkirtNumerics, cp: float, y: np.ndarray) -> _March:
    """A march from rest: new lands (the mass-conserving film's liner strips laid for
    the piston positions ``y`` [m]), their model and its stepper."""
    model = _Model(params, num, cp)
    if model.mc:
        model.lay_liner(y)
    stepper = _Stepper(model, params, num, cp)
    return _March(stepper, num.scheme or ("euler" if model.mc else "bdf2"))


def friction_power(friction: np.ndarray, piston_speed: np.ndarray) -> np.ndarray:
    """The skirt's friction power ``|F_f dY/dt|`` at each instant [W]."""
    return np.abs(friction * piston_speed)


def _changes(powers: list[float]) -> list[float]:
    """The relative change of each cycle's power from the one before."""
    return [abs(b - a) / max(abs(a), 1e-300) for a, b in itertools.pairwise(powers)]


_BURN_IN = 2
"""The mass-conserving film's first compared cycles, which a mean over cycles leaves
out: they still carry the start's transient (the skirt alone at 0.25 deg, BDF2: 1-2 %
below the later cycles)."""


def _standard_error(powers: list[float]) -> float:
    """The standard error of the mean of ``powers``, over that mean [-]."""
    p = np.asarray(powers, float)
    return float(np.std(p, ddof=1) / math.sqrt(p.size) / abs(np.mean(p)))


def _phase_mean(cycles: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The traces of ``cycles`` averaged instant by instant (the power with them, so
    the mean trace's power is the cycles' mean power)."""
    return {k: np.mean([tr[k] for tr in cycles], axis=0) for k in cycles[0]}


_END_WINDOW_DEG = 10.0
"""The end of the cycle compared with the warm-up's for the one-cycle test [deg]."""


def _end_state(tr: dict[str, np.ndarray], window: int) -> np.ndarray:
    """The last ``window`` instants of the eccentricities and the lands' deflections
    (zero for a rigid skirt) [m]: the state a cycle ends in."""
    return np.hstack([tr["e"][-window:], tr["deflection"][-window:]])


def _end_window(step: float, tail: int) -> int:
    """Instants in the last ``_END_WINDOW_DEG`` of the cycle at the step ``step``
    [rad], at least two (the state and its rate), at most the warm-up's tail."""
    return max(2, min(tail, round(_END_WINDOW_DEG / math.degrees(step))))


class _March:
    """The implicit march of :func:`solve_skirt`: the state and its history (two
    instants back for BDF2) carried from step to step and cycle to cycle."""

    def __init__(self, stepper: _Stepper, scheme: str):
        self.stepper = stepper
        self.scheme = scheme
        self.e, self.v = np.zeros(2), np.zeros(2)
        self.y: float | None = None  # the piston position of the last instant
        self.restart()

    def restart(self) -> None:
        """Forget the history (the step changes): the next step is backward Euler from
        the present state, its start extrapolated from the present velocity only."""
        self.e_prev: np.ndarray | None = None
        self.v_prev: np.ndarray | None = None
        self.v_prev2: np.ndarray | None = None
        self.stepper.jac = None  # it holds mass / dt

    def cycle(self, crank: np.ndarray, loads: np.ndarray, dt: float, cycle: int):
        """Step through the instants ``crank`` with ``loads`` (columns), ``dt`` apart;
        returns the traces (``cycle`` names the cycle in errors)."""
        stepper, model = self.stepper, self.stepper.model
        stats = model.stats
        n = crank.size
        tr = {k: np.zeros((n, 2)) for k in ("e", "v", "oil", "deflection")}
        tr |= {k: np.zeros(n) for k in ("hmin_t", "hmin_a", "fh", "fc", "ff", "below_ring")}
        e, v, e_prev, v_prev, v_prev2 = self.e, self.v, self.e_prev, self.v_prev, self.v_prev2
        for k in range(n):
            where = (float(crank[k]), cycle)
            check_time("the skirt's secondary motion, cycle {} at {:.1f} deg", cycle, where[0])
            y_now = float(loads[4, k])
            y_prev = y_now if self.y is None else self.y
            model.begin_step(y_prev, y_now, float(loads[3, k]), dt)
            hist = _history(self.scheme, e, e_prev, v, v_prev)
            # start from the velocities extrapolated (quadratically once possible)
            if v_prev is None:
                v0 = v.copy()
            elif v_prev2 is None:
                v0 = 2.0 * v - v_prev
            else:
                v0 = 3.0 * v - 3.0 * v_prev + v_prev2
            try:
                ek, vk, evals, f = stepper.solve(hist, dt, v0, loads[:, k], where)
                model.accept_film(dt)
            except _StepFailed as failed:
                ek, vk, evals, f = _substeps(stepper, e, v, dt, loads, k, where, failed)
            model.accept()
            model.end_step(y_prev, y_now, float(loads[5, k]))
            self.y = y_now
            if model.mc:
                tr["oil"][k] = [land.stored for land in model.lands]
                tr["below_ring"][k] = model.below_ring
            if model.compliant:
                tr["deflection"][k] = [land.deflection_old for land in model.lands]
            stats.iterations.append(stepper.last_iters)
            stats.steps += 1
            v_prev2 = v_prev
            e_prev, v_prev = e, v
            e, v = ek, vk
            tr["e"][k] = e
            tr["v"][k] = v
            tr["hmin_t"][k] = evals[0].forces.min_film
            tr["hmin_a"][k] = evals[1].forces.min_film
            tr["fh"][k] = evals[0].forces.hydro_force + evals[1].forces.hydro_force
            tr["fc"][k] = evals[0].forces.contact_force + evals[1].forces.contact_force
            tr["ff"][k] = f[2]
        self.e, self.v, self.e_prev, self.v_prev, self.v_prev2 = e, v, e_prev, v_prev, v_prev2
        return tr


def _substeps(stepper: _Stepper, e, v, dt, loads, k, where, failed: _StepFailed):
    """Retry the step to index ``k`` in 2, 4, ... backward-Euler substeps."""
    before = loads[:, k - 1]  # k = 0: the previous cycle's last instant (periodic)
    parts = 2
    model = stepper.model
    saved = model.film_state()
    while parts <= _MAX_SUBSTEPS:
        model.stats.substeps += 1
        fracs = np.arange(1, parts + 1) / parts
        model.substep_inlets((1.0 - fracs) * before[3] + fracs * loads[3, k])
        try:
            es, vs = e, v
            for j in range(1, parts + 1):
                frac = j / parts
                load = (1.0 - frac) * before + frac * loads[:, k]
                hist = (1.0, vs, es, 1.0)
                es, vs, evals, f = stepper.solve(hist, dt / parts, vs, load, where)
                model.accept_film(dt / parts)
            return es, vs, evals, f
        except _StepFailed as again:
            failed = again
            parts *= 2
            model.restore_film(saved)
    clear = stepper.tol / stepper.num.newton_tol
    raise ConvergenceError(
        f"skirt: Newton did not converge at {where[0]:g} deg in cycle {where[1]}, not even "
        f"in {_MAX_SUBSTEPS} substeps of {stepper.num.max_newton} iterations (last "
        f"correction {failed.correction / clear:.2e} C, tolerance {stepper.num.newton_tol:.1e} C)"
    )


def _result(
    state, params, tr, cycles, residual, stats: _Stats, warmup: int, balances: dict[str, float]
) -> ComponentResult:
    g, m = params.geometry, params.inertia
    L, a, b = g.length, g.pin_height, g.cg_height
    e, v = tr["e"], tr["v"]
    yd = np.asarray(state.kin.Yd, float)
    power = tr["power"] if "power" in tr else friction_power(tr["ff"], yd)
    cycle_time = state.cycle_time
    power_loss = float(np.mean(power))
    # the samples are periodic and uniform: the rectangle rule is the trapezoidal rule
    friction_work = power_loss * cycle_time
    series = {
        "skirt_e_top": e[:, 0].copy(),
        "skirt_e_bottom": e[:, 1].copy(),
        "skirt_tilt": (e[:, 1] - e[:, 0]) / L,
        "skirt_min_film": np.minimum(tr["hmin_t"], tr["hmin_a"]),
        "skirt_min_film_thrust": tr["hmin_t"].copy(),
        "skirt_min_film_antithrust": tr["hmin_a"].copy(),
        "skirt_hydro_force": tr["fh"].copy(),
        "skirt_contact_force": tr["fc"].copy(),
        "skirt_friction": tr["ff"].copy(),
        "skirt_power": power,
    }
    if "oil_throughput" in balances:  # the mass-conserving film's
        series["skirt_oil_thrust"] = tr["oil"][:, 0].copy()
        series["skirt_oil_antithrust"] = tr["oil"][:, 1].copy()
        if params.lubricant.rings_read_liner:
            series["oil_ring_supply"] = tr["below_ring"].copy()
    # lateral kinetic energy; each side change (the pin crossing the bore axis) ends
    # in an impact that dissipates the most the motion carried on the way over
    xp = e[:, 0] * (1 - a / L) + e[:, 1] * a / L
    vg = v[:, 0] * (1 - b / L) + v[:, 1] * b / L
    vp = v[:, 0] * (1 - a / L) + v[:, 1] * a / L
    wt = (v[:, 1] - v[:, 0]) / L
    kinetic = 0.5 * (m.piston_mass * vg**2 + m.pin_mass * vp**2 + m.piston_inertia * wt**2)
    slap, changes = slap_energy(xp, kinetic)
    steps = max(stats.steps, 1)
    convergence = {
        "cycles": float(cycles),
        "residual": float(residual),
        "warmup_cycles": float(warmup),
        "steps": float(stats.steps),
        "newton_mean": stats.newton / steps,
        "newton_max": float(stats.max_newton),
        "reynolds_solves": float(2 * stats.evaluations),
        "jacobians": float(stats.jacobians),
        "substep_retries": float(stats.substeps),
        "side_changes": float(changes),
        "wall_s": stats.t_total,
        "psor_s": stats.timer.psor,
        "film_s": stats.timer.film,
        "jacobian_s": stats.timer.jacobian,
        **balances,
    }
    deflection = None
    if g.land_stiffness is not None:
        deflection = LandDeflection(*(float(x) for x in tr["deflection"].max(axis=0)))
    return ComponentResult(
        name="skirt",
        series=series,
        power_loss=power_loss,
        friction_work=friction_work,
        extras=SkirtExtras(slap_energy=slap, land_deflection=deflection),
        convergence=convergence,
    )


def slap_energy(position: np.ndarray, kinetic: np.ndarray) -> tuple[float, int]:
    """Energy of the lateral impacts over a periodic cycle [J] and their number.

    position : lateral position whose sign is the side of the bore [m]
    kinetic : lateral kinetic energy at the same instants [J]

    At each side change the skirt crosses the clearance and is stopped by the film
    on the far side: the largest kinetic energy between that change and the next
    is taken as dissipated.
    """
    side = np.sign(position)
    nz = np.flatnonzero(side != 0)
    if nz.size == 0:
        return 0.0, 0
    side = side[nz]
    change = np.flatnonzero(side != np.roll(side, 1))
    if change.size == 0:
        return 0.0, 0
    starts = nz[change]
    total = 0.0
    for j, s0 in enumerate(starts):
        s1 = starts[(j + 1) % starts.size]
        idx = np.arange(s0, s1 if s1 > s0 else s1 + position.size) % position.size
        total += float(np.max(kinetic[idx]))
    return total, int(starts.size)


def with_small_end(params: SkirtParams, state: CrankTrainState) -> SkirtParams:
    """The skirt's pin carrying the rod's small end.

    The two-mass rod (docs/model.md §Gas and inertia forces) puts ``m_rod,rec`` at the
    small end, which moves with the pin, up and down and sideways: its inertia
    ``-m_rod,rec Y''`` is in the rod's axial push, as in
    :func:`solver.crank_train.dynamics.cylinder_forces` (so the lateral load the skirt carries is
    the case's side force ``(F_gas + F_f - m_rec Y'') tan(beta)``), and its mass in
    the pin's lateral inertia. The paper's Eq. 4 writes the piston and
    pin alone; leaving the small end out would drive the skirt with a side force that
    differs from the one the case reports (by half the inertia part, for the preset).
    """
    engine = getattr(state, "engine", None)
    small_end = engine.masses.rod_reciprocating if engine is not None else 0.0
    if small_end <= 0.0:
        return params
    inertia = replace(params.inertia, pin_mass=params.inertia.pin_mass + small_end)
    return replace(params, inertia=inertia)


PIN_BELOW_TOP_RING = 25e-3
"""The pin axis below the top ring [m], for the liner's temperature under the skirt:
a 75.5 mm gasoline piston's compression height of about 30 mm (pin to crown) less a
top land of about 5 mm. With the paper's skirt (pin 11 mm below its top, 28 mm long)
the skirt's middle runs 28 mm below the top ring."""


def skirt_viscosity(
    state: CrankTrainState,
    params: SkirtParams,
    oil: lube.Oil,
    temps: lube.Temperatures,
    effects: OilEffects | None = None,
) -> tuple[lube.FilmViscosity, np.ndarray]:
    """The skirt film's oil over the cycle: ``(vis, T [K])``.

    ``T`` is the liner's temperature under the skirt's middle at each crank step,
    ``liner_temperature(temps, Y + d, stroke)`` with ``d = PIN_BELOW_TOP_RING - a +
    L/2`` below the top ring (:func:`solver.lubrication.oil.liner_temperature`); the
    kernels take the oil there at each node's Couette rate ``|dY/dt|/h`` (the Cross
    law, unless ``effects.shear_thinning`` is off). One temperature a step for the
    whole film: along the 28 mm skirt the default liner gradient spans 10 K."""
    fx = effects or OilEffects()
    g = params.geometry
    below = PIN_BELOW_TOP_RING - g.pin_height + 0.5 * g.length
    y = np.asarray(state.kin.Y, float)
    t = np.asarray(lube.liner_temperature(temps, y + below, state.geom.stroke), float)
    return lube.film_viscosity(oil, t, fx.shear_thinning), t


def skirt_component(
    state: CrankTrainState, case, march: SkirtMarch | None = None
) -> ComponentResult:
    """The skirt for ``run_case`` (``solver.case.COMPONENT_SOLVERS``).

    The engine's ``skirt`` (a :class:`SkirtParams`) if it has one, else
    :data:`PAPER_L4_SKIRT`, with ``case.options.skirt_numerics`` (default
    :class:`SkirtNumerics`). With
    ``engine.skirt_from_oil`` the film takes the engine's oil at each crank step
    (:func:`skirt_viscosity`) at the operating point's temperatures, and
    ``extras.oil`` (:class:`solver.extras.FilmOil`) says what it used; else the
    lubricant's fixed viscosity. ``march``: :func:`solve_skirt`'s.
    """
    params = case.engine.skirt or PAPER_L4_SKIRT
    numerics = case.options.skirt_numerics
    oil = case.engine.oil
    if oil is None or not case.engine.skirt_from_oil:
        result = solve_skirt(state, params, numerics, march=march)
        used: FixedViscosity | FilmOil = FixedViscosity(params.lubricant.viscosity)
    else:
        temps = case.operating_point.temperatures or lube.DEFAULT_TEMPERATURES
        vis, t = skirt_viscosity(state, params, oil, temps, case.options.oil_effects)
        result = solve_skirt(state, params, numerics, viscosity=vis, march=march)
        power = np.abs(np.asarray(result.series["skirt_power"], float))
        # the viscosity at the least film of the two lands, weighted by the power: what
        # the most sheared faces ran at, where the skirt loses its power
        h_min = np.asarray(result.series["skirt_min_film"], float)
        speed = np.abs(np.asarray(state.kin.Yd, float))
        eta = vis.at(np.arange(t.size), speed / np.maximum(h_min, 1e-9))
        mean = float(np.sum(eta * power) / np.sum(power)) if power.sum() > 0 else float(eta.mean())
        used = FilmOil(
            low_shear_viscosity=Span(float(vis.eta0.min()), float(vis.eta0.max())),
            effective_viscosity=mean,
            shear_thinning=vis.thinning,
            liner_temperature=Span(float(t.min()), float(t.max())),
        )  # the rings' shape, solver.rings._oil_summary
    return replace(result, extras=replace(result.extras, oil=used))


def with_changes(params: SkirtParams, **changes) -> SkirtParams:
    """``params`` with fields of its groups replaced, e.g.
    ``with_changes(p, clearance=20e-6, viscosity=5e-3)``."""
    groups = {"geometry": {}, "inertia": {}, "surfaces": {}, "lubricant": {}}
    for key, value in changes.items():
        for name in groups:
            if key in getattr(params, name).__dataclass_fields__:
                groups[name][key] = value
                break
        else:
            raise InputError("skirt", key, "a field of geometry, inertia, surfaces or lubricant")
    return SkirtParams(**{k: replace(getattr(params, k), **v) for k, v in groups.items()})


def warm() -> None:
    """Compile (or load from numba's cache) the skirt's kernels: one small case."""
    op = OperatingPoint(2000.0 * math.pi / 30.0, load_preset("full", 2000.0))
    case = Case(PAPER_L4, op, 0.0, Options(crank_step_deg=10.0, components=()))
    numerics = SkirtNumerics(8, 8, warmup_step_deg=20.0, warmup_tail_deg=90.0)
    solve_skirt(crank_train_state(case)[0], PAPER_L4_SKIRT, numerics)
