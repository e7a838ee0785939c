"""Piston ring pack: film, friction and blow-by over the cycle (docs/model.md §Ring pack,
Rohde 1980).

Each ring is one or more lands (a compression ring's barrel or taper face, the two
narrow lands of the oil-control ring) pressed against the liner by its elastic
tension and the gas behind it. Across each land's axial width the 1-D average
Reynolds equation (Patir & Cheng 1978, :mod:`solver.lubrication.reynolds`) holds in
the ring's frame, where the ring is still and the liner slides:

.. math:: \\frac{d}{dz}\\Big(\\frac{\\phi_z h^3}{12\\eta}\\frac{dp}{dz}\\Big)
          = \\frac{U}{2}\\frac{d}{dz}(h_T + \\sigma\\phi_s) + \\frac{dh_T}{dt},
          \\qquad U = -\\dot Y, \\qquad h(z, t) = h_m(t) + f(z)

with ``z`` across the face from its head-side edge towards the crank (along the
piston displacement ``Y``), ``f`` the face profile (drop below the crown) and
``h_m`` the minimum film. The gas pressures above and below the land are its edge
pressures; the film ruptures at the lower of the two (Reynolds / Swift-Stieber, or
the mass-conserving option). Greenwood–Tripp asperity pressure acts where the film
is thin. The radial balance of the ring (paper Eq. 7), per unit circumference,

.. math:: \\sum_{lands}\\int (p - p_b)\\,dz + \\int P_c\\,dz = b\\,p_{TE}
          = F_t / R, \\qquad p_{TE} = \\frac{F_t}{b R}

(``F_t`` the tangential tension, ``p_b`` the gas pressure in the groove behind the
ring; written absolute it is the paper's Eq. 7, ``F_oil + F_c = 2 pi R b (p_TE + p_b)``), is
solved at each crank step for ``h_m`` with the squeeze rate implicit in time
(second-order backward differences, ``dh_m/dt = (3 h^n - 4 h^{n-1} + h^{n-2})/(2 dt)``):
a bracketed Newton iteration on ``ln h_m`` with secant slopes (each residual one
Reynolds solve). Whole cycles repeat until the film trace is periodic.

Friction on the liner is the average shear of Patir & Cheng (1979), ``tau = -eta U/h
(phi_f + phi_fs) - phi_fp h/2 dp/dz`` (:func:`solver.lubrication.reynolds.shear_stress`,
the liner being the moving surface), with the Couette part scaled by the film
fraction in the ruptured zone (the oil the full film carries past the rupture,
striated), plus boundary friction ``mu_f P_c``. The force on the piston is its
opposite; its power ``|F_f dY/dt|``.

**Oil.** A fixed ``RingPack.viscosity`` (today's model), or, with ``None`` there, the
engine's oil (:mod:`solver.lubrication.oil`): at each crank step its low-shear
viscosity at the liner temperature under the rings (the top ring's travel, linear
between the liner's TDC and BDC temperatures: :func:`ring_temperatures`), thinned at
each face by the Cross law at the Couette rate ``|U|/h`` (HTHS-anchored second
plateau), in the pressure flow and in the shear alike (:func:`ring_viscosity`).

Asperity contact is Greenwood–Tripp in the paper's modulus convention
(``2/E' = (1-nu1^2)/E1 + (1-nu2^2)/E2`` with ``8 sqrt(2) pi / 15``,
:func:`solver.lubrication.roughness.asperity_pressure`), on the local nominal gap.
Oil supply: flooded by default (every land edge a full film at the gas pressure);
with an available oil film ``h_oil`` on the liner a land is wet only where a full
film's Couette content is below ``2 h_oil`` (:class:`RingPack`), which is where the
reversal zones get their mixed lubrication.

The gas pressures between the rings come first, from the orifice-volume labyrinth of
:mod:`solver.rings.blowby`: the ring films do not change the gas flow through the end gaps.

Module map: :class:`FaceProfile`, :class:`Land`, :class:`Ring`, :class:`RingPack`
(inputs, once per engine), :data:`PAPER_L4_RINGS` and :data:`api.defaults.RINGS_DEFAULTS`,
:class:`RingNumerics`, :func:`land_film` (one land at one instant through the
lubrication kernels: the reference), :func:`ring_film` (one ring over a time
series), :func:`solve_ring_pack` (the whole pack over the cycle),
:func:`solve_rings` and :func:`rings_component` (the component contract). The numba
kernels (the land film on tabulated roughness functions, the radial balance, the
march in time) are the ring-pack section of :mod:`solver.lubrication.kernels`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Literal

import numpy as np

from solver.components import ComponentResult, ConvergenceError, CrankTrainState, check_time
from solver.extras import FilmOil, FixedViscosity, RingsExtras, Span
from solver.lubrication import oil as lube
from solver.lubrication import reynolds as rey
from solver.lubrication import roughness as rough
from solver.lubrication.liner import LinerOil
from solver.params import InputError, OilEffects
from solver.rings import blowby, kernels

__all__ = [
    "KGF",
    "LAND_HEIGHT",
    "PAPER_L4_RINGS",
    "FaceProfile",
    "Land",
    "LandFilm",
    "LinerPasses",
    "Ring",
    "RingFilm",
    "RingNumerics",
    "RingPack",
    "RingPackSolution",
    "land_film",
    "land_grid",
    "liner_passes",
    "ring_film",
    "ring_offsets",
    "ring_temperatures",
    "ring_viscosity",
    "rings_component",
    "solve_ring_pack",
    "solve_rings",
]

KGF = 9.80665
"""One kilogram-force [N]."""

LAND_HEIGHT = 3.5e-3
"""Default height of a piston land between two rings [m]: the second and third lands
of a 75 mm gasoline piston, the annuli behind :data:`PAPER_L4_RINGS`'s land volumes."""

BackPressure = Literal["max", "above", "below"]


# --------------------------------------------------------------------------- #
# Inputs
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class FaceProfile:
    """Radial drop ``f(z)`` of a land's face below its crown [m], ``z`` from the
    land's head-side edge.

    crown_height : drop of the parabola at half the land width from the crown [m]
    crown_offset : crown position from the land's mid-width, ``+`` towards the
        crank [m]; beyond an edge it makes a taper face
    table : optional ``(z / width, drop [m])`` pairs covering 0..1, interpolated
        linearly; replaces the parabola. The drop is measured from its lowest value.

    .. math:: f(z) = c\\,\\Big(\\frac{z - (w/2 + e)}{w/2}\\Big)^2 - \\min_{[0, w]}(\\cdot)
    """

    crown_height: float = 0.0
    crown_offset: float = 0.0
    table: tuple[tuple[float, float], ...] | None = None

    def validate(self, where: str, width: float) -> None:
        if self.table is None:
            if not (math.isfinite(self.crown_height) and self.crown_height >= 0.0):
                raise InputError(f"{where}.crown_height", self.crown_height, ">= 0")
            if not math.isfinite(self.crown_offset):
                raise InputError(f"{where}.crown_offset", self.crown_offset, "finite")
            return
        t = np.asarray(self.table, float)
        if t.ndim != 2 or t.shape[1] != 2 or t.shape[0] < 2:
            raise InputError(f"{where}.table", t.shape, "(n >= 2, 2) pairs (z/width, drop)")
        s = t[:, 0]
        if not (np.all(np.diff(s) > 0.0) and s[0] <= 0.0 and s[-1] >= 1.0):
            raise InputError(f"{where}.table", s.tolist(), "increasing z/width covering 0..1")
        if not np.all(np.isfinite(t[:, 1])):
            raise InputError(f"{where}.table", "non-finite drop", "finite drops [m]")

    def drop(self, z, width: float) -> np.ndarray:
        """``f(z)`` [m] at positions ``z`` [m] across a land of ``width`` [m]; zero at
        the lowest point of the face."""
        z = np.asarray(z, float)
        if self.table is not None:
            t = np.asarray(self.table, float)
            raw = np.interp(z / width, t[:, 0], t[:, 1])
            inside = (t[:, 0] >= 0.0) & (t[:, 0] <= 1.0)
            ends = np.interp([0.0, 1.0], t[:, 0], t[:, 1])
            return raw - min(float(t[inside, 1].min(initial=np.inf)), float(ends.min()))
        half = 0.5 * width
        zc = half + self.crown_offset
        lowest = min(max(zc, 0.0), width)
        c = self.crown_height / half**2
        return c * ((z - zc) ** 2 - (lowest - zc) ** 2)

    def crown(self, width: float) -> float:
        """Position of the face's lowest point [m] (where ``h = h_m``)."""
        if self.table is not None:
            z = np.linspace(0.0, width, 2001)
            return float(z[np.argmin(self.drop(z, width))])
        return min(max(0.5 * width + self.crown_offset, 0.0), width)


@dataclass(frozen=True)
class Land:
    """One face of a ring running on the liner: axial width [m] and profile."""

    width: float
    profile: FaceProfile = field(default_factory=FaceProfile)


@dataclass(frozen=True)
class Ring:
    """One ring of the pack, top (head side) first.

    name : label
    width : axial width ``b`` of the ring [m] (the paper's ring width, summed)
    tension : tangential tension ``F_t`` [N] (the force that closes the end gap; the
        paper's ring tension, summed); elastic pressure ``p_TE = F_t / (b R)``
    gap_area : flow area of the end gap [m^2] (blow-by orifice)
    lands : the faces on the liner, head side first; their widths may not exceed
        ``width`` (an oil-control ring: two narrow lands; the rest of its width,
        between the lands, sees the groove pressure on both sides and cancels)
    back_pressure : the gas pressure behind the ring and between its lands:
        ``"max"`` the higher of the two sides (the ring seats on the flank away from
        it and the groove fills from it: compression rings), ``"above"`` or
        ``"below"`` (an oil ring whose groove drains to the crankcase)
    """

    name: str
    width: float
    tension: float
    gap_area: float
    lands: tuple[Land, ...]
    back_pressure: BackPressure = "max"

    def elastic_pressure(self, bore: float) -> float:
        """``p_TE = 2 F_t / (b D)`` [Pa]."""
        return 2.0 * self.tension / (self.width * bore)

    def validate(self, where: str) -> None:
        for name in ("width", "tension", "gap_area"):
            v = getattr(self, name)
            positive = name == "width"
            if not (math.isfinite(v) and (v > 0.0 if positive else v >= 0.0)):
                raise InputError(f"{where}.{name}", v, "> 0" if positive else ">= 0")
        if not self.lands:
            raise InputError(f"{where}.lands", (), "at least one land")
        total = 0.0
        for j, land in enumerate(self.lands):
            if not (math.isfinite(land.width) and land.width > 0.0):
                raise InputError(f"{where}.lands[{j}].width", land.width, "> 0")
            land.profile.validate(f"{where}.lands[{j}].profile", land.width)
            total += land.width
        if total > self.width * (1.0 + 1e-9):
            raise InputError(
                f"{where}.lands", total, "<= ring width {}", bounds=(self.width,), unit="m"
            )
        if self.back_pressure not in ("max", "above", "below"):
            raise InputError(f"{where}.back_pressure", self.back_pressure, "max | above | below")


@dataclass(frozen=True)
class RingPack:
    """The ring pack of one piston: rings, gas spaces, lubricant and surfaces.

    rings : top compression, second, oil control (1 to 3 rings)
    land_volumes : gas volume between ring ``k`` and ``k + 1`` (land annulus and the
        groove behind the lower ring) [m^3], one per pair
    viscosity : lubricant dynamic viscosity on the liner [Pa s], fixed; ``None``: the
        engine's oil at the liner temperature and the film's shear rate
        (:func:`ring_viscosity`)
    liner_roughness, ring_roughness : RMS roughness of the liner (the surface that
        moves in the ring's frame) and of the ring faces [m]
    gamma : Peklenik surface-pattern parameter of both surfaces [-]
    n_beta_sigma, sigma_over_beta : Greenwood–Tripp groups [-]
    composite_modulus : ``E'`` with ``2/E' = (1-nu1^2)/E1 + (1-nu2^2)/E2`` [Pa]
    boundary_friction : coefficient ``mu_f`` of the asperity contact [-]
    oil_film : oil film available on the liner [m]; None: every land flooded. The
        liner carries ``U h_oil``, a full film ``U/2 C`` (``C = h_T + sigma phi_s``
        its Couette content), so a land is wet only where ``C <= 2 h_oil``: the
        Reynolds model holds the dry parts at the gas pressure of their edge, the
        mass-conserving one feeds the film fraction ``2 h_oil / C`` at the inlet
    gas_temperature : temperature of the gas in the lands and gaps [K]
    gas_constant : specific gas constant of the blow-by gas [J/(kg K)]
    kappa : ratio of specific heats of the blow-by gas [-]
    discharge_coefficient : of the end gaps [-]
    land_heights : axial height of the piston land between ring ``k`` and ``k + 1``
        [m], one per pair; ``None``: :data:`LAND_HEIGHT` each. With the ring widths, how
        far apart the rings run on the liner (:func:`ring_offsets`)
    oil_transport : the rings feed each other through the liner (:func:`liner_passes`):
        each ring meets the film the last ring to pass that height left there, and only
        the oil-control ring's down-stroke takes the pack's ``oil_film`` (or the
        skirt's liner map); ``False``: every ring meets ``oil_film``
    """

    rings: tuple[Ring, ...]
    land_volumes: tuple[float, ...]
    viscosity: float | None
    liner_roughness: float
    ring_roughness: float
    gamma: float = 1.0
    n_beta_sigma: float = 0.04
    sigma_over_beta: float = 1.0e-3
    composite_modulus: float = 1.56e11
    boundary_friction: float = 0.1
    oil_film: float | None = None
    gas_temperature: float = 400.0
    gas_constant: float = 287.0
    kappa: float = 1.35
    discharge_coefficient: float = 0.65
    land_heights: tuple[float, ...] | None = None
    oil_transport: bool = False

    @property
    def sigma(self) -> float:
        """Composite RMS roughness [m]."""
        return rough.combined_roughness(self.liner_roughness, self.ring_roughness)

    @property
    def asperity(self) -> rough.AsperityParams:
        return rough.AsperityParams.from_roughness(
            self.sigma, self.composite_modulus, self.n_beta_sigma, self.sigma_over_beta
        )

    @property
    def total_width(self) -> float:
        return sum(r.width for r in self.rings)

    @property
    def total_tension(self) -> float:
        return sum(r.tension for r in self.rings)

    def validate(self) -> None:
        if not 1 <= len(self.rings) <= 3:
            raise InputError("rings", len(self.rings), "1 to 3 rings (the result series)")
        for i, ring in enumerate(self.rings):
            ring.validate(f"rings[{i}]")
        if len(self.land_volumes) != len(self.rings) - 1:
            raise InputError(
                "land_volumes", len(self.land_volumes), f"{len(self.rings) - 1}: one per land"
            )
        for k, v in enumerate(self.land_volumes):
            if not (math.isfinite(v) and v > 0.0):
                raise InputError(f"land_volumes[{k}]", v, "> 0")
        heights = self.land_heights if self.land_heights is not None else ()
        if self.land_heights is not None and len(heights) != len(self.rings) - 1:
            raise InputError("land_heights", len(heights), f"{len(self.rings) - 1}: one per land")
        for k, v in enumerate(heights):
            if not (math.isfinite(v) and 0.0 < v <= 0.05):
                raise InputError(f"land_heights[{k}]", v, "in (0, 0.05] m")
        if self.viscosity is not None and not (
            math.isfinite(self.viscosity) and self.viscosity > 0.0
        ):
            raise InputError("viscosity", self.viscosity, "> 0 or None (the engine's oil)")
        positive = (
            "gas_temperature",
            "gas_constant",
            "discharge_coefficient",
            "composite_modulus",
            "n_beta_sigma",
            "sigma_over_beta",
        )
        for name in positive:
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise InputError(name, v, "> 0")
        for name in ("liner_roughness", "ring_roughness", "boundary_friction"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise InputError(name, v, ">= 0")
        if self.sigma <= 0.0:
            raise InputError("liner_roughness, ring_roughness", 0.0, "not both 0")
        if not 1.0 / 9.0 <= self.gamma <= 9.0:
            raise InputError("gamma", self.gamma, "[1/9, 9] (Patir-Cheng fits)")
        if self.oil_film is not None and not (math.isfinite(self.oil_film) and self.oil_film > 0):
            raise InputError("oil_film", self.oil_film, "> 0 or None (flooded)")
        if not 1.0 < self.kappa < 2.0:
            raise InputError("kappa", self.kappa, "1 < kappa < 2")


def _barrel(width: float, crown: float, offset: float = 0.0) -> Land:
    return Land(width, FaceProfile(crown, offset))


PAPER_L4_RINGS = RingPack(
    rings=(
        Ring("top", 1.2e-3, 0.90 * KGF, 0.10e-6, (_barrel(1.2e-3, 8.0e-6),), "max"),
        Ring("second", 1.5e-3, 0.85 * KGF, 0.15e-6, (_barrel(1.5e-3, 10.0e-6, 0.5e-3),), "max"),
        Ring(
            "oil",
            2.5e-3,
            3.34 * KGF,
            0.50e-6,
            (_barrel(0.25e-3, 1.5e-6), _barrel(0.25e-3, 1.5e-6)),
            "below",
        ),
    ),
    land_volumes=(0.50e-6, 0.60e-6),
    viscosity=6.0e-3,
    liner_roughness=0.40e-6,
    ring_roughness=0.20e-6,
    gamma=1.0,
    n_beta_sigma=0.04,
    sigma_over_beta=1.0e-3,
    composite_modulus=rough.composite_modulus(110e9, 0.26, 210e9, 0.30),
    boundary_friction=0.10,
    oil_film=None,
    gas_temperature=400.0,
    gas_constant=287.0,
    kappa=1.35,
    discharge_coefficient=0.65,
)
"""Ring pack of ``paper-l4-1.5`` (bore 75.5 mm); see :data:`api.defaults.RINGS_DEFAULTS`."""


@dataclass(frozen=True)
class RingNumerics:
    """Solver settings of the ring pack.

    nodes_per_land : grid nodes across each land (uniform)
    cavitation : "reynolds" (Swift-Stieber) or "mass_conserving" (JFO)
    balance_tol : radial balance residual over the ring's load scale
        (``F_t/R`` plus the gas load across the face)
    film_tol : accept a step when the bracket on ``h_m`` is narrower than this,
        relative, even if the residual is not below ``balance_tol`` there: where
        it jumps across zero (a starved meniscus crossing a node leaves small jumps)
    jump_tol : the largest such residual accepted; a step that needs more is an
        error (:class:`~solver.components.ConvergenceError`)
    max_balance_iter : iterations of the radial balance per step
    min_film, max_film : bounds of the minimum film [m]; an equilibrium outside
        them is an error (above: the gas lifts the ring off the liner)
    cycle_tol : stop repeating cycles when no film of the trace changes by more than
        this, relative, between two cycles
    max_cycles : film cycles before :class:`~solver.components.ConvergenceError`
    blowby_tol, max_blowby_cycles : the labyrinth's periodicity (see
        :func:`solver.rings.blowby.solve_labyrinth`)
    """

    nodes_per_land: int = 61
    cavitation: Literal["reynolds", "mass_conserving"] = "reynolds"
    balance_tol: float = 1e-9
    film_tol: float = 1e-10
    jump_tol: float = 1e-2
    max_balance_iter: int = 100
    min_film: float = 1e-9
    max_film: float = 2e-4
    cycle_tol: float = 1e-4
    max_cycles: int = 30
    blowby_tol: float = 1e-7
    max_blowby_cycles: int = 200

    def validate(self) -> None:
        if self.nodes_per_land < 5:
            raise InputError("nodes_per_land", self.nodes_per_land, ">= 5")
        if self.cavitation not in ("reynolds", "mass_conserving"):
            raise InputError("cavitation", self.cavitation, "reynolds | mass_conserving")
        if not 0.0 < self.min_film < self.max_film:
            raise InputError("min_film, max_film", (self.min_film, self.max_film), "0 < min < max")
        for name in ("balance_tol", "film_tol", "jump_tol", "cycle_tol", "blowby_tol"):
            if not 0.0 < getattr(self, name) < 0.1:
                raise InputError(name, getattr(self, name), "in (0, 0.1)")
        for name in ("max_balance_iter", "max_cycles", "max_blowby_cycles"):
            if getattr(self, name) < 1:
                raise InputError(name, getattr(self, name), ">= 1")


DEFAULT_NUMERICS = RingNumerics()


# --------------------------------------------------------------------------- #
# Film properties: tables of the roughness functions for the kernels
# --------------------------------------------------------------------------- #

_LNH_LO = math.log(1e-3)
_LNH_HI = math.log(300.0)
_N_TABLE = 6000


def _phi_s(H, gamma: float, liner: float, ring: float) -> np.ndarray:
    return np.asarray(rough.phi_s(H, gamma, liner, ring))


@lru_cache(maxsize=16)
def _tables(
    liner: float, ring: float, gamma: float, asperity: rough.AsperityParams
) -> tuple[np.ndarray, float, float]:
    """The roughness functions on a uniform grid of ``ln H`` (rows ``kernels.RING_*``):
    flow factors, ``F_1 = h_T/sigma - H``, ``dh_T/dh``, shear factors and
    ``ln P_c``. Linear interpolation in ``ln H`` is within 2e-5 of the exact
    functions (relative) where they matter; outside the grid they are held."""
    lnh = np.linspace(_LNH_LO, _LNH_HI, _N_TABLE)
    H = np.exp(lnh)
    tab = np.empty((kernels.RING_TABLE_ROWS, _N_TABLE))
    tab[kernels.RING_PHI_Z] = rough.phi_z(H, gamma)
    tab[kernels.RING_PHI_S] = _phi_s(H, gamma, liner, ring)
    tab[kernels.RING_F1] = rough.greenwood_tripp(1.0, H)
    tab[kernels.RING_SLOPE] = rough.expected_gap_slope(H)
    tab[kernels.RING_PHI_F] = rough.phi_f(H)
    tab[kernels.RING_PHI_FS] = rough.phi_fs(H, gamma, liner, ring)
    tab[kernels.RING_PHI_FP] = rough.phi_fp(H, gamma)
    pc = np.asarray(rough.asperity_pressure(H, asperity))
    tab[kernels.RING_LN_PC] = np.log(np.maximum(pc, 1e-300))
    tab.setflags(write=False)
    return tab, _LNH_LO, (_N_TABLE - 1) / (_LNH_HI - _LNH_LO)


def _pack_tables(pack: RingPack) -> tuple[np.ndarray, float, float]:
    return _tables(pack.liner_roughness, pack.ring_roughness, pack.gamma, pack.asperity)


# --------------------------------------------------------------------------- #
# One land at one instant: the reference through solver.lubrication.reynolds
# --------------------------------------------------------------------------- #


def land_grid(land: Land, nodes: int) -> rey.Grid1D:
    """The grid across a land: ``nodes`` uniform nodes from the head-side edge."""
    return rey.Grid1D.uniform(land.width, nodes)


@dataclass(frozen=True)
class LandFilm:
    """The film of one land at one instant.

    grid, problem, solution : the Reynolds problem and its solution (``solution.theta``
        carries the film fraction used for the shear, also under Reynolds cavitation)
    load : ``integral (p - p_back) dz`` [N/m]
    contact : ``integral P_c dz`` [N/m]
    friction : shear force on the liner along ``+z``, per unit circumference [N/m]
        (hydrodynamic; the boundary part is ``-mu_f contact sign(U)``)
    """

    grid: rey.Grid1D
    problem: rey.Reynolds1D
    solution: rey.ReynoldsSolution
    load: float
    contact: float
    friction: float


def reynolds_film_fraction(problem: rey.Reynolds1D, solution: rey.ReynoldsSolution) -> np.ndarray:
    """Film fraction at the nodes of a Reynolds-cavitated 1-D film.

    In the ruptured zone the film is striated: the Couette content ``theta C`` that
    crosses a ruptured cell is the flow that entered it, ``theta_i = min(1, q_in /
    (U/2 C_i))`` with ``C_i`` the content of the cell's downstream face; swept in
    the sliding direction from the inlet. Full nodes carry 1. Pure squeeze
    (``U = 0``): 1 everywhere (no Couette shear to scale).
    """
    n = problem.grid.n
    theta = np.ones(n)
    u = problem.speed
    if u == 0.0:
        return theta
    cav = np.asarray(solution.cavitated, bool)
    a = problem.conductance / problem.grid.spacing
    c = problem.content
    p = solution.p
    half = 0.5 * abs(u)
    if u > 0.0:
        for i in range(1, n - 1):
            if cav[i]:
                q_in = half * c[i - 1] * theta[i - 1] - a[i - 1] * (p[i] - p[i - 1])
                theta[i] = min(1.0, max(q_in, 0.0) / (half * c[i]))
    else:
        for i in range(n - 2, 0, -1):
            if cav[i]:
                q_in = half * c[i] * theta[i + 1] - a[i] * (p[i] - p[i + 1])
                theta[i] = min(1.0, max(q_in, 0.0) / (half * c[i - 1]))
    return theta


def land_film(
    land: Land,
    pack: RingPack,
    h_min: float,
    speed: float,
    p_start: float,
    p_end: float,
    p_back: float,
    dhdt: float = 0.0,
    nodes: int = DEFAULT_NUMERICS.nodes_per_land,
    cavitation: Literal["reynolds", "mass_conserving"] = "reynolds",
    oil: tuple[float, float, float, float] | None = None,
) -> LandFilm:
    """One flooded land's film at the minimum film ``h_min`` [m], liner speed
    ``speed`` [m/s] along ``+z`` (``-dY/dt``), edge pressures ``p_start`` (head side),
    ``p_end`` [Pa] and squeeze ``dhdt`` [m/s], through :mod:`solver.lubrication`
    (``film_1d``, ``solve``, ``load``, ``friction``): the plain reference of the
    ring kernel, with the exact roughness functions instead of the tables.

    oil : ``(eta_0, eta_inf, rate_c, m)``: the Cross law at each face's ``|U|/h``
        (:func:`solver.lubrication.oil.cross`); default the pack's fixed viscosity
    """
    grid = land_grid(land, nodes)
    sigma = pack.sigma
    if oil is None:
        eta = pack.viscosity
    else:
        eta = lube.cross(oil[0], oil[1], speed / (h_min + land.profile.drop(grid.faces,
                         land.width)), oil[2], oil[3])  # fmt: skip

    def gap(z):
        return h_min + land.profile.drop(z, land.width)

    def mean_gap(z):
        return sigma * np.asarray(rough.expected_gap(gap(z) / sigma))

    Hf = gap(grid.faces) / sigma
    Hn = gap(grid.nodes) / sigma
    g, s1, s2 = pack.gamma, pack.liner_roughness, pack.ring_roughness
    problem = rey.film_1d(
        grid,
        gap,
        eta,
        speed,
        np.asarray(rough.expected_gap_slope(Hn)) * dhdt,
        p_start,
        p_end,
        phi_z=rough.phi_z(Hf, g),
        phi_s=_phi_s(Hf, g, s1, s2),
        sigma=sigma,
        h_t=mean_gap,
    )
    settings = rey.ReynoldsSettings(cavitation=cavitation, p_cav=min(p_start, p_end))
    sol = rey.solve(problem, settings)
    if cavitation == "reynolds":
        sol = replace(sol, theta=reynolds_film_fraction(problem, sol))
    friction = rey.friction(
        problem,
        sol,
        gap(grid.faces),
        eta,
        rough.phi_f(Hf),
        rough.phi_fs(Hf, g, s1, s2),
        rough.phi_fp(Hf, g),
        film_fraction_shear=True,
    )
    contact = rey.load(grid, np.asarray(rough.asperity_pressure(Hn, pack.asperity)))
    return LandFilm(grid, problem, sol, rey.load(grid, sol.p, p_back), contact, friction)


# --------------------------------------------------------------------------- #
# One ring over a time series
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class RingFilm:
    """One ring over the steps of a time series (per ring, whole circumference).

    min_film : ``h_m`` [m]; film_rate : ``dh_m/dt`` [m/s]
    hydro_force : ``2 pi R sum integral (p - p_back) dz`` [N]
    contact_force : ``2 pi R integral P_c dz`` [N]
    friction : friction force on the piston along ``+Y`` (towards the crank, the sign
        of ``gas_force``) [N]: negative while the piston moves down
    power : ``|friction * dY/dt|`` [W]
    exit_flux : the oil the ring passes out of its trailing edge onto the liner, per
        unit circumference, in the liner's direction of travel past the ring [m^2/s]
        (:func:`solver.rings.kernels.ring_land_exit_flux`; 0 at rest)
    left_film : the film that leaves on the liner behind the ring [m]: ``exit_flux /
        |dY/dt|``, the liner carrying all that leaves the trailing edge, up to the gap
        at that edge (the most a layer on the liner can carry out under it: near a
        dead centre the gas can push out more than the slow liner takes, and that
        stays behind the ring). At rest, where nothing is laid, half the least film, a
        full film's exit content
    cycles, residual : film cycles taken and the last relative change of the trace
    balance_residual : largest radial-balance residual accepted, over the load scale
    iterations : largest number of balance iterations in one step
    """

    min_film: np.ndarray
    film_rate: np.ndarray
    hydro_force: np.ndarray
    contact_force: np.ndarray
    friction: np.ndarray
    power: np.ndarray
    exit_flux: np.ndarray
    left_film: np.ndarray
    cycles: int
    residual: float
    balance_residual: float
    iterations: int

    @property
    def contact_share(self) -> np.ndarray:
        """Share of the radial load carried by the asperities [-]:
        ``F_c / (F_c + max(F_h, 0))``."""
        fc = self.contact_force
        return fc / np.maximum(fc + np.maximum(self.hydro_force, 0.0), 1e-300)


def _back_pressure(mode: str, above: np.ndarray, below: np.ndarray) -> np.ndarray:
    if mode == "above":
        return above.copy()
    if mode == "below":
        return below.copy()
    return np.maximum(above, below)


def _ring_arrays(ring: Ring, nodes: int):
    """Profile drops at nodes and faces, node widths and face spacings, ``(L, ...)``."""
    nl = len(ring.lands)
    dn = np.empty((nl, nodes))
    df = np.empty((nl, nodes - 1))
    wn = np.empty((nl, nodes))
    dz = np.empty((nl, nodes - 1))
    for j, land in enumerate(ring.lands):
        g = land_grid(land, nodes)
        dn[j] = land.profile.drop(g.nodes, land.width)
        df[j] = land.profile.drop(g.faces, land.width)
        wn[j] = g.widths
        dz[j] = g.spacing
    return dn, df, wn, dz


def ring_film(
    ring: Ring,
    pack: RingPack,
    bore: float,
    speed: np.ndarray,
    p_above: np.ndarray,
    p_below: np.ndarray,
    dt: float,
    numerics: RingNumerics = DEFAULT_NUMERICS,
    periodic: bool = True,
    h_start: float | None = None,
    viscosity: lube.FilmViscosity | None = None,
    supply: np.ndarray | None = None,
) -> RingFilm:
    """One ring's film over a time series of piston speed and gas pressures.

    Parameters
    ----------
    ring, pack : the ring and its pack (lubricant, surfaces, oil supply)
    bore : cylinder bore [m]
    speed : piston velocity ``dY/dt`` at each step [m/s] (+ towards the crank)
    p_above, p_below : gas pressure on the head side and the crank side [Pa]
    dt : time step [s]
    numerics : :class:`RingNumerics`
    periodic : the series is one cycle: repeat it until the film repeats. Otherwise
        march once from ``h_start`` (default: the steady film of the first step)
    h_start : minimum film before the first step [m] (not periodic only)
    viscosity : the oil at each step (:func:`ring_viscosity`); default the pack's
        fixed viscosity
    supply : the oil film on the liner ahead of the ring at each step [m] (the
        :class:`RingPack` ``oil_film`` rule); NaN at a step, or no ``supply``: the
        pack's ``oil_film`` (flooded where that is None)

    Raises :class:`~solver.components.ConvergenceError` where the radial balance or
    the cycle does not converge.
    """
    numerics.validate()
    ring.validate("ring")
    speed = np.ascontiguousarray(speed, float)
    p_above = np.ascontiguousarray(p_above, float)
    p_below = np.ascontiguousarray(p_below, float)
    n = speed.size
    if p_above.shape != (n,) or p_below.shape != (n,) or n < 3:
        raise InputError("p_above, p_below", (p_above.shape, p_below.shape), f"({n},), n >= 3")
    if not (np.all(np.isfinite(speed)) and np.all(np.isfinite(p_above + p_below))):
        raise InputError("speed, pressures", "non-finite", "finite")
    if not (math.isfinite(bore) and bore > 0.0 and math.isfinite(dt) and dt > 0.0):
        raise InputError("bore, dt", (bore, dt), "> 0")
    nl = len(ring.lands)
    p_back = _back_pressure(ring.back_pressure, p_above, p_below)
    pa = np.empty((nl, n))
    pb = np.empty((nl, n))
    for j in range(nl):
        pa[j] = p_above if j == 0 else p_back
        pb[j] = p_below if j == nl - 1 else p_back
    dn, df, wn, dz = _ring_arrays(ring, numerics.nodes_per_land)
    tab, lnh0, inv = _pack_tables(pack)
    radius = 0.5 * bore
    load = ring.tension / radius  # b p_TE, per unit circumference
    model = 0 if numerics.cavitation == "reynolds" else 1
    h_oil = np.full(n, -1.0 if pack.oil_film is None else float(pack.oil_film))
    if supply is not None:
        supply = np.asarray(supply, float)
        given = np.isfinite(supply) if supply.shape == (n,) else np.zeros(n, bool)
        if supply.shape != (n,) or np.any(supply[given] <= 0.0):
            raise InputError("supply", supply.shape, f"({n},) films > 0 [m], NaN: the pack's")
        h_oil[given] = supply[given]
    bounds = (math.log(numerics.min_film), math.log(numerics.max_film))
    u = -speed  # the liner's speed in the ring's frame, along +z
    if viscosity is None:
        if pack.viscosity is None:
            raise InputError("engine.rings.viscosity", None, "a number, or the engine's oil")
        viscosity = lube.FilmViscosity.fixed(pack.viscosity, n)
    vis = viscosity
    if vis.eta0.shape != (n,):
        raise InputError("viscosity", vis.eta0.shape, f"({n},): one per step")

    def march(sl: slice, hist: np.ndarray, steady: bool, out: np.ndarray, cycle: int):
        status, step, res, it = kernels.ring_march(
            u[sl], pa[:, sl], pb[:, sl], p_back[sl], dt, load, dn, df, wn, dz, tab, lnh0,
            inv, pack.sigma, vis.eta0[sl], vis.eta_inf[sl], vis.rate_c[sl], vis.exponent,
            vis.thinning, pack.boundary_friction, h_oil[sl], model, hist, steady,
            numerics.balance_tol, numerics.film_tol, numerics.max_balance_iter, bounds[0],
            bounds[1], out,
        )  # fmt: skip
        if not status and res > numerics.jump_tol:
            status = 4
            step = int(np.argmax(np.abs(out[6])))
        if status:
            k = step + (sl.start or 0)
            where = f"near crank angle {k * 720.0 / n:.1f} deg" if periodic else f"at step {k}"
            text = kernels.RING_MARCH_TEXT.get(status, status)
            raise ConvergenceError(
                f"ring {ring.name!r}: radial balance {text} {where} "
                f"(cycle {cycle}, residual {res:.2e})"
            )
        return res, it

    out = np.empty((8, n))
    if periodic:
        # spin-up over the last quarter of the cycle from the steady film: the film
        # forgets its start well within that, so two cycles usually close the loop
        k0 = n - max(n // 4, 2)
        spin = np.empty((8, n - k0))
        march(slice(k0, n), np.full(2, math.log(1e-6)), True, spin, 0)
        hist = np.log(np.array([spin[0, -1], spin[0, -2]]))
        steady = False
    else:
        steady = h_start is None
        hist = np.full(2, math.log(h_start if h_start is not None else 1e-6))
    prev_h = None
    cycles = 0
    residual = math.inf
    worst = 0.0
    iters = 0
    for cycle in range(1, (numerics.max_cycles if periodic else 1) + 1):
        check_time("ring {!r}, cycle {}", ring.name, cycle)
        res, it = march(slice(0, n), hist, steady, out, cycle)
        worst = max(worst, res)
        iters = max(iters, it)
        cycles = cycle
        h = out[0]
        if not periodic:
            residual = 0.0
            break
        if prev_h is not None:
            residual = float(np.max(np.abs(h - prev_h) / h))
            if residual <= numerics.cycle_tol:
                break
        prev_h = h.copy()
        hist = np.log(np.array([out[0, -1], out[0, -2]]))
    else:
        raise ConvergenceError(
            f"ring {ring.name!r}: the film did not repeat within {numerics.max_cycles} cycles "
            f"(last change {residual:.2e}, tolerance {numerics.cycle_tol:.1e})"
        )
    circ = 2.0 * math.pi * radius
    friction = -circ * (out[4] + out[5])  # on the piston, along +Y
    passed = out[7] * np.sign(u)  # along the liner's travel past the ring
    moving = u != 0.0
    laid = np.divide(np.maximum(passed, 0.0), np.abs(u), where=moving, out=np.zeros(n))
    exit_gap = out[0] + np.where(u > 0.0, dn[-1, -1], dn[0, 0])
    laid = np.minimum(laid, exit_gap)
    return RingFilm(
        min_film=out[0].copy(),
        film_rate=out[1].copy(),
        hydro_force=circ * out[2],
        contact_force=circ * out[3],
        friction=friction,
        power=np.abs(friction * speed),
        exit_flux=passed,
        left_film=np.where(moving, laid, 0.5 * out[0]),
        cycles=cycles,
        residual=residual,
        balance_residual=worst,
        iterations=iters,
    )


# --------------------------------------------------------------------------- #
# The ring pack over the cycle
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class RingPackSolution:
    """The ring pack over one cycle.

    films : one :class:`RingFilm` per ring
    labyrinth : the gas state (:class:`solver.rings.blowby.Labyrinth`)
    p_above, p_below : gas pressure on each ring's two sides ``(n_rings, n)`` [Pa]
    power : ring-pack friction power [W]
    passes : with ``oil_transport``, the liner's oil the final films give
        (:class:`LinerPasses`); ``None`` without
    rounds : ring-pack solves taken (1 without ``oil_transport``)
    """

    films: tuple[RingFilm, ...]
    labyrinth: blowby.Labyrinth
    p_above: np.ndarray
    p_below: np.ndarray
    power: np.ndarray
    passes: LinerPasses | None = None
    rounds: int = 1

    @property
    def blowby(self) -> np.ndarray:
        return self.labyrinth.blowby


def ring_temperatures(state: CrankTrainState, temps: lube.Temperatures) -> np.ndarray:
    """The liner's temperature under the rings at each crank step [K]: the top ring's
    travel, ``liner_temperature(temps, Y, stroke)`` with ``Y`` the piston's
    displacement from TDC. The whole pack is taken at the top ring's position (the
    pack spans about 10 mm, a few kelvin of the liner's gradient)."""
    return np.asarray(
        lube.liner_temperature(temps, np.asarray(state.kin.Y, float), state.geom.stroke)
    )


def ring_viscosity(
    state: CrankTrainState,
    oil: lube.Oil,
    temps: lube.Temperatures,
    effects: OilEffects | None = None,
) -> lube.FilmViscosity:
    """The oil of the ring films over the cycle: at each step the Cross law's
    parameters at the liner temperature under the rings (:func:`ring_temperatures`),
    thinning at ``|U|/h`` in the kernels unless ``effects.shear_thinning`` is off."""
    fx = effects or OilEffects()
    return lube.film_viscosity(oil, ring_temperatures(state, temps), fx.shear_thinning)


# --------------------------------------------------------------------------- #
# Oil carried from ring to ring
# --------------------------------------------------------------------------- #

TRANSPORT_TOL = 1e-3
"""The rounds of :func:`solve_ring_pack` with ``oil_transport`` stop when the pack's
mean power repeats to this, relative."""
TRANSPORT_ROUNDS = 30
"""Ring-pack solves before the transport is an error."""
TRANSPORT_RELAXATION = 0.7
"""Each round's films are this share of the new map's and the rest of the last
round's. Undamped, the pack's power climbs to its limit in fewer rounds (7 at 2000 rpm
full load), but a round can overshoot into a top ring fed too little to carry the gas
behind it (at 4000 rpm full load); 0.7 settles in 12-15 rounds at 1000-4000 rpm."""
DRY_FILM = 1e-10
"""The film a ring meets on a liner the pack has wiped clean [m]: a tenth of a
nanometre, no oil for any face (the kernels need a positive film)."""


def ring_offsets(pack: RingPack) -> np.ndarray:
    """Each ring's mid-width below the top ring's [m]: half widths and the lands
    between (``pack.land_heights``, :data:`LAND_HEIGHT` each by default)."""
    heights = pack.land_heights or (LAND_HEIGHT,) * (len(pack.rings) - 1)
    out = [0.0]
    for i in range(1, len(pack.rings)):
        w = 0.5 * (pack.rings[i - 1].width + pack.rings[i].width)
        out.append(out[-1] + w + heights[i - 1])
    return np.array(out)


@dataclass(frozen=True)
class LinerPasses:
    """What the rings met on the liner over a periodic cycle (:func:`liner_passes`).

    met : the mean film on the liner each ring swept at each step ``(n_rings, n)`` [m]
        (at rest the film under it; NaN where the ring meets the oil below the pack
        instead)
    met_volume, left_volume : oil each ring met on this map and left on it over the
        cycle, per unit circumference ``(n_rings,)`` [m^2]
    below : the map's oil the oil-control ring's down-stroke sweeps off without meeting
        it (its oil comes from below the pack: the oil the ring left going up, which goes
        on to the skirt), per unit circumference [m^2]
    stored : what the map gained over the cycle [m^2]: the books are ``left_volume.sum()
        = met_volume.sum() + below + stored``, and the map repeats, so it is round-off
    """

    met: np.ndarray
    met_volume: np.ndarray
    left_volume: np.ndarray
    below: float
    stored: float


def liner_passes(position: np.ndarray, offsets: np.ndarray, left: np.ndarray) -> LinerPasses:
    """The oil the rings meet when each ring meets what the last ring to pass a height
    of the liner left there, over a periodic cycle.

    Ring ``i`` sweeps ``position + offsets[i]`` (the piston's distance from TDC) and
    lays ``left[i, k]`` [m] on what it sweeps in step ``k``; in each step the ring that
    leads goes first (the oil-control ring going down, the top ring going up). What a
    ring meets is the mean film over what it sweeps. The oil-control ring's
    down-stroke meets the oil below the pack, which this map does not hold (the
    caller's supply), so its ``met`` is NaN there. The map is one column of the
    liner's oil strip (:class:`solver.lubrication.liner.LinerOil`, exact cells). Two
    cycles: the first lays the map, the second meets it.
    """
    n_rings, n = left.shape
    x = position[None, :] + offsets[:, None]
    # one column round the bore; no bow (nothing is pushed ahead) and no snapping
    liner = LinerOil(1, float(x.min()) - 1e-3, float(x.max()) + 1e-3, 0.0, 0.0)
    ones = np.ones(1)
    met = np.full((n_rings, n), np.nan)
    met_volume = np.zeros(n_rings)
    left_volume = np.zeros(n_rings)
    below = 0.0
    start = 0.0
    for cycle in range(2):
        start = liner.total(ones)
        for k in range(n):
            down = position[k] > position[k - 1]
            order = range(n_rings - 1, -1, -1) if down else range(n_rings)
            for i in order:
                a, b = sorted((float(x[i, k - 1]), float(x[i, k])))
                outside = down and i == n_rings - 1
                if b <= a:  # at rest: the film under it
                    if cycle == 1 and not outside:
                        met[i, k] = float(liner.film_at(a)[0])
                    continue
                removed, laid = liner.lay(a, b, float(left[i, k]))
                if cycle == 1:
                    if outside:
                        below += float(removed[0])
                    else:
                        met[i, k] = float(removed[0]) / (b - a)
                        met_volume[i] += float(removed[0])
                    left_volume[i] += float(laid[0])
            liner.merge()
    return LinerPasses(met, met_volume, left_volume, below, liner.total(ones) - start)


def solve_ring_pack(
    state: CrankTrainState,
    params: RingPack = PAPER_L4_RINGS,
    numerics: RingNumerics = DEFAULT_NUMERICS,
    viscosity: lube.FilmViscosity | None = None,
    oil_ring_supply: np.ndarray | None = None,
) -> RingPackSolution:
    """Gas pressures and blow-by (labyrinth), then every ring's film over the cycle
    (the oil: ``viscosity``, default the pack's fixed one).

    ``oil_ring_supply``: the liner's oil film just below the oil-control ring (the last
    ring) at each step [m], the skirt's liner map (:mod:`solver.skirt`); the ring reads
    it on its down-stroke, where that side leads (``dY/dt > 0``), and the pack's
    ``oil_film`` on its up-stroke.

    With ``params.oil_transport`` the rings feed each other: from the pack as above
    (each ring on the pack's ``oil_film``), each round's films give the liner map of
    :func:`liner_passes`, what each ring meets on it is its next supply (relaxed,
    :data:`TRANSPORT_RELAXATION`), and the rounds repeat until the pack's power repeats
    to :data:`TRANSPORT_TOL`. The oil-control ring's down-stroke keeps its supply from
    below. A pack that does not settle in :data:`TRANSPORT_ROUNDS` solves raises
    :class:`~solver.components.ConvergenceError`."""
    params.validate()
    numerics.validate()
    dt = state.step / state.kin.omega
    p_cyl = np.asarray(state.pressure, float)
    p_cc = float(state.crankcase_pressure)
    lab = blowby.solve_labyrinth(
        p_cyl,
        p_cc,
        [r.gap_area for r in params.rings],
        params.land_volumes,
        dt,
        cd=params.discharge_coefficient,
        gas_constant=params.gas_constant,
        temperature=params.gas_temperature,
        kappa=params.kappa,
        tol=numerics.blowby_tol,
        max_cycles=numerics.max_blowby_cycles,
    )
    chain = np.vstack([p_cyl, lab.pressures, np.full(p_cyl.size, p_cc)])
    speed = np.asarray(state.kin.Yd, float)
    supplies: list[np.ndarray | None] = [None] * len(params.rings)
    if oil_ring_supply is not None:
        supplies[-1] = np.where(speed > 0.0, np.asarray(oil_ring_supply, float), np.nan)

    def films_on(supply: list[np.ndarray | None]) -> tuple[RingFilm, ...]:
        return tuple(
            ring_film(ring, params, state.geom.bore, speed, chain[i], chain[i + 1], dt,
                      numerics, viscosity=viscosity, supply=supply[i])
            for i, ring in enumerate(params.rings)
        )  # fmt: skip

    films = films_on(supplies)
    passes = None
    rounds = 1
    if params.oil_transport:
        position = np.asarray(state.kin.Y, float)
        offsets = ring_offsets(params)
        fed = None
        last = float(np.mean(np.sum([f.power for f in films], axis=0)))
        for rounds in range(2, TRANSPORT_ROUNDS + 1):
            check_time("the ring pack's oil transport, round {}", rounds)
            passes = liner_passes(position, offsets, np.array([f.left_film for f in films]))
            new = np.maximum(passes.met, DRY_FILM)
            w = TRANSPORT_RELAXATION
            fed = new if fed is None else w * new + (1.0 - w) * fed
            supply = [fed[i].copy() for i in range(len(params.rings))]
            outside = np.isnan(passes.met[-1])
            supply[-1][outside] = np.nan if supplies[-1] is None else supplies[-1][outside]
            films = films_on(supply)
            power = float(np.mean(np.sum([f.power for f in films], axis=0)))
            change = abs(power - last) / max(last, 1e-300)
            last = power
            if change <= TRANSPORT_TOL:
                break
        else:
            raise ConvergenceError(
                f"the ring pack's oil transport: the pack's power still changed by "
                f"{change:.1e} after {TRANSPORT_ROUNDS} solves (tolerance {TRANSPORT_TOL:.0e})"
            )
        passes = liner_passes(position, offsets, np.array([f.left_film for f in films]))
    power = np.sum([f.power for f in films], axis=0)
    return RingPackSolution(films, lab, chain[:-1].copy(), chain[1:].copy(), power, passes, rounds)


def solve_rings(
    state: CrankTrainState,
    params: RingPack = PAPER_L4_RINGS,
    numerics: RingNumerics = DEFAULT_NUMERICS,
    viscosity: lube.FilmViscosity | None = None,
    temperatures: np.ndarray | None = None,
    oil_ring_supply: np.ndarray | None = None,
) -> ComponentResult:
    """The ring pack as a component (:mod:`solver.components`).

    Series: ``ring{i}_min_film``, ``ring{i}_friction`` (on the piston, + towards the
    crank), ``ring{i}_power``, ``ring{i}_contact_force`` and ``ring{i}_contact_share``
    (:attr:`RingFilm.contact_share`), ``ring{i}_left_film`` (:attr:`RingFilm.left_film`,
    the oil it leaves on the liner), ``rings_power``, ``blowby`` (mass flow past the last
    ring into the crankcase), ``land{k}_pressure``. ``power_loss`` is the cycle mean
    of the ring-pack power of one cylinder, ``friction_work`` its integral over the
    cycle. ``extras`` (:class:`solver.extras.RingsExtras`): ``blowby_volume_flow``, the
    cycle-mean blow-by of **one cylinder** as a volume flow at 1 bar and 20 °C [m^3/s]
    (times the cylinder count for the engine), and ``oil``, the viscosity the films used
    (:func:`_oil_summary`);
    ``temperatures`` the liner's under the rings [K] when the oil gave ``viscosity``;
    ``oil_ring_supply`` as :func:`solve_ring_pack`'s.
    """
    sol = solve_ring_pack(state, params, numerics, viscosity, oil_ring_supply)
    series: dict[str, np.ndarray] = {}
    for i, film in enumerate(sol.films, start=1):
        series[f"ring{i}_min_film"] = film.min_film
        series[f"ring{i}_friction"] = film.friction
        series[f"ring{i}_power"] = film.power
        series[f"ring{i}_contact_force"] = film.contact_force
        series[f"ring{i}_contact_share"] = film.contact_share
        series[f"ring{i}_left_film"] = film.left_film
    series["rings_power"] = sol.power
    series["blowby"] = sol.blowby.copy()
    for k in range(sol.labyrinth.pressures.shape[0]):
        series[f"land{k + 1}_pressure"] = sol.labyrinth.pressures[k].copy()
    power = float(np.mean(sol.power))
    flow = float(np.mean(sol.blowby)) / blowby.STANDARD_DENSITY
    return ComponentResult(
        name="rings",
        series=series,
        power_loss=power,
        friction_work=power * state.cycle_time,
        extras=RingsExtras(flow, _oil_summary(state, params, sol, viscosity, temperatures)),
        convergence={
            "cycles": float(max(f.cycles for f in sol.films)),
            "residual": float(max(f.residual for f in sol.films)),
            "balance_residual": float(max(f.balance_residual for f in sol.films)),
            "balance_iterations": float(max(f.iterations for f in sol.films)),
            "blowby_cycles": float(sol.labyrinth.cycles),
            "blowby_residual": float(sol.labyrinth.residual),
        }
        | ({"transport_rounds": float(sol.rounds)} if params.oil_transport else {}),
    )


def _oil_summary(
    state: CrankTrainState,
    pack: RingPack,
    sol: RingPackSolution,
    vis: lube.FilmViscosity | None,
    temps: np.ndarray | None,
) -> FixedViscosity | FilmOil:
    """What the ring films' oil was (SI): the fixed viscosity, or the low-shear
    viscosity over the cycle, and the effective viscosity, the friction-power-weighted
    mean over the pack and the cycle of each ring's viscosity at its least film and
    its Couette rate ``|U|/h_m``."""
    if vis is None:
        return FixedViscosity(float(pack.viscosity))
    speed = np.abs(np.asarray(state.kin.Yd, float))
    k = np.arange(speed.size)
    num = 0.0
    den = 0.0
    for film in sol.films:
        eta = vis.at(k, speed / film.min_film)
        num += float(np.sum(eta * film.power))
        den += float(np.sum(film.power))
    return FilmOil(
        low_shear_viscosity=Span(float(vis.eta0.min()), float(vis.eta0.max())),
        effective_viscosity=num / den if den > 0.0 else float(vis.eta0.mean()),
        shear_thinning=vis.thinning,
        liner_temperature=None if temps is None else Span(float(temps.min()), float(temps.max())),
    )


def rings_component(state: CrankTrainState, case) -> ComponentResult:
    """Adapter for :data:`solver.case.COMPONENT_SOLVERS`: the engine's ring pack
    (``case.engine.rings``, default :data:`PAPER_L4_RINGS`) with ``case.options.
    ring_numerics`` (default :data:`DEFAULT_NUMERICS`); a
    pack without its own viscosity takes the engine's oil at the operating point's
    temperatures (:func:`ring_viscosity`)."""
    pack = case.engine.rings or PAPER_L4_RINGS
    numerics = case.options.ring_numerics or DEFAULT_NUMERICS
    supply = state.oil_ring_supply
    if pack.viscosity is not None:
        return solve_rings(state, pack, numerics, oil_ring_supply=supply)
    oil = case.engine.oil
    if oil is None:
        raise InputError(
            "engine.rings.viscosity", None, "a number, or an engine.oil to take it from"
        )
    temps = case.operating_point.temperatures or lube.DEFAULT_TEMPERATURES
    t_liner = ring_temperatures(state, temps)
    vis = ring_viscosity(state, oil, temps, case.options.oil_effects)
    return solve_rings(
        state, pack, numerics, viscosity=vis, temperatures=t_liner, oil_ring_supply=supply
    )


def warm() -> None:
    """Compile (or load from the cache) the ring and blow-by kernels on a tiny case."""
    n = 8
    speed = np.linspace(-5.0, 5.0, n)
    ring = PAPER_L4_RINGS.rings[2]
    ring_film(ring, PAPER_L4_RINGS, 0.0755, speed, np.full(n, 2e5), np.full(n, 1e5), 1e-4,
              RingNumerics(nodes_per_land=9), periodic=False)  # fmt: skip
    blowby.solve_labyrinth(np.full(n, 2e5), 1e5, [1e-7, 1e-7], [1e-6], 1e-2, cd=0.6,
                           gas_constant=287.0, temperature=400.0, kappa=1.35)  # fmt: skip
