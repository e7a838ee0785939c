"""Results of a case: named series in SI, and the figures of the case.

The solver speaks SI only. :data:`SERIES` names every series a case can hold, with its
SI unit; the names and units the HTTP API exports them in are :mod:`api.export`'s (the
one table of the API's names). Components not solved leave their series and figures
out: absent, never zeros.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from solver.components import ComponentResult
from solver.extras import CaseOil


@dataclass(frozen=True)
class SeriesSpec:
    si_unit: str
    description: str


def _spec(si_unit: str, description: str) -> SeriesSpec:
    return SeriesSpec(si_unit, description)


SERIES: dict[str, SeriesSpec] = {
    "crank_angle": _spec("deg", "crank angle, firing TDC near 360"),
    "piston_position": _spec("m", "distance of the pin from TDC"),
    "piston_velocity": _spec("m/s", "dY/dt, + away from the head"),
    "piston_acceleration": _spec("m/s2", "d2Y/dt2"),
    "rod_angle": _spec("rad", "con-rod angle beta, + leaning to thrust"),
    "cylinder_volume": _spec("m3", "cylinder volume"),
    "cylinder_pressure": _spec("Pa", "absolute gas pressure"),
    "gas_force": _spec("N", "(p - p_crankcase) A, + towards the crank"),
    "axial_force": _spec("N", "gas plus reciprocating inertia force"),
    "side_force": _spec("N", "lateral pin force, + pressing to thrust"),
    "rod_force": _spec("N", "force along the rod, + compression"),
    "crank_torque": _spec("N m", "torque of one cylinder on the crank"),
    "conrod_load_x": _spec("N", "big-end load across the rod"),
    "conrod_load_y": _spec("N", "big-end load along the rod"),
    "conrod_load": _spec("N", "big-end load magnitude"),
}
MAX_MAINS = 13
"""Main bearings named in the series table: an in-line engine of up to 12 cylinders."""
for _j in range(1, MAX_MAINS + 1):
    SERIES[f"main{_j}_load_x"] = _spec("N", f"main {_j} load, x")
    SERIES[f"main{_j}_load_y"] = _spec("N", f"main {_j} load, y")
    SERIES[f"main{_j}_load"] = _spec("N", f"main {_j} load magnitude")

# lubricated components (solver.components): present only when solved
SERIES.update(
    {
        "skirt_e_top": _spec("m", "skirt-top eccentricity, + thrust"),
        "skirt_e_bottom": _spec("m", "skirt-bottom eccentricity"),
        "skirt_tilt": _spec("rad", "tilt (e_b - e_t)/L"),
        "skirt_min_film": _spec("m", "least film, either side"),
        "skirt_min_film_thrust": _spec("m", "thrust side"),
        "skirt_min_film_antithrust": _spec("m", "anti-thrust side"),
        "skirt_hydro_force": _spec("N", "fluid normal force"),
        "skirt_contact_force": _spec("N", "asperity normal force"),
        "skirt_friction": _spec("N", "friction on the skirt, axial"),
        "skirt_power": _spec("W", "|F_f U|"),
        "skirt_oil_thrust": _spec("m3", "oil in the thrust land's clearance (mass-conserving)"),
        "skirt_oil_antithrust": _spec("m3", "oil in the anti-thrust land's clearance"),
        "oil_ring_supply": _spec(
            "m", "liner film below the oil ring: met going down, left going up (mass-conserving)"
        ),
        "rings_power": _spec("W", "ring-pack friction power"),
        "blowby": _spec("kg/s", "blow-by mass flow to the crankcase"),
        "land1_pressure": _spec("Pa", "between rings 1 and 2"),
        "land2_pressure": _spec("Pa", "between rings 2 and 3"),
        "conrod_eccentricity": _spec("-", "eccentricity ratio"),
        "conrod_attitude": _spec("rad", "attitude, rod frame"),
        "conrod_min_film": _spec("m", "least film"),
        "conrod_max_pressure": _spec("Pa", "peak film pressure"),
        "conrod_friction_torque": _spec("N m", "friction"),
        "bearings_friction_torque": _spec("N m", "con-rod plus every main bearing"),
        "bearings_power": _spec("W", "con-rod plus every main"),
    }
)
for _i in range(1, 4):
    SERIES[f"ring{_i}_min_film"] = _spec("m", f"ring {_i} film")
    SERIES[f"ring{_i}_friction"] = _spec("N", f"ring {_i} friction")
    SERIES[f"ring{_i}_power"] = _spec("W", f"ring {_i} power")
    SERIES[f"ring{_i}_contact_force"] = _spec("N", f"ring {_i} asperity force on the liner")
    SERIES[f"ring{_i}_contact_share"] = _spec(
        "-", f"ring {_i} share of the load the asperities carry"
    )
    SERIES[f"ring{_i}_left_film"] = _spec("m", f"oil film ring {_i} leaves on the liner")
for _j in range(1, MAX_MAINS + 1):
    SERIES[f"main{_j}_eccentricity"] = _spec("-", "ratio")
    SERIES[f"main{_j}_min_film"] = _spec("m", "least film")
    SERIES[f"main{_j}_attitude"] = _spec("rad", "attitude, block")
    SERIES[f"main{_j}_max_pressure"] = _spec("Pa", f"main {_j} peak film pressure")
    SERIES[f"main{_j}_friction_torque"] = _spec("N m", f"main {_j} friction torque")


@dataclass(frozen=True)
class BearingLoadSummary:
    max_load: float
    """[N]"""
    mean_load: float
    """Cycle mean of the load magnitude [N]."""


@dataclass(frozen=True)
class Geometry:
    """The geometry actually used after the offset adjustment (docs/model.md §Keeping the
    displacement)."""

    rod_length: float
    crank_radius: float
    stroke: float
    displacement: float
    compression_ratio: float
    crank_offset: float
    pin_offset: float
    tdc_deg: float
    bdc_deg: float


@dataclass(frozen=True)
class Result:
    """Everything a case returns. ``series`` are SI arrays over ``crank_deg``."""

    crank_deg: np.ndarray
    series: Mapping[str, np.ndarray]
    geometry: Geometry
    bearings: Mapping[str, BearingLoadSummary]
    components: tuple[str, ...]
    """Components solved in this result."""
    components_unavailable: tuple[str, ...] = ()
    """Components asked for that this solver version does not have yet."""
    pressure_info: Mapping[str, float] = field(default_factory=dict)
    """Figures of the pressure trace (:class:`solver.crank_train.pressure.PressureTrace`):
    ``peak_pressure`` [Pa], ``peak_deg_atdc``, ``imep`` [Pa], and of a synthetic cycle
    ``fuel_energy`` [J], ``start_deg_atdc``, ``duration_deg``."""
    convergence: Mapping[str, float] = field(default_factory=dict)
    component_results: Mapping[str, ComponentResult] = field(default_factory=dict)
    oil: CaseOil | None = None
    """The case's oil and its temperatures; each component's ``extras.oil`` says what
    its films used."""
