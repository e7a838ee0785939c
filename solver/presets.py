"""Built-in engines and load presets (docs/model.md §Cylinder pressure, §Defaults).

``paper-l4-1.5`` is the paper's Table 1 engine. Every input the paper does not give
has its source or its reason in :data:`api.defaults.DEFAULTS` (in the API's names and
units); the README prints that table (``desaxe presets --table``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from solver.params import (
    Combustion,
    Crankshaft,
    CrankTrain,
    Engine,
    ImepTarget,
    InputError,
    JournalBearingGeometry,
    Masses,
    PeakTarget,
    SyntheticPressure,
)
from solver.rings import PAPER_L4_RINGS

PAPER_L4 = Engine(
    name="paper-l4-1.5",
    crank_train=CrankTrain(
        bore=0.0755,
        stroke=0.0835,
        rod_length=0.131,
        pin_offset=0.0,
        compression_ratio=10.0,
        keep_displacement=True,
        crankcase_pressure=1.0e5,
        big_end_clearance_radius=0.035,
        liner_bottom_height=0.075,
    ),
    masses=Masses(piston=0.240, pin=0.065, rod=0.450, rod_cg_from_big_end=1.0 / 3.0),
    crankshaft=Crankshaft(
        mass=13.4,
        bore_pitch=0.082,
        firing_order=(1, 3, 4, 2),
        throw_unbalance=0.020,
        counterweight_ratio=0.75,
    ),
    conrod_bearing=JournalBearingGeometry(diameter=0.045, width=0.016),
    main_bearing=JournalBearingGeometry(diameter=0.050, width=0.018),
    rings=PAPER_L4_RINGS,
)

ENGINES: dict[str, Engine] = {PAPER_L4.name: PAPER_L4}


def engine_preset(name: str) -> Engine:
    try:
        return ENGINES[name]
    except KeyError:
        raise InputError("engine", name, f"one of {sorted(ENGINES)}") from None


LOAD_SPEEDS_RPM: tuple[float, ...] = (1500.0, 2000.0, 3000.0, 4000.0)


@dataclass(frozen=True)
class LoadPreset:
    """A ``full`` or ``part`` load at one speed: intake pressure, burn and target."""

    intake_pressure: float
    start_deg: float
    duration_deg: float
    target: PeakTarget | ImepTarget


# Full load at 2000 rpm: peak pressure and start of combustion fitted (two
# parameters, the burn duration held at a slow 70 deg) so that the zero-offset
# con-rod bearing load meets the paper's Table 2, 18.0 kN max and 2.85 kN mean
# (tests/validation/test_paper_table2.py). The other full-load speeds keep that burn
# with the peak following a typical naturally aspirated torque curve. Part load: a
# throttled road-load point, IMEP 3.5-4.5 bar with a normal 50 deg burn. Neither
# the part-load points nor the other speeds come from the paper, which gives no
# pressure at all.
CALIBRATED_FULL_2000 = LoadPreset(0.95e5, -15.18, 70.0, PeakTarget(43.92e5))
LOAD_PRESETS: dict[str, dict[float, LoadPreset]] = {
    "full": {
        1500.0: LoadPreset(0.95e5, -15.18, 70.0, PeakTarget(42.5e5)),
        2000.0: CALIBRATED_FULL_2000,
        3000.0: LoadPreset(0.95e5, -15.18, 70.0, PeakTarget(45.5e5)),
        4000.0: LoadPreset(0.95e5, -15.18, 70.0, PeakTarget(46.5e5)),
    },
    "part": {
        1500.0: LoadPreset(0.45e5, -22.0, 50.0, ImepTarget(3.5e5)),
        2000.0: LoadPreset(0.45e5, -22.0, 50.0, ImepTarget(3.8e5)),
        3000.0: LoadPreset(0.45e5, -24.0, 50.0, ImepTarget(4.2e5)),
        4000.0: LoadPreset(0.45e5, -26.0, 50.0, ImepTarget(4.5e5)),
    },
}


def load_preset(
    load: str, speed_rpm: float, combustion: Combustion | None = None
) -> SyntheticPressure:
    """The synthetic pressure of a named load at a speed.

    Between the tabulated speeds the preset's numbers (intake pressure, start,
    duration, target value) are interpolated linearly in speed; outside they are
    held at the nearest end. ``combustion`` supplies the fields the preset does not
    set (defaults: :class:`Combustion`).
    """
    if load not in LOAD_PRESETS:
        raise InputError("operating_point.pressure", load, f"one of {sorted(LOAD_PRESETS)}")
    table = LOAD_PRESETS[load]
    speeds = sorted(table)

    def interp(get: Callable[[LoadPreset], float]) -> float:
        return float(np.interp(speed_rpm, speeds, [get(table[s]) for s in speeds]))

    base = combustion or Combustion()
    comb = replace(
        base,
        intake_pressure=interp(lambda lp: lp.intake_pressure),
        start_deg=interp(lambda lp: lp.start_deg),
        duration_deg=interp(lambda lp: lp.duration_deg),
    )
    first = table[speeds[0]].target
    target: PeakTarget | ImepTarget
    if isinstance(first, PeakTarget):
        target = PeakTarget(peak_pressure=interp(lambda lp: lp.target.peak_pressure))  # type: ignore[union-attr]
    else:
        target = ImepTarget(imep=interp(lambda lp: lp.target.imep))  # type: ignore[union-attr]
    return SyntheticPressure(comb, target)
