"""The crank train: geometry, cylinder pressure and forces, solved before the components.

The model: docs/model.md §Frame and signs, §Kinematics, §Cylinder pressure, §Forces.

Module map
----------
kinematics  piston and rod kinematics with crank and pin offset, dead centres, feasibility
pressure    cylinder pressure: measured trace (periodic spline) or single-zone Wiebe model
dynamics    gas and inertia forces, side force, rod force, con-rod and main-bearing loads
state       a case's crank angles and its crank-train state (``crank_train_state``), what
            every component starts from (not imported here: it needs solver.components)
"""

from solver.crank_train.dynamics import (
    CylinderForces,
    MainBearingLoads,
    cylinder_forces,
    firing_phase_deg,
    main_bearing_loads,
)
from solver.crank_train.kinematics import (
    CrankGeometry,
    Kinematics,
    check_feasible,
    crank_geometry,
    cylinder_volume,
    cylinder_volume_derivative,
    kinematics,
    max_crank_offset,
)
from solver.crank_train.pressure import (
    PressureTrace,
    cylinder_pressure,
    measured_spline,
    synthetic_cycle,
    wiebe_fraction,
)

__all__ = [
    "CrankGeometry",
    "CylinderForces",
    "Kinematics",
    "MainBearingLoads",
    "PressureTrace",
    "check_feasible",
    "crank_geometry",
    "cylinder_forces",
    "cylinder_pressure",
    "cylinder_volume",
    "cylinder_volume_derivative",
    "firing_phase_deg",
    "kinematics",
    "main_bearing_loads",
    "max_crank_offset",
    "measured_spline",
    "synthetic_cycle",
    "wiebe_fraction",
]
