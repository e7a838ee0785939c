"""``POST /v1/bearings/steady``: a steady journal bearing, solved in the worker pool (no job)."""

from __future__ import annotations

import asyncio
import math
from typing import Any

from fastapi import APIRouter, Request
from fastapi.exceptions import RequestValidationError

from api.export import STEADY_FIELDS, api_error
from api.jobs.worker import SolveError, timed_task
from api.problems import problem
from api.routes import ManagerDep, SettingsDep, problem_responses
from api.schemas.steady import SteadyBearingPublic, SteadyBearingRequest
from solver import InputError
from solver.bearings.journal import JournalBearing, JournalSettings, steady_journal

router = APIRouter(prefix="/v1/bearings", tags=["bearings"])


WAITING_PER_WORKER = 4
"""Steady solves that may wait for a pool slot, per worker, before 503."""
RETRY_AFTER_S = "2"
HARD_MARGIN_S = 60.0
"""The API stops waiting this long past the limit (a worker warming, a deaf solve)."""


SteadyRefusal = tuple[str, Any, str, str, tuple[float, ...], str]
"""A solver ``InputError`` as plain values: path, value, limit, reason, bounds, unit."""


def _solve_steady(body: SteadyBearingRequest) -> SteadyBearingPublic | SteadyRefusal:
    """In a pool worker: the answer, or the solver's ``InputError`` as plain values
    (they cross the process boundary, the exception's keywords would not)."""
    try:
        return _steady(body)
    except InputError as exc:
        return (exc.path, exc.value, exc.limit, exc.reason, exc.bounds, exc.unit)


@router.post(
    "/steady", response_model=SteadyBearingPublic, responses=problem_responses(422, 503, 504)
)
async def steady_bearing(
    body: SteadyBearingRequest, manager: ManagerDep, settings: SettingsDep, request: Request
) -> Any:
    """Load and attitude from the eccentricity ratio, or the eccentricity from the load.

    Solved in the worker pool under the solve time limit (`DESAXE_SOLVE_TIMEOUT_S`),
    as many at once as there are workers; more waiting than four per worker: 503."""
    state = request.app.state
    if getattr(state, "steady_slots", None) is None:
        state.steady_slots, state.steady_waiting = asyncio.Semaphore(manager.workers), 0
    if state.steady_waiting >= WAITING_PER_WORKER * manager.workers:
        return problem(
            503,
            f"{state.steady_waiting} steady bearing solves are waiting for the "
            f"{manager.workers} workers already (at most {WAITING_PER_WORKER} per worker); "
            f"try again in {RETRY_AFTER_S} s",
            kind="busy",
            headers={"Retry-After": RETRY_AFTER_S},
        )
    limit = settings.solve_timeout_s
    state.steady_waiting += 1
    try:
        await state.steady_slots.acquire()
    finally:
        state.steady_waiting -= 1
    try:
        out = await asyncio.wait_for(
            manager.call(timed_task, _solve_steady, limit, body), limit + HARD_MARGIN_S
        )
    except (SolveError, TimeoutError):
        points = body.n_circumferential * body.n_axial
        return problem(
            504,
            f"the steady bearing solve took longer than the solve time limit of {limit:g} s "
            f"(DESAXE_SOLVE_TIMEOUT_S) on a grid of {body.n_circumferential} x "
            f"{body.n_axial} = {points} points; use a coarser grid (n_circumferential, "
            "n_axial)",
            kind="solve-timeout",
        )
    finally:
        state.steady_slots.release()
    if isinstance(out, tuple):
        path, value, limit_text, reason, bounds, unit = out
        refused = InputError(path, value, limit_text, reason, bounds=bounds, unit=unit)
        loc, msg, value = api_error(refused, STEADY_FIELDS)
        raise RequestValidationError(
            [{"type": "input_limit", "loc": ("body", *loc), "msg": msg, "input": value}]
        )
    return out


def _steady(body: SteadyBearingRequest) -> SteadyBearingPublic:
    grid = JournalSettings(n_circumferential=body.n_circumferential, n_axial=body.n_axial)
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
