"""Time the Reynolds solvers at the default grids and twice as fine; the steady bearing vs ROSS.

Run ``.venv/bin/python benchmarks/reynolds.py`` (``--repeats N``, ``--no-ross``,
``--ross-load`` to also time ROSS's equilibrium search from a load, about 15 s).

Cases, each a cavitating solve with the numba kernels already compiled
(median of ``repeats`` runs, milliseconds):

* 1-D ring face, 200 nodes (and 400): Reynolds and mass-conserving cavitation;
* 2-D skirt land, 60 x 40 (and 120 x 80), sliding along the 40-node direction,
  ambient on all four edges; PSOR and the sparse-LU active set;
* journal bearing film, 120 x 24 (and 240 x 48), periodic round the journal;
  PSOR and the active set.

"cold" starts from nothing; "warm" starts from the solution of a neighbouring
operating point (speed 1 % higher, and for the bearing eccentricity 0.6 -> 0.61),
as a time-stepping or root-finding caller does.

Targets: 2-D solve under 2 ms at the default grid; the steady bearing at least
20x faster than ROSS (``ross-rotordynamics``, ``ross.bearings.fluid_flow.FluidFlow``,
its finite-difference fluid-flow model) at equal or better accuracy. ROSS solves
the full-Sommerfeld problem and clips negative pressures (half-Sommerfeld);
ours solves Reynolds' complementarity. So the accuracy of each is its distance
to its own model's converged answer (Richardson from grids 4x and 8x finer,
computed with our solver, which solves the half-Sommerfeld model too); both
Sommerfeld numbers are printed with their ratio.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
from common import quiet

from solver.bearings import journal as jb
from solver.lubrication import reynolds as rey
from solver.lubrication.kernels import warm as warm_kernels


def median_ms(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3


# ---- problems --------------------------------------------------------------------------
def ring(n: int, speed: float = 10.0) -> rey.Reynolds1D:
    b = 1.5e-3
    g = rey.Grid1D.uniform(b, n)
    return rey.film_1d(g, lambda z: 1e-6 + 8e-6 * (2 * z / b - 1) ** 2, 0.01, speed,
                       dhdt=-2e-4, p_start=2e5)  # fmt: skip


def skirt_land(nx: int, nz: int, speed: float = 10.0) -> rey.Reynolds2D:
    """A skirt land: 60 deg arc of a 75.5 mm bore (x) by 30 mm (z, sliding), barrel
    profile, tilted skirt, ambient round the edges."""
    arc, length, clearance = 0.0755 / 2 * math.radians(60.0), 0.03, 15e-6
    g = rey.Grid2D(rey.Grid1D.uniform(arc, nx, start=-arc / 2), rey.Grid1D.uniform(length, nz))

    def gap(x, z):
        th = x / (0.0755 / 2)
        barrel = 20e-6 * ((z - 0.4 * length) / (0.6 * length)) ** 2
        tilt = (5e-6 + 8e-6 * z / length) * np.cos(th)
        return clearance + barrel - tilt

    return rey.film_2d(g, gap, 0.008, speed, dhdt=-1e-4)


def bearing_grid(nth: int, nx: int, ld: float = 0.36, r: float = 0.025) -> rey.Grid2D:
    length = ld * 2 * r
    return rey.Grid2D(rey.Grid1D.uniform(length, nx, start=-length / 2),
                      rey.Grid1D.uniform(2 * math.pi * r, nth, periodic=True))  # fmt: skip


def bearing_film(g: rey.Grid2D, eps: float, speed: float = 7.5) -> rey.Reynolds2D:
    r = g.z.period / (2 * math.pi)
    return rey.film_2d(g, lambda x, z: 25e-6 * (1 + eps * np.cos(z / r)) + 0 * x, 0.01, speed)


# ---- timings ----------------------------------------------------------------------------
def time_solves(repeats: int) -> None:
    rey.warm()
    print("One cavitating solve, median of", repeats, "runs [ms] (numba compiled)")
    print(f"{'case':44s} {'grid':>9s} {'cold':>8s} {'warm':>8s} {'sweeps/steps':>14s}")
    mc = rey.ReynoldsSettings(cavitation="mass_conserving")
    for n in (200, 400):
        for label, st in (("1-D ring, Reynolds (active set)", rey.DEFAULT_SETTINGS),
                          ("1-D ring, mass-conserving (active set)", mc)):  # fmt: skip
            pb, near = ring(n), ring(n, 10.1)
            ref = rey.solve(near, st)
            cold = median_ms(lambda pb=pb, st=st: rey.solve(pb, st), repeats)
            warm = median_ms(lambda pb=pb, st=st, ref=ref: rey.solve(pb, st, warm=ref), repeats)
            it = rey.solve(pb, st, warm=ref).iterations
            print(f"{label:44s} {n:>9d} {cold:8.3f} {warm:8.3f} {it:>14d}")
    psor = rey.ReynoldsSettings(method="psor")
    act = rey.ReynoldsSettings(method="active_set")
    for grid_label, make, near_make, shape in (
        ("2-D skirt land", lambda s: skirt_land(*s), lambda s: skirt_land(*s, 10.1),
         [(60, 40), (120, 80)]),
        ("bearing film", lambda s: bearing_film(bearing_grid(*s), 0.6),
         lambda s: bearing_film(bearing_grid(*s), 0.61), [(120, 24), (240, 48)]),
    ):  # fmt: skip
        for s in shape:
            pb, near = make(s), near_make(s)
            for label, st in (("PSOR", psor), ("active set + splu", act)):
                ref = rey.solve(near, st)
                reps = repeats if label == "PSOR" else max(3, repeats // 10)
                cold = median_ms(lambda pb=pb, st=st: rey.solve(pb, st), reps)
                warm = median_ms(lambda pb=pb, st=st, ref=ref: rey.solve(pb, st, warm=ref), reps)
                it = rey.solve(pb, st, warm=ref).iterations
                name = f"{grid_label}, Reynolds, {label}"
                print(f"{name:44s} {s[0]:>4d}x{s[1]:<4d} {cold:8.3f} {warm:8.3f} {it:>14d}")
        pb = make(shape[0])
        mc_cold = median_ms(lambda pb=pb: rey.solve(pb, mc), max(3, repeats // 10))
        name = f"{grid_label}, mass-conserving (splu)"
        print(f"{name:44s} {shape[0][0]:>4d}x{shape[0][1]:<4d} {mc_cold:8.3f} {'':>8s}")


# ---- steady journal against ROSS ----------------------------------------------------------
D, L, C, ETA, RPM, EPS = 0.05, 0.018, 25e-6, 0.01, 3000.0, 0.6
OMEGA = RPM * math.pi / 30.0


def _forces(g: rey.Grid2D, p: np.ndarray) -> float:
    th = g.z.nodes / (D / 2)
    return math.hypot(rey.load(g, p, weight=np.cos(th)[None, :]),
                      rey.load(g, p, weight=np.sin(th)[None, :]))  # fmt: skip


def converged_loads() -> tuple[float, float]:
    """Converged load of each model at eps 0.6: Richardson from 480 x 96 and 960 x 192."""
    out = []
    for cav in ("reynolds", "half-sommerfeld"):
        w = []
        for nth, nx in ((480, 96), (960, 192)):
            g = jb.journal_grid(jb.JournalBearing(D, L, C, ETA), jb.JournalSettings(nth, nx))
            pb, _ = jb.journal_film(jb.JournalBearing(D, L, C, ETA), OMEGA, EPS, g)
            if cav == "reynolds":
                p = rey.solve(pb, rey.ReynoldsSettings(rtol=1e-11)).p
            else:
                p = np.maximum(rey.solve(pb, rey.ReynoldsSettings(cavitation="none")).p, 0.0)
            w.append(_forces(g, p))
        out.append((4 * w[1] - w[0]) / 3)
    return out[0], out[1]


def sommerfeld(w: float) -> float:
    return (D / 2 / C) ** 2 * ETA * (OMEGA / (2 * math.pi)) / (w / (L * D))


def compare_ross(repeats: int, ross: bool, ross_load: bool) -> None:
    bearing = jb.JournalBearing(D, L, C, ETA)
    print(f"\nSteady journal bearing D {D * 1e3:g} mm, L {L * 1e3:g} mm, c {C * 1e6:g} um, "
          f"eta {ETA * 1e3:g} mPa s, {RPM:g} rpm, eps {EPS}")  # fmt: skip
    w_rey, w_half = converged_loads()
    print(f"converged loads (Richardson, 480x96 / 960x192): Reynolds condition {w_rey:.2f} N, "
          f"half-Sommerfeld {w_half:.2f} N")  # fmt: skip
    rows = []
    for nth, nx in ((120, 24), (240, 48)):
        st = jb.JournalSettings(nth, nx)
        res = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=EPS, settings=st)
        t_e = median_ms(lambda st=st: jb.steady_journal(bearing, OMEGA, eccentricity_ratio=EPS,
                                                        settings=st), repeats)  # fmt: skip
        t_w = median_ms(lambda st=st, w=res.load_N: jb.steady_journal(bearing, OMEGA, load_N=w,
                                                                     settings=st),
                        max(3, repeats // 5))  # fmt: skip
        rows.append((f"ours {nth}x{nx}", res.load_N, res.attitude_deg, t_e, t_w,
                     abs(res.load_N / w_rey - 1)))  # fmt: skip
        # our solver on ROSS's model, for the like-for-like accuracy
        pb, _ = jb.journal_film(bearing, OMEGA, EPS, res.grid)
        p_half = np.maximum(rey.solve(pb, rey.ReynoldsSettings(cavitation="none")).p, 0.0)
        w_h = _forces(res.grid, p_half)
        rows.append((f"ours {nth}x{nx}, half-Sommerfeld", w_h, float("nan"), float("nan"),
                     float("nan"), abs(w_h / w_half - 1)))  # fmt: skip
    if ross:
        try:
            with quiet():
                from ross.bearings.fluid_flow import FluidFlow
                from ross.bearings.fluid_flow_coefficients import calculate_oil_film_force
        except Exception as exc:  # any import failure: report it and go on without ROSS
            print(f"ROSS not available ({type(exc).__name__}: {exc}); ours alone")
            ross = False
    if ross:
        for nz, nth in ((24, 121), (48, 241)):

            def run(nz=nz, nth=nth):
                ff = FluidFlow(nz, nth, L, OMEGA, 0.0, 0.0, D / 2, D / 2 + C, ETA, 860.0,
                               attitude_angle=math.pi / 4, eccentricity=EPS * C,
                               bearing_type="medium_size",
                               immediately_calculate_pressure_matrix_numerically=False)  # fmt: skip
                ff.calculate_pressure_matrix_numerical()
                fr, ft, _, _ = calculate_oil_film_force(ff, force_type="numerical")
                return math.hypot(fr, ft), math.degrees(math.atan2(ft, fr))

            reps = 3 if nz == 24 else 1
            t0 = time.perf_counter()
            for _ in range(reps):
                w, att = run()
            t_e = (time.perf_counter() - t0) / reps * 1e3
            t_w = float("nan")
            if ross_load and nz == 24:
                t0 = time.perf_counter()
                FluidFlow(nz, nth, L, OMEGA, 0.0, 0.0, D / 2, D / 2 + C, ETA, 860.0, load=w,
                          bearing_type="medium_size",
                          immediately_calculate_pressure_matrix_numerically=False)  # fmt: skip
                t_w = (time.perf_counter() - t0) * 1e3
            rows.append((f"ROSS FluidFlow {nth}x{nz}", w, att, t_e, t_w, abs(w / w_half - 1)))
    print(f"{'solver':36s} {'load [N]':>9s} {'S':>8s} {'att':>6s} {'eps->W [ms]':>12s} "
          f"{'W->eps [ms]':>12s} {'error':>8s}")  # fmt: skip

    def cell(v: float, fmt: str) -> str:
        return "-" if math.isnan(v) else format(v, fmt)

    for name, w, att, t_e, t_w, err in rows:
        print(f"{name:36s} {w:9.2f} {sommerfeld(w):8.4f} {cell(att, '6.2f'):>6s} "
              f"{cell(t_e, '12.2f'):>12s} {cell(t_w, '12.1f'):>12s} {err:8.2e}")  # fmt: skip
    print("error: distance of the load to its own model's converged value (ROSS and the "
          "'half-Sommerfeld' rows: the half-Sommerfeld model)")  # fmt: skip
    if ross:
        ours = rows[0]
        ross_row = next(r for r in rows if r[0].startswith("ROSS") and "121x24" in r[0])
        speed_up = f"{ross_row[3] / ours[3]:.0f}x from the eccentricity"
        if not math.isnan(ross_row[4]):
            speed_up += f", {ross_row[4] / ours[4]:.0f}x from the load"
        print(f"default grid, ROSS time / ours: {speed_up}; Sommerfeld ours / ROSS "
              f"{sommerfeld(ours[1]) / sommerfeld(ross_row[1]):.4f}; error to its own "
              f"converged model: ours {ours[5]:.1e}, ROSS {ross_row[5]:.1e}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=50)
    ap.add_argument("--no-ross", action="store_true", help="skip the ROSS comparison")
    ap.add_argument("--ross-load", action="store_true",
                    help="also time ROSS's search from a load (about 15 s)")  # fmt: skip
    args = ap.parse_args()
    warm_kernels()
    time_solves(args.repeats)
    compare_ross(args.repeats, not args.no_ross, args.ross_load)


if __name__ == "__main__":
    main()
