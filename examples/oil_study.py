"""The paper engine on its oil: friction against the oil's temperature and its grade.

A solver-only study (no service): ``paper-l4-1.5`` with every contact on the oil
(:func:`solver.case.oil_engine`), 2000 rpm, full and part load, the crank offset at
0 and 12 mm, the default numerics (1 deg, FD bearings unless ``--mobility``).

* the oil's temperature: 5W-30 fed at 20, 40, 60, 90 and 110 C, the liner by its
  defaults (40 K and 10 K above the oil at the top ring's TDC and BDC);
* the grade: every SAE preset at 90 C.

It prints each component's loss, the FMEP of what we model and the fuel it costs at
the same brake work, ``dFMEP / IMEP``, the figure set beside Ford's measured 0.5 % for
5W-20 against 5W-30 in docs/validation.md ("Friction and the oil").

Run ``.venv/bin/python examples/oil_study.py`` (``--mobility`` for the fast bearings,
``--loads full,part``).
"""

from __future__ import annotations

import argparse
import math
import time

from api import export
from solver import run_case
from solver.case import oil_engine
from solver.lubrication import oil as lube
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset

RPM = 2000.0
TEMPERATURES = (20.0, 40.0, 60.0, 90.0, 110.0)


def solve(grade: str, t_oil: float, load: str, offset_mm: float, method: str) -> dict:
    engine = oil_engine(PAPER_L4, lube.grade(grade))
    temps = lube.Temperatures.from_oil(t_oil + lube.CELSIUS)
    op = OperatingPoint(RPM * math.pi / 30.0, load_preset(load, RPM), temperatures=temps)
    r = run_case(Case(engine, op, offset_mm * 1e-3, Options(bearing_method=method)))
    s = export.summary(r)
    oil = s["oil"]
    return {
        "power": s["power_loss_W"],
        "fmep": s["fmep_kPa"],
        "imep_bar": s["pressure"].get("imep_bar"),
        "skirt_eta": oil["skirt"]["effective_viscosity_mPa_s"],
        "rings_eta": oil["rings"]["effective_viscosity_mPa_s"],
        "conrod_T": oil["bearings"]["conrod"]["effective_temperature_C"],
        "conrod_eta": oil["bearings"]["conrod"]["effective_viscosity_mPa_s"],
        "conrod_film": s["bearings"]["conrod"]["min_film_um"],
        "contact": {k: float(r.series[f"ring{k}_contact_force"].mean()) for k in (1, 2, 3)},
        "wall": s["convergence"]["wall_s"],
    }


def row(label: str, x: dict) -> str:
    p = x["power"]
    return (
        f"{label:22s} {p['skirt']:7.2f} {p['rings']:7.2f} {p['bearings']:8.2f} {p['total']:8.2f}"
        f" {x['fmep']['total']:7.2f} {x['skirt_eta']:6.2f} {x['rings_eta']:6.2f}"
        f" {x['conrod_T']:6.1f} {x['conrod_eta']:6.2f} {x['conrod_film']:6.2f} {x['wall']:6.1f}"
    )


HEAD = (
    f"{'':22s} {'skirt':>7s} {'rings':>7s} {'bearings':>8s} {'total':>8s} {'FMEP':>7s}"
    f" {'eta_sk':>6s} {'eta_rg':>6s} {'T_rod':>6s} {'eta_rd':>6s} {'h_rod':>6s} {'wall':>6s}\n"
    f"{'':22s} {'[W]':>7s} {'[W]':>7s} {'[W]':>8s} {'[W]':>8s} {'[kPa]':>7s}"
    f" {'[mPas]':>6s} {'[mPas]':>6s} {'[C]':>6s} {'[mPas]':>6s} {'[um]':>6s} {'[s]':>6s}"
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mobility", action="store_true", help="mobility bearings (fast)")
    ap.add_argument("--loads", default="full,part")
    args = ap.parse_args()
    method = "mobility" if args.mobility else "fd"
    t0 = time.perf_counter()
    for load in args.loads.split(","):
        print(f"\n{load} load, {RPM:g} rpm, bearings {method}; per cylinder (skirt, rings, "
              "con-rod bearing + 1/4 of the mains)")  # fmt: skip
        print("5W-30 against the oil temperature (liner 40 K / 10 K above it), 0 and 12 mm")
        print(HEAD)
        base = {}
        for t in TEMPERATURES:
            for x_mm in (0.0, 12.0):
                res = solve("5W-30", t, load, x_mm, method)
                base[(t, x_mm)] = res
                print(row(f"{t:5.0f} C, {x_mm:4.0f} mm", res))
        saving = {t: 1 - base[(t, 12.0)]["power"]["total"] / base[(t, 0.0)]["power"]["total"]
                  for t in TEMPERATURES}  # fmt: skip
        print("offset's saving, 12 mm against 0 mm: "
              + ", ".join(f"{t:g} C {100 * v:+.1f} %" for t, v in saving.items()))  # fmt: skip
        print("\nevery grade at 90 C, 0 mm")
        print(HEAD)
        grades = {}
        for g in lube.GRADES:
            grades[g] = solve(g, 90.0, load, 0.0, method)
            print(row(g, grades[g]))
        ref = grades["5W-30"]
        imep = ref["imep_bar"] * 100.0
        for g, x in grades.items():
            d = x["fmep"]["total"] - ref["fmep"]["total"]
            print(f"  {g:7s} against 5W-30: FMEP {d:+6.2f} kPa of IMEP {imep:.0f} kPa, "
                  f"fuel at the same brake work {100 * d / imep:+.2f} %")  # fmt: skip
    print(f"\n{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
