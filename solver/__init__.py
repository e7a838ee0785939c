"""desaxe solver: engine friction with a crankshaft offset (Cho, Kim, Oh & Han 2003).

A plain library: validated SI inputs in, SI results out; no web, no database, and no
API names or engineering units (those are ``api.export``'s).

Module map
----------
params      frozen SI inputs: engine, operating point, case, options
presets     the built-in engine ``paper-l4-1.5``, the load presets, the defaults table
paper       the paper's published Tables 2 and 3, which the validation holds us against
crank_train kinematics, cylinder pressure, gas and inertia forces, bearing loads, the
            state of a case's crank train that every component starts from
components  the contract between the crank train and the lubricated components; the
            cooperative time limit of a solve (``time_limit``, ``TimeLimitExceeded``)
errors      the solver's errors, one hierarchy: InputError (solver path, SI value and
            limits), ConvergenceError, ...
skirt       piston skirt: secondary motion in mixed lubrication, slap, the liner's oil
rings       ring pack: per-ring 1-D films, radial balance, friction, the blow-by labyrinth
bearings    con-rod and main bearings: FD orbits, Booker's mobility method and its maps,
            the steady journal bearing
lubrication what the films share: Reynolds solvers, cavitation, flow factors, asperity
            contact, the oil, the generic kernels
extras      each component's figures beside its series, typed and SI
result      the SI series (their names and SI units) and the figures of a case
case        ``run_case``: the one entry point the workers call
"""

from solver.case import SOLVER_VERSION, run_case, warm
from solver.components import time_limit
from solver.errors import (
    ConvergenceError,
    InputError,
    NonConvergence,
    SolverError,
    TimeLimitExceeded,
)
from solver.params import Case
from solver.result import Result

__all__ = [
    "SOLVER_VERSION",
    "Case",
    "ConvergenceError",
    "InputError",
    "NonConvergence",
    "Result",
    "SolverError",
    "TimeLimitExceeded",
    "run_case",
    "time_limit",
    "warm",
]
