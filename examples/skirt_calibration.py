"""A search over the skirt inputs the paper leaves open, against Table 3.

Each input set is solved at the paper's 8 operating points and 7 offsets (full load
compared at equal IMEP, as the service's sweeps do), and scored on the Table 3 cells
chosen for the fit (1500 and 3000 rpm, both loads: 24 of the 48 cells); the other 24
cells, the load following and the skirt's share are predictions. One JSON line per
input set goes to the output file, so a long run can be read as it goes.

    .venv/bin/python examples/skirt_calibration.py OUT.jsonl \
        [--quick | --running | --rough | --crown | --flooded-rough | --mass-conserving
        | --compliant] [--shard=I/N] [--defaults]

``--defaults`` solves at the service's own step and grid (1 deg, 24 x 40 nodes, the
mass-conserving film's own cycle tests) instead of the study's 2 deg and 30 x 20.
"""

from __future__ import annotations

import itertools
import json
import math
import sys
import time
from dataclasses import replace

import numpy as np

from solver import paper
from solver.case import crank_train_state
from solver.crank_train.kinematics import crank_geometry
from solver.crank_train.pressure import cylinder_pressure
from solver.params import Case, ImepTarget, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from solver.skirt import (
    PAPER_L4_SKIRT,
    SkirtNumerics,
    barrel_parabola,
    solve_skirt,
    with_changes,
)

TREND = SkirtNumerics(n_circumferential=30, n_axial=20)
STEP_DEG = 2.0
OFFSETS = (0.0, 5.0, 9.0, 12.0, 15.0, 20.0, 25.0)
POINTS = [(load, rpm) for load in ("part", "full") for rpm in (1500, 2000, 3000, 4000)]
FIT_RPM = (1500, 3000)
RINGS_2000_FULL_W = 111.0  # the ring pack at 2000 rpm full load, 0 mm (validation.md)


def pressure_at(load: str, rpm: float, offset_mm: float, preset=load_preset):
    """The load at equal IMEP: full load holds the IMEP its peak gives at 0 mm;
    ``preset(load, rpm)`` gives the load's trace at 0 mm."""
    trace = preset(load, rpm)
    if load != "full" or offset_mm == 0.0:
        return trace
    geom = crank_geometry(PAPER_L4.crank_train, 0.0)
    theta = np.radians(np.arange(0.0, 720.0, STEP_DEG))
    imep = cylinder_pressure(trace, geom, theta).info["imep"]
    return replace(trace, target=ImepTarget(imep))


def state_at(load: str, rpm: float, offset_mm: float, preset=load_preset):
    op = OperatingPoint(rpm * math.pi / 30.0, pressure_at(load, rpm, offset_mm, preset))
    case = Case(PAPER_L4, op, offset_mm * 1e-3, Options(crank_step_deg=STEP_DEG, components=()))
    return crank_train_state(case)[0]


def skirt_with(changes: dict):
    """The paper skirt with ``changes``; ``crown`` (a fraction of L) moves the barrel
    crown of the 20 um parabola."""
    changes = dict(changes)
    crown = changes.pop("crown", None)
    if crown is not None:
        z, drop = barrel_parabola(PAPER_L4_SKIRT.geometry.length, 20e-6, crown)
        changes |= {"profile_z": z, "profile_drop": drop}
    return with_changes(PAPER_L4_SKIRT, **changes)


def evaluate(changes: dict, numerics: SkirtNumerics = TREND) -> dict:
    params = skirt_with(changes)
    loss: dict[str, list[float]] = {}
    for load, rpm in POINTS:
        row = []
        for off in OFFSETS:
            try:
                result = solve_skirt(state_at(load, rpm, off), params, numerics)
                row.append(float(result.power_loss))
            except Exception as exc:  # a failed solve scores as missing
                print(f"  {load} {rpm} {off}: {type(exc).__name__}: {exc}", file=sys.stderr)
                row.append(float("nan"))
        loss[f"{load} {rpm}"] = row
    return score(changes, loss)


def score(changes: dict, loss: dict[str, list[float]]) -> dict:
    signs = fit_signs = 0
    sq = 0.0
    rates = {}
    for load, rpm in POINTS:
        row = loss[f"{load} {rpm}"]
        r = [100.0 * (row[0] - x) / row[0] for x in row[1:]]
        rates[f"{load} {rpm}"] = r
        for off, ours in zip(OFFSETS[1:], r, strict=True):
            pub = paper.table3_at(load, rpm, off)
            same = math.isfinite(ours) and (ours > 0) == (pub > 0)  # a failed solve: no
            signs += same
            if rpm in FIT_RPM:
                fit_signs += same
                sq += (ours - pub) ** 2
    follows = all(
        loss[f"full {rpm}"][k] > loss[f"part {rpm}"][k]
        for rpm in (1500, 2000)
        for k in range(len(OFFSETS))
    )
    share = loss["full 2000"][0] / (loss["full 2000"][0] + RINGS_2000_FULL_W)
    part_ok = sum(
        rates[f"part {rpm}"][OFFSETS[1:].index(off)] >= 15.0
        for rpm in (1500, 2000)
        for off in (12.0, 15.0, 20.0)
    )
    pen = [rates[f"{load} 4000"][-1] for load in ("full", "part")]
    return {
        "changes": changes,
        "fit_rms": math.sqrt(sq / 24.0),
        "fit_signs": fit_signs,
        "signs": signs,
        "load_follows": follows,
        "share": share,
        "part_low_ok": part_ok,
        "penalty_4000_25": pen,
        "loss": loss,
        "rates": rates,
    }


def grid_running_clearance():
    """Hot running clearances (the piston's expansion closes the cold fit), the crown's
    height and the oil on the liner."""
    for c, crown, film in itertools.product([10e-6, 12.5e-6], [0.4, 0.5, 0.6], [None, 8e-6]):
        yield {"clearance": c, "crown": crown, "oil_film": film}


def grid_rough():
    """A starved, rough skirt: mixed lubrication under the side force."""
    for film, (s1, s2), c in itertools.product(
        [1e-6, 2e-6], [(0.8e-6, 0.6e-6), (1.2e-6, 0.8e-6)], [15e-6, 25e-6]
    ):
        yield {"oil_film": film, "sigma_skirt": s1, "sigma_liner": s2, "clearance": c}


def grid_crown():
    """The barrel crown near the pin (0.4-0.5 L; the pin at 0.4 L), flooded, against
    the clearance: without the pin-to-crown couple the skirt does not turn onto its
    anti-thrust bottom at part load."""
    for c, crown in itertools.product([15e-6, 20e-6, 25e-6], [0.4, 0.5]):
        yield {"clearance": c, "crown": crown}
    # and at 0.5 L on a starved liner, smooth and rough
    for c in (20e-6, 25e-6):
        yield {"clearance": c, "crown": 0.5, "oil_film": 4e-6}
    for film, (s1, s2) in [(2e-6, (0.8e-6, 0.6e-6)), (1e-6, (1.2e-6, 0.8e-6))]:
        rough = {"sigma_skirt": s1, "sigma_liner": s2}
        yield {"clearance": 20e-6, "crown": 0.5, "oil_film": film, **rough}


def grid_flooded_rough():
    """A flooded, rough skirt: a turned skirt's roughness (1.4-3 um RMS) on a
    plateau-honed liner (0.4 um), mixed lubrication with the oil it finds."""
    for c, s1 in itertools.product([15e-6, 20e-6, 25e-6], [1.4e-6, 2.0e-6, 3.0e-6]):
        yield {"clearance": c, "sigma_skirt": s1, "sigma_liner": 0.4e-6}


# The mass-conserving film's motion can vary from cycle to cycle (under BDF2 its power
# by 0.3-3 % on these numerics: docs/validation.md, "The skirt's oil supply"): where
# neither its trace nor its power repeats, a cell is the mean of four cycles after two,
# good to 1 %.
MASS_CONSERVING = replace(TREND, max_cycles=8, average_cycles=4, mean_tol=0.01)


def grid_mass_conserving():
    """The mass-conserving film fed from the liner (the oil ring above, the crank's oil
    below): the clearance against the oil thrown onto the lower liner."""
    for c, lower in [(25e-6, 5e-6), (15e-6, 5e-6), (25e-6, 10e-6), (15e-6, 2e-6)]:
        yield {"film": "mass_conserving", "clearance": c, "lower_liner_film": lower}


def grid_compliant():
    """Compliant lands (docs/model.md §Skirt compliance) on a flooded liner: the land's
    stiffness against the hot running clearance."""
    for c, k in itertools.product([10e-6, 12.5e-6, 15e-6, 20e-6], [10e6, 20e6, 40e6]):
        yield {"clearance": c, "land_stiffness": k}


def grid(quick: bool):
    films = [None, 8e-6, 4e-6, 2e-6]
    clearances = [10e-6, 15e-6, 20e-6, 25e-6]
    rough = [(0.4e-6, 0.3e-6), (0.8e-6, 0.6e-6)]
    if quick:
        films, clearances, rough = [None, 4e-6], [15e-6, 25e-6], rough[:1]
    for film, c, (s1, s2) in itertools.product(films, clearances, rough):
        yield {"oil_film": film, "clearance": c, "sigma_skirt": s1, "sigma_liner": s2}


def main(argv: list[str]) -> int:
    out = argv[1]
    quick = "--quick" in argv
    if "--running" in argv:
        sets = grid_running_clearance()
    elif "--rough" in argv:
        sets = grid_rough()
    elif "--crown" in argv:
        sets = grid_crown()
    elif "--mass-conserving" in argv:
        sets = grid_mass_conserving()
    elif "--flooded-rough" in argv:
        sets = grid_flooded_rough()
    elif "--compliant" in argv:
        sets = grid_compliant()
    else:
        sets = grid(quick)
    global STEP_DEG
    defaults = "--defaults" in argv
    if defaults:
        STEP_DEG = 1.0
    # --shard=i/n: every n-th input set from the i-th, to run a grid in n processes
    shard = next((a.split("=", 1)[1] for a in argv if a.startswith("--shard=")), "0/1")
    first, every = (int(x) for x in shard.split("/"))
    sets = itertools.islice(sets, first, None, every)
    with open(out, "a") as f:
        for changes in sets:
            t0 = time.perf_counter()
            numerics = MASS_CONSERVING if changes.get("film") == "mass_conserving" else TREND
            if defaults:
                numerics = SkirtNumerics()
            res = evaluate(changes, numerics)
            res["seconds"] = time.perf_counter() - t0
            f.write(json.dumps(res) + "\n")
            f.flush()
            print(
                f"{changes}: rms {res['fit_rms']:.1f}, signs {res['signs']}/48 "
                f"(fit {res['fit_signs']}/24), follows {res['load_follows']}, "
                f"share {100 * res['share']:.0f} %, part-low {res['part_low_ok']}/6, "
                f"4000/25 {res['penalty_4000_25'][0]:.1f}/{res['penalty_4000_25'][1]:.1f} "
                f"({res['seconds']:.0f} s)",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
