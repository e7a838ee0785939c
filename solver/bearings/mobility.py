"""Booker's mobility method with finite-bearing maps tabulated from the project's FD film.

**Mobility.** Quasi-statically the film force balances the load, ``F = -W``. The
film depends on the journal's motion only through the squeeze velocity ``u``
(:mod:`solver.bearings`), and with ambient and cavitation pressure equal the
pressure is positively homogeneous in ``u``; so for a given eccentricity ratio
and load angle the velocity is proportional to the load (Booker 1965, J. Basic
Eng. 87:537):

.. math:: \\mathbf u = \\frac{|W|\\,c^3}{\\eta R^4}\\,\\mathbf M(\\varepsilon, \\gamma),
          \\qquad \\dot{\\mathbf e} = \\frac{w_j + w_b}{2}\\hat z\\times\\mathbf e
          + \\frac{\\mathbf u}{c}

with ``gamma`` the angle of the load from the line of centres and ``M`` the
dimensionless mobility vector of a bearing of width ratio ``B/D`` (the map).

**The map** is tabulated once per ``B/D`` and film grid from
:class:`~solver.bearings.BearingFilm` on the dimensionless bearing
(``R = c = eta = 1``): for each eccentricity ratio, a sweep of the squeeze
direction ``alpha`` over a half turn (the other half is the mirror image) gives the
film force, hence the load angle ``gamma(alpha)`` (monotone); the map stores, on a
grid uniform in ``xi = -ln(1 - epsilon)`` (dense towards the wall) and in an angle
``eta`` with ``tan(gamma/2) = k(epsilon) tan(eta/2)`` (dense about the line of
centres near the wall, where a squeeze turns the load through a few degrees only,
see :func:`~solver.bearings.kernels.map_stretch`), ``ln|M|``, the turn
``alpha - gamma`` of the velocity from the load, the peak pressure
``ln(p_max R^2/|W|)`` and the pressure-gradient torque over ``c |W|``, each read
back with periodic Catmull-Rom bicubic interpolation. It is cached as ``.npz`` under
the user cache directory (see :func:`cache_dir`), keyed by everything it depends on,
written atomically.

**The orbit** is stepped by fixed-step BDF2 on the duty's grid (``substeps`` per
output step), Newton on ``e`` with a difference Jacobian and the journal mass
implicit, in a compiled kernel; whole cycles until ``e`` at every output angle
repeats within ``orbit_tol``.

**The oil's map** (:class:`OilMap`, :func:`oil_map`) adds what the engine's oil needs
(solver.lubrication.oil): three more tables, the Couette integral ``integral theta
exp(alpha p)/h dA`` over ``R^2/c`` (the cavitated arc sheared by its film fraction
``theta``, the Couette flow of the rupture carried on), the side flow over ``|W|
c^3/(eta R^2)`` and the Couette integral of the full film (``theta = 1``); and
layers in the Barus load ``abar = alpha |W|/R^2`` (Barus piezoviscosity,
``eta = eta_s exp(alpha p)``). The film equation is exact for the reduced pressure
``q = (1 - exp(-alpha p))/alpha`` (a field of the isoviscous shape): for each unit
film of the tabulation and each layer the amplitude that carries ``abar`` is found
(:func:`~solver.bearings.kernels.oil_map_barus_amplitude`), the pressure
``alpha p = -ln(1 - alpha q)`` (held beyond ``alpha p = 3``,
:data:`solver.lubrication.oil.BARUS_HOLD`) gives the load angle, mobility, peak and
torque of that layer; no Reynolds solve more than the plain map's. Read
back linear between layers. The orbit
(:func:`~solver.bearings.kernels.mobility_cycles_oil`) takes one viscosity per
step, the Cross law at the least film's Couette rate.

The ``@njit`` kernels (the map's interpolation, the squeeze velocity, the orbit) are
the bearing-mobility section of :mod:`solver.lubrication.kernels`, each with its
plain-Python reference there.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
import time
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from solver.bearings import kernels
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
from solver.components import ConvergenceError
from solver.lubrication import oil as lube
from solver.params import InputError

MAP_VERSION = 2
"""Part of every map's cache key: bump it when the tabulation changes."""
STRETCH_POWER = kernels.MAP_STRETCH_POWER
"""``k = tan(phi_s/2)^STRETCH_POWER`` of :func:`~solver.bearings.kernels.map_stretch`
(part of the cache key)."""

__all__ = [
    "MAP_VERSION",
    "MobilityMap",
    "OilMap",
    "cache_dir",
    "mobility_map",
    "mobility_orbit",
    "mobility_orbit_oil",
    "oil_map",
    "tabulate_map",
    "tabulate_oil_map",
]


@dataclass(frozen=True, eq=False)
class MobilityMap:
    """A finite-bearing mobility map (dimensionless).

    width_ratio : ``B/D`` [-]
    xi_max : the grid runs over ``xi = -ln(1 - epsilon)`` in ``[0, xi_max]``, uniform
    log_m, turn, log_p, torque : tables ``(n_xi, n_eta)`` over ``xi`` and the
        stretched load angle ``eta`` in ``[0, 2 pi)``, both uniform (see the module
        docstring)
    """

    width_ratio: float
    xi_max: float
    log_m: np.ndarray
    turn: np.ndarray
    log_p: np.ndarray
    torque: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        return self.log_m.shape  # type: ignore[return-value]

    @property
    def eccentricity_max(self) -> float:
        return 1.0 - math.exp(-self.xi_max)

    @cached_property
    def _stacked(self) -> np.ndarray:
        return np.ascontiguousarray(np.stack([self.log_m, self.turn, self.log_p, self.torque]))

    def tables(self) -> np.ndarray:
        """The four tables stacked, ``(4, n_xi, n_eta)``, for the kernels."""
        return self._stacked

    def evaluate(self, eps, gamma) -> np.ndarray:
        """The four interpolated quantities at ``(eps, gamma)`` arrays, ``(4, n)``."""
        e = np.atleast_1d(np.asarray(eps, float))
        g = np.atleast_1d(np.asarray(gamma, float))
        xi = -np.log1p(-np.minimum(e, 1.0 - 1e-15))
        return kernels.map_interp_many(self.tables(), xi, g, self.xi_max)


# --------------------------------------------------------------------------- #
# Tabulation
# --------------------------------------------------------------------------- #


OIL_MAP_VERSION = 1
"""Part of every oil map's cache key: bump it when its tabulation changes."""
ABAR_STEP = 0.125
ABAR_LAYERS = 21
"""The oil map's layers in ``abar = alpha |W| / R^2``: 0 to 2.5 by 0.125 (the paper
engine's con-rod bearing at 18 kN with 25 GPa^-1 reaches 0.9)."""


@dataclass(frozen=True, eq=False)
class OilMap:
    """A layered mobility map for the engine's oil (dimensionless).

    width_ratio, xi_max : as :class:`MobilityMap`
    da : layer spacing in ``abar = alpha |W|/R^2``
    tables : ``(n_abar, 7, n_xi, n_eta)``: per layer the four tables of
        :class:`MobilityMap` (layer 0 equals its numbers), the Couette integral, the
        side flow and the Couette integral of the full film (module docstring)
    """

    width_ratio: float
    xi_max: float
    da: float
    tables: np.ndarray

    @property
    def eccentricity_max(self) -> float:
        return 1.0 - math.exp(-self.xi_max)

    @property
    def abar_max(self) -> float:
        return self.da * (self.tables.shape[0] - 1)

    def evaluate(self, eps, gamma, abar) -> np.ndarray:
        """The seven interpolated quantities at ``(eps, gamma, abar)`` arrays, ``(7, n)``."""
        e = np.atleast_1d(np.asarray(eps, float))
        g = np.atleast_1d(np.asarray(gamma, float))
        a = np.broadcast_to(np.asarray(abar, float), e.shape).astype(float)
        xi = -np.log1p(-np.minimum(e, 1.0 - 1e-15))
        return kernels.oil_map_interp_many(self.tables, xi, g, a, self.xi_max, self.da)


def tabulate_oil_map(width_ratio: float, numerics: BearingNumerics) -> OilMap:
    """Tabulate the oil's map of a bearing of ``B/D = width_ratio`` on the film grid of
    ``numerics``: the Reynolds solves of :func:`tabulate_map`, each unit film then read
    at every Barus layer (module docstring)."""
    nm = numerics
    film = BearingFilm(1.0, 2.0 * width_ratio, 1.0, 1.0, nm)
    n_xi, n_g = nm.map_eccentricity_points, nm.map_angle_points
    xi_max = -math.log1p(-nm.map_max_eccentricity)
    xis = np.linspace(0.0, xi_max, n_xi)
    alphas = np.linspace(0.0, math.pi, n_g + 1)
    half_eta = np.linspace(0.0, math.pi, n_g // 2 + 1)
    abars = ABAR_STEP * np.arange(ABAR_LAYERS)
    tabs = np.zeros((ABAR_LAYERS, 7, n_xi, n_g))
    areas = film.grid.areas
    wcos = np.ascontiguousarray(np.broadcast_to(2.0 * film.cos_nodes, areas.shape) * areas)
    wsin = np.ascontiguousarray(np.broadcast_to(2.0 * np.sin(film.theta), areas.shape) * areas)
    warm = None
    j = np.arange(n_g)
    src = np.where(j <= n_g // 2, j, n_g - j)
    sign = np.where(j <= n_g // 2, 1.0, -1.0)
    for i, xi in enumerate(xis):
        eps = 1.0 - math.exp(-xi)
        fields = np.empty((alphas.size, *film.grid.shape))
        hz_face = None
        for k, a in enumerate(alphas):
            pb, hz, sol, _ = film.solve(eps, math.cos(a), math.sin(a), warm)
            warm = sol
            fields[k] = sol.p
            hz_face = hz
        amps = kernels.oil_map_barus_amplitude(fields, wcos, wsin, abars)
        k_stretch = kernels.map_stretch(eps)
        for ll, abar in enumerate(abars):
            gam = np.empty(alphas.size)
            mag = np.empty(alphas.size)  # the load over the amplitude (|F| of a unit film)
            pmax = np.empty(alphas.size)  # the peak over the amplitude
            tq = np.empty(alphas.size)  # the pressure torque over the amplitude
            cou = np.empty(alphas.size)
            cou_full = np.empty(alphas.size)
            side = np.empty(alphas.size)
            for k, a in enumerate(alphas):
                q = fields[k]
                qmax = q.max()
                if ll == 0 or qmax <= 0.0:
                    pt, amp = q, 1.0  # the isoviscous film, unit amplitude
                else:
                    amp = amps[k, ll] / qmax  # s: alpha q = s Q
                    pt = _barus_ap(amp * q)  # the field of alpha p
                f = film.forces(pt)
                gam[k] = math.atan2(-f[1], -f[0])
                mag[k] = math.hypot(f[0], f[1]) / amp
                pmax[k] = float(pt.max()) / amp
                tq[k] = film.poiseuille_torque(pb, _Field(pt), hz_face) / amp
                # the Couette integrals and the side flow of the unit film: the shear
                # takes no pressure factor and the cavitated set is every layer's
                cou[k], side[k] = film.oil_integrals(q, eps, math.sin(a), 1.0, 1.0)
                cou_full[k] = film.oil_integrals(q, eps, math.sin(a), 1.0, 1.0, 0.0, False)[0]
            gam[0], gam[-1] = 0.0, math.pi
            gam = np.unwrap(gam)
            if not np.all(np.diff(gam) > 0.0):
                raise ConvergenceError(
                    f"oil map B/D = {width_ratio:.4g}: the load angle is not monotone in the "
                    f"squeeze direction at eccentricity ratio {eps:.4f}, Barus load {abar:g}"
                )
            half = _gamma_of_eta(half_eta, k_stretch)
            half[-1] = math.pi
            a_h = _cubic_monotone(gam, alphas, half)
            m_h = -np.log(_cubic_monotone(gam, mag, half))
            p_h = np.log(_cubic_monotone(gam, pmax, half)) + m_h
            t_h = _cubic_monotone(gam, tq, half) * np.exp(m_h)
            c_h = _cubic_monotone(gam, cou, half)
            f_h = _cubic_monotone(gam, cou_full, half)
            s_h = _cubic_monotone(gam, side, half) * np.exp(m_h)
            turn_h = a_h - half
            tabs[ll, 0, i] = m_h[src]
            tabs[ll, 1, i] = sign * turn_h[src]
            tabs[ll, 2, i] = p_h[src]
            tabs[ll, 3, i] = sign * t_h[src]
            tabs[ll, 4, i] = c_h[src]
            tabs[ll, 5, i] = s_h[src]
            tabs[ll, 6, i] = f_h[src]
    return OilMap(width_ratio, xi_max, ABAR_STEP, np.ascontiguousarray(tabs))


def _barus_ap(aq: np.ndarray) -> np.ndarray:
    """:func:`~solver.bearings.kernels.barus_ap` on an array."""
    hold = lube.BARUS_HOLD
    aq_hold = -math.expm1(-hold)
    inside = -np.log1p(-np.minimum(aq, aq_hold))
    return np.where(aq <= aq_hold, inside, hold + (aq - aq_hold) * math.exp(hold))


class _Field:
    """A pressure field where :func:`solver.lubrication.reynolds.friction` wants a
    solution (it reads ``p`` only)."""

    def __init__(self, p: np.ndarray) -> None:
        self.p = p


def tabulate_map(width_ratio: float, numerics: BearingNumerics) -> MobilityMap:
    """Tabulate the map of a bearing of ``B/D = width_ratio`` on the film grid of
    ``numerics`` (a :class:`~solver.bearings.BearingNumerics`): about
    ``n_xi * (n_gamma + 1)`` Reynolds solves."""
    nm = numerics
    film = BearingFilm(1.0, 2.0 * width_ratio, 1.0, 1.0, nm)
    n_xi, n_g = nm.map_eccentricity_points, nm.map_angle_points
    xi_max = -math.log1p(-nm.map_max_eccentricity)
    xis = np.linspace(0.0, xi_max, n_xi)
    n_a = n_g  # squeeze directions over the half turn
    alphas = np.linspace(0.0, math.pi, n_a + 1)
    half_eta = np.linspace(0.0, math.pi, n_g // 2 + 1)
    tabs = np.zeros((4, n_xi, n_g))
    warm = None
    for i, xi in enumerate(xis):
        eps = 1.0 - math.exp(-xi)
        gam = np.empty(n_a + 1)
        mag = np.empty(n_a + 1)
        pmax = np.empty(n_a + 1)
        tq = np.empty(n_a + 1)
        for k, a in enumerate(alphas):
            pb, hz, sol, f = film.solve(eps, math.cos(a), math.sin(a), warm)
            warm = sol
            gam[k] = math.atan2(-f[1], -f[0])
            mag[k] = math.hypot(f[0], f[1])
            pmax[k] = float(sol.p.max())
            tq[k] = film.poiseuille_torque(pb, sol, hz)
        gam[0], gam[-1] = 0.0, math.pi  # exact by symmetry
        gam = np.unwrap(gam)
        if not np.all(np.diff(gam) > 0.0):
            raise ConvergenceError(
                f"mobility map B/D = {width_ratio:.4g}: the load angle is not monotone in the "
                f"squeeze direction at eccentricity ratio {eps:.4f}"
            )
        # read the sweep back at the map's load angles (cubic in the monotone gamma)
        half = _gamma_of_eta(half_eta, kernels.map_stretch(eps))
        half[-1] = math.pi
        a_h = _cubic_monotone(gam, alphas, half)
        m_h = -np.log(_cubic_monotone(gam, mag, half))
        p_h = np.log(_cubic_monotone(gam, pmax, half)) + m_h
        t_h = _cubic_monotone(gam, tq, half) * np.exp(m_h)
        turn_h = a_h - half
        # mirror: gamma -> 2 pi - gamma flips the turn and the torque
        j = np.arange(n_g)
        src = np.where(j <= n_g // 2, j, n_g - j)
        sign = np.where(j <= n_g // 2, 1.0, -1.0)
        tabs[0, i] = m_h[src]
        tabs[1, i] = sign * turn_h[src]
        tabs[2, i] = p_h[src]
        tabs[3, i] = sign * t_h[src]
    return MobilityMap(width_ratio, xi_max, *[np.ascontiguousarray(t) for t in tabs])


def _gamma_of_eta(eta: np.ndarray, k: float) -> np.ndarray:
    return 2.0 * np.arctan2(k * np.sin(0.5 * eta), np.cos(0.5 * eta))


def _cubic_monotone(x: np.ndarray, y: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Monotone piecewise-cubic Hermite (PCHIP) interpolation of ``y(x)`` at ``at``:
    no overshoot between the sweep's samples, which crowd where ``gamma`` turns slowly."""
    from scipy.interpolate import PchipInterpolator

    return np.asarray(PchipInterpolator(x, y)(at))


def cache_dir(override: str | None = None) -> Path:
    """Where maps are cached: ``override``, else ``$DESAXE_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/desaxe``, else ``~/.cache/desaxe``; a ``mobility`` folder in it."""
    if override:
        base = Path(override)
    elif os.environ.get("DESAXE_CACHE_DIR"):
        base = Path(os.environ["DESAXE_CACHE_DIR"])
    elif os.environ.get("XDG_CACHE_HOME"):
        base = Path(os.environ["XDG_CACHE_HOME"]) / "desaxe"
    else:
        base = Path.home() / ".cache" / "desaxe"
    return base / "mobility"


def _key(width_ratio: float, nm: BearingNumerics, oil: tuple | None = None) -> str:
    spec: dict[str, object] = {
        "version": MAP_VERSION,
        "stretch": STRETCH_POWER,
        "width_ratio": round(float(width_ratio), 9),
        "grid": [nm.n_circumferential, nm.n_axial, nm.grid_stretch, nm.reynolds_rtol],
        "map": [nm.map_eccentricity_points, nm.map_angle_points, nm.map_max_eccentricity],
    }
    if oil is not None:
        spec["oil"] = list(oil)
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:16]


_MEMORY: dict[str, MobilityMap] = {}
_OIL_MEMORY: dict[str, OilMap] = {}


def oil_map(width_ratio: float, numerics: BearingNumerics) -> OilMap:
    """The oil's map for ``B/D = width_ratio`` (:class:`OilMap`): from memory, from the
    disk cache, or tabulated now and cached, as :func:`mobility_map`."""
    key = "oil-" + _key(width_ratio, numerics, oil=(OIL_MAP_VERSION, ABAR_STEP, ABAR_LAYERS))
    if key in _OIL_MEMORY:
        return _OIL_MEMORY[key]
    folder = cache_dir(numerics.cache_dir)
    path = folder / f"mobility-{key}.npz"
    om = None
    if path.is_file():
        try:
            with np.load(path) as z:
                om = OilMap(
                    float(z["width_ratio"]), float(z["xi_max"]), float(z["da"]), z["tables"]
                )
        except (OSError, KeyError, ValueError):
            om = None
    if om is None:
        om = tabulate_oil_map(width_ratio, numerics)
        _store_arrays(
            folder,
            path,
            width_ratio=om.width_ratio,
            xi_max=om.xi_max,
            da=om.da,
            tables=om.tables,
        )
    _OIL_MEMORY[key] = om
    return om


def mobility_map(width_ratio: float, numerics: BearingNumerics) -> MobilityMap:
    """The map for ``B/D = width_ratio``: from memory, from the disk cache, or
    tabulated now and cached (a cache that cannot be written is skipped)."""
    key = _key(width_ratio, numerics)
    if key in _MEMORY:
        return _MEMORY[key]
    folder = cache_dir(numerics.cache_dir)
    path = folder / f"mobility-{key}.npz"
    mm = None
    if path.is_file():
        try:
            with np.load(path) as z:
                mm = MobilityMap(
                    float(z["width_ratio"]),
                    float(z["xi_max"]),
                    z["log_m"],
                    z["turn"],
                    z["log_p"],
                    z["torque"],
                )
        except (OSError, KeyError, ValueError):
            mm = None
    if mm is None:
        mm = tabulate_map(width_ratio, numerics)
        _store(mm, folder, path)
    _MEMORY[key] = mm
    return mm


def _store(mm: MobilityMap, folder: Path, path: Path) -> None:
    """Write the map atomically (see :func:`_store_arrays`)."""
    _store_arrays(
        folder,
        path,
        width_ratio=mm.width_ratio,
        xi_max=mm.xi_max,
        log_m=mm.log_m,
        turn=mm.turn,
        log_p=mm.log_p,
        torque=mm.torque,
    )


def _store_arrays(folder: Path, path: Path, **arrays) -> None:
    """Write a map's arrays atomically (a temporary file renamed over the target, so
    that concurrent workers never read half a file); a cache that cannot be written is
    skipped: the map is then tabulated again by the next process."""
    tmp = None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".npz.tmp")
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, path)
        tmp = None
    except OSError:
        pass
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)


# --------------------------------------------------------------------------- #
# The orbit of one bearing
# --------------------------------------------------------------------------- #


def _substeps(duty: BearingDuty, sub: int) -> tuple[np.ndarray, np.ndarray]:
    """The crank angles of ``sub`` fixed steps per output step and the duty at them,
    ``(load_x, load_y, relative_speed, frame_speed, frame_acceleration)`` as rows
    (the duty's own values at one step per output step, else its periodic spline)."""
    n = duty.theta.size
    th = duty.theta[0] + duty.step / sub * np.arange(n * sub)
    if sub == 1:
        vals = np.column_stack(
            [
                duty.load_x,
                duty.load_y,
                duty.relative_speed,
                duty.frame_speed,
                duty.frame_acceleration,
            ]
        )
    else:
        vals = duty.spline()(th)
    return th, np.ascontiguousarray(vals.T)


def _orbit_error(
    name: str,
    bearing: Bearing,
    nm: BearingNumerics,
    th: np.ndarray,
    status: int,
    where: int,
    residual: float,
) -> ConvergenceError:
    """The error of an orbit kernel's non-zero ``status`` (1 film collapse, 2 a step
    that did not converge, else no repeated orbit) at step ``where``."""
    deg = math.degrees(th[(where + 1) % th.size])
    if status == 1:
        return collapse_error(name, deg, residual, bearing)
    if status == 2:
        return ConvergenceError(
            f"bearings: {name} mobility step at crank angle {deg % 720.0:.1f} deg did not converge"
        )
    return ConvergenceError(
        f"bearings: the {name} orbit did not repeat within {nm.max_cycles} cycles "
        f"(change over the last cycle {residual:.2e} > {nm.orbit_tol:.0e})"
    )


def mobility_orbit(
    name: str, bearing: Bearing, duty: BearingDuty, numerics: BearingNumerics
) -> BearingOrbit:
    """The periodic orbit of one bearing by the mobility method (see
    :func:`solver.bearings.solve_orbit`)."""
    t0 = time.perf_counter()
    nm = numerics
    mm = mobility_map(bearing.width_ratio, nm)
    tables = mm.tables()
    sub = nm.substeps
    n = duty.theta.size
    th, vals = _substeps(duty, sub)
    r, c, eta = bearing.radius, bearing.clearance, bearing.viscosity
    scale = c * c / (eta * r**4)
    dt = duty.step / sub / duty.omega
    cap = 0.5 * (nm.eccentricity_max + mm.eccentricity_max)
    e, de, cycles, residual, status, where = kernels.mobility_cycles(
        tables,
        mm.xi_max,
        scale,
        c,
        bearing.journal_mass,
        vals[0],
        vals[1],
        vals[2],
        vals[3],
        vals[4],
        dt,
        sub,
        nm.eccentricity_max,
        cap,
        nm.orbit_tol,
        nm.max_cycles,
        1e-11,
        50,
    )
    if status:
        raise _orbit_error(name, bearing, nm, th, status, where, residual)
    eps = np.hypot(e[:, 0], e[:, 1])
    psi = np.arctan2(e[:, 1], e[:, 0])
    wm = np.hypot(duty.load_x, duty.load_y)
    gamma = np.arctan2(duty.load_y, duty.load_x) - psi
    q = mm.evaluate(eps, gamma)
    p_max = wm / r**2 * np.exp(q[2])
    t_pois = c * wm * q[3]
    film = BearingFilm(r, bearing.width, c, eta, nm)
    return orbit_outputs(
        name,
        bearing,
        duty,
        film,
        e,
        de,
        p_max,
        t_pois,
        cycles,
        residual,
        n * sub,
        "mobility",
        time.perf_counter() - t0,
    )


def mobility_orbit_oil(
    name: str, bearing: Bearing, duty: BearingDuty, numerics: BearingNumerics, oil: FilmOil
) -> BearingOrbit:
    """The periodic orbit of one bearing by the mobility method with the engine's oil
    (``oil`` a :class:`solver.bearings.FilmOil`): the oil's map (:func:`oil_map`), one
    viscosity per step at the least film's Couette rate, the Barus layer of the load;
    the Couette torque with the cavitated arc's film fraction (the map's) times the
    full film's Cross-weighted viscosity, the side flow from the map."""
    t0 = time.perf_counter()
    nm = numerics
    om = oil_map(bearing.width_ratio, nm)
    sub = nm.substeps
    n = duty.theta.size
    th, vals = _substeps(duty, sub)
    r, c = bearing.radius, bearing.clearance
    wm = np.hypot(duty.load_x, duty.load_y)
    abar = oil.alpha * wm / r**2
    if float(abar.max(initial=0.0)) > om.abar_max:
        raise InputError(
            "oil.pressure_viscosity",
            oil.alpha,
            f"alpha |W| / R^2 <= {om.abar_max:g} in the {name} bearing",
            f"its peak load reaches {float(abar.max()):.3g}, beyond the oil map's Barus layers",
        )
    dt = duty.step / sub / duty.omega
    cap = 0.5 * (nm.eccentricity_max + om.eccentricity_max)
    args = (oil.eta0, oil.eta_inf, oil.rate_c, oil.exponent, float(oil.thinning), r, c, oil.alpha)
    e, de, cycles, residual, status, where = kernels.mobility_cycles_oil(
        om.tables, om.xi_max, om.da, args, c, bearing.journal_mass, vals[0], vals[1], vals[2],
        vals[3], vals[4], dt, sub, nm.eccentricity_max, cap, nm.orbit_tol, nm.max_cycles,
        1e-11, 50,
    )  # fmt: skip
    if status:
        raise _orbit_error(name, bearing, nm, th, status, where, residual)
    eps = np.hypot(e[:, 0], e[:, 1])
    psi = np.arctan2(e[:, 1], e[:, 0])
    gamma = np.arctan2(duty.load_y, duty.load_x) - psi
    q = om.evaluate(eps, gamma, abar)
    film = BearingFilm(r, bearing.width, c, oil.eta0, nm)
    w_abs = np.abs(duty.relative_speed)
    eta_film = oil.film_viscosity(w_abs, r, c, eps)
    eta_c = oil.couette_viscosity(w_abs, r, c, eps, film.cos_faces, film._dz)
    p_max = wm / r**2 * np.exp(q[kernels.MAP_LOG_P])
    t_pois = c * wm * q[kernels.MAP_TORQUE]
    if oil.film_fraction:
        c_int = r**2 / c * eta_c * q[kernels.MAP_COUETTE]
    else:  # the full film's integral is exact in eps
        c_int = eta_c * film.couette_integral(eps)
    side = wm * c**3 / (eta_film * r**2) * q[kernels.MAP_SIDE]
    return orbit_outputs(
        name,
        bearing,
        duty,
        film,
        e,
        de,
        p_max,
        t_pois,
        cycles,
        residual,
        n * sub,
        "mobility",
        time.perf_counter() - t0,
        (c_int, side),
    )
