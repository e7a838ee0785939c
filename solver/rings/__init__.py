"""The ring pack: per-ring 1-D films, radial balance, friction and the blow-by labyrinth.

The model: docs/model.md §Ring pack, §Blow-by.

Module map
----------
model    the ring pack's inputs, its films, friction and the component adapter
         (``rings_component``)
blowby   the orifice-volume labyrinth of the gas between the rings, solved before the films
kernels  their numba kernels (the land film, the radial balance and march, the orifice
         and the labyrinth cycle), each beside its plain reference
"""

from solver.rings.blowby import (
    LINEAR_BAND,
    STANDARD_DENSITY,
    Labyrinth,
    orifice_mass_flow,
    solve_labyrinth,
)
from solver.rings.model import (
    KGF,
    LAND_HEIGHT,
    PAPER_L4_RINGS,
    FaceProfile,
    Land,
    LandFilm,
    LinerPasses,
    Ring,
    RingFilm,
    RingNumerics,
    RingPack,
    RingPackSolution,
    land_film,
    land_grid,
    liner_passes,
    ring_film,
    ring_offsets,
    ring_temperatures,
    ring_viscosity,
    rings_component,
    solve_ring_pack,
    solve_rings,
    warm,
)

__all__ = [
    "KGF",
    "LAND_HEIGHT",
    "LINEAR_BAND",
    "PAPER_L4_RINGS",
    "STANDARD_DENSITY",
    "FaceProfile",
    "Labyrinth",
    "Land",
    "LandFilm",
    "LinerPasses",
    "Ring",
    "RingFilm",
    "RingNumerics",
    "RingPack",
    "RingPackSolution",
    "land_film",
    "land_grid",
    "liner_passes",
    "orifice_mass_flow",
    "ring_film",
    "ring_offsets",
    "ring_temperatures",
    "ring_viscosity",
    "rings_component",
    "solve_labyrinth",
    "solve_ring_pack",
    "solve_rings",
    "warm",
]
