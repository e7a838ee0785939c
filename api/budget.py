"""Solve budgets: what a request books, in solve units, before anything is queued.

A **solve unit** is about one second of one solver process on the development machine
(a 2-core x86 box) on a slow day: one case costs the sum of its components' seconds per
cycle at a 1 deg crank step, divided by its step (a 0.25 deg step is four times the
work). The weights below are the slowest whole solve measured over 1000-6000 rpm at
full and part load, on the fixed viscosities and on the engine's oil (5W-30; paper
engine, 0 mm, 1 deg, warm kernels; 2026-12-24, a fast day with a CI run beside it),
doubled for a slow day, since this machine's speed drifts by about two between days,
and rounded up:

=====================================  ============  =======
component                               measured [s]  weight
=====================================  ============  =======
crank train                                    0.003     0.05
skirt, Reynolds film                            0.76      1.5
skirt, Reynolds film, compliant lands           2.62      6
skirt, mass-conserving film                  26-43        60
rings                                           0.12      0.25
rings, oil carried from ring to ring         1.9-4.0      8
bearings, finite differences                    0.50      1
bearings, mobility                              0.03      0.1
=====================================  ============  =======

A compliant skirt is booked as :data:`COMPLIANT_SKIRT_FACTOR` rigid ones, on either
film (on the mass-conserving film measured at 2.2-3.1 times the rigid one: 51-95 s
against 24-41 s at 1 deg, 1500-4000 rpm, 10 and 30 N/um, beside another solve). With the
rings in the case, the mass-conserving skirt is solved once more for each round in
which the rings read its liner oil (``solver.case.share_liner_oil``), each round going
on from where the last ended: measured, the skirt and the rings together took 1.6-2.4
times the skirt alone (2-3 rounds at 1000-4000 rpm; 3.2-4.0 times while each round
started from rest), and the case books :data:`LINER_SKIRT_SOLVES` skirt solves. Rings
that feed each other (``rings.oil_transport``; 12-15 ring-pack solves, measured on a
busy day, 2026-12-25) are booked at :data:`TRANSPORT_RINGS_UNITS` a solve, and with the
mass-conserving skirt's liner oil once more a round.

A sweep books its cells, plus ``max_evaluations`` search cases per operating point
when it refines; an optimisation books ``grid_points + max_evaluations`` cases per
operating point, plus one crank-train case per point for fuel shares. These are
upper bounds (cached cells cost nothing; a search may stop early).

Three bounds (``api.settings``): one request may book at most ``DESAXE_MAX_REQUEST_COST``
(past it: 422 naming the estimate, the limit and the fix); one API key may have at most
``DESAXE_MAX_KEY_COST`` queued or running (past it: 429 with ``Retry-After``); and one
case may not be estimated to take longer than ``DESAXE_SOLVE_TIMEOUT_S``, which would
stop it unfinished (past it: 422 naming the estimate, the timeout and the finest step
that fits, :class:`TooLong`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

CRANK_TRAIN_UNITS = 0.05
"""Units per cycle at 1 deg of the crank train (kinematics, gas and inertia forces)."""
SKIRT_UNITS: dict[str, float] = {"reynolds": 1.5, "mass_conserving": 60.0}
"""Units per cycle at 1 deg of a rigid skirt, by its film model."""
COMPLIANT_SKIRT_FACTOR = 4.0
"""A skirt with compliant lands (``land_stiffness_N_per_um``) against a rigid one."""
LINER_SKIRT_SOLVES = 3.0
"""Skirt solves of a case whose rings read the mass-conserving skirt's liner oil."""
TRANSPORT_RINGS_UNITS = 8.0
"""Units per cycle at 1 deg of a ring pack whose rings feed each other through the
liner (``rings.oil_transport``)."""
COMPONENT_UNITS: dict[str, float] = {"rings": 0.25, "bearings": 1.0}
"""Units per cycle at 1 deg of the rings and of the bearings by finite differences."""
MOBILITY_BEARINGS_UNITS = 0.1
"""The bearings by the mobility method, per cycle at 1 deg."""
RETRY_AFTER_BUSY_S = 30
"""Retry-After of a 429: a key's queued work drains in minutes, not seconds."""


def _skirt(case: Mapping[str, Any]) -> Mapping[str, Any]:
    engine = case.get("engine")
    skirt = engine.get("skirt") if isinstance(engine, Mapping) else None
    return skirt if isinstance(skirt, Mapping) else {}


def _film(case: Mapping[str, Any]) -> str:
    return str(_skirt(case).get("film") or "reynolds")


def _coupled(case: Mapping[str, Any]) -> bool:
    """Whether the rings read the mass-conserving skirt's liner oil, in turn with it."""
    components = case["options"].get("components") or ()
    return (
        _film(case) == "mass_conserving"
        and "rings" in components
        and "skirt" in components
        and _skirt(case).get("rings_read_liner", True) is not False
    )


def _transported(case: Mapping[str, Any]) -> bool:
    engine = case.get("engine")
    rings = engine.get("rings") if isinstance(engine, Mapping) else None
    return isinstance(rings, Mapping) and rings.get("oil_transport") is True


def _compliant(case: Mapping[str, Any]) -> bool:
    return _skirt(case).get("land_stiffness_N_per_um") is not None


def _step(case: Mapping[str, Any]) -> float:
    return float(case["options"].get("crank_step_deg") or 1.0)


def cycle_units(case: Mapping[str, Any]) -> float:
    """Solve units of one cycle at 1 deg of a (resolved) case: a request's ``engine``
    and ``options``, as ``CaseCreate.model_dump(mode="json")`` gives them (a sweep's
    ``base``); an engine of another form is booked as the Reynolds default."""
    options = case["options"]
    per_cycle = CRANK_TRAIN_UNITS
    for name in options.get("components") or ():
        if name == "skirt":
            skirt = SKIRT_UNITS.get(_film(case), SKIRT_UNITS["mass_conserving"])
            skirt *= COMPLIANT_SKIRT_FACTOR if _compliant(case) else 1.0
            per_cycle += skirt * (LINER_SKIRT_SOLVES if _coupled(case) else 1.0)
        elif name == "bearings" and options.get("bearing_method") == "mobility":
            per_cycle += MOBILITY_BEARINGS_UNITS
        elif name == "rings" and _transported(case):
            solves = 1.0 + (LINER_SKIRT_SOLVES if _coupled(case) else 0.0)
            per_cycle += TRANSPORT_RINGS_UNITS * solves
        else:
            per_cycle += COMPONENT_UNITS.get(name, 1.0)
    return per_cycle


def case_units(case: Mapping[str, Any]) -> float:
    """Solve units of one (resolved) case: :func:`cycle_units` over its crank step."""
    return cycle_units(case) / _step(case)


def _what(case: Mapping[str, Any]) -> str:
    options = case["options"]
    names = []
    for c in options.get("components") or ():
        if c == "bearings" and options.get("bearing_method") == "mobility":
            names.append("bearings (mobility)")
        elif c == "rings" and _transported(case):
            names.append("rings (oil carried from ring to ring)")
        elif c == "skirt":
            how = ["mass-conserving" if _film(case) == "mass_conserving" else "Reynolds"]
            if _compliant(case):
                how.append("compliant")
            if _coupled(case):
                how.append(f"{LINER_SKIRT_SOLVES:g} solves with the rings on its oil")
            names.append(f"skirt ({', '.join(how)})")
        else:
            names.append(c)
    components = ", ".join(names) or "the crank train alone"
    return f"at {_step(case):g} deg with {components}"


@dataclass(frozen=True)
class Estimate:
    """What a request books: at most ``solves`` cases, ``cost`` solve units."""

    solves: int
    cost: float
    detail: str
    """How the figure is made, for a refusal's message."""


def sweep_estimate(request: Mapping[str, Any]) -> Estimate:
    """A sweep request (``SweepCreate.model_dump(mode="json")``)."""
    base = request["base"]
    points = len(request["operating_points"])
    offsets = len(request["crank_offsets_mm"])
    searches = (
        points * int(request["max_evaluations"])
        if request.get("objective") is not None and offsets > 1
        else 0
    )
    solves = points * offsets + searches
    detail = f"{points} operating points x {offsets} offsets"
    if searches:
        detail += f" + {points} x {request['max_evaluations']} search evaluations"
    detail += f" = {solves} cases {_what(base)}"
    return Estimate(solves, solves * case_units(base), detail)


def optimize_estimate(request: Mapping[str, Any]) -> Estimate:
    """An optimisation request (``OptimizeCreate.model_dump(mode="json")``)."""
    base = request["base"]
    points = len(request["operating_points"])
    per_point = int(request["grid_points"]) + int(request["max_evaluations"])
    fuel = points if request.get("weights") == "fuel" else 0
    solves = points * per_point + fuel
    crank_train = {**base, "options": {**base["options"], "components": []}}
    cost = points * per_point * case_units(base) + fuel * case_units(crank_train)
    detail = (
        f"{points} operating points x ({request['grid_points']} grid points + "
        f"{request['max_evaluations']} evaluations)"
        + (f" + {fuel} crank-train cases for the fuel shares" if fuel else "")
        + f" = {solves} cases {_what(base)}"
    )
    return Estimate(solves, cost, detail)


class OverBudget(Exception):
    """A request that would book more than one request may (422)."""

    def __init__(self, kind: str, estimate: Estimate, limit: float) -> None:
        self.kind, self.estimate, self.limit = kind, estimate, limit
        fix = (
            "fewer operating points or offsets, a coarser crank_step_deg, fewer "
            "max_evaluations (or objective null), the mobility bearing method, or fewer "
            "components"
            if kind == "sweep"
            else "fewer operating points, fewer grid_points or max_evaluations, a coarser "
            "crank_step_deg, the mobility bearing method, or fewer components"
        )
        super().__init__(
            f"the {kind} would book about {estimate.cost:.0f} solve units ({estimate.detail}), "
            f"over the limit of {limit:g} per request (DESAXE_MAX_REQUEST_COST); ask for "
            f"{fix}, or split it into smaller requests"
        )


class KeyBusy(Exception):
    """An API key with too much queued already (429, ``Retry-After``)."""

    def __init__(self, booked: float, cost: float, limit: float, anonymous: bool) -> None:
        self.booked, self.cost, self.limit = booked, cost, limit
        who = (
            "this service's clients (no API keys: one budget for all) already have"
            if anonymous
            else "this API key already has"
        )
        super().__init__(
            f"{who} {booked:.0f} solve units queued or running; this request "
            f"adds about {cost:.0f}, over the limit of {limit:g} (DESAXE_MAX_KEY_COST); "
            f"try again in {RETRY_AFTER_BUSY_S} s, once some have finished, or cancel some "
            "(DELETE /v1/cases/{id}, /v1/sweeps/{id}, /v1/optimize/{id})"
        )


class TooLong(Exception):
    """One case estimated to outlast the solve timeout, which would stop it unfinished
    (422): refused before anything is queued, naming the finest step that fits."""

    def __init__(self, case: Mapping[str, Any], timeout_s: float, where: str = "options") -> None:
        self.estimate, self.timeout_s = case_units(case), timeout_s
        self.where = where
        self.finest_step_deg = cycle_units(case) / timeout_s
        fixes = [f"a crank_step_deg of at least {self.finest_step_deg:.2g} deg"]
        if _coupled(case):
            fixes.append(
                f"skirt.rings_read_liner false (one skirt solve, not {LINER_SKIRT_SOLVES:g})"
            )
        if _film(case) == "mass_conserving":
            fixes.append("skirt.film 'reynolds' (about 40 times faster)")
        if _compliant(case):
            fixes.append("a rigid skirt (skirt.land_stiffness_N_per_um null)")
        super().__init__(
            f"one case would take about {self.estimate:.0f} solve units ({_what(case)}), "
            f"longer than the solve timeout of {timeout_s:g} s (DESAXE_SOLVE_TIMEOUT_S), "
            f"which would stop it unfinished; ask for {', or '.join(fixes)}"
        )


def check_duration(case: Mapping[str, Any], timeout_s: float, where: str = "options") -> None:
    """:class:`TooLong` if one ``case`` would be estimated past ``timeout_s``."""
    if case_units(case) > timeout_s:
        raise TooLong(case, timeout_s, where)
