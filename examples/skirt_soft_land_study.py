"""What a local compliance of the skirt's lands does to their films, quasi-static.

The paper skirt's two lands on a Winkler bed (``solver.skirt.soft_land``): for a side
force at the pin and a sliding speed, the two eccentricities at which the lands carry
it with no moment about the pin, rigid, at the wall's hoop stiffness ``E t / R^2``
(2.5 mm of aluminium, 1.2e11 Pa/m) and at a third of it (a wall that bends as well
as stretches), on a uniform bed and on one whose top is held by the ring belt
(``free edge``: the modulus ``k (L/z)^2``). Prints the friction of both lands, the
least gap, the peak film pressure, the asperities' share of the load and the
eccentricities, then the mean power of each over the cycle at 2000 rpm (every 10
deg, both loads); a balance that is not found is printed as the solver's error.
About ten minutes.

    .venv/bin/python examples/skirt_soft_land_study.py
"""

from __future__ import annotations

import math
import time

import numpy as np

from solver.errors import SolverError
from solver.skirt import PAPER_L4_SKIRT
from solver.skirt.soft_land import HOOP_STIFFNESS, carry_side_force

SPEEDS = (5.0, -5.0, 10.0)  # the liner's speed along the skirt, + from top to bottom [m/s]
SIDE_FORCES = (300.0, 1000.0, 3000.0)  # [N]
BEDS = (
    ("rigid", math.inf, "uniform"),
    ("hoop", HOOP_STIFFNESS, "uniform"),
    ("hoop / 3", HOOP_STIFFNESS / 3.0, "uniform"),
    ("hoop, free edge", HOOP_STIFFNESS, "free_edge"),
    ("hoop / 3, free edge", HOOP_STIFFNESS / 3.0, "free_edge"),
)


def main() -> None:
    print(
        "| speed [m/s] | side force [N] | land | friction [N] | least gap [um] "
        "| peak film pressure [MPa] | asperities' share | e_top, e_bottom [um] | CPU [s] |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for speed in SPEEDS:
        for name, k, bed in BEDS:
            start = None  # each force from the last one's balance (a continuation)
            for force in SIDE_FORCES:
                t0 = time.process_time()
                try:
                    film = carry_side_force(PAPER_L4_SKIRT, force, speed, k, start=start, bed=bed)
                except SolverError as exc:
                    text = " ".join(str(exc).split())
                    print(f"| {speed:g} | {force:g} | {name} | no balance: {text} | | | | | |")
                    continue
                start = (film.e_top, film.e_bottom)
                cpu = time.process_time() - t0
                print(
                    f"| {speed:g} | {force:g} | {name} | {abs(film.friction):.2f} "
                    f"| {film.least_gap * 1e6:.2f} | {film.peak_pressure / 1e6:.2f} "
                    f"| {film.contact_load / film.load:.0%} "
                    f"| {film.e_top * 1e6:.1f}, {film.e_bottom * 1e6:.1f} "
                    f"| {cpu:.1f} |",
                    flush=True,
                )


def cycle(load: str, rpm: float, every_deg: float = 10.0) -> None:
    """Quasi-static over a cycle (0 mm, full load at equal IMEP): at every
    ``every_deg`` both lands carry the crank train's side force at the piston's speed;
    the mean power of both, over the cycle and by stroke [W]."""
    from skirt_calibration import state_at

    state = state_at(load, rpm, 0.0)
    deg = np.asarray(state.crank_deg)
    pick = np.arange(0, deg.size - 1, max(round(every_deg / (deg[1] - deg[0])), 1))
    side = np.asarray(state.forces.side_force)[pick]
    speed = -np.asarray(state.kin.Yd)[pick]  # the liner along the skirt, + top to bottom
    print(f"\n{load} load, {rpm:g} rpm, 0 mm, every {every_deg:g} deg:\n")
    print(
        "| land | mean power [W] | intake | compression | expansion | exhaust [W] | failed points |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, k, bed in BEDS:
        power = np.zeros(pick.size)
        failed = 0
        start = None
        for i, (f, u) in enumerate(zip(side, speed, strict=True)):
            try:
                both = carry_side_force(
                    PAPER_L4_SKIRT, float(f), float(u), k, nx=21, nz=19, start=start, bed=bed
                )
            except SolverError:
                failed += 1
                power[i] = np.nan
                start = None
                continue
            start = (both.e_top, both.e_bottom)
            power[i] = abs(both.friction * float(u))
        stroke = np.minimum(deg[pick] // 180.0, 3).astype(int)
        means = " | ".join(f"{np.nanmean(power[stroke == j]):.1f}" for j in range(4))
        print(
            f"| {name} | {np.nanmean(power):.1f} | {means} | {failed} of {pick.size} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
    for load in ("full", "part"):
        cycle(load, 2000.0)
