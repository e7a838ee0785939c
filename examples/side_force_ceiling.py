"""What a skirt whose loss follows our side force could give in Table 3.

Each candidate loss is a functional of the crank train's side force ``|F|`` and the
piston speed ``|U|`` over the cycle. Each grows with ``|F|`` at every instant: a power
of it, or what exceeds a threshold (a film that carries the force up to ``F_c`` and
touches beyond it), weighted by the speed or its square. For each one the script
prints Table 3's reduction rates against the paper's, scored as
``skirt_calibration.py`` scores a skirt. The crank train only (2 deg, full load at
equal IMEP); it runs in about 10 s. In the table ``F`` and ``U`` are magnitudes and
``(x)+`` is ``max(x, 0)``. ``--burn START DURATION`` replaces the full-load presets'
Wiebe start [deg ATDC] and duration [deg], at the same peak pressure.

    .venv/bin/python examples/side_force_ceiling.py [--burn -12 50]
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import replace

import numpy as np
from skirt_calibration import OFFSETS, POINTS, score, state_at

from solver.presets import load_preset

Loss = Callable[[np.ndarray, np.ndarray], float]


def _power(n: float, m: float = 1.0) -> Loss:
    return lambda f, u: float(np.mean(f**n * u**m))


def _threshold(f_c: float, m: float = 1.0) -> Loss:
    return lambda f, u: float(np.mean(np.maximum(f - f_c, 0.0) * u**m))


CANDIDATES: list[tuple[str, Loss]] = [
    ("F^0.5 U", _power(0.5)),
    ("F U (boundary friction)", _power(1.0)),
    ("F^2 U", _power(2.0)),
    ("F U^2", _power(1.0, 2.0)),
    ("(F - 200 N)+ U", _threshold(200.0)),
    ("(F - 400 N)+ U", _threshold(400.0)),
    ("(F - 700 N)+ U", _threshold(700.0)),
    ("(F - 200 N)+ U^2", _threshold(200.0, 2.0)),
    ("(F - 400 N)+ U^2", _threshold(400.0, 2.0)),
]


def burn_preset(start: float, duration: float):
    """The load presets with the full load's Wiebe start [deg ATDC] and duration [deg]
    replaced, at the same peak pressure."""

    def preset(load: str, rpm: float):
        trace = load_preset(load, rpm)
        if load != "full":
            return trace
        combustion = replace(trace.combustion, start_deg=start, duration_deg=duration)
        return replace(trace, combustion=combustion)

    return preset


def main(argv: list[str]) -> int:
    preset = load_preset
    if "--burn" in argv:
        k = argv.index("--burn")
        preset = burn_preset(float(argv[k + 1]), float(argv[k + 2]))
    traces = {}
    for load, rpm in POINTS:
        for off in OFFSETS:
            state = state_at(load, rpm, off, preset)
            f = np.abs(np.asarray(state.forces.side_force, float))
            traces[load, rpm, off] = (f, np.abs(np.asarray(state.kin.Yd, float)))
    print("| loss | signs | part-load savings >= 15 % | 4000 rpm 25 mm full / part [%] |")
    print("| --- | --- | --- | --- |")
    for label, loss in CANDIDATES:
        losses = {
            f"{load} {rpm}": [loss(*traces[load, rpm, off]) for off in OFFSETS]
            for load, rpm in POINTS
        }
        res = score({}, losses)  # scored as a skirt is (its share is meaningless here)
        full, part = res["penalty_4000_25"]
        print(
            f"| {label} | {res['signs']}/48 | {res['part_low_ok']}/6 | {full:+.1f} / {part:+.1f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
