"""What both orbit methods share: one bearing, its duty, its FD film and its orbit.

The model: docs/model.md §Journal bearings. The FD method (:mod:`solver.bearings.model`)
steps the film below; the mobility method (:mod:`solver.bearings.mobility`) tabulates
its maps from the same film on the dimensionless bearing. Both return a
:class:`BearingOrbit` through :func:`orbit_outputs` and report a film that cannot carry
the load with :func:`collapse_error`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.interpolate import CubicSpline

from solver.bearings import kernels
from solver.components import ConvergenceError
from solver.lubrication import oil as lube
from solver.lubrication import reynolds as rey
from solver.params import InputError

__all__ = [
    "Bearing",
    "BearingDuty",
    "BearingFilm",
    "BearingNumerics",
    "BearingOrbit",
    "FilmOil",
    "Method",
    "collapse_error",
    "orbit_outputs",
]

Method = Literal["fd", "mobility"]


@dataclass(frozen=True)
class Bearing:
    """One plain journal bearing, built once per engine (SI).

    diameter : journal diameter ``D`` [m]
    width : bearing width ``B`` (the film's axial length) [m]
    clearance : radial clearance ``C_R`` [m]
    viscosity : effective lubricant viscosity in the film ``eta`` [Pa s], fixed;
        ``None``: the engine's oil at the bearing's effective temperature, thinned and
        piezoviscous (:func:`~solver.bearings.model.solve_bearing_oil`)
    journal_mass : ``m_j`` of the paper's Eqs. 5-6 [kg]
    feed_pressure : oil supply pressure, gauge [Pa]. The film is taken as flooded
        from the feed (Reynolds' condition reforms it at ambient pressure) and the
        feed hole is not resolved: its pressure is under 1 % of the film pressure
        that carries the load (Booker's mobility method makes the same assumption)
    """

    diameter: float
    width: float
    clearance: float
    viscosity: float | None
    journal_mass: float = 0.0
    feed_pressure: float = 3.0e5

    def __post_init__(self) -> None:
        for name in ("diameter", "width", "clearance", "viscosity"):
            v = getattr(self, name)
            if name == "viscosity" and v is None:
                continue
            if not (math.isfinite(v) and v > 0.0):
                raise InputError(name, v, "> 0")
        if not self.clearance < 0.01 * self.diameter:
            raise InputError(
                "clearance",
                self.clearance,
                f"< 0.01 D = {0.01 * self.diameter}",
                "the thin-film Reynolds equation needs c << R",
            )
        if not 0.05 <= self.width / self.diameter <= 2.0:
            raise InputError("width", self.width, f"0.05 D .. 2 D (D = {self.diameter})")
        if not (math.isfinite(self.journal_mass) and self.journal_mass >= 0.0):
            raise InputError("journal_mass", self.journal_mass, ">= 0")
        if not (math.isfinite(self.feed_pressure) and self.feed_pressure >= 0.0):
            raise InputError("feed_pressure", self.feed_pressure, ">= 0")

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    @property
    def width_ratio(self) -> float:
        """``B/D`` [-]."""
        return self.width / self.diameter


@dataclass(frozen=True)
class BearingNumerics:
    """Solver settings of the bearings (the failure policy: raise, never return
    untrusted numbers).

    method : "fd" (Reynolds at every step) or "mobility" (Booker, cached maps)
    n_circumferential : film nodes round the journal (even)
    n_axial : film nodes from the mid-plane to the edge (half the width)
    grid_stretch : ``k`` of ``theta = s + k sin s``: spacing at the thinnest film
        ``1 - k`` times the uniform one, ``1 + k`` at the thickest
    reynolds_rtol : PSOR tolerance of each film solve (relative to its peak)
    step_rtol : FD: local error of ``epsilon`` per step over ``1 - epsilon``
    max_step_deg, min_step_deg : FD: crank-angle step limits [deg]
    fd_start : FD: the state the first cycle starts from, the mobility orbit's (the
        transient is then short) or the centred journal
    fd_jacobian : FD: the Newton matrix of each step from the mobility map of the same
        film (no extra solves; superposition where it stops contracting) or from the
        superposition on every step. Either way the residual is the Reynolds film's
    substeps : mobility: fixed BDF2 steps per output step
    newton_tol : change of ``e`` that ends a step's Newton iteration [-]
    max_newton : Newton iterations before a step is retried with half the step
    orbit_tol : change of ``e`` over one cycle that counts as a repeated orbit [-]
    max_cycles : cycles before giving up
    eccentricity_max : eccentricity ratio beyond which the film counts as
        collapsed (the load is not carried; a ConvergenceError with the angle)
    map_eccentricity_points, map_angle_points, map_max_eccentricity : mobility map
        resolution (uniform in ``-ln(1 - epsilon)`` and in the load angle) and reach
    cache_dir : where mobility maps are kept; None for the user cache directory
        (``$DESAXE_CACHE_DIR`` or ``$XDG_CACHE_HOME/desaxe`` or ``~/.cache/desaxe``)
    """

    method: Method = "fd"
    n_circumferential: int = 48
    n_axial: int = 7
    grid_stretch: float = 0.8
    reynolds_rtol: float = 1e-5
    step_rtol: float = 2e-3
    max_step_deg: float = 8.0
    min_step_deg: float = 1e-3
    fd_start: Literal["mobility", "centre"] = "mobility"
    fd_jacobian: Literal["map", "superposition"] = "map"
    substeps: int = 1
    newton_tol: float = 1e-4
    max_newton: int = 10
    orbit_tol: float = 1e-4
    max_cycles: int = 40
    eccentricity_max: float = 0.985
    map_eccentricity_points: int = 64
    map_angle_points: int = 72
    map_max_eccentricity: float = 0.995
    cache_dir: str | None = None

    def __post_init__(self) -> None:
        if self.method not in ("fd", "mobility"):
            raise InputError("bearing_method", self.method, "fd | mobility")
        if self.n_circumferential < 16 or self.n_circumferential % 2:
            raise InputError("n_circumferential", self.n_circumferential, "even, >= 16")
        if self.n_axial < 3:
            raise InputError("n_axial", self.n_axial, ">= 3")
        if not 0.0 <= self.grid_stretch < 1.0:
            raise InputError("grid_stretch", self.grid_stretch, "0 <= k < 1")
        if not 0.0 < self.eccentricity_max < self.map_max_eccentricity < 1.0:
            raise InputError(
                "eccentricity_max",
                self.eccentricity_max,
                f"0 < e < map_max_eccentricity = {self.map_max_eccentricity} < 1",
            )
        if not 0.0 < self.min_step_deg <= self.max_step_deg <= 20.0:
            raise InputError("max_step_deg", self.max_step_deg, "min_step_deg <= step <= 20")
        if self.fd_jacobian not in ("map", "superposition"):
            raise InputError("fd_jacobian", self.fd_jacobian, "map | superposition")
        if self.fd_start not in ("mobility", "centre"):
            raise InputError("fd_start", self.fd_start, "mobility | centre")
        if self.substeps < 1 or self.max_cycles < 1 or self.max_newton < 2:
            raise InputError("iteration limits", self.substeps, ">= 1")
        if self.map_eccentricity_points < 8 or self.map_angle_points < 16:
            raise InputError("map resolution", self.map_angle_points, ">= 8 x 16")
        if self.map_angle_points % 2:
            raise InputError("map_angle_points", self.map_angle_points, "even")


@dataclass(frozen=True, eq=False)
class BearingDuty:
    """Load and speeds of one bearing over one period, on a uniform crank-angle grid.

    theta : crank angles [rad], uniform, one period from ``theta[0]``
    omega : crank speed [rad/s] (time is ``theta / omega``)
    load_x, load_y : force of the journal on the shell, shell frame [N]
    relative_speed : angular speed of the journal relative to the shell [rad/s]
    frame_speed, frame_acceleration : angular speed and acceleration of the shell
        frame about ``+z`` [rad/s, rad/s^2] (the journal-mass terms)
    period : [rad], 4 pi for an engine cycle
    """

    theta: np.ndarray
    omega: float
    load_x: np.ndarray
    load_y: np.ndarray
    relative_speed: np.ndarray
    frame_speed: np.ndarray
    frame_acceleration: np.ndarray
    period: float = 4.0 * math.pi

    def __post_init__(self) -> None:
        th = np.asarray(self.theta, float)
        n = th.size
        if n < 8 or not np.allclose(np.diff(th), self.period / n, rtol=1e-9, atol=0.0):
            raise InputError("duty.theta", n, f"uniform, {n} points over {self.period} rad")
        if not (math.isfinite(self.omega) and self.omega > 0.0):
            raise InputError("duty.omega", self.omega, "> 0")
        for name in ("load_x", "load_y", "relative_speed", "frame_speed", "frame_acceleration"):
            a = np.broadcast_to(np.asarray(getattr(self, name), float), (n,)).copy()
            if not np.all(np.isfinite(a)):
                raise InputError(f"duty.{name}", "non-finite", "finite")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        th.setflags(write=False)
        object.__setattr__(self, "theta", th)

    @property
    def step(self) -> float:
        return self.period / self.theta.size

    def spline(self) -> CubicSpline:
        """Periodic cubic spline of ``(load_x, load_y, relative_speed, frame_speed,
        frame_acceleration)`` in the crank angle."""
        values = np.column_stack(
            [
                self.load_x,
                self.load_y,
                self.relative_speed,
                self.frame_speed,
                self.frame_acceleration,
            ]
        )
        th = np.append(self.theta, self.theta[0] + self.period)
        return CubicSpline(th, np.vstack([values, values[:1]]), bc_type="periodic")


# --------------------------------------------------------------------------- #
# The film in the line-of-centres frame
# --------------------------------------------------------------------------- #


class BearingFilm:
    """The finite-difference film of one bearing on half its width, in the frame of
    the line of centres (see :mod:`solver.bearings.model`). Dimensional; with ``radius =
    clearance = viscosity = 1`` it is the dimensionless film of the mobility maps.

    All integrals are over the whole width (twice the half-film).
    """

    def __init__(
        self,
        radius: float,
        width: float,
        clearance: float,
        viscosity: float,
        numerics: BearingNumerics,
    ) -> None:
        self.radius, self.width, self.clearance, self.viscosity = (
            radius,
            width,
            clearance,
            viscosity,
        )
        nz, nx, k = numerics.n_circumferential, numerics.n_axial, numerics.grid_stretch
        s = 2.0 * math.pi * np.arange(nz) / nz
        th = s + k * np.sin(s)
        gx = rey.Grid1D(np.linspace(0.0, 0.5 * width, nx))
        gz = rey.Grid1D(radius * th, periodic=True, period=2.0 * math.pi * radius)
        self.grid = rey.Grid2D(gx, gz)
        self.settings = rey.ReynoldsSettings(rtol=numerics.reynolds_rtol)
        self.theta = th
        self.theta_faces = gz.faces / radius
        self.cos_faces = np.cos(self.theta_faces)
        cn, sn = np.cos(th), np.sin(th)
        self.cos_nodes = cn
        shape = self.grid.shape
        self._sq_cos = np.broadcast_to(cn, shape)
        self._sq_sin = np.broadcast_to(sn, shape)
        self._w_cos = np.broadcast_to(2.0 * cn, shape)
        self._w_sin = np.broadcast_to(2.0 * sn, shape)
        self._areas = self.grid.areas
        self._inputs = (rey.UnitInput(squeeze=self._sq_cos), rey.UnitInput(squeeze=self._sq_sin))
        self._dz = gz.spacing
        self.edge = self.grid.x.nodes[:, None] == self.grid.x.nodes[-1]  # ambient row
        self._kernel_args = tuple(
            np.ascontiguousarray(a, dtype=float)
            for a in (self.cos_faces, cn, sn, gx.widths, gz.widths, gx.spacing, gz.spacing)
        )

    def gap(self, eps: float) -> tuple[np.ndarray, np.ndarray]:
        """Film on the z-faces and at the nodes [m]."""
        c = self.clearance
        return c * (1.0 + eps * self.cos_faces), c * (1.0 + eps * self.cos_nodes)

    def problem(self, eps: float, u_r: float, u_t: float) -> tuple[rey.Reynolds2D, np.ndarray]:
        """The Reynolds problem at eccentricity ratio ``eps`` and squeeze velocity
        ``(u_r, u_t)`` [m/s] along and across the line of centres."""
        nx = self.grid.x.n
        hz, hn = self.gap(eps)
        k = 1.0 / (12.0 * self.viscosity)
        cond_z = np.broadcast_to(k * hz**3, (nx, hz.size))
        cond_x = np.broadcast_to(k * hn**3, (nx - 1, hn.size))
        content = np.broadcast_to(hz, (nx, hz.size))
        squeeze = u_r * self._sq_cos + u_t * self._sq_sin
        pb = rey.Reynolds2D(self.grid, cond_x, cond_z, content, 0.0, squeeze, None, 0.0)
        return pb, hz

    def solve(self, eps: float, u_r: float, u_t: float, warm: rey.ReynoldsSolution | None = None):
        """``(problem, gap on the faces, solution, film force on the journal (F_r, F_t))``:
        ``F_r`` along the line of centres (towards the thinnest film), ``F_t``
        90 deg ahead of it [N]."""
        pb, hz = self.problem(eps, u_r, u_t)
        if u_r == 0.0 and u_t == 0.0:  # no motion, no pressure (PSOR needs a scale)
            z = np.zeros(self.grid.shape)
            zero = rey.ReynoldsSolution(
                z, np.zeros(z.shape, bool), np.ones(z.shape), "reynolds", 0.0, "exact", 0
            )
            return pb, hz, zero, np.zeros(2)
        sol = rey.solve(pb, self.settings, warm)
        return pb, hz, sol, self.forces(sol.p)

    def solve_compiled(self, eps: float, u_r: float, u_t: float, p: np.ndarray, omega: float):
        """:meth:`solve` in one compiled call (:func:`~solver.bearings.kernels.\
bearing_film_solve`, whose reference :meth:`solve` is): ``p`` is the warm start in and
        the pressure out, ``omega`` the SOR factor to start from (nan: the settings').
        Returns ``(force (F_r, F_t), peak pressure, pressure torque, omega, sweeps,
        error)``; raises :class:`~solver.lubrication.reynolds.ConvergenceError` as
        :meth:`solve` does."""
        st = self.settings
        start = omega if math.isfinite(omega) else st.omega_start
        f_r, f_t, p_max, t_p, omega, sweeps, rel, status = kernels.bearing_film_solve(
            eps, u_r, u_t, self.clearance, self.viscosity, self.radius, *self._kernel_args,
            p, start, st.rtol, st.max_sweeps, st.check_every,
        )  # fmt: skip
        if status != kernels.OK:
            raise rey.ConvergenceError(
                f"2-D Reynolds cavitation (PSOR): {kernels.STATUS_TEXT.get(status, status)} "
                f"after {sweeps} iterations; estimated error {rel:.2e} of the peak, "
                f"omega {omega:.3f}"
            )
        return np.array([f_r, f_t]), p_max, t_p, omega, sweeps, rel

    def stiffness_compiled(self, eps: float, p: np.ndarray) -> np.ndarray:
        """:meth:`stiffness` at eccentricity ratio ``eps`` on the cavitated set of the
        pressure ``p`` (a :meth:`solve_compiled` solution), in one compiled call
        (:func:`~solver.bearings.kernels.bearing_film_stiffness`)."""
        cav = (p <= 0.0) & ~np.broadcast_to(self.edge, p.shape)
        return kernels.bearing_film_stiffness(
            eps, self.clearance, self.viscosity, *self._kernel_args, cav
        )

    def forces(self, p: np.ndarray) -> np.ndarray:
        """``(integral p cos theta, integral p sin theta)`` over the film [N]."""
        a = self._areas
        return np.array([np.sum(p * self._w_cos * a), np.sum(p * self._w_sin * a)])

    def stiffness(self, pb: rey.Reynolds2D, sol: rey.ReynoldsSolution) -> np.ndarray:
        """``dF/du`` on the solution's cavitated set, 2x2 [N/(m/s)] (superposition)."""
        sup = rey.superpose(pb, sol, self._inputs, (self._w_cos, self._w_sin))
        return np.asarray(sup.jacobian)

    def poiseuille_torque(
        self, pb: rey.Reynolds2D, sol: rey.ReynoldsSolution, hz: np.ndarray
    ) -> float:
        """Pressure-gradient part of the torque resisting the journal's rotation
        along ``+theta``: ``integral (h/2) dp/dtheta dA`` [N m], the kernels'
        :func:`~solver.lubrication.reynolds.friction` on a film with no sliding."""
        return -2.0 * self.radius * rey.friction(pb, sol, hz[None, :], self.viscosity)

    def film_fraction(self, p: np.ndarray, eps: float, direction: int) -> np.ndarray:
        """Film fraction of the cavitated zone of the pressure ``p`` at ``eps``, the
        oil transported round the journal along ``direction`` (+1, -1): plain
        reference of :func:`~solver.bearings.kernels.bearing_film_fraction`."""
        hn = self.clearance * (1.0 + eps * self.cos_nodes)
        nx, nz = p.shape
        theta = np.ones((nx, nz))
        for i in range(nx - 1):
            full = np.flatnonzero(p[i] > 0.0)
            if full.size == 0:
                continue
            h_r = hn[full[0]]
            for t in range(1, nz + 1):
                j = (full[0] + direction * t) % nz
                if p[i, j] > 0.0:
                    h_r = hn[j]
                else:
                    theta[i, j] = min(1.0, h_r / hn[j])
        theta[nx - 1] = theta[nx - 2]
        return theta

    def oil_integrals(
        self,
        q: np.ndarray,
        eps: float,
        u_t: float,
        eta_faces,
        eta_nodes,
        alpha: float = 0.0,
        film_fraction: bool = True,
    ) -> tuple[float, float]:
        """``(C, Q)`` of a solved film whose reduced pressure is ``q``: the Couette
        integral ``integral theta eta / h dA`` over the whole width [Pa s m] (the
        Couette torque is ``w_rel R^2 C``; the shear takes no pressure factor,
        :func:`solver.lubrication.oil.barus`) and the side flow out of both edges
        [m^3/s]; plain reference of the last two returns of
        :func:`~solver.bearings.kernels.bearing_film_solve_oil` (``alpha`` does not
        enter: the flow is the reduced pressure's)."""
        direction = -1 if u_t >= 0.0 else 1
        hz = self.clearance * (1.0 + eps * self.cos_faces)
        hn = self.clearance * (1.0 + eps * self.cos_nodes)
        theta = self.film_fraction(q, eps, direction) if film_fraction else np.ones(q.shape)
        th = theta if direction > 0 else np.roll(theta, -1, axis=1)
        wx = self.grid.x.widths
        c = 2.0 * float(np.sum(th * (np.asarray(eta_faces) / hz * self._dz)[None, :] *
                               wx[:, None]))  # fmt: skip
        cx = hn**3 / (12.0 * np.asarray(eta_nodes, float))
        gz = self.grid.z.widths
        dx = self.grid.x.spacing[-1]
        side = 2.0 * float(np.sum(cx * gz / dx * (q[-2] - q[-1])))
        return c, side

    def couette_integral(self, eps) -> np.ndarray:
        """``integral dA / h`` over the full film at each ``eps`` [m], the Couette
        torque being ``eta w_rel R^2`` times it (the midpoint rule of ``friction``)."""
        e = np.asarray(eps, float)
        h = self.clearance * (1.0 + e[..., None] * self.cos_faces)
        return self.width * np.sum(self._dz / h, axis=-1)


# --------------------------------------------------------------------------- #
# Results
# --------------------------------------------------------------------------- #


@dataclass(frozen=True, eq=False)
class BearingOrbit:
    """One bearing over the converged cycle, at the duty's crank angles (SI).

    eccentricity : ratio ``epsilon`` [-]
    attitude : angle of the journal centre (and of the thinnest film) from the shell
        frame's ``+x`` towards ``+y`` [rad], in (-pi, pi]
    min_film : ``c (1 - epsilon)`` [m]; its angle is ``attitude``
    max_pressure : peak film pressure [Pa, gauge]
    friction_torque : torque resisting the journal's rotation relative to the shell [N m]
    power : power dissipated in the film [W]
    relative_speed : ``w_j - w_b`` [rad/s]
    cycles, residual : cycles taken and the last cycle's change of ``e``
    steps : integration steps in the last cycle
    method : "fd" or "mobility"
    solves : Reynolds solves taken (FD; 0 for the mobility method)
    wall_s : wall time [s]
    """

    crank_deg: np.ndarray
    eccentricity: np.ndarray
    attitude: np.ndarray
    min_film: np.ndarray
    max_pressure: np.ndarray
    friction_torque: np.ndarray
    power: np.ndarray
    relative_speed: np.ndarray
    cycles: int
    residual: float
    steps: int
    method: str
    wall_s: float = 0.0
    solves: int = 0
    side_flow: np.ndarray | None = None
    """With the engine's oil: the film's side flow out of both edges [m^3/s]."""
    couette_viscosity: np.ndarray | None = None
    """With the engine's oil: the viscosity a full isoviscous film would need for the
    Couette torque the film has (thinning, piezoviscosity and the cavitated arc's film
    fraction in one figure) [Pa s]."""

    @property
    def least_film(self) -> float:
        """Least film over the cycle [m]."""
        return float(self.min_film.min())

    @property
    def least_film_deg(self) -> float:
        """Crank angle of the least film [deg]."""
        return float(self.crank_deg[int(np.argmin(self.min_film))])

    @property
    def mean_friction_torque(self) -> float:
        return float(np.mean(self.friction_torque))

    @property
    def mean_power(self) -> float:
        return float(np.mean(self.power))


def collapse_error(name: str, deg: float, eps: float, bearing: Bearing) -> ConvergenceError:
    """The error of a film that cannot carry the load: the bearing ``name``'s eccentricity
    ratio ``eps`` reached the collapse limit at crank angle ``deg``."""
    film = bearing.clearance * (1.0 - min(eps, 1.0)) * 1e6
    return ConvergenceError(
        f"bearings: film collapse in the {name} bearing at crank angle {deg % 720.0:.1f} deg: "
        f"eccentricity ratio {eps:.4f} (minimum film {film:.2f} um); the film cannot carry "
        "the load"
    )


@dataclass(frozen=True)
class FilmOil:
    """The oil of one bearing's film at its effective temperature (SI).

    eta0, eta_inf, rate_c, exponent : the Cross law (:func:`solver.lubrication.oil.cross`)
        at the effective temperature; the film's local rate is ``|w_rel| R / h``
    thinning : evaluate the Cross law (else ``eta0`` everywhere)
    alpha : Barus coefficient [1/Pa] (0: no piezoviscosity)
    film_fraction : shear the cavitated arc by its film fraction (else the full film)
    temperature : the effective temperature it was taken at [K]
    """

    eta0: float
    eta_inf: float
    rate_c: float
    exponent: float
    thinning: bool
    alpha: float
    film_fraction: bool
    temperature: float = math.nan

    def kernel_args(self) -> tuple:
        return (self.eta0, self.eta_inf, self.rate_c, self.exponent, self.thinning)

    def film_viscosity(self, w_abs, radius: float, clearance: float, eps):
        """The mobility method's one viscosity per instant: the Cross law at the least
        film's Couette rate (:func:`~solver.bearings.kernels.oil_film_viscosity`)."""
        e = np.asarray(eps, float)
        if not self.thinning:
            return np.full(e.shape, self.eta0)
        h_min = clearance * (1.0 - np.minimum(e, 0.999))
        return lube.cross(self.eta0, self.eta_inf, np.abs(w_abs) * radius / h_min, self.rate_c,
                          self.exponent)  # fmt: skip

    def couette_viscosity(self, w_abs, radius: float, clearance: float, eps, cos_faces, dz):
        """The full film's mean viscosity for the Couette torque at each ``eps``:
        ``integral eta(|w| R/h)/h / integral 1/h`` round the journal (``eta0`` without
        thinning)."""
        e = np.atleast_1d(np.asarray(eps, float))
        if not self.thinning:
            return np.full(e.shape, self.eta0)
        h = clearance * (1.0 + e[:, None] * cos_faces[None, :])
        w = np.broadcast_to(np.abs(np.asarray(w_abs, float)), e.shape)[:, None]
        eta = lube.cross(self.eta0, self.eta_inf, w * radius / h, self.rate_c, self.exponent)
        return np.sum(eta * dz / h, axis=1) / np.sum(dz / h, axis=1)


def orbit_outputs(
    name: str,
    bearing: Bearing,
    duty: BearingDuty,
    film: BearingFilm,
    e: np.ndarray,
    de_dt: np.ndarray,
    p_max: np.ndarray,
    t_pois: np.ndarray,
    cycles: int,
    residual: float,
    steps: int,
    method: Method,
    wall: float,
    oil_outputs: tuple[np.ndarray, np.ndarray] | None = None,
) -> BearingOrbit:
    """The orbit of ``bearing`` (called ``name``) under ``duty`` as a
    :class:`BearingOrbit`, from either method's state ``e`` and ``de/dt`` (over the
    clearance) at the duty's angles, the peak pressures and the Poiseuille torques;
    ``oil_outputs = (C, Q)`` with the engine's oil: the Couette
    integral ``integral theta eta exp(alpha p)/h dA`` [Pa s m] and the side flow
    [m^3/s] at each output angle (else the fixed viscosity's full film)."""
    eps = np.hypot(e[:, 0], e[:, 1])
    att = np.arctan2(e[:, 1], e[:, 0])
    w_rel = duty.relative_speed
    r = bearing.radius
    side = couette_eta = None
    if oil_outputs is None:
        torque = bearing.viscosity * w_rel * r * r * film.couette_integral(eps) + t_pois
    else:
        c_int, side = oil_outputs
        torque = w_rel * r * r * c_int + t_pois
        couette_eta = c_int / film.couette_integral(eps)
    squeeze = bearing.clearance * (duty.load_x * de_dt[:, 0] + duty.load_y * de_dt[:, 1])
    power = torque * w_rel + squeeze
    return BearingOrbit(
        crank_deg=np.degrees(duty.theta),
        eccentricity=eps,
        attitude=att,
        min_film=bearing.clearance * (1.0 - eps),
        max_pressure=np.asarray(p_max, float),
        friction_torque=torque,
        power=power,
        relative_speed=np.asarray(w_rel, float),
        cycles=int(cycles),
        residual=float(residual),
        steps=int(steps),
        method=method,
        wall_s=wall,
        side_flow=None if side is None else np.asarray(side, float),
        couette_viscosity=None if couette_eta is None else np.asarray(couette_eta, float),
    )
