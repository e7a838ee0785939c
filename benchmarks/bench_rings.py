"""Time the ring pack, warm: one film cycle of the three rings at 1 deg (target < 100 ms).

Run ``.venv/bin/python benchmarks/bench_rings.py`` (``--repeats N``). Case: the
paper engine, 2000 rpm full load, zero offset, default ring pack and numerics
(61 nodes per land, Reynolds cavitation).

Printed (medians of ``repeats`` runs, the numba kernels compiled beforehand):

* one ring-pack cycle: the three rings marched once over the 720 steps of the
  cycle (the unit of work the target is about);
* the blow-by labyrinth until periodic;
* the whole component, ``solve_rings``: labyrinth, spin-up and the film cycles
  until the trace repeats (usually two);
* the pack whose rings feed each other through the liner (``oil_transport``): its
  rounds of the whole pack until the pack's power repeats (a few repeats only).
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace

import numpy as np

from solver.case import crank_train_state
from solver.components import CrankTrainState
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from solver.rings import PAPER_L4_RINGS, ring_film, solve_ring_pack, solve_rings, warm
from solver.rings.blowby import solve_labyrinth


def state(step_deg: float = 1.0) -> CrankTrainState:
    """The crank-train state of the benchmark case, built as ``run_case`` builds it."""
    case = Case(
        PAPER_L4,
        OperatingPoint(2000.0 * np.pi / 30.0, load_preset("full", 2000.0)),
        0.0,
        Options(crank_step_deg=step_deg),
    )
    return crank_train_state(case)[0]


def median_ms(fn, repeats: int) -> str:
    """Median wall and CPU time of ``fn`` [ms], as text: on a shared machine the wall
    time counts the other jobs' turns, the CPU time mostly not."""
    fn()
    times = []
    cpu = []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return f"{statistics.median(times) * 1e3:.1f} ms (CPU {statistics.median(cpu) * 1e3:.1f} ms)"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    warm()
    st = state()
    pack = PAPER_L4_RINGS
    sol = solve_ring_pack(st, pack)
    dt = st.step / st.kin.omega

    def one_cycle() -> None:
        for i, ring in enumerate(pack.rings):
            ring_film(
                ring, pack, st.geom.bore, st.kin.Yd, sol.p_above[i], sol.p_below[i], dt,
                periodic=False, h_start=float(sol.films[i].min_film[-1]),
            )  # fmt: skip

    def labyrinth() -> None:
        solve_labyrinth(
            st.pressure, st.crankcase_pressure, [r.gap_area for r in pack.rings],
            pack.land_volumes, dt, cd=pack.discharge_coefficient,
            gas_constant=pack.gas_constant, temperature=pack.gas_temperature, kappa=pack.kappa,
        )  # fmt: skip

    result = solve_rings(st)
    print(
        f"one ring-pack cycle (3 rings, 720 steps of 1 deg): "
        f"{median_ms(one_cycle, args.repeats)} (target < 100 ms)"
    )
    print(f"blow-by labyrinth until periodic: {median_ms(labyrinth, args.repeats)}")
    print(
        f"solve_rings (labyrinth, spin-up, {result.convergence['cycles']:.0f} film cycles): "
        f"{median_ms(lambda: solve_rings(st), args.repeats)}; mean power "
        f"{result.power_loss:.1f} W, blow-by "
        f"{result.extras.blowby_volume_flow * 60e3:.2f} l/min per cylinder"
    )
    moved = replace(pack, oil_transport=True)
    fed = solve_ring_pack(st, moved)
    print(
        f"solve_ring_pack with oil_transport ({fed.rounds} rounds): "
        f"{median_ms(lambda: solve_ring_pack(st, moved), max(args.repeats // 10, 2))}; "
        f"mean power {float(np.mean(fed.power)):.1f} W"
    )


if __name__ == "__main__":
    main()
