"""Time one crank-train case (720 points, full load, 2000 rpm), warm. Target: < 20 ms."""

from __future__ import annotations

import math
import statistics
import time

from solver import run_case, warm
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset


def main(repeats: int = 200) -> None:
    warm()
    cases = {
        "full load preset (peak target)": load_preset("full", 2000.0),
        "part load preset (IMEP target)": load_preset("part", 2000.0),
    }
    for label, pressure in cases.items():
        case = Case(PAPER_L4, OperatingPoint(2000.0 * math.pi / 30.0, pressure), 0.012, Options())
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            run_case(case)
            times.append(time.perf_counter() - t0)
        times.sort()
        median = statistics.median(times) * 1e3
        print(
            f"crank-train case, 720 points, {label}: median {median:.2f} ms,"
            f" p95 {times[int(0.95 * len(times))] * 1e3:.2f} ms (target < 20 ms)"
        )


if __name__ == "__main__":
    main()
