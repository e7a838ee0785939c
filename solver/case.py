"""``run_case``: the one entry point the workers call (docs/model.md §What a case returns).

The crank train is always solved: kinematics, pressure, forces, bearing loads.
Each lubricated component (skirt, rings, bearings) is a
:class:`~solver.components.ComponentSolver` registered in :data:`COMPONENT_SOLVERS`;
asked-for components that this version does not have would be listed in
``Result.components_unavailable`` (every known one is built).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

import solver.bearings
import solver.rings
import solver.skirt
from solver.bearings import EngineBearings, bearings_component, default_bearings
from solver.bearings.journal import JournalBearing, steady_journal
from solver.components import (
    ComponentResult,
    ComponentSolver,
    ConvergenceError,
    CrankTrainState,
    check_time,
)
from solver.crank_train.dynamics import cylinder_forces, main_bearing_loads
from solver.crank_train.kinematics import cylinder_volume
from solver.crank_train.state import crank_train_state
from solver.extras import CaseOil
from solver.lubrication import oil as lube
from solver.lubrication import reynolds
from solver.params import KNOWN_COMPONENTS, Case, Engine, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from solver.result import BearingLoadSummary, Geometry, Result
from solver.rings import PAPER_L4_RINGS, rings_component
from solver.skirt import SkirtMarch, skirt_component

SOLVER_VERSION = "0.7.10"
"""Part of every cache key: bump it whenever a result could change."""

Progress = Callable[[float], None]
COMPONENT_SOLVERS: dict[str, ComponentSolver] = {
    "rings": rings_component,
    "skirt": skirt_component,
    "bearings": bearings_component,
}
"""The lubricated components this version solves, in the order they are solved: the
rings first (their friction is in the skirt's axial balance, and the film their
oil-control ring leaves feeds the skirt's up-strokes), then the skirt, then the
bearings under the loads both frictions give. With the mass-conserving skirt the rings
and the skirt share the liner's oil (:func:`share_liner_oil`)."""

LINER_TOL = 5e-3
"""The rings and the mass-conserving skirt, solved in turn, agree when the ring pack's
power read off the skirt's last liner map is within this of the one before [-]."""

LINER_ROUNDS = 6
"""At most this many ring-pack solves on a skirt's liner map."""

LINER_RELAXATION = 0.5
"""Each round's film below the oil ring is this part of the new map's, the rest the
last round's: the coupling feeds back negatively (a thinner oil-ring film passes less
under the ring on its down-stroke, so more is scraped into the bow it meets), and
undamped it alternates (2000 rpm full load, 2 deg: the ring pack's power 114.2, 111.6,
113.1, 111.7 W, slope -0.6 to -0.95 a round)."""


def oil_summary(case: Case) -> CaseOil | None:
    """The case's oil and its temperatures [K], ``None`` without an oil (each contact
    adds what it used, its ``extras.oil``; the skirt reads the oil at each crank step,
    :func:`solver.skirt.skirt_viscosity`)."""
    engine, op = case.engine, case.operating_point
    oil = engine.oil
    temps = op.temperatures or lube.DEFAULT_TEMPERATURES
    if oil is None:
        return None
    return CaseOil(oil.name, oil.law, temps.oil, temps.liner_top, temps.liner_bottom)


def run_case(case: Case, progress: Progress | None = None) -> Result:
    """Solve one case: one engine at one operating point and one crank offset."""
    t0 = time.perf_counter()
    report = progress or (lambda fraction: None)
    engine, op = case.engine, case.operating_point
    train = engine.crank_train
    state, trace = crank_train_state(case)
    geom, kin, deg = state.geom, state.kin, state.crank_deg
    forces, mains, theta = state.forces, state.mains, kin.theta
    report(0.1)
    asked = tuple(dict.fromkeys(case.options.components))
    solved = tuple(c for c in COMPONENT_SOLVERS if c in asked)  # rings, skirt, bearings
    unavailable = tuple(c for c in asked if c not in COMPONENT_SOLVERS)
    component_results: dict[str, ComponentResult] = {}
    for k, name in enumerate(solved):
        check_time("the case, before the {}", name)
        coupled = name == "skirt" and "rings" in component_results
        march = SkirtMarch() if coupled else None  # each round goes on from the last
        result = (
            skirt_component(state, case, march=march)
            if coupled
            else COMPONENT_SOLVERS[name](state, case)
        )
        if name == "rings":
            state = _with_rings(state, result)
        if coupled and "oil_ring_supply" in result.series:
            rings, result, state = share_liner_oil(
                state, case, component_results["rings"], result, march
            )
            component_results["rings"] = rings
        component_results[name] = result
        if name in ("rings", "skirt"):
            # the piston's friction joins the axial balance (docs/model.md §Axial balance,
            # paper Eq. 4): side force, rod force and every bearing load after it include it
            friction = np.zeros(deg.size)
            if state.ring_friction is not None:
                friction = friction + state.ring_friction
            if "skirt" in component_results:
                friction = friction + np.asarray(
                    component_results["skirt"].series["skirt_friction"]
                )
            forces = cylinder_forces(
                geom, kin, engine.masses, trace.p, train.crankcase_pressure,
                piston_friction=friction,
            )  # fmt: skip
            mains = main_bearing_loads(
                geom, engine.masses, engine.crankshaft, theta, op.speed, forces
            )
            state = replace(state, forces=forces, mains=mains)
        report(0.1 + 0.9 * (k + 1) / len(solved))

    series: dict[str, np.ndarray] = {
        "piston_position": kin.Y,
        "piston_velocity": kin.Yd,
        "piston_acceleration": kin.Ydd,
        "rod_angle": kin.beta,
        "cylinder_volume": cylinder_volume(geom, kin.Y),
        "cylinder_pressure": trace.p,
        "gas_force": forces.gas_force,
        "axial_force": forces.axial_force,
        "side_force": forces.side_force,
        "rod_force": forces.rod_force,
        "crank_torque": forces.crank_torque,
        "conrod_load_x": forces.conrod_load_x,
        "conrod_load_y": forces.conrod_load_y,
        "conrod_load": np.hypot(forces.conrod_load_x, forces.conrod_load_y),
    }
    bearings = {"conrod": _load_summary(series["conrod_load"])}
    for j in range(mains.x.shape[0]):
        series[f"main{j + 1}_load_x"] = mains.x[j]
        series[f"main{j + 1}_load_y"] = mains.y[j]
        series[f"main{j + 1}_load"] = mains.magnitude[j]
        bearings[f"main{j + 1}"] = _load_summary(mains.magnitude[j])

    # reported in the components' canonical order (skirt, rings, bearings), whatever
    # order they were solved in
    component_results = {
        c: component_results[c] for c in KNOWN_COMPONENTS if c in component_results
    }
    solved = tuple(component_results)
    for cr in component_results.values():
        series.update(cr.series)
    report(1.0)
    return Result(
        crank_deg=deg,
        series=series,
        geometry=Geometry(
            rod_length=geom.rod_length,
            crank_radius=geom.crank_radius,
            stroke=geom.stroke,
            displacement=geom.displacement,
            compression_ratio=geom.compression_ratio,
            crank_offset=geom.crank_offset,
            pin_offset=geom.pin_offset,
            tdc_deg=math.degrees(geom.tdc),
            bdc_deg=math.degrees(geom.bdc),
        ),
        bearings=bearings,
        components=solved,
        components_unavailable=unavailable,
        pressure_info=trace.info,
        convergence={"wall_s": time.perf_counter() - t0},
        component_results=component_results,
        oil=oil_summary(case),
    )


def _with_rings(state: CrankTrainState, rings: ComponentResult) -> CrankTrainState:
    """``state`` with what the rings give the skirt: their friction and film."""
    return replace(
        state, ring_friction=ring_pack_friction(rings), oil_ring_film=oil_ring_film(rings)
    )


def share_liner_oil(
    state: CrankTrainState,
    case: Case,
    rings: ComponentResult,
    skirt: ComponentResult,
    march: SkirtMarch | None = None,
) -> tuple[ComponentResult, ComponentResult, CrankTrainState]:
    """The ring pack and the mass-conserving skirt on the same liner oil, solved in turn.

    The skirt reads the rings' friction (its axial balance) and the film the
    oil-control ring leaves (its up-strokes); the rings, solved again, read the film the
    skirt's liner map holds below the oil-control ring on its down-stroke (the skirt's
    trail, the crank's oil between the lands and the ring's own bow,
    ``oil_ring_supply``). Each new map (relaxed, :data:`LINER_RELAXATION`) gives the
    rings again, each new ring pack the skirt again, until the ring pack's power repeats
    within :data:`LINER_TOL`, in at most :data:`LINER_ROUNDS` ring-pack solves. With
    ``march`` (the first skirt solve's :class:`~solver.skirt.SkirtMarch`) each round's
    skirt goes on from where the last one ended, not from rest. Returns the rings (their
    convergence with ``liner_rounds`` and ``liner_residual``), the skirt and the state
    with both.
    """
    residual = math.inf
    supply: np.ndarray | None = None
    for rounds in range(1, LINER_ROUNDS + 1):
        check_time("the rings on the skirt's liner oil, round {}", rounds)
        new = np.asarray(skirt.series["oil_ring_supply"], float)
        w = LINER_RELAXATION
        supply = new if supply is None else w * new + (1.0 - w) * supply
        state = replace(state, oil_ring_supply=supply)
        again = COMPONENT_SOLVERS["rings"](state, case)
        residual = abs(again.power_loss - rings.power_loss) / max(rings.power_loss, 1e-300)
        rings = again
        state = _with_rings(state, rings)
        if residual <= LINER_TOL:
            break
        if rounds < LINER_ROUNDS:
            skirt = skirt_component(state, case, march=march)
    else:
        raise ConvergenceError(
            f"the rings and the skirt on the liner's oil: the ring pack's power still "
            f"changed by {residual:.1e} after {LINER_ROUNDS} solves on the skirt's map "
            f"(tolerance {LINER_TOL:.0e})"
        )
    conv = {**rings.convergence, "liner_rounds": float(rounds), "liner_residual": residual}
    return replace(rings, convergence=conv), skirt, state


def ring_pack_friction(rings: ComponentResult) -> np.ndarray:
    """The whole ring pack's friction on the piston, + towards the crank [N]."""
    keys = sorted(k for k in rings.series if k.startswith("ring") and k.endswith("_friction"))
    return np.sum([np.asarray(rings.series[k], float) for k in keys], axis=0)


def oil_ring_film(rings: ComponentResult) -> np.ndarray:
    """The film the last ring (the oil-control ring) leaves on the liner [m]: the oil
    its trailing land passes, over the liner's speed (``ring{i}_left_film``,
    :attr:`solver.rings.RingFilm.left_film`); the skirt reads it where the ring leaves
    it below itself, on its up-strokes."""
    last = max(k for k in rings.series if k.startswith("ring") and k.endswith("_left_film"))
    return np.asarray(rings.series[last], float)


def _load_summary(magnitude: np.ndarray) -> BearingLoadSummary:
    return BearingLoadSummary(max_load=float(magnitude.max()), mean_load=float(magnitude.mean()))


WarmProgress = Callable[[int, int, str], None]
"""``(stage, stages, what)`` before each stage of :func:`warm`, 1-based."""


def warm(progress: WarmProgress | None = None) -> float:
    """Run one small case so that every compiled kernel is built (or loaded from the
    numba cache), and the bearings' mobility maps tabulated (or loaded from their
    disk cache), before a worker takes jobs; returns the seconds it took.
    ``progress(n, N, what)`` is called before each of the N stages."""

    def warm_case() -> None:
        op = OperatingPoint(speed=2000.0 * math.pi / 30.0, pressure=load_preset("full", 2000.0))
        # every component once; the mobility method tabulates (or loads) the maps that the
        # FD method uses too, without its 2 s of orbit integration
        warm_options = Options(crank_step_deg=5.0, components=("rings", "bearings"),
                               bearing_method="mobility")  # fmt: skip
        run_case(Case(PAPER_L4, op, 0.0, warm_options))
        # the same on the engine's oil: its kernels, and its mobility maps tabulated (or
        # loaded) for the bearings' widths
        run_case(Case(oil_engine(PAPER_L4, lube.grade("5W-30")), op, 0.0, warm_options))
        steady_journal(JournalBearing(0.05, 0.018, 25e-6, 0.01), 300.0, eccentricity_ratio=0.5)

    stages: list[tuple[str, Callable[[], None]]] = [
        ("kernels 1 of 4: Reynolds films and cavitation", reynolds.warm),
        ("kernels 2 of 4: ring pack and blow-by", solver.rings.warm),
        ("kernels 3 of 4: FD bearing step", solver.bearings.warm),
        ("kernels 4 of 4: piston skirt", solver.skirt.warm),
        ("bearing maps (fixed viscosity and oil) and warm cases", warm_case),
    ]
    t0 = time.perf_counter()
    for n, (what, run) in enumerate(stages, 1):
        if progress is not None:
            progress(n, len(stages), what)
        run()
    return time.perf_counter() - t0


def oil_engine(engine: Engine, oil: lube.Oil) -> Engine:
    """``engine`` with every contact on ``oil``: the skirt, the rings and every bearing
    take their viscosity from it (the components' own fixed viscosities left out)."""
    bearings = engine.bearings or default_bearings(engine)
    rings = engine.rings or PAPER_L4_RINGS
    return replace(
        engine,
        oil=oil,
        skirt_from_oil=True,
        rings=replace(rings, viscosity=None),
        bearings=EngineBearings(
            replace(bearings.conrod, viscosity=None),
            tuple(replace(b, viscosity=None) for b in bearings.mains),
        ),
    )
