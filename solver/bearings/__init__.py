"""The engine's journal bearings: con-rod and mains under the crank-train loads.

The model: docs/model.md §Journal bearings, §Steady journal bearing.

Module map
----------
model     the engine's bearings and their defaults, the duties from the crank train, the
          FD orbit (BDF2 + Newton on the film), the heat balance on the engine's oil,
          the component adapter (``bearings_component``)
film      what both orbit methods share: one bearing, its numerics and duty, the FD film
          in the line-of-centres frame, the orbit it gives, the film's oil
mobility  Booker's mobility method: the finite-bearing maps (tabulated, cached on
          disk) and the quasi-static orbit
journal   the steady finite journal bearing (``POST /v1/bearings/steady``): load,
          attitude, Sommerfeld, friction, side flow
kernels   their numba kernels (mobility maps and march, steady journal, FD film and
          step), each beside its plain reference
"""

from solver.bearings.film import (
    Bearing,
    BearingDuty,
    BearingFilm,
    BearingNumerics,
    BearingOrbit,
    FilmOil,
    collapse_error,
    orbit_outputs,
)
from solver.bearings.journal import (
    JournalBearing,
    JournalSettings,
    SteadyJournal,
    journal_film,
    journal_grid,
    steady_journal,
)
from solver.bearings.mobility import (
    MAP_VERSION,
    MobilityMap,
    OilMap,
    cache_dir,
    mobility_map,
    mobility_orbit,
    mobility_orbit_oil,
    oil_map,
    tabulate_map,
    tabulate_oil_map,
)
from solver.bearings.model import (
    CONROD_CLEARANCE,
    CONROD_JOURNAL_MASS,
    FEED_GROOVE,
    FEED_PRESSURE,
    MAIN_CLEARANCE,
    MAIN_JOURNAL_MASS,
    MIXING,
    PAPER_L4_BEARINGS,
    TEMPERATURE_TOL,
    VISCOSITY,
    EngineBearings,
    HeatBalance,
    bearing_duties,
    bearings_component,
    default_bearings,
    feed_flow,
    film_oil,
    solve_bearing_oil,
    solve_bearing_orbits,
    solve_bearings,
    solve_orbit,
    warm,
)

__all__ = [
    "CONROD_CLEARANCE",
    "CONROD_JOURNAL_MASS",
    "FEED_GROOVE",
    "FEED_PRESSURE",
    "MAIN_CLEARANCE",
    "MAIN_JOURNAL_MASS",
    "MAP_VERSION",
    "MIXING",
    "PAPER_L4_BEARINGS",
    "TEMPERATURE_TOL",
    "VISCOSITY",
    "Bearing",
    "BearingDuty",
    "BearingFilm",
    "BearingNumerics",
    "BearingOrbit",
    "EngineBearings",
    "FilmOil",
    "HeatBalance",
    "JournalBearing",
    "JournalSettings",
    "MobilityMap",
    "OilMap",
    "SteadyJournal",
    "bearing_duties",
    "bearings_component",
    "cache_dir",
    "collapse_error",
    "default_bearings",
    "feed_flow",
    "film_oil",
    "journal_film",
    "journal_grid",
    "mobility_map",
    "mobility_orbit",
    "mobility_orbit_oil",
    "oil_map",
    "orbit_outputs",
    "solve_bearing_oil",
    "solve_bearing_orbits",
    "solve_bearings",
    "solve_orbit",
    "steady_journal",
    "tabulate_map",
    "tabulate_oil_map",
    "warm",
]
