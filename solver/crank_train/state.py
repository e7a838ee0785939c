"""The crank train of one case over a cycle: the crank angles and the state every
lubricated component starts from (docs/model.md §Kinematics, §Forces)."""

from __future__ import annotations

import math

import numpy as np

from solver.components import CrankTrainState
from solver.crank_train.dynamics import cylinder_forces, main_bearing_loads
from solver.crank_train.kinematics import crank_geometry, kinematics
from solver.crank_train.pressure import PressureTrace, cylinder_pressure
from solver.params import Case, InputError


def crank_angles(step_deg: float, n_cylinders: int = 4) -> np.ndarray:
    """Crank angles [deg] over one cycle, 0 up to but not including 720.

    The step must divide the firing interval ``720/n_cylinders`` so that every
    cylinder's cycle falls on the same grid (main-bearing loads).
    """
    interval = 720.0 / n_cylinders
    per_interval = round(interval / step_deg) if step_deg > 0 else 0
    if not (
        math.isfinite(step_deg)
        and 0.05 <= step_deg <= 10.0
        and abs(per_interval * step_deg - interval) <= 1e-9 * interval
    ):
        raise InputError(
            "options.crank_step_deg", step_deg, f"in [0.05, 10] and dividing {interval:g} deg"
        )
    return step_deg * np.arange(per_interval * n_cylinders)


def crank_train_state(case: Case) -> tuple[CrankTrainState, PressureTrace]:
    """The crank train of a case, without skirt friction: what every component gets."""
    engine, op = case.engine, case.operating_point
    if not (math.isfinite(op.speed) and op.speed > 0.0):
        raise InputError("operating_point.speed", op.speed, "> 0", unit="rad/s")
    train = engine.crank_train
    geom = crank_geometry(train, case.crank_offset)
    deg = crank_angles(case.options.crank_step_deg, engine.crankshaft.n_cylinders)
    theta = np.radians(deg)
    kin = kinematics(geom, theta, op.speed)
    trace = cylinder_pressure(op.pressure, geom, theta)
    forces = cylinder_forces(geom, kin, engine.masses, trace.p, train.crankcase_pressure)
    mains = main_bearing_loads(geom, engine.masses, engine.crankshaft, theta, op.speed, forces)
    state = CrankTrainState(
        crank_deg=deg,
        geom=geom,
        kin=kin,
        pressure=trace.p,
        crankcase_pressure=train.crankcase_pressure,
        forces=forces,
        mains=mains,
        engine=engine,
    )
    return state, trace
