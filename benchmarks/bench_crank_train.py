"""Time one case (720 points, 2000 rpm, 12 mm offset), warm: the crank train alone
(``components=[]``; target < 20 ms) and a full case with every component (skirt,
rings, bearings by each method), its median wall time and best CPU time of three
(the steadier figure on a shared machine)."""

from __future__ import annotations

import math
import statistics
import time

from solver import run_case, warm
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset


def _times(case: Case, repeats: int) -> list[float]:
    return sorted(t for t, _ in _timed(case, repeats))


def _timed(case: Case, repeats: int) -> list[tuple[float, float]]:
    """Wall and CPU seconds of each of ``repeats`` solves of ``case``."""
    out = []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        run_case(case)
        out.append((time.perf_counter() - t0, time.process_time() - c0))
    return out


def main(repeats: int = 200) -> None:
    warm()
    loads = {
        "full load preset (peak target)": load_preset("full", 2000.0),
        "part load preset (IMEP target)": load_preset("part", 2000.0),
    }
    for label, pressure in loads.items():
        op = OperatingPoint(2000.0 * math.pi / 30.0, pressure)
        times = _times(Case(PAPER_L4, op, 0.012, Options(components=())), repeats)
        print(
            f"crank-train case, 720 points, {label}: median {statistics.median(times) * 1e3:.2f}"
            f" ms, p95 {times[int(0.95 * len(times))] * 1e3:.2f} ms (target < 20 ms)"
        )
    op = OperatingPoint(2000.0 * math.pi / 30.0, loads["full load preset (peak target)"])
    for method in ("mobility", "fd"):
        timed = _timed(Case(PAPER_L4, op, 0.012, Options(bearing_method=method)), 3)
        print(
            f"full case (skirt, rings, bearings by {method}), 1 deg: median "
            f"{statistics.median(t for t, _ in timed):.2f} s, best CPU "
            f"{min(c for _, c in timed):.2f} s (targets: mobility 1.5 s, FD 2 s)"
        )


if __name__ == "__main__":
    main()
