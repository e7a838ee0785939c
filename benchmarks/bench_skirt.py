"""Time the piston skirt over converged cycles at the default grid and 1 deg, warm.

Run ``.venv/bin/python benchmarks/bench_skirt.py`` (``--rpm``, ``--load``,
``--offset-mm``, ``--step-deg``, ``--grid NX NZ``, ``--starved-um`` for a
starved liner, ``--oil GRADE`` to solve on a fixed viscosity and then on the
engine's oil at the default temperatures, in one run).
Target: one cycle under 1 s on the 2-core machine.

Prints the solve (a warm-up pass, then every cycle until the trace repeats), the
time per compared cycle (the whole solve over their number) and per crank step,
and the split of a step: the PSOR solves, the film assembly and integrals around
them (flow factors, asperities, forces), the superposition Jacobians, and the
Newton bookkeeping left over; with the Newton iterations (each one a Reynolds
solve of both lands) and Jacobians per step; and the process's CPU time, the
steadier figure on a shared machine.
"""

from __future__ import annotations

import argparse
import math
import time

from solver.case import crank_train_state
from solver.components import CrankTrainState
from solver.lubrication import oil as lube
from solver.lubrication.kernels import warm as warm_kernels
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from solver.skirt import PAPER_L4_SKIRT, SkirtNumerics, skirt_viscosity, solve_skirt, with_changes
from solver.skirt import warm as warm_skirt


def crank_state(rpm: float, load: str, offset_mm: float, step_deg: float) -> CrankTrainState:
    """The crank-train state as ``solver.case.run_case`` builds it."""
    op = OperatingPoint(rpm * math.pi / 30.0, load_preset(load, rpm))
    case = Case(PAPER_L4, op, offset_mm * 1e-3, Options(crank_step_deg=step_deg, components=()))
    return crank_train_state(case)[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rpm", type=float, default=2000.0)
    ap.add_argument("--load", default="full")
    ap.add_argument("--offset-mm", type=float, default=0.0)
    ap.add_argument("--step-deg", type=float, default=1.0)
    ap.add_argument("--starved-um", type=float, default=None)
    ap.add_argument("--grid", type=int, nargs=2, default=(24, 40), metavar=("NX", "NZ"))
    ap.add_argument("--oil", default=None, help="an SAE grade: the fixed viscosity, then this oil")
    args = ap.parse_args()
    params = PAPER_L4_SKIRT
    if args.starved_um is not None:
        params = with_changes(params, oil_film=args.starved_um * 1e-6)
    warm_kernels()
    warm_skirt()
    state = crank_state(args.rpm, args.load, args.offset_mm, args.step_deg)
    num = SkirtNumerics(*args.grid)
    supply = "flooded" if args.starved_um is None else f"starved {args.starved_um:g} um"
    fixed = run(
        state,
        params,
        num,
        None,
        f"{supply}, fixed {params.lubricant.viscosity * 1e3:g} mPa s",
        args,
    )
    if args.oil is not None:
        vis, t = skirt_viscosity(state, params, lube.grade(args.oil), lube.DEFAULT_TEMPERATURES)
        # one more warm-up: the thinning branch of the kernels
        solve_skirt(state, params, num, viscosity=vis)
        label = (
            f"{supply}, {args.oil} at the liner {t.min() - lube.CELSIUS:.0f}-"
            f"{t.max() - lube.CELSIUS:.0f} C, Cross"
        )
        oil = run(state, params, num, vis, label, args)
        print(
            f"the oil against the fixed viscosity: wall {oil[0] / fixed[0]:.2f}x, CPU "
            f"{oil[1] / fixed[1]:.2f}x, CPU per Newton iteration "
            f"{oil[2] / fixed[2]:.2f}x"
        )


def run(state, params, num, vis, label, args) -> tuple[float, float, float]:
    """Solve on the oil ``vis`` (``None``: the fixed viscosity), print the figures under
    ``label``; return (wall, CPU, CPU per Newton iteration)."""
    t0, c0 = time.perf_counter(), time.process_time()
    r = solve_skirt(state, params, num, viscosity=vis)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    c = r.convergence
    cycles = int(c["cycles"])
    steps = int(c["steps"])  # the warm-up's steps included
    warmup = int(c["warmup_cycles"])
    print(
        f"skirt, {args.rpm:g} rpm {args.load} load, offset {args.offset_mm:g} mm, {label}, "
        f"{num.n_circumferential} x {num.n_axial} per land, {args.step_deg:g} deg"
    )
    print(
        f"  solve {wall:.2f} s: {warmup} warm-up pass at {num.warmup_step_deg:g} deg and "
        f"{cycles} cycles to a change of {c['residual']:.1e} C; one cycle {wall / cycles:.2f} s "
        f"(the solve over the compared cycles; target < 1 s); power {r.power_loss:.2f} W"
    )
    rest = wall - c["psor_s"] - c["film_s"] - c["jacobian_s"]
    ms = 1e3 / steps
    print(
        f"  per crank step {wall * ms:.2f} ms: PSOR {c['psor_s'] * ms:.2f}, film assembly and "
        f"integrals {c['film_s'] * ms:.2f}, superposition Jacobians {c['jacobian_s'] * ms:.2f}, "
        f"Newton bookkeeping {rest * ms:.2f}"
    )
    evals = c["reynolds_solves"] / 2
    print(
        f"  Newton iterations per step {c['newton_mean']:.2f} (max {c['newton_max']:.0f}), "
        f"each one Reynolds solve of both lands: {evals / steps:.2f} per step, "
        f"{c['psor_s'] * 1e3 / c['reynolds_solves']:.2f} ms of PSOR per land; "
        f"Jacobians per step {c['jacobians'] / steps:.3f}"
    )
    # the machine is shared: the process's CPU time is the steadier figure
    print(
        f"  CPU time {cpu:.2f} s ({cpu / cycles:.2f} s per cycle, {cpu * ms:.2f} ms per step; "
        f"wall over CPU {wall / cpu:.2f}); {steps} crank steps in all"
    )

    return wall, cpu, cpu / (c["newton_mean"] * steps)


if __name__ == "__main__":
    main()
