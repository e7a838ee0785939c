"""Cold start of a solver worker: a freshly spawned process imports the solver (and
the API's worker module), warms it with a first case, then solves a second one.

Run twice to see the effect of a populated numba cache (``NUMBA_CACHE_DIR``).
This module imports nothing heavy at top level: the child re-imports it on spawn.
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor


def _measure(spawned_at: float) -> dict[str, float]:
    t_start = time.time()
    t0 = time.perf_counter()
    import solver

    t1 = time.perf_counter()
    solver.warm()  # numba kernels: compiled, or loaded from NUMBA_CACHE_DIR
    t1b = time.perf_counter()
    from api import worker

    t2 = time.perf_counter()
    first = dict(worker.WARM_REQUEST, options={"crank_step_deg": 1.0, "components": []})
    worker.solve(first)
    t3 = time.perf_counter()
    worker.solve(dict(first, crank_offset_mm=12.0))
    t4 = time.perf_counter()
    return {
        "spawn (interpreter up)": t_start - spawned_at,
        "import solver": t1 - t0,
        "solver.warm() (numba kernels)": t1b - t1,
        "import api.worker (pydantic schemas)": t2 - t1b,
        "first case (warm-up)": t3 - t2,
        "second case": t4 - t3,
    }


def main() -> None:
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=ctx) as pool:
        t0 = time.perf_counter()
        figures = pool.submit(_measure, time.time()).result()
        total = time.perf_counter() - t0
    print("cold start of a spawned solver process (crank train, 720 points):")
    for label, seconds in figures.items():
        print(f"  {label:<38} {seconds * 1e3:9.1f} ms")
    print(f"  {'total, submit to second result':<38} {total * 1e3:9.1f} ms")


if __name__ == "__main__":
    main()
