"""Frozen SI inputs of a case, grouped by lifetime (docs/model.md §Frame and signs to
§Forces, §Defaults).

Built once per engine: :class:`CrankTrain`, :class:`Masses`, :class:`Crankshaft`,
:class:`JournalBearingGeometry`, collected in :class:`Engine`.
Once per operating point: :class:`Combustion` with a pressure source
(:class:`SyntheticPressure` or :class:`MeasuredPressure`) in :class:`OperatingPoint`.
Once per case: :class:`Case` (engine, operating point, crank offset, :class:`Options`).

Every length is in metres, mass in kg, pressure in Pa, angle in degrees of crank
where the name says ``_deg`` and radians otherwise, speed in rad/s.
Angles of combustion events are measured from the true firing TDC (docs/model.md §Frame and
signs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

# re-exported: every input check imports it from here (solver.errors holds the hierarchy)
from solver.errors import InputError as InputError

if TYPE_CHECKING:  # the components' own inputs: their packages import this module
    from solver.bearings import BearingNumerics, EngineBearings
    from solver.lubrication.oil import Oil, Temperatures
    from solver.rings import RingNumerics, RingPack
    from solver.skirt import SkirtNumerics, SkirtParams

Component = Literal["skirt", "rings", "bearings"]
KNOWN_COMPONENTS: tuple[Component, ...] = ("skirt", "rings", "bearings")
"""The lubricated components, in their canonical (reporting) order; this version solves
every one of them (``solver.case.COMPONENT_SOLVERS``)."""


@dataclass(frozen=True)
class CrankTrain:
    """Nominal (zero-offset) crank-train geometry.

    bore : cylinder bore [m]
    stroke : stroke of the zero-offset engine, ``2*rc0`` [m]
    rod_length : con-rod length between pin centres of the zero-offset engine ``l0`` [m]
    pin_offset : wrist-pin offset ``Cp``, positive towards thrust [m]
    compression_ratio : geometric compression ratio [-]
    keep_displacement : adjust ``l`` and ``rc`` with the offset so that the TDC and BDC
        pin heights, the stroke and the compression ratio stay those of the nominal
        engine (docs/model.md §Keeping the displacement)
    crankcase_pressure : pressure below the piston [Pa]
    big_end_clearance_radius : radius about the crank-pin centre that must clear the
        bore's lower edge, the big-end bolt circle [m]
    liner_bottom_height : height of the liner's lower edge above the crank axis [m]
    """

    bore: float
    stroke: float
    rod_length: float
    pin_offset: float = 0.0
    compression_ratio: float = 10.0
    keep_displacement: bool = True
    crankcase_pressure: float = 1.0e5
    big_end_clearance_radius: float = 0.035
    liner_bottom_height: float = 0.090

    @property
    def crank_radius(self) -> float:
        return 0.5 * self.stroke

    @property
    def piston_area(self) -> float:
        return 0.25 * math.pi * self.bore**2


@dataclass(frozen=True)
class Masses:
    """Moving masses of one cylinder.

    piston : piston with rings, without the pin ``m_pis`` [kg]
    pin : wrist pin with its clips ``m_pin`` [kg]
    rod : con-rod [kg]
    rod_cg_from_big_end : distance of the rod's centre of gravity from the big-end
        centre as a fraction of the rod length; the two-mass split puts that fraction
        of the rod mass at the small end (reciprocating) and the rest at the big end
        (rotating) [-]
    """

    piston: float
    pin: float
    rod: float
    rod_cg_from_big_end: float = 1.0 / 3.0

    @property
    def rod_reciprocating(self) -> float:
        return self.rod * self.rod_cg_from_big_end

    @property
    def rod_rotating(self) -> float:
        return self.rod * (1.0 - self.rod_cg_from_big_end)

    @property
    def reciprocating(self) -> float:
        """Piston, pin and the rod's small-end share [kg]."""
        return self.piston + self.pin + self.rod_reciprocating


@dataclass(frozen=True)
class Crankshaft:
    """In-line crankshaft on ``n_cylinders + 1`` main bearings (docs/model.md §Bearing loads).

    mass : whole crankshaft [kg]
    bore_pitch : distance between cylinder axes; each throw sits midway between two
        mains [m]
    firing_order : cylinder numbers in firing order, cylinders 1..n from the front
    throw_unbalance : rotating unbalance of one throw (crank pin and webs) about the
        crank axis, ``m*r`` [kg m]
    counterweight_ratio : counterweight unbalance of one throw over the throw's
        rotating unbalance (its own plus the rod's rotating mass at the crank radius),
        acting opposite the crank pin [-]
    """

    mass: float
    bore_pitch: float
    firing_order: tuple[int, ...] = (1, 3, 4, 2)
    throw_unbalance: float = 0.0
    counterweight_ratio: float = 0.0

    @property
    def n_cylinders(self) -> int:
        return len(self.firing_order)


@dataclass(frozen=True)
class JournalBearingGeometry:
    """Nominal size of a journal bearing: diameter and width [m]."""

    diameter: float
    width: float


@dataclass(frozen=True)
class Engine:
    name: str
    crank_train: CrankTrain
    masses: Masses
    crankshaft: Crankshaft
    conrod_bearing: JournalBearingGeometry
    main_bearing: JournalBearingGeometry
    skirt: SkirtParams | None = None
    """Skirt geometry, inertia, surfaces and oil; None: the skirt's built-in default."""
    rings: RingPack | None = None
    """The ring pack; None: the rings component uses its built-in default."""
    bearings: EngineBearings | None = None
    """Clearances, viscosities and journal masses of the con-rod and main bearings;
    None: the engine's bearing sizes with the defaults of ``solver.bearings``."""
    oil: Oil | None = None
    """The oil every contact shares (:class:`solver.lubrication.oil.Oil`); a contact
    whose own viscosity is set keeps it fixed. None: every contact at its fixed
    viscosity (the model before the oil)."""
    skirt_from_oil: bool = False
    """With an oil: the skirt's film takes the oil at each crank step, at the liner's
    temperature under the skirt (:func:`solver.skirt.skirt_viscosity`), its
    lubricant's own viscosity a placeholder."""


@dataclass(frozen=True)
class Combustion:
    """Single-zone gas model: polytropic closed cycle with Wiebe heat release (docs/model.md
    §Cylinder pressure).

    intake_pressure, exhaust_pressure : manifold pressures during the open cycle [Pa]
    polytropic_index : ``n`` of compression and expansion [-]
    start_deg : start of heat release, degrees after firing TDC (negative before)
    duration_deg : Wiebe burn duration [deg]
    wiebe_a, wiebe_m : Wiebe efficiency and form factors [-]
    ivc_deg : start of the closed cycle, degrees after firing TDC
    evo_deg : end of the closed cycle (exhaust valve opening), degrees after firing TDC
    blowdown_deg : crank angle over which the cylinder blows down to exhaust pressure
    """

    intake_pressure: float = 0.95e5
    exhaust_pressure: float = 1.05e5
    polytropic_index: float = 1.32
    start_deg: float = -10.0
    duration_deg: float = 50.0
    wiebe_a: float = 5.0
    wiebe_m: float = 2.0
    ivc_deg: float = -180.0
    evo_deg: float = 130.0
    blowdown_deg: float = 60.0


@dataclass(frozen=True)
class FuelEnergy:
    """Heat released per cycle and cylinder [J]."""

    energy: float


@dataclass(frozen=True)
class PeakTarget:
    """Peak cylinder pressure [Pa], optionally at a crank angle after firing TDC [deg]."""

    peak_pressure: float
    peak_deg_atdc: float | None = None


@dataclass(frozen=True)
class ImepTarget:
    """Gross indicated mean effective pressure [Pa] (p dV over the whole cycle)."""

    imep: float


@dataclass(frozen=True)
class SyntheticPressure:
    combustion: Combustion
    target: FuelEnergy | PeakTarget | ImepTarget


@dataclass(frozen=True)
class MeasuredPressure:
    """A measured trace: crank angle with firing TDC at 360 deg, absolute pressure [Pa]."""

    crank_deg: tuple[float, ...]
    pressure: tuple[float, ...]


PressureSource = SyntheticPressure | MeasuredPressure


@dataclass(frozen=True)
class OperatingPoint:
    speed: float
    """Crank speed [rad/s]."""
    pressure: PressureSource
    label: str = ""
    temperatures: Temperatures | None = None
    """Oil feed and liner temperatures (:class:`solver.lubrication.oil.Temperatures`),
    read by the contacts that take the engine's oil; None: its defaults."""


BearingMethod = Literal["fd", "mobility"]


@dataclass(frozen=True)
class OilEffects:
    """The parts of the oil model a case uses, for the contacts that take the engine's
    oil (every one on by default). All off, with one liner temperature, a contact
    solves as with a fixed viscosity, the model before the oil.

    shear_thinning : the Cross law at the film's local shear rate
    piezoviscosity : Barus in the bearings
    heat_balance : the bearings' effective temperature from their friction and flow;
        off, each bearing's film is at the oil feed temperature
    film_fraction : the bearings shear the cavitated arc by its film fraction; off,
        the full film shears there (an upper bound)
    """

    shear_thinning: bool = True
    piezoviscosity: bool = True
    heat_balance: bool = True
    film_fraction: bool = True

    @classmethod
    def none(cls) -> OilEffects:
        return cls(False, False, False, False)


@dataclass(frozen=True)
class Options:
    """Numerics of a case: crank step [deg], components to solve, bearing method, the
    parts of the oil model used (:class:`OilEffects`) and each component's own
    numerics (``None``: that component's defaults; the bearings' method is
    ``bearing_method`` whatever ``bearing_numerics`` says)."""

    crank_step_deg: float = 1.0
    components: tuple[Component, ...] = KNOWN_COMPONENTS
    bearing_method: BearingMethod = "fd"
    oil_effects: OilEffects = field(default_factory=OilEffects)
    skirt_numerics: SkirtNumerics | None = None
    ring_numerics: RingNumerics | None = None
    bearing_numerics: BearingNumerics | None = None


@dataclass(frozen=True)
class Case:
    engine: Engine
    operating_point: OperatingPoint
    crank_offset: float = 0.0
    """Crank offset ``Co``: crank axis at ``x = Co``, positive towards thrust [m]."""
    options: Options = field(default_factory=Options)
