"""``POST /v1/bearings/steady``: a steady journal bearing, solved at once (no job)."""

from __future__ import annotations

import math

from fastapi import APIRouter
from fastapi.exceptions import RequestValidationError

from api.routes import problem_responses
from api.schemas import SteadyBearingPublic, SteadyBearingRequest
from solver import InputError
from solver.lubrication.journal import JournalBearing, JournalSettings, steady_journal

router = APIRouter(prefix="/v1/bearings", tags=["bearings"])

# solver field -> (request field, factor from SI to the request's unit)
_FIELDS: dict[str, tuple[str, float]] = {
    "diameter": ("diameter_mm", 1e3),
    "length": ("length_mm", 1e3),
    "clearance": ("radial_clearance_um", 1e6),
    "viscosity": ("viscosity_mPa_s", 1e3),
    "speed": ("speed_rpm", 30.0 / math.pi),
    "load_N": ("load_N", 1.0),
    "eccentricity_ratio": ("eccentricity_ratio", 1.0),
}


@router.post("/steady", responses=problem_responses(422))
def steady_bearing(body: SteadyBearingRequest) -> SteadyBearingPublic:
    """Load and attitude from the eccentricity ratio, or the eccentricity from the load."""
    grid = JournalSettings(n_circumferential=body.n_circumferential, n_axial=body.n_axial)
    try:
        bearing = JournalBearing(
            diameter=body.diameter_mm * 1e-3,
            length=body.length_mm * 1e-3,
            clearance=body.radial_clearance_um * 1e-6,
            viscosity=body.viscosity_mPa_s * 1e-3,
        )
        out = steady_journal(
            bearing,
            body.speed_rpm * math.pi / 30.0,
            eccentricity_ratio=body.eccentricity_ratio,
            load_N=body.load_N,
            settings=grid,
        )
    except InputError as exc:
        name, scale = _FIELDS.get(exc.field, (exc.field, 1.0))
        value = exc.value * scale if isinstance(exc.value, float) else exc.value
        msg = f"{name} = {value!r} is outside its limit ({exc.limit})"
        if exc.reason:
            msg += f": {exc.reason}"
        raise RequestValidationError(
            [{"type": "input_limit", "loc": ("body", name), "msg": msg, "input": value}]
        ) from exc
    return SteadyBearingPublic(
        load_N=out.load_N,
        eccentricity_ratio=out.eccentricity_ratio,
        attitude_deg=out.attitude_deg,
        sommerfeld=out.sommerfeld,
        min_film_um=out.min_film * 1e6,
        max_pressure_MPa=out.max_pressure * 1e-6,
        friction_coefficient=out.friction_coefficient,
        friction_torque_Nm=out.friction_torque,
        power_W=out.power,
        side_flow_l_min=out.side_flow * 6e4,
        solve_ms=out.solve_s * 1e3,
    )
