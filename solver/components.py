"""The contract between the crank-train solve and the lubricated components.

``run_case`` solves the crank train first and hands every component the same
:class:`CrankTrainState`. A component (skirt, rings, bearings) is a pure function,
a :class:`ComponentSolver` ``(state, case) -> ComponentResult``
(``solver.case.COMPONENT_SOLVERS``: ``rings_component``, ``skirt_component``,
``bearings_component``); it reads its own parameters from ``case.engine`` (or the
paper engine's), its numerics from ``case.options`` (its own ``*_numerics``, the
bearing method, the oil effects) and the oil from the engine and the operating
point, and calls its own ``solve_*`` on them. ``run_case`` collects the results, so a
component never touches another's state or the result export; what one component gives
the next (the rings' friction and oil film to the skirt) travels in the state.

Also here: the cooperative time limit of a solve (:func:`time_limit`,
:func:`check_time`). The errors live in :mod:`solver.errors`; ``ConvergenceError`` and
``TimeLimitExceeded`` are re-exported from here, where the components import them.
"""

from __future__ import annotations

import contextvars
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from solver.crank_train.dynamics import CylinderForces, MainBearingLoads
from solver.crank_train.kinematics import CrankGeometry, Kinematics

# re-exported: the components raise them from here (solver.errors holds the hierarchy)
from solver.errors import ConvergenceError as ConvergenceError
from solver.errors import TimeLimitExceeded
from solver.extras import Extras
from solver.params import Case, Engine


@dataclass(frozen=True)
class CrankTrainState:
    """Everything the crank train gives the components, over one cycle of cylinder 1.

    crank_deg : the case's crank angles [deg], 0 up to 720, firing TDC near 360
    geom : crank geometry after the offset adjustment
    kin : kinematics at ``crank_deg`` (``kin.theta`` in rad, ``kin.omega`` in rad/s)
    pressure : cylinder pressure [Pa], absolute
    crankcase_pressure : [Pa]
    forces : cylinder 1's forces without skirt friction (side force, rod force, pin
        loads, con-rod load in the rod frame)
    mains : the main-bearing loads of the whole crankshaft
    engine : the engine, for component parameters
    ring_friction : the ring pack's friction on the piston, + towards the crank [N], once
        the rings are solved (they are solved before the skirt); ``None`` before
    oil_ring_film : the oil film the oil-control ring leaves on the liner below it [m],
        once the rings are solved
    oil_ring_supply : the oil film on the liner just below the oil-control ring [m],
        from the mass-conserving skirt's liner map once the skirt is solved: the rings,
        solved again, read it on the ring's down-stroke (``solver.case``)
    """

    crank_deg: np.ndarray
    geom: CrankGeometry
    kin: Kinematics
    pressure: np.ndarray
    crankcase_pressure: float
    forces: CylinderForces
    mains: MainBearingLoads
    engine: Engine
    ring_friction: np.ndarray | None = None
    oil_ring_film: np.ndarray | None = None
    oil_ring_supply: np.ndarray | None = None

    @property
    def step(self) -> float:
        """Crank step [rad]."""
        return float(self.kin.theta[1] - self.kin.theta[0])

    @property
    def cycle_time(self) -> float:
        """Duration of one 720 deg cycle [s]."""
        return 4.0 * np.pi / self.kin.omega


class ComponentSolver(Protocol):
    """A lubricated component as :func:`solver.case.run_case` calls it: the crank
    train's state and the case in, its :class:`ComponentResult` out; it reads its own
    inputs from ``case.engine`` and its numerics from ``case.options``
    (``skirt_numerics``, ``ring_numerics``, ``bearing_numerics``, ``bearing_method``,
    ``oil_effects``)."""

    def __call__(self, state: CrankTrainState, case: Case, /) -> ComponentResult: ...


@dataclass(frozen=True)
class ComponentResult:
    """What one lubricated component returns.

    name : "skirt", "rings" or "bearings"
    series : SI arrays over ``crank_deg``, keyed by the names of
        :data:`solver.result.SERIES`
    power_loss : cycle-mean friction power [W] (one cylinder for the skirt, the rings
        and the con-rod bearing; see :mod:`solver.result` for the bearings' sum)
    friction_work : friction work per cycle [J]; FMEP is this over the displacement
    extras : the component's summary figures, typed and in SI
        (:mod:`solver.extras`: ``SkirtExtras``, ``RingsExtras``, ``BearingsExtras``);
        :mod:`api.export` gives them the API's names and units
    convergence : ``cycles`` taken, final ``residual`` and anything else worth reporting
    """

    name: str
    series: Mapping[str, np.ndarray]
    power_loss: float
    friction_work: float
    extras: Extras | None = None
    convergence: Mapping[str, float] = field(default_factory=dict)


_DEADLINE: contextvars.ContextVar[tuple[float, float] | None] = contextvars.ContextVar(
    "desaxe_deadline", default=None
)
"""(``time.monotonic()`` deadline, the limit in seconds) of this thread's solve."""


@contextmanager
def time_limit(seconds: float | None) -> Iterator[None]:
    """Stop the solves inside this block after ``seconds`` of wall time (``None`` or
    ``<= 0``: no limit; an enclosing, earlier limit stays). Cooperative: the
    components call :func:`check_time` between crank steps and cycles, so the solve
    stops within one of them and raises :class:`TimeLimitExceeded`; no signal, so it
    works in any thread (a Dask worker's, where ``SIGALRM`` cannot reach). The limit
    belongs to the calling thread's context only."""
    outer = _DEADLINE.get()
    limit = outer
    if seconds is not None and seconds > 0:
        mine = (time.monotonic() + seconds, seconds)
        limit = mine if outer is None or mine[0] < outer[0] else outer
    token = _DEADLINE.set(limit)
    try:
        yield
    finally:
        _DEADLINE.reset(token)


def check_time(where: str, *args: object) -> None:
    """Raise :class:`TimeLimitExceeded` naming ``where.format(*args)`` once this
    thread's :func:`time_limit` has run out; otherwise one clock read (the text is
    only formatted when raising, so the check can sit in a crank-step loop)."""
    limit = _DEADLINE.get()
    if limit is not None and time.monotonic() > limit[0]:
        raise TimeLimitExceeded(f"time limit of {limit[1]:g} s reached in {where.format(*args)}")
