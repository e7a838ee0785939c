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
see :func:`_stretch`), ``ln|M|``, the turn ``alpha - gamma`` of the velocity from
the load, the peak pressure ``ln(p_max R^2/|W|)`` and the pressure-gradient torque
over ``c |W|``, each read back with periodic Catmull-Rom bicubic interpolation. It
is cached as ``.npz`` under the user cache directory (see :func:`cache_dir`), keyed
by everything it depends on, written atomically.

**The orbit** is stepped by fixed-step BDF2 on the duty's grid (``substeps`` per
output step), Newton on ``e`` with a difference Jacobian and the journal mass
implicit, in a compiled kernel; whole cycles until ``e`` at every output angle
repeats within ``orbit_tol``.

The ``@njit`` kernels are here, each with a plain-Python reference that a test
holds them to; STYLE asks for every kernel in :mod:`solver.lubrication.kernels`,
which is outside this module's remit: moving them there is a follow-up.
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
from numba import njit

from solver.components import ConvergenceError

MAP_VERSION = 2
"""Part of every map's cache key: bump it when the tabulation changes."""
STRETCH_POWER = 0.5
"""``k = tan(phi_s/2)^STRETCH_POWER`` of :func:`_stretch` (part of the cache key)."""

__all__ = [
    "MAP_VERSION",
    "MobilityMap",
    "cache_dir",
    "mobility_map",
    "mobility_orbit",
    "tabulate_map",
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
        return _interp_many(self.tables(), xi, g, self.xi_max)


# --------------------------------------------------------------------------- #
# Tabulation
# --------------------------------------------------------------------------- #


def tabulate_map(width_ratio: float, numerics) -> MobilityMap:
    """Tabulate the map of a bearing of ``B/D = width_ratio`` on the film grid of
    ``numerics`` (a :class:`~solver.bearings.BearingNumerics`): about
    ``n_xi * (n_gamma + 1)`` Reynolds solves."""
    from solver.bearings import BearingFilm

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
        half = _gamma_of_eta(half_eta, _stretch(eps))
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


@njit(cache=True, nogil=True, error_model="numpy")
def _stretch(eps):
    """``k`` of the map's angular coordinate ``eta``: ``tan(gamma/2) = k tan(eta/2)``.

    Towards the wall the load angle is squeezed into a few degrees either side of
    the line of centres (a radial squeeze needs the load almost along it), so the
    map's nodes crowd there: ``k = sqrt(tan(phi_s/2))`` with ``phi_s`` the short-bearing
    attitude angle, ``tan phi_s = pi sqrt(1 - eps^2) / (4 eps)``; 1 (uniform) at the
    centre, 0.31 at ``eps = 0.98`` (nodes 1.5 deg apart at ``gamma = 0``, 16 deg at pi).
    """
    e = min(max(eps, 0.0), 1.0)
    phi = math.atan2(math.pi * math.sqrt(1.0 - e * e), 4.0 * e)
    return math.tan(0.5 * phi) ** STRETCH_POWER


@njit(cache=True, nogil=True, error_model="numpy")
def _eta_of_gamma(gamma, k):
    g = gamma % (2.0 * math.pi)
    return 2.0 * math.atan2(math.sin(0.5 * g), k * math.cos(0.5 * g))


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


def _key(width_ratio: float, nm) -> str:
    spec = {
        "version": MAP_VERSION,
        "stretch": STRETCH_POWER,
        "width_ratio": round(float(width_ratio), 9),
        "grid": [nm.n_circumferential, nm.n_axial, nm.grid_stretch, nm.reynolds_rtol],
        "map": [nm.map_eccentricity_points, nm.map_angle_points, nm.map_max_eccentricity],
    }
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:16]


_MEMORY: dict[str, MobilityMap] = {}


def mobility_map(width_ratio: float, numerics) -> MobilityMap:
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
    """Write the map atomically (a temporary file renamed over the target, so that
    concurrent workers never read half a file); a cache that cannot be written is
    skipped: the map is then tabulated again by the next process."""
    tmp = None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".npz.tmp")
        with os.fdopen(fd, "wb") as fh:
            np.savez(
                fh,
                width_ratio=mm.width_ratio,
                xi_max=mm.xi_max,
                log_m=mm.log_m,
                turn=mm.turn,
                log_p=mm.log_p,
                torque=mm.torque,
            )
        os.replace(tmp, path)
        tmp = None
    except OSError:
        pass
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)


# --------------------------------------------------------------------------- #
# Kernels
# --------------------------------------------------------------------------- #


@njit(cache=True, nogil=True, error_model="numpy")
def _cr(t):
    """Catmull-Rom weights of the nodes -1, 0, 1, 2 at ``t`` in [0, 1]."""
    t2 = t * t
    t3 = t2 * t
    return (
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    )


@njit(cache=True, nogil=True, error_model="numpy")
def _stencil(xi, gamma, xi_max, n_xi, n_g):
    """Row, column and weights of the bicubic stencil at ``(xi, gamma)``."""
    x = min(max(xi, 0.0), xi_max)
    fx = x / xi_max * (n_xi - 1)
    i = min(int(fx), n_xi - 2)
    eps = 1.0 - math.exp(-x)
    fg = _eta_of_gamma(gamma, _stretch(eps)) / (2.0 * math.pi) * n_g
    j = int(fg)
    return i, j, _cr(fx - i), _cr(fg - j)


@njit(cache=True, nogil=True, error_model="numpy")
def _apply(tables, q, i, j, wx, wg):
    n_xi = tables.shape[1]
    n_g = tables.shape[2]
    out = 0.0
    for a in range(4):
        ii = i - 1 + a
        row = 0.0
        for b in range(4):
            jj = (j - 1 + b) % n_g
            if ii < 0:
                v = 2.0 * tables[q, 0, jj] - tables[q, 1, jj]
            elif ii >= n_xi:
                v = 2.0 * tables[q, n_xi - 1, jj] - tables[q, n_xi - 2, jj]
            else:
                v = tables[q, ii, jj]
            row += wg[b] * v
        out += wx[a] * row
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _interp(tables, q, xi, gamma, xi_max):
    """Catmull-Rom bicubic interpolation of ``tables[q]`` at ``(xi, gamma)``: the
    table is uniform in ``xi`` and in the stretched angle ``eta`` (:func:`_stretch`),
    periodic over ``[0, 2 pi)``; ``xi`` clamped to the table with linear ghost rows
    at both ends."""
    i, j, wx, wg = _stencil(xi, gamma, xi_max, tables.shape[1], tables.shape[2])
    return _apply(tables, q, i, j, wx, wg)


def _interp_ref(tables, q, xi, gamma, xi_max):
    """Reference of :func:`_interp`: the same Catmull-Rom weights, padded numpy tables."""
    tab = np.asarray(tables[q], float)
    pad = np.vstack([2 * tab[:1] - tab[1:2], tab, 2 * tab[-1:] - tab[-2:-1]])
    n_xi, n_g = tab.shape
    fx = min(max(xi, 0.0), xi_max) / xi_max * (n_xi - 1)
    i = min(int(fx), n_xi - 2)
    t = fx - i
    eps = 1.0 - math.exp(-min(max(xi, 0.0), xi_max))
    k = math.tan(0.5 * math.atan2(math.pi * math.sqrt(1 - eps * eps), 4 * eps)) ** STRETCH_POWER
    g = gamma % (2 * math.pi)
    fg = 2 * math.atan2(math.sin(g / 2), k * math.cos(g / 2)) / (2 * math.pi) * n_g
    j = int(fg)
    s = fg - j

    def w(x):
        return 0.5 * np.array(
            [-(x**3) + 2 * x**2 - x, 3 * x**3 - 5 * x**2 + 2, -3 * x**3 + 4 * x**2 + x, x**3 - x**2]
        )

    rows = pad[i : i + 4][:, [(j - 1 + b) % n_g for b in range(4)]]
    return float(w(t) @ rows @ w(s))


@njit(cache=True, nogil=True, error_model="numpy")
def _interp_many(tables, xi, gamma, xi_max):
    out = np.empty((tables.shape[0], xi.size))
    for k in range(xi.size):
        i, j, wx, wg = _stencil(xi[k], gamma[k], xi_max, tables.shape[1], tables.shape[2])
        for q in range(tables.shape[0]):
            out[q, k] = _apply(tables, q, i, j, wx, wg)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _velocity(tables, xi_max, scale, ex, ey, wx, wy, w_rel):
    """``de/dt`` [1/s] at ``e`` under the load ``(wx, wy)``: the mean surface speed's
    rotation plus the map's squeeze velocity, ``scale = c^2 / (eta R^4)``."""
    vx = -0.5 * w_rel * ey
    vy = 0.5 * w_rel * ex
    wm = math.hypot(wx, wy)
    if wm == 0.0:
        return vx, vy
    eps = math.hypot(ex, ey)
    psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
    phi = math.atan2(wy, wx)
    xi = -math.log1p(-min(eps, 1.0 - 1e-12))
    gamma = phi - psi
    i, j, cx, cg = _stencil(xi, gamma, xi_max, tables.shape[1], tables.shape[2])
    mag = scale * wm * math.exp(_apply(tables, 0, i, j, cx, cg))
    ang = phi + _apply(tables, 1, i, j, cx, cg)
    return vx + mag * math.cos(ang), vy + mag * math.sin(ang)


@njit(cache=True, nogil=True, error_model="numpy")
def _residual(tables, xi_max, p, ex, ey):
    """BDF residual ``(e - h_e)/bdt - de/dt(e, W - m c a(e))`` of one step, with the
    step's constants ``p = (scale, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd)``."""
    scale, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd = p
    edx = (ex - hx) / bdt
    edy = (ey - hy) / bdt
    ax = (edx - hdx) / bdt - 2.0 * om * edy - omd * ey - om * om * ex
    ay = (edy - hdy) / bdt + 2.0 * om * edx + omd * ex - om * om * ey
    vx, vy = _velocity(tables, xi_max, scale, ex, ey, wx - m * c * ax, wy - m * c * ay, w_rel)
    return edx - vx, edy - vy


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_cycles(tables, xi_max, scale, c, m, load_x, load_y, w_rel, om, omd, dt, substeps,
                    eps_max, cap, orbit_tol, max_cycles, newton_tol, max_newton):  # fmt: skip
    """Fixed-step BDF2 orbit from the centred journal, whole cycles until it repeats.

    The duty arrays hold one cycle on the step grid (``substeps`` steps per output
    point, the first at the cycle's start); ``dt`` is the step [s]. Each step is a
    chord Newton iteration (the difference Jacobian of the predictor, refreshed
    where the iteration contracts slowly). Returns ``(e, de/dt, cycles, residual,
    status, where)`` with ``e``, ``de/dt`` at the output points; ``status`` 0
    converged, 1 film collapse (``residual`` is then the eccentricity ratio
    reached), 2 Newton failure, 3 no repeat; ``where`` the step index of a failure.
    """
    n = load_x.size
    n_out = n // substeps
    e_out = np.zeros((n_out, 2))
    d_out = np.zeros((n_out, 2))
    prev = np.full((n_out, 2), np.inf)
    e0x = e0y = e1x = e1y = d0x = d0y = d1x = d1y = 0.0
    started = False
    residual = np.inf
    h = 1e-7
    for cycle in range(1, max_cycles + 1):
        for k in range(n):
            if k % substeps == 0:
                o = k // substeps
                e_out[o, 0] = e1x
                e_out[o, 1] = e1y
                d_out[o, 0] = d1x
                d_out[o, 1] = d1y
            kk = (k + 1) % n
            a1, a2, b = (4.0 / 3.0, -1.0 / 3.0, 2.0 / 3.0) if started else (1.0, 0.0, 1.0)
            hx = a1 * e1x + a2 * e0x
            hy = a1 * e1y + a2 * e0y
            p = (scale, c, m, hx, hy, a1 * d1x + a2 * d0x, a1 * d1y + a2 * d0y, b * dt,
                 load_x[kk], load_y[kk], w_rel[kk], om[kk], omd[kk])  # fmt: skip
            # predictor: linear extrapolation
            x = 2.0 * e1x - e0x if started else e1x
            y = 2.0 * e1y - e0y if started else e1y
            ok = False
            fresh = True
            last = np.inf
            i11 = i12 = i21 = i22 = 0.0
            for _ in range(max_newton):
                r = math.hypot(x, y)
                if r > cap:
                    x *= cap / r
                    y *= cap / r
                fx, fy = _residual(tables, xi_max, p, x, y)
                if fresh:
                    gx1, gy1 = _residual(tables, xi_max, p, x + h, y)
                    gx2, gy2 = _residual(tables, xi_max, p, x, y + h)
                    j11 = (gx1 - fx) / h
                    j21 = (gy1 - fy) / h
                    j12 = (gx2 - fx) / h
                    j22 = (gy2 - fy) / h
                    det = j11 * j22 - j12 * j21
                    if det == 0.0 or not math.isfinite(det):
                        break
                    i11, i12, i21, i22 = j22 / det, -j12 / det, -j21 / det, j11 / det
                    fresh = False
                dx = -(i11 * fx + i12 * fy)
                dy = -(i21 * fx + i22 * fy)
                x += dx
                y += dy
                size = math.hypot(dx, dy)
                if size < newton_tol:
                    ok = True
                    break
                fresh = size > 0.25 * last
                last = size
            if not ok:
                return e_out, d_out, cycle, residual, 2, k
            if math.hypot(x, y) > eps_max:
                return e_out, d_out, cycle, math.hypot(x, y), 1, k
            e0x, e0y, d0x, d0y = e1x, e1y, d1x, d1y
            d1x = (x - hx) / p[7]
            d1y = (y - hy) / p[7]
            e1x, e1y = x, y
            started = True
        residual = 0.0
        for o in range(n_out):
            residual = max(residual, abs(e_out[o, 0] - prev[o, 0]), abs(e_out[o, 1] - prev[o, 1]))
        if residual < orbit_tol:
            return e_out, d_out, cycle, residual, 0, 0
        prev[:, :] = e_out
    return e_out, d_out, max_cycles, residual, 3, 0


def mobility_cycles_ref(
    tables,
    xi_max,
    scale,
    c,
    m,
    load_x,
    load_y,
    w_rel,
    om,
    omd,
    dt,
    substeps,
    eps_max,
    cap,
    orbit_tol,
    max_cycles,
    newton_tol,
    max_newton,
):
    """Plain-Python reference of :func:`mobility_cycles` (same scheme, numpy Newton
    with the same difference Jacobian, :func:`_interp_ref`)."""

    def vel(ex, ey, wx, wy, wr):
        v = np.array([-0.5 * wr * ey, 0.5 * wr * ex])
        wm = math.hypot(wx, wy)
        if wm == 0.0:
            return v
        eps = math.hypot(ex, ey)
        psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
        phi = math.atan2(wy, wx)
        xi = -math.log1p(-min(eps, 1.0 - 1e-12))
        g = phi - psi
        mag = scale * wm * math.exp(_interp_ref(tables, 0, xi, g, xi_max))
        ang = phi + _interp_ref(tables, 1, xi, g, xi_max)
        return v + mag * np.array([math.cos(ang), math.sin(ang)])

    n = len(load_x)
    n_out = n // substeps
    e_out = np.zeros((n_out, 2))
    d_out = np.zeros((n_out, 2))
    prev = np.full((n_out, 2), np.inf)
    e0 = np.zeros(2)
    e1 = np.zeros(2)
    d0 = np.zeros(2)
    d1 = np.zeros(2)
    started = False
    residual = math.inf
    for cycle in range(1, max_cycles + 1):
        for k in range(n):
            if k % substeps == 0:
                e_out[k // substeps] = e1
                d_out[k // substeps] = d1
            kk = (k + 1) % n
            a1, a2, b = (4 / 3, -1 / 3, 2 / 3) if started else (1.0, 0.0, 1.0)
            he, hd, bdt = a1 * e1 + a2 * e0, a1 * d1 + a2 * d0, b * dt

            def res(e, he=he, hd=hd, bdt=bdt, kk=kk):
                ed = (e - he) / bdt
                a = (ed - hd) / bdt
                a = a + np.array(
                    [
                        -2 * om[kk] * ed[1] - omd[kk] * e[1] - om[kk] ** 2 * e[0],
                        2 * om[kk] * ed[0] + omd[kk] * e[0] - om[kk] ** 2 * e[1],
                    ]
                )
                w = np.array([load_x[kk], load_y[kk]]) - m * c * a
                return ed - vel(e[0], e[1], w[0], w[1], w_rel[kk])

            x = 2 * e1 - e0 if started else e1.copy()
            ok = False
            for _ in range(max_newton):
                r = math.hypot(*x)
                if r > cap:
                    x = x * cap / r
                f = res(x)
                dx1, dx2 = np.array([1e-7, 0.0]), np.array([0.0, 1e-7])
                jac = np.column_stack([(res(x + dx1) - f) / 1e-7, (res(x + dx2) - f) / 1e-7])
                dx = -np.linalg.solve(jac, f)
                x = x + dx
                if math.hypot(*dx) < newton_tol:
                    ok = True
                    break
            if not ok:
                return e_out, d_out, cycle, residual, 2, k
            if math.hypot(*x) > eps_max:
                return e_out, d_out, cycle, math.hypot(*x), 1, k
            e0, d0 = e1, d1
            d1 = (x - he) / bdt
            e1 = x
            started = True
        residual = float(np.max(np.abs(e_out - prev)))
        if residual < orbit_tol:
            return e_out, d_out, cycle, residual, 0, 0
        prev = e_out.copy()
    return e_out, d_out, max_cycles, residual, 3, 0


# --------------------------------------------------------------------------- #
# The orbit of one bearing
# --------------------------------------------------------------------------- #


def mobility_orbit(name: str, bearing, duty, numerics):
    """The periodic orbit of one bearing by the mobility method (see
    :func:`solver.bearings.solve_orbit`)."""
    from solver.bearings import BearingFilm, _collapse, _outputs

    t0 = time.perf_counter()
    nm = numerics
    mm = mobility_map(bearing.width_ratio, nm)
    tables = mm.tables()
    sub = nm.substeps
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
    vals = np.ascontiguousarray(vals.T)
    r, c, eta = bearing.radius, bearing.clearance, bearing.viscosity
    scale = c * c / (eta * r**4)
    dt = duty.step / sub / duty.omega
    cap = 0.5 * (nm.eccentricity_max + mm.eccentricity_max)
    e, de, cycles, residual, status, where = mobility_cycles(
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
        deg = math.degrees(th[(where + 1) % th.size])
        if status == 1:
            raise _collapse(name, deg, residual, bearing)
        if status == 2:
            raise ConvergenceError(
                f"bearings: {name} mobility step at crank angle "
                f"{deg % 720.0:.1f} deg did not converge"
            )
        raise ConvergenceError(
            f"bearings: the {name} orbit did not repeat within {nm.max_cycles} cycles "
            f"(change over the last cycle {residual:.2e} > {nm.orbit_tol:.0e})"
        )
    eps = np.hypot(e[:, 0], e[:, 1])
    psi = np.arctan2(e[:, 1], e[:, 0])
    wm = np.hypot(duty.load_x, duty.load_y)
    gamma = np.arctan2(duty.load_y, duty.load_x) - psi
    q = mm.evaluate(eps, gamma)
    p_max = wm / r**2 * np.exp(q[2])
    t_pois = c * wm * q[3]
    film = BearingFilm(r, bearing.width, c, eta, nm)
    return _outputs(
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
