"""Our bearings' effective-temperature heat balance against ROSS's thermo-hydrodynamic
bearing, and the steady solve's speed against ROSS's, side by side in one run.

Run ``.venv/bin/python benchmarks/bench_oil_bearing.py`` (the ``bench`` extra installs
``ross-rotordynamics``; ``--quick`` for a coarser ROSS grid, ``--repeats N``).

**Heat balance.** One plain 360 deg bearing, the paper engine's main (D 50 x L 18 mm,
25 um radial clearance), a steady load at one speed, fed at ``T_SUPPLY`` with 5W-30
(its Walther law; ROSS fits its own ``a T^b`` through the two points given, here 70 and
130 C, so that the two laws agree within the film's range). Newtonian and without
piezoviscosity on both sides (ROSS's THD has neither), no feed pressure (ROSS's flooded
pad has none): the oil that leaves is the film's side leakage.

* ours: :func:`solver.bearings.solve_bearing_oil` on a constant duty (the journal
  turning, the shell still), FD and mobility: one effective temperature ``T_eff =
  T_supply + k dT`` with ``dT = P/(rho c_p Q_side)``, ``k = 1/2``, iterated to a fixed
  point; the cavitated arc sheared by its film fraction (the model) and, like for like
  with ROSS's flooded film, by the full film.
* ROSS: ``ross.bearings.plain_journal.PlainJournal`` (v2.3), ``model_type=
  "thermo_hydro_dynamic"``, one 360 deg pad fed at one axial groove (groove factor
  ``GROOVE``: that share of the inlet is fresh oil, the rest the outlet's; 1 by the
  mass balance, see ``GROOVE``), Reynolds
  with the pressure clipped at 0 plus the film-averaged energy equation with
  dissipation, convection and conduction; equilibrium by Nelder-Mead. It gives no
  friction: it is integrated here from its fields, ``tau = mu(T) w R/h + (h/2R)
  dp/dtheta`` over the film (full film, as its flooded model assumes), ``mu(T)`` its own
  law. Its temperature rise: the film's mean temperature over the supply (about
  the temperature its side leakage leaves at: the same energy balance as our ``dT``),
  its pad outlet's and its hottest point's.

**Speed.** One full case (every component, FD bearings) with today's fixed viscosities
and on the oil with every effect, side by side (``--before TREE`` adds the fixed case
on the code before the oil, ``git archive`` of it). The isothermal steady solve as a
user calls it, ``POST /v1/bearings/steady``
through the app in this process (its ``solve_ms``), on ROSS FluidFlow's grid
(21 axial x 81 round; ours 80 round, an even count) from the eccentricity ratio, against
``ross.bearings.fluid_flow.FluidFlow`` on the same bearing (median of the repeats).
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import statistics
import sys
import time
from dataclasses import replace

import numpy as np
from common import quiet

from solver.bearings import Bearing, BearingDuty, BearingNumerics, solve_bearing_oil
from solver.lubrication import oil as lube
from solver.params import OilEffects

D, L, C = 0.050, 0.018, 25e-6
RPM, LOAD = 2000.0, 2000.0
T_SUPPLY = 80.0
GROOVE = 1.0
"""ROSS's groove factor, the fresh share of its pad's inlet: by the mass balance the oil
that leaves (the side leakage, about 1.6e-6 m^3/s here) comes back fresh at the
groove, and it exceeds ROSS's inlet flow there (``U h/2 L``, about 0.7e-6): all of the
inlet is fresh."""
OMEGA = RPM * math.pi / 30.0
OIL = lube.grade("5W-30")
NEWTONIAN = OilEffects(shear_thinning=False, piezoviscosity=False)
FULL_FILM = replace(NEWTONIAN, film_fraction=False)


def steady_duty(n: int = 72) -> BearingDuty:
    """A constant load under the journal (-y) for one 720 deg period, the shell still."""
    th = 4.0 * math.pi * np.arange(n) / n
    zero = np.zeros(n)
    return BearingDuty(th, OMEGA, zero, np.full(n, -LOAD), np.full(n, OMEGA), zero, zero)


def ours(method: str, effects: OilEffects) -> dict[str, float]:
    bearing = Bearing(D, L, C, None, journal_mass=0.0, feed_pressure=0.0)
    nm = BearingNumerics(method=method)
    t0 = time.perf_counter()
    orb, heat = solve_bearing_oil(
        "bench", bearing, steady_duty(), OIL, T_SUPPLY + lube.CELSIUS, effects, nm
    )
    wall = time.perf_counter() - t0
    return {
        "power_W": orb.mean_power,
        "rise_eff_K": heat.effective_temperature - heat.feed_temperature,
        "rise_out_K": heat.temperature_rise,
        "eps": float(np.mean(orb.eccentricity)),
        "min_film_um": orb.least_film * 1e6,
        "wall_s": wall,
    }


def ross_thd(n_circ: int, n_axial: int) -> dict[str, float]:
    with quiet():
        from ross.bearings.plain_journal import PlainJournal
    t_lo, t_hi = 70.0, 130.0
    eta = [float(lube.low_shear_viscosity(OIL, t + lube.CELSIUS)) for t in (t_lo, t_hi)]
    rho = float(lube.density(OIL, T_SUPPLY + 20.0 + lube.CELSIUS))
    lubricant = {
        "liquid_viscosity1": eta[0],
        "temperature1": t_lo + lube.CELSIUS,
        "liquid_viscosity2": eta[1],
        "temperature2": t_hi + lube.CELSIUS,
        "liquid_density": rho,
        "liquid_specific_heat": OIL.specific_heat,
        "liquid_thermal_conductivity": 0.13,
    }
    t0 = time.perf_counter()
    with quiet():
        b = PlainJournal(
            n=0,
            axial_length=L,
            journal_radius=D / 2,
            radial_clearance=C,
            elements_circumferential=n_circ,
            elements_axial=n_axial,
            n_pad=1,
            pad_arc_length=360,
            preload=0,
            geometry="circular",
            reference_temperature=T_SUPPLY,
            frequency=np.array([OMEGA]),
            fxs_load=0.0,
            fys_load=-LOAD,
            groove_factor=[GROOVE],
            lubricant=lubricant,
            sommerfeld_type=2,
            initial_guess=[0.5, -1.0],
            method="perturbation",
            operating_type="flooded",
        )
    wall = time.perf_counter() - t0
    eps, att = b.equilibrium_pos
    x, y = eps * math.cos(att), eps * math.sin(att)
    theta = np.asarray(b.theta_range[0])
    h = C * (1.0 - x * np.cos(theta) - y * np.sin(theta))  # per column
    p = b.Pdim_last[:, :, 0]  # (axial, circumferential) [Pa]
    t_field = b.Tdim_last[:, :, 0]  # [C]
    mu = b.interpolate(t_field)
    r = D / 2
    # dp/dtheta with the pad ends at ambient (the groove)
    pad = np.pad(p, ((0, 0), (1, 1)))
    dpdth = (pad[:, 2:] - pad[:, :-2]) / (2.0 * b.dtheta)
    tau = mu * OMEGA * r / h[None, :] + h[None, :] / (2.0 * r) * dpdth
    area = (r * b.dtheta) * (L / n_axial)
    torque = r * float(np.sum(tau)) * area
    t_out = float(np.mean(t_field[:, -1]))
    return {
        "power_W": torque * OMEGA,
        "rise_eff_K": float(np.mean(t_field)) - T_SUPPLY,
        "rise_out_K": t_out - T_SUPPLY,
        "rise_max_K": float(np.max(t_field)) - T_SUPPLY,
        "eps": float(eps),
        "min_film_um": C * (1.0 - eps) * 1e6,
        "wall_s": wall,
    }


def heat_balance(quick: bool) -> None:
    print(
        f"Heat balance: D {D * 1e3:g} x L {L * 1e3:g} mm, c {C * 1e6:g} um, {RPM:g} rpm, "
        f"{LOAD:g} N, {OIL.name} fed at {T_SUPPLY:g} C (Newtonian, no Barus, no feed "
        f"pressure); ROSS groove factor {GROOVE}"
    )
    rows = [
        ("ours FD, film fraction (the model)", ours("fd", NEWTONIAN)),
        ("ours mobility, film fraction", ours("mobility", NEWTONIAN)),
        ("ours FD, full film (like ROSS)", ours("fd", FULL_FILM)),
        ("ours mobility, full film", ours("mobility", FULL_FILM)),
    ]
    grid = (40, 8) if quick else (80, 12)
    try:
        rows.append((f"ROSS PlainJournal THD {grid[0]}x{grid[1]}", ross_thd(*grid)))
    except Exception as exc:  # ROSS missing or failing: report it, go on with ours
        print(f"ROSS not available ({type(exc).__name__}: {exc}); ours alone")
    print(
        f"{'model':40s} {'friction W':>10s} {'T_eff-T_s K':>11s} {'T_out-T_s K':>11s} "
        f"{'eps':>6s} {'h_min um':>8s} {'wall s':>7s}"
    )
    for name, r in rows:
        print(
            f"{name:40s} {r['power_W']:10.2f} {r['rise_eff_K']:11.2f} {r['rise_out_K']:11.2f} "
            f"{r['eps']:6.3f} {r['min_film_um']:8.2f} {r['wall_s']:7.2f}"
        )
    if rows[-1][0].startswith("ROSS"):
        ross = rows[-1][1]
        print("against ROSS: friction; the oil's temperature rise (ours dT = P/(rho c_p Q), "
              "ROSS's film mean, about its side leakage's); our effective film temperature's "
              "rise (T_eff - T_s = dT/2) against ROSS's film mean")  # fmt: skip
        for name, r in rows[:4]:
            dp = r["power_W"] / ross["power_W"] - 1.0
            dt = r["rise_out_K"] / ross["rise_eff_K"] - 1.0
            de = r["rise_eff_K"] / ross["rise_eff_K"] - 1.0
            print(f"  {name:38s} friction {dp:+6.1%}, temperature rise {dt:+6.1%}, "
                  f"effective {de:+6.1%}")  # fmt: skip
        print(f"  ROSS's pad outlet (before the groove) {ross['rise_out_K']:.1f} K, its hottest "
              f"point {ross['rise_max_K']:.1f} K over the supply")  # fmt: skip


def speed(repeats: int) -> None:
    import tempfile

    from fastapi.testclient import TestClient

    from api.main import create_app
    from api.settings import Settings

    body = {"diameter_mm": D * 1e3, "length_mm": L * 1e3, "radial_clearance_um": C * 1e6,
            "viscosity_mPa_s": 10.0, "speed_rpm": RPM, "eccentricity_ratio": 0.6,
            "n_circumferential": 80, "n_axial": 21}  # fmt: skip
    db = tempfile.mkdtemp(prefix="desaxe-bench-")
    app = create_app(Settings(workers=1, database_url=f"sqlite:///{db}/bench.db"))
    with TestClient(app) as tc:
        logging.getLogger("desaxe.access").setLevel(logging.WARNING)  # a line per request
        tc.post("/v1/bearings/steady", json=body)  # warm
        ms = []
        for _ in range(repeats):
            r = tc.post("/v1/bearings/steady", json=body)
            ms.append(r.json()["solve_ms"])
    ours_ms = statistics.median(ms)
    line = f"\nSteady solve, eccentricity 0.6, 80 x 21 nodes: ours {ours_ms:.2f} ms (solve_ms)"
    try:
        with quiet():
            from ross.bearings.fluid_flow import FluidFlow
            from ross.bearings.fluid_flow_coefficients import calculate_oil_film_force
    except Exception as exc:
        print(f"{line}; ROSS not available ({type(exc).__name__}: {exc})")
        return

    def run():
        ff = FluidFlow(21, 81, L, OMEGA, 0.0, 0.0, D / 2, D / 2 + C, 0.01, 860.0,
                       attitude_angle=math.pi / 4, eccentricity=0.6 * C,
                       bearing_type="medium_size",
                       immediately_calculate_pressure_matrix_numerically=False)  # fmt: skip
        ff.calculate_pressure_matrix_numerical()
        return calculate_oil_film_force(ff, force_type="numerical")

    run()
    times = []
    for _ in range(max(3, repeats // 10)):
        t0 = time.perf_counter()
        run()
        times.append((time.perf_counter() - t0) * 1e3)
    ross_ms = statistics.median(times)
    print(f"{line}; ROSS FluidFlow 21 x 81 {ross_ms:.1f} ms: {ross_ms / ours_ms:.0f}x")


_CASE_TIMER = """
import math, statistics, sys, time
from solver import run_case
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
op = OperatingPoint(2000 * math.pi / 30, load_preset("full", 2000.0))
case = Case(PAPER_L4, op, 0.012, Options())
run_case(case)
times = []
for _ in range(int(sys.argv[1])):
    t0 = time.perf_counter(); run_case(case); times.append(time.perf_counter() - t0)
print(statistics.median(times))
"""


def full_case(repeats: int, before: str | None) -> None:
    """One full case (every component, 1 deg, 2000 rpm full load, 12 mm), FD and
    mobility bearings: today's fixed viscosities against every contact on 5W-30 with
    every effect, the median of ``repeats`` each, alternated, wall and CPU time (the
    steadier on a shared machine); with ``before`` also the fixed-viscosity FD case on
    another source tree (the code before the oil), in a subprocess."""
    import subprocess

    from solver import run_case
    from solver.case import oil_engine
    from solver.params import Case, OperatingPoint, Options
    from solver.presets import PAPER_L4, load_preset

    op = OperatingPoint(2000 * math.pi / 30, load_preset("full", 2000.0),
                        temperatures=lube.DEFAULT_TEMPERATURES)  # fmt: skip
    b_fd = None
    for method in ("fd", "mobility"):
        fixed = Case(PAPER_L4, op, 0.012, Options(bearing_method=method))
        oil = Case(oil_engine(PAPER_L4, OIL), op, 0.012, Options(bearing_method=method))
        run_case(fixed)
        run_case(oil)
        wall: dict[str, list[float]] = {"fixed": [], "oil": []}
        cpu: dict[str, list[float]] = {"fixed": [], "oil": []}
        for _ in range(repeats):
            for key, case in (("fixed", fixed), ("oil", oil)):
                t0, c0 = time.perf_counter(), time.process_time()
                run_case(case)
                wall[key].append(time.perf_counter() - t0)
                cpu[key].append(time.process_time() - c0)
        a, b = statistics.median(wall["fixed"]), statistics.median(wall["oil"])
        ca, cb = min(cpu["fixed"]), min(cpu["oil"])
        b_fd = b if method == "fd" else b_fd
        # the best CPU time of each: this machine's speed drifts by tens of per cent
        # between runs of the same solve (shared hardware), and the least is the solve's
        print(f"\nFull case, every component, {method} bearings: fixed viscosities {a:.2f} s, "
              f"on {OIL.name} (every effect) {b:.2f} s: {b / a - 1:+.0%} (median of "
              f"{repeats}); best CPU {ca:.2f} s against {cb:.2f} s: "
              f"{cb / ca - 1:+.0%}")  # fmt: skip
    if before and b_fd is not None:
        env = dict(os.environ, PYTHONPATH=before)
        out = subprocess.run([sys.executable, "-c", _CASE_TIMER, str(repeats)], env=env,
                             capture_output=True, text=True, check=True, cwd=before)  # fmt: skip
        t_before = float(out.stdout.strip().splitlines()[-1])
        print(f"  the fixed-viscosity FD case on {before} (before): {t_before:.2f} s; the oil "
              f"case against it {b_fd / t_before - 1:+.0%}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a coarser ROSS THD grid")
    ap.add_argument("--repeats", type=int, default=50)
    ap.add_argument("--case-repeats", type=int, default=3, help="0: no full-case timing")
    ap.add_argument("--before", help="a source tree of the code before the oil (git archive)")
    ap.add_argument("--no-heat", action="store_true", help="the speed comparisons only")
    args = ap.parse_args()
    if not args.no_heat:
        heat_balance(args.quick)
    speed(args.repeats)
    if args.case_repeats > 0:
        full_case(args.case_repeats, args.before)


if __name__ == "__main__":
    main()
