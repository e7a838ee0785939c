"""The piston skirt: secondary motion of the piston in its mixed-lubrication film.

The model: docs/model.md §Piston skirt, §Skirt gap, §Average Reynolds equation.

Module map
----------
model    the skirt's inputs (geometry, surfaces, lubricant, inertia, numerics), the two
         lands' films, the liner's oil, the implicit march of the secondary motion over
         a cycle and the component adapter (``skirt_component``)
kernels  their numba kernels (Patir-Cheng factors, Greenwood-Tripp integrals, film
         assembly, PSOR, the mass-conserving film, force integrals, the banded
         superposition Jacobian), each beside its plain reference
soft_land  both lands on a Winkler bed, quasi-static (a study of a local give, not in
         the cycle solve: docs/model.md §Local compliance, quasi-static)
"""

from solver.skirt.model import (
    H_FLOOR,
    OIL_BOOKS,
    PAPER_L4_SKIRT,
    PIN_BELOW_TOP_RING,
    FilmForces,
    LandForces,
    Lubricant,
    PistonInertia,
    SkirtGeometry,
    SkirtMarch,
    SkirtNumerics,
    SkirtParams,
    SkirtSurfaces,
    barrel_parabola,
    film_forces,
    mass_matrix,
    skirt_component,
    skirt_viscosity,
    slap_energy,
    solve_skirt,
    warm,
    with_changes,
)

__all__ = [
    "H_FLOOR",
    "OIL_BOOKS",
    "PAPER_L4_SKIRT",
    "PIN_BELOW_TOP_RING",
    "FilmForces",
    "LandForces",
    "Lubricant",
    "PistonInertia",
    "SkirtGeometry",
    "SkirtMarch",
    "SkirtNumerics",
    "SkirtParams",
    "SkirtSurfaces",
    "barrel_parabola",
    "film_forces",
    "mass_matrix",
    "skirt_component",
    "skirt_viscosity",
    "slap_energy",
    "solve_skirt",
    "warm",
    "with_changes",
]
