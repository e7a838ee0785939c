"""Steady finite journal bearing by finite-difference Reynolds (``/v1/bearings/steady``).

The model: docs/model.md §Steady journal bearing.

The film of a plain journal bearing unwrapped onto ``(x, z = R theta)``, ``x``
axial in ``[-L/2, L/2]``, ``theta`` from the line of centres at the thickest
film, periodic, the journal turning along ``+theta`` at ``omega`` and the shell
still:

.. math:: h(\\theta) = c\\,(1 + \\varepsilon\\cos\\theta), \\qquad
          \\nabla\\cdot\\Big(\\frac{h^3}{12\\eta}\\nabla p\\Big) = \\frac{U}{2}
          \\frac{\\partial h}{\\partial z}, \\quad U = \\omega R

with ambient pressure at both ends, an optional feed (an axial groove at a given
angle held at the feed pressure) and Reynolds (Swift-Stieber) cavitation, solved
by :mod:`solver.lubrication.reynolds`. From the pressure field: the film force,
its components along and across the line of centres, the attitude angle between
load and line of centres, the Raimondi-Boyd Sommerfeld number

.. math:: S = \\Big(\\frac{R}{c}\\Big)^2 \\frac{\\eta N}{P}, \\quad N = \\frac{\\omega}{2\\pi}
          \\;[\\mathrm{rev/s}], \\quad P = \\frac{W}{L D}

(Raimondi & Boyd 1958, ASLE Trans. 1:159), the friction force on the journal
surface, Couette plus Poiseuille, ``F = integral(eta U/h + (h/2) dp/dz) dA``
(the full film shears across the cavitated zone), its torque ``F R``, power
``F R omega``, and the side flow through both ends.

Given the load instead of the eccentricity ratio, Brent's method finds the
eccentricity ratio on the finite-difference solution (the load rises
monotonically with it), each solve warm-started from the last.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from solver.bearings import kernels
from solver.lubrication.reynolds import (
    ConvergenceError,
    Grid1D,
    Grid2D,
    Reynolds2D,
    ReynoldsSettings,
    ReynoldsSolution,
    edge_flows,
    friction,
    load,
    solve,
)
from solver.params import InputError

__all__ = [
    "JournalBearing",
    "JournalSettings",
    "SteadyJournal",
    "journal_film",
    "journal_grid",
    "steady_journal",
]


@dataclass(frozen=True)
class JournalBearing:
    """A plain journal bearing, built once.

    diameter : journal diameter ``D`` [m]
    length : bearing length ``L`` [m]
    clearance : radial clearance ``c`` [m]
    viscosity : lubricant dynamic viscosity ``eta`` [Pa s]
    ambient_pressure : pressure at both axial ends [Pa] (gauge, as ``p_cav``)
    feed_pressure : pressure of the feed groove [Pa]; None for no feed
    feed_angle_deg : groove position from the thickest film, along the rotation [deg]
    feed_length_ratio : axial length of the groove over ``L`` (0..1, centred)
    """

    diameter: float
    length: float
    clearance: float
    viscosity: float
    ambient_pressure: float = 0.0
    feed_pressure: float | None = None
    feed_angle_deg: float = 0.0
    feed_length_ratio: float = 0.5

    def __post_init__(self) -> None:
        for name in ("diameter", "length", "clearance", "viscosity"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise InputError(name, v, "> 0")
        if not self.clearance < 0.05 * self.diameter:
            raise InputError("clearance", self.clearance, f"< 0.05 D = {0.05 * self.diameter}",
                             "the thin-film Reynolds equation needs c << R")  # fmt: skip
        if not 0.0 < self.feed_length_ratio <= 1.0:
            raise InputError("feed_length_ratio", self.feed_length_ratio, "0 < r <= 1")

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter


@dataclass(frozen=True)
class JournalSettings:
    """Numerics of the steady bearing.

    n_circumferential : nodes round the film (even; periodic)
    n_axial : nodes along the length, both end nodes included
    reynolds : settings of the Reynolds solves (cavitation model, tolerances)
    eccentricity_max : largest eccentricity ratio searched or accepted; beyond it
        the film is too thin for the default grid to resolve the pressure peak
    eccentricity_xtol : absolute tolerance of the eccentricity ratio from a load
    """

    n_circumferential: int = 120
    n_axial: int = 24
    reynolds: ReynoldsSettings = field(default_factory=ReynoldsSettings)
    eccentricity_max: float = 0.95
    eccentricity_xtol: float = 1e-9

    def __post_init__(self) -> None:
        if self.n_circumferential < 8 or self.n_circumferential % 2:
            raise InputError("n_circumferential", self.n_circumferential, "even, >= 8")
        if self.n_axial < 3:
            raise InputError("n_axial", self.n_axial, ">= 3")
        if not 0.0 < self.eccentricity_max < 1.0:
            raise InputError("eccentricity_max", self.eccentricity_max, "0 < e < 1")


@dataclass(frozen=True, eq=False)
class SteadyJournal:
    """Steady operating point of a journal bearing (SI).

    load_N : film force magnitude, equal to the applied load [N]
    eccentricity_ratio : ``e / c`` [-]
    attitude_deg : angle from the load line to the line of centres [deg]
    sommerfeld : Raimondi-Boyd ``S = (R/c)^2 eta N / P`` [-]
    min_film : ``c (1 - eps)`` [m]
    max_pressure : peak film pressure [Pa] (same gauge as the inputs)
    friction_force : shear force on the journal surface, Couette + Poiseuille [N]
    friction_coefficient : friction force over load [-]
    friction_torque : ``F R`` [N m]
    power : ``F R omega`` [W]
    side_flow : flow out through both axial ends [m^3/s] (wall fluxes, second order)
    radial_force, tangential_force : film force on the journal along the line of
        centres (towards the bearing centre) and across it (against the rotation
        side) [N]
    solve_s : wall time of the whole computation [s]
    solves : Reynolds solves done (1 given the eccentricity)
    solution : the pressure field on ``grid``
    """

    load_N: float
    eccentricity_ratio: float
    attitude_deg: float
    sommerfeld: float
    min_film: float
    max_pressure: float
    friction_force: float
    friction_coefficient: float
    friction_torque: float
    power: float
    side_flow: float
    radial_force: float
    tangential_force: float
    solve_s: float
    solves: int
    solution: ReynoldsSolution = field(repr=False)
    grid: Grid2D = field(repr=False)


def journal_grid(bearing: JournalBearing, st: JournalSettings) -> Grid2D:
    """The unwrapped film grid: axial nodes (ends included) by circumferential nodes."""
    r = bearing.radius
    half = 0.5 * bearing.length
    return Grid2D(
        Grid1D.uniform(bearing.length, st.n_axial, start=-half),
        Grid1D.uniform(2.0 * math.pi * r, st.n_circumferential, periodic=True),
    )


def journal_film(
    bearing: JournalBearing, speed: float, eps: float, grid: Grid2D
) -> tuple[Reynolds2D, np.ndarray]:
    """The bearing's Reynolds problem at eccentricity ratio ``eps`` and the film on
    the z-faces; the gap is evaluated exactly on every face."""
    r, c, eta = bearing.radius, bearing.clearance, bearing.viscosity
    th_face = grid.z.faces / r
    th_node = grid.z.nodes / r
    h_zf = c * (1.0 + eps * np.cos(th_face))
    h_node = c * (1.0 + eps * np.cos(th_node))
    nx = grid.x.n
    cond_z = np.broadcast_to(h_zf**3 / (12.0 * eta), (nx, h_zf.size))
    cond_x = np.broadcast_to(h_node**3 / (12.0 * eta), (nx - 1, h_node.size))
    content = np.broadcast_to(h_zf, (nx, h_zf.size))
    fixed = None
    p_fixed = 0.0
    if bearing.feed_pressure is not None:
        dth = 2.0 * math.pi / grid.z.n
        j = round(math.radians(bearing.feed_angle_deg) / dth) % grid.z.n
        fixed = np.zeros(grid.shape, bool)
        inside = np.abs(grid.x.nodes) <= 0.5 * bearing.feed_length_ratio * bearing.length + 1e-12
        fixed[inside, j] = True
        fixed[0, :] = fixed[-1, :] = False
        p_fixed = np.where(fixed, bearing.feed_pressure, 0.0)
    pa = bearing.ambient_pressure
    pb = Reynolds2D(grid, cond_x, cond_z, content, speed * r, 0.0, pa, pa,
                    fixed=fixed, p_fixed=p_fixed)  # fmt: skip
    return pb, h_zf


def _forces(bearing, grid, p):
    th = grid.z.nodes / bearing.radius
    pr = p - bearing.ambient_pressure
    fr = -load(grid, pr, weight=np.cos(th)[None, :])
    ft = -load(grid, pr, weight=np.sin(th)[None, :])
    return fr, ft


def steady_journal(
    bearing: JournalBearing,
    speed: float,
    *,
    eccentricity_ratio: float | None = None,
    load_N: float | None = None,
    settings: JournalSettings | None = None,
) -> SteadyJournal:
    """Steady bearing at a given eccentricity ratio or a given load (exactly one).

    speed : journal angular speed [rad/s], positive (the shell still)
    eccentricity_ratio : ``e/c`` in ``(0, eccentricity_max]``
    load_N : applied load [N] > 0; the eccentricity ratio is found by Brent's method

    Raises :class:`~solver.params.InputError` for inputs out of range (a load the
    bearing cannot carry below ``eccentricity_max``) and
    :class:`~solver.lubrication.reynolds.ConvergenceError` if a solve fails.
    """
    t0 = time.perf_counter()
    st = settings or JournalSettings()
    if (eccentricity_ratio is None) == (load_N is None):
        raise InputError("eccentricity_ratio/load_N", None, "exactly one of the two")
    if not (math.isfinite(speed) and speed > 0.0):
        raise InputError("speed", speed, "> 0")
    grid = journal_grid(bearing, st)
    if _compiled(bearing, st):
        return _steady_compiled(bearing, speed, eccentricity_ratio, load_N, st, grid, t0)
    state: dict[str, ReynoldsSolution | None] = {"warm": None}
    count = [0]

    def run(eps: float):
        pb, h_zf = journal_film(bearing, speed, eps, grid)
        sol = solve(pb, st.reynolds, warm=state["warm"])
        state["warm"] = sol
        count[0] += 1
        return pb, h_zf, sol

    if eccentricity_ratio is not None:
        eps = float(eccentricity_ratio)
        if not 0.0 < eps <= st.eccentricity_max:
            raise InputError("eccentricity_ratio", eps, f"0 < e <= {st.eccentricity_max}")
        pb, h_zf, sol = run(eps)
    else:
        w_target = float(load_N)
        if not (math.isfinite(w_target) and w_target > 0.0):
            raise InputError("load_N", w_target, "> 0")

        def residual(e: float) -> float:
            _, _, s = run(e)
            return math.hypot(*_forces(bearing, grid, s.p)) / w_target - 1.0

        e_hi = st.eccentricity_max
        r_hi = residual(e_hi)
        if r_hi < 0.0:
            raise InputError("load_N", w_target, f"<= {w_target * (1 + r_hi):.6g} N",
                             f"the load the film carries at eccentricity ratio {e_hi}")  # fmt: skip
        try:
            eps = brentq(residual, 1e-6, e_hi, xtol=st.eccentricity_xtol, rtol=1e-12,
                         maxiter=100)  # fmt: skip
        except (ValueError, RuntimeError) as exc:
            raise ConvergenceError(f"steady journal: eccentricity search failed: {exc}") from exc
        pb, h_zf, sol = run(eps)
    fr, ft = _forces(bearing, grid, sol.p)
    w = math.hypot(fr, ft)
    r = bearing.radius
    # friction() gives the shear force on the journal along +theta; it drags back
    f_fric = -friction(pb, sol, h_zf[None, :], bearing.viscosity)
    flows = edge_flows(pb, sol, method="wall")
    n_rev = speed / (2.0 * math.pi)
    unit_load = w / (bearing.length * bearing.diameter)
    return SteadyJournal(
        load_N=w,
        eccentricity_ratio=eps,
        attitude_deg=math.degrees(math.atan2(-ft, fr)),
        sommerfeld=(r / bearing.clearance) ** 2 * bearing.viscosity * n_rev / unit_load,
        min_film=bearing.clearance * (1.0 - eps),
        max_pressure=float(sol.p.max()),
        friction_force=f_fric,
        friction_coefficient=f_fric / w,
        friction_torque=f_fric * r,
        power=f_fric * r * speed,
        side_flow=flows.x0 + flows.x1,
        radial_force=fr,
        tangential_force=ft,
        solve_s=time.perf_counter() - t0,
        solves=count[0],
        solution=sol,
        grid=grid,
    )


def _compiled(bearing: JournalBearing, st: JournalSettings) -> bool:
    """The film the compiled kernel solves: no feed, ambient 0, Reynolds cavitation at
    0 by PSOR with an adapted factor (every request of ``/v1/bearings/steady``)."""
    r = st.reynolds
    return (
        bearing.feed_pressure is None
        and bearing.ambient_pressure == 0.0
        and r.cavitation == "reynolds"
        and r.p_cav == 0.0
        and r.method in ("auto", "psor")
        and r.omega is None
    )


def _steady_compiled(
    bearing: JournalBearing,
    speed: float,
    eccentricity_ratio: float | None,
    load_N: float | None,
    st: JournalSettings,
    grid: Grid2D,
    t0: float,
) -> SteadyJournal:
    """:func:`steady_journal` by :func:`~solver.bearings.kernels.journal_steady_film`
    (one compiled call per film, warm-started along the search): the same film, the
    same figures as the reference path through solver.lubrication.reynolds."""
    r, c, eta = bearing.radius, bearing.clearance, bearing.viscosity
    gx, gz = grid.x, grid.z
    th_f = gz.faces / r
    th_n = gz.nodes / r
    args = tuple(
        np.ascontiguousarray(a, dtype=float)
        for a in (gx.nodes, gx.widths, gx.spacing, np.cos(th_f), np.cos(th_n), np.sin(th_n),
                  gz.widths, gz.spacing)
    )  # fmt: skip
    rs = st.reynolds
    p = np.zeros(grid.shape)
    state = {"omega": rs.omega_start, "count": 0}

    def run(eps: float):
        out = kernels.journal_steady_film(
            eps, c, eta, r, speed, *args, p, state["omega"], rs.rtol, rs.max_sweeps,
            rs.check_every,
        )  # fmt: skip
        omega, sweeps, rel, status = out[5:]
        state["count"] += 1
        if status != kernels.OK:
            raise ConvergenceError(
                f"2-D Reynolds cavitation (PSOR): {kernels.STATUS_TEXT.get(status, status)} "
                f"after {sweeps} iterations; estimated error {rel:.2e} of the peak, "
                f"omega {omega:.3f}"
            )
        state["omega"] = omega
        return out

    if eccentricity_ratio is not None:
        eps = float(eccentricity_ratio)
        if not 0.0 < eps <= st.eccentricity_max:
            raise InputError("eccentricity_ratio", eps, f"0 < e <= {st.eccentricity_max}")
        out = run(eps)
    else:
        w_target = float(load_N)
        if not (math.isfinite(w_target) and w_target > 0.0):
            raise InputError("load_N", w_target, "> 0")

        def residual(e: float) -> float:
            o = run(e)
            return math.hypot(o[0], o[1]) / w_target - 1.0

        e_hi = st.eccentricity_max
        r_hi = residual(e_hi)
        if r_hi < 0.0:
            raise InputError("load_N", w_target, f"<= {w_target * (1 + r_hi):.6g} N",
                             f"the load the film carries at eccentricity ratio {e_hi}")  # fmt: skip
        try:
            eps = brentq(residual, 1e-6, e_hi, xtol=st.eccentricity_xtol, rtol=1e-12,
                         maxiter=100)  # fmt: skip
        except (ValueError, RuntimeError) as exc:
            raise ConvergenceError(f"steady journal: eccentricity search failed: {exc}") from exc
        out = run(eps)
    fr, ft, p_max, f_fric, q_side, omega, sweeps, rel, _ = out
    w = math.hypot(fr, ft)
    n_rev = speed / (2.0 * math.pi)
    unit_load = w / (bearing.length * bearing.diameter)
    nx, nz = grid.shape
    sol = ReynoldsSolution(p.copy(), p <= 0.0, np.ones((nx, nz)), "reynolds", 0.0, "psor",
                           int(sweeps), omega, rel)  # fmt: skip
    return SteadyJournal(
        load_N=w,
        eccentricity_ratio=eps,
        attitude_deg=math.degrees(math.atan2(-ft, fr)),
        sommerfeld=(r / c) ** 2 * eta * n_rev / unit_load,
        min_film=c * (1.0 - eps),
        max_pressure=float(p_max),
        friction_force=f_fric,
        friction_coefficient=f_fric / w,
        friction_torque=f_fric * r,
        power=f_fric * r * speed,
        side_flow=q_side,
        radial_force=fr,
        tangential_force=ft,
        solve_s=time.perf_counter() - t0,
        solves=int(state["count"]),
        solution=sol,
        grid=grid,
    )
