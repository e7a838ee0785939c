"""The bearings' numba kernels, each beside its plain reference.

Booker's mobility method of :mod:`solver.bearings.mobility` (the map's interpolation,
the squeeze velocity it gives, the quasi-static orbit), the steady journal bearing of
:mod:`solver.bearings.journal` and the finite-difference film of
:mod:`solver.bearings.model` (the film, its stiffness and the Newton step of the FD
orbit). Each ``@njit(cache=True, nogil=True)`` kernel ``name`` has its plain
Python/numpy twin ``name_ref`` in its section, or names the reference it is held
against (the FD film's is :meth:`solver.bearings.film.BearingFilm.solve`, through
:mod:`solver.lubrication.reynolds`); ``tests/solver/bearings/test_kernels.py`` and
``tests/solver/bearings/test_journal.py`` hold each pair together.

The generic kernels (red-black PSOR, the oil's Cross law) and the status codes come
from :mod:`solver.lubrication.kernels`.

numba's cache keys each kernel on the source of this file alone: a change here
recompiles these kernels only, and a change to a generic kernel they call would not be
seen by their cache. :data:`GENERIC_SOURCE` holds a hash of the generic kernels' source in
this file, so that such a change makes ``tests/solver/test_kernel_caches.py`` fail until it
is updated here, which rebuilds this cache.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from solver.lubrication.kernels import OK, oil_cross, psor_rb

# re-exported: the status texts of the codes these kernels return
from solver.lubrication.kernels import STATUS_TEXT as STATUS_TEXT
from solver.lubrication.oil import BARUS_HOLD, cross

GENERIC_SOURCE = "bf062f87c7b5063f9b4aa519690f5821ce63c90772765042febb9b9e8aac39af"
"""sha256 of the source of the :mod:`solver.lubrication.kernels` kernels (and their
constants) that these kernels call, as ``tests/solver/test_kernel_caches.py`` computes
it: part of this file, so that a change there rebuilds this file's numba cache."""

# --- bearing mobility ---
#
# Booker's mobility method of solver.bearings.mobility: the map's stretched angle, its
# periodic Catmull-Rom bicubic interpolation, the squeeze velocity it gives and the
# fixed-step BDF2 orbit. Plain references: ``map_interp_ref`` (padded numpy tables)
# and ``mobility_cycles_ref`` (numpy Newton); tests/solver/bearings/test_kernels.py
# holds each pair together.

MAP_STRETCH_POWER = 0.5
"""``k = tan(phi_s/2)^MAP_STRETCH_POWER`` of :func:`map_stretch` (part of every
map's cache key, solver.bearings.mobility.STRETCH_POWER)."""
MAP_LOG_M, MAP_TURN, MAP_LOG_P, MAP_TORQUE, MAP_COUETTE, MAP_SIDE, MAP_COUETTE_FULL = range(7)
"""Tables of a mobility map, stacked in this order (solver.bearings.mobility.MobilityMap); the
oil's maps (solver.bearings.mobility.OilMap) add the Couette integrals with the film fraction
and of the full film, and the side flow."""


@njit(cache=True, nogil=True, error_model="numpy")
def map_stretch(eps):
    """``k`` of the map's angular coordinate ``eta``: ``tan(gamma/2) = k tan(eta/2)``.

    Towards the wall the load angle is squeezed into a few degrees either side of
    the line of centres (a radial squeeze needs the load almost along it), so the
    map's nodes crowd there: ``k = sqrt(tan(phi_s/2))`` with ``phi_s`` the short-bearing
    attitude angle, ``tan phi_s = pi sqrt(1 - eps^2) / (4 eps)``; 1 (uniform) at the
    centre, 0.31 at ``eps = 0.98`` (nodes 1.5 deg apart at ``gamma = 0``, 16 deg at pi).
    """
    e = min(max(eps, 0.0), 1.0)
    phi = math.atan2(math.pi * math.sqrt(1.0 - e * e), 4.0 * e)
    return math.tan(0.5 * phi) ** MAP_STRETCH_POWER


@njit(cache=True, nogil=True, error_model="numpy")
def map_eta_of_gamma(gamma, k):
    """The map's angle ``eta`` in ``[0, 2 pi)`` of the load angle ``gamma``:
    ``tan(gamma/2) = k tan(eta/2)`` (inverse: solver.bearings.mobility._gamma_of_eta)."""
    g = gamma % (2.0 * math.pi)
    return 2.0 * math.atan2(math.sin(0.5 * g), k * math.cos(0.5 * g))


@njit(cache=True, nogil=True, error_model="numpy")
def _map_cr(t):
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
def map_stencil(xi, gamma, xi_max, n_xi, n_g):
    """Row, column and weights of the bicubic stencil at ``(xi, gamma)``."""
    x = min(max(xi, 0.0), xi_max)
    fx = x / xi_max * (n_xi - 1)
    i = min(int(fx), n_xi - 2)
    eps = 1.0 - math.exp(-x)
    fg = map_eta_of_gamma(gamma, map_stretch(eps)) / (2.0 * math.pi) * n_g
    j = int(fg)
    return i, j, _map_cr(fx - i), _map_cr(fg - j)


@njit(cache=True, nogil=True, error_model="numpy")
def map_apply(tables, q, i, j, wx, wg):
    """The 4 x 4 stencil of :func:`map_stencil` on ``tables[q]``: periodic in the
    angle, linear ghost rows beyond both ends of ``xi``."""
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
def map_interp(tables, q, xi, gamma, xi_max):
    """Catmull-Rom bicubic interpolation of ``tables[q]`` at ``(xi, gamma)``: the
    table is uniform in ``xi`` and in the stretched angle ``eta`` (:func:`map_stretch`),
    periodic over ``[0, 2 pi)``; ``xi`` clamped to the table with linear ghost rows
    at both ends."""
    i, j, wx, wg = map_stencil(xi, gamma, xi_max, tables.shape[1], tables.shape[2])
    return map_apply(tables, q, i, j, wx, wg)


def map_interp_ref(tables, q, xi, gamma, xi_max):
    """Reference of :func:`map_interp`: the same Catmull-Rom weights, padded numpy tables."""
    tab = np.asarray(tables[q], float)
    pad = np.vstack([2 * tab[:1] - tab[1:2], tab, 2 * tab[-1:] - tab[-2:-1]])
    n_xi, n_g = tab.shape
    fx = min(max(xi, 0.0), xi_max) / xi_max * (n_xi - 1)
    i = min(int(fx), n_xi - 2)
    t = fx - i
    eps = 1.0 - math.exp(-min(max(xi, 0.0), xi_max))
    k = math.tan(0.5 * math.atan2(math.pi * math.sqrt(1 - eps * eps), 4 * eps)) ** MAP_STRETCH_POWER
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
def map_interp_many(tables, xi, gamma, xi_max):
    """Every table at each point ``(xi[k], gamma[k])``, ``(n_tables, n)``; one
    :func:`map_stencil` per point, as :func:`map_interp` each."""
    out = np.empty((tables.shape[0], xi.size))
    for k in range(xi.size):
        i, j, wx, wg = map_stencil(xi[k], gamma[k], xi_max, tables.shape[1], tables.shape[2])
        for q in range(tables.shape[0]):
            out[q, k] = map_apply(tables, q, i, j, wx, wg)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_velocity(tables, xi_max, scale, ex, ey, wx, wy, w_rel):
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
    i, j, cx, cg = map_stencil(xi, gamma, xi_max, tables.shape[1], tables.shape[2])
    mag = scale * wm * math.exp(map_apply(tables, MAP_LOG_M, i, j, cx, cg))
    ang = phi + map_apply(tables, MAP_TURN, i, j, cx, cg)
    return vx + mag * math.cos(ang), vy + mag * math.sin(ang)


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_residual(tables, xi_max, p, ex, ey):
    """BDF residual ``(e - h_e)/bdt - de/dt(e, W - m c a(e))`` of one step, with the
    step's constants ``p = (scale, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd)``."""
    scale, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd = p
    edx = (ex - hx) / bdt
    edy = (ey - hy) / bdt
    ax = (edx - hdx) / bdt - 2.0 * om * edy - omd * ey - om * om * ex
    ay = (edy - hdy) / bdt + 2.0 * om * edx + omd * ex - om * om * ey
    vx, vy = mobility_velocity(
        tables, xi_max, scale, ex, ey, wx - m * c * ax, wy - m * c * ay, w_rel
    )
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
    return _mobility_march(tables, np.zeros((1, 1, 1, 1)), xi_max, 0.0, _NO_OIL, False, scale, c,
                           m, load_x, load_y, w_rel, om, omd, dt, substeps, eps_max, cap,
                           orbit_tol, max_cycles, newton_tol, max_newton)  # fmt: skip


_NO_OIL = (0.0,) * 8
"""The oil argument of :func:`_mobility_march` on a fixed viscosity (not read)."""


@njit(cache=True, nogil=True, error_model="numpy")
def _march_residual(with_oil, tables, oil_tables, xi_max, da, oil, p, x, y):
    """The step residual of :func:`_mobility_march`: :func:`mobility_residual_oil` on the
    oil's layered map, else :func:`mobility_residual` on the fixed viscosity's."""
    if with_oil:
        return mobility_residual_oil(oil_tables, xi_max, da, oil, p, x, y)
    return mobility_residual(tables, xi_max, p, x, y)


@njit(cache=True, nogil=True, error_model="numpy")
def _mobility_march(tables, oil_tables, xi_max, da, oil, with_oil, scale, c, m, load_x, load_y,
                    w_rel, om, omd, dt, substeps, eps_max, cap, orbit_tol, max_cycles,
                    newton_tol, max_newton):  # fmt: skip
    """The fixed-step BDF2 march of :func:`mobility_cycles` and
    :func:`mobility_cycles_oil`, on the fixed viscosity's map ``tables`` with
    ``scale = c^2 / (eta R^4)`` or, ``with_oil``, on the oil's ``oil_tables`` (``da``,
    ``oil``; ``scale`` 0, the oil sets it per step); the other map is not read."""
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
                fx, fy = _march_residual(with_oil, tables, oil_tables, xi_max, da, oil, p, x, y)
                if fresh:
                    gx1, gy1 = _march_residual(with_oil, tables, oil_tables, xi_max, da, oil, p,
                                               x + h, y)  # fmt: skip
                    gx2, gy2 = _march_residual(with_oil, tables, oil_tables, xi_max, da, oil, p,
                                               x, y + h)  # fmt: skip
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
    with the same difference Jacobian, :func:`map_interp_ref`)."""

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
        mag = scale * wm * math.exp(map_interp_ref(tables, MAP_LOG_M, xi, g, xi_max))
        ang = phi + map_interp_ref(tables, MAP_TURN, xi, g, xi_max)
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


@njit(cache=True, nogil=True, error_model="numpy")
def _barus_load(field, qmax, a, wcos, wsin):
    """``|integral barus_ap(a q/q_max) (wcos, wsin)|`` of one unit film."""
    fr = 0.0
    ft = 0.0
    for i in range(field.shape[0]):
        for j in range(field.shape[1]):
            x = field[i, j]
            if x > 0.0:
                v = barus_ap(a * x / qmax)
                fr += v * wcos[i, j]
                ft += v * wsin[i, j]
    return math.hypot(fr, ft)


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_barus_amplitude(fields, wcos, wsin, abars):
    """The Barus amplitude of each unit film and load of the oil's map: for field
    ``fields[k]`` (``(n_dir, nx, nz)``, the dimensionless reduced pressure of a unit
    squeeze, peak ``Q_k``) and each ``abars[l] = alpha |W|/R^2 > 0``, the peak's
    ``a = alpha q_max`` with ``|integral barus_ap(a q/Q_k) (wcos, wsin)| = abars[l]``
    (:func:`barus_ap`; the load grows without bound in ``a``): bracketed by doubling,
    bisected to 1e-13. Returns ``(n_dir, n_abar)``. Reference:
    :func:`oil_map_barus_amplitude_ref`."""
    n_dir = fields.shape[0]
    out = np.zeros((n_dir, abars.size))
    for k in range(n_dir):
        field = fields[k]
        qmax = field.max()
        if qmax <= 0.0:
            continue
        for ll in range(abars.size):
            target = abars[ll]
            if target <= 0.0:
                continue
            lo = 0.0
            hi = 1.0
            while _barus_load(field, qmax, hi, wcos, wsin) < target:
                lo = hi
                hi *= 2.0
            for _ in range(200):
                if hi - lo <= 1e-13 * hi:
                    break
                mid = 0.5 * (lo + hi)
                if _barus_load(field, qmax, mid, wcos, wsin) < target:
                    lo = mid
                else:
                    hi = mid
            out[k, ll] = 0.5 * (lo + hi)
    return out


def oil_map_barus_amplitude_ref(fields, wcos, wsin, abars):
    """Reference of :func:`oil_map_barus_amplitude`: scipy's Brent root in ``a``, the
    held Barus law written out in numpy."""
    from scipy.optimize import brentq

    aq_hold = -math.expm1(-BARUS_HOLD)

    def ap(aq):
        return np.where(aq <= aq_hold, -np.log1p(-np.minimum(aq, aq_hold)),
                        BARUS_HOLD + (aq - aq_hold) * math.exp(BARUS_HOLD))  # fmt: skip

    out = np.zeros((fields.shape[0], len(abars)))
    for k, q in enumerate(fields):
        qmax = q.max()
        if qmax <= 0.0:
            continue
        x = np.where(q > 0.0, q / qmax, 0.0)

        def load(a, x=x):
            v = np.where(x > 0.0, ap(a * x), 0.0)
            return math.hypot(float(np.sum(v * wcos)), float(np.sum(v * wsin)))

        for ll, target in enumerate(abars):
            if target <= 0.0:
                continue
            hi = 1.0
            while load(hi) < target:
                hi *= 2.0
            out[k, ll] = brentq(lambda a, t=target: load(a) - t, 0.0, hi, xtol=1e-14)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_layer(abar, da, n_a):
    """Layers ``(i, i + 1)`` and the weight of the upper one at ``abar = alpha |W|/R^2``
    on layers ``da`` apart from 0; ``abar`` beyond the last layer is held there (the
    caller checks the reach, :class:`solver.bearings.mobility.OilMap`)."""
    if n_a == 1:
        return 0, 0, 0.0
    f = min(max(abar / da, 0.0), n_a - 1.0)
    i = min(int(f), n_a - 2)
    return i, i + 1, f - i


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_apply(tables, q, ia, ib, wa, i, j, wx, wg):
    """:func:`map_apply` of table ``q`` on the layered map ``tables`` ``(n_a, n_q, n_xi,
    n_g)``, linear between layers ``ia`` and ``ib`` (weight ``wa`` on ``ib``); one
    layer's value exactly when ``wa`` is 0."""
    va = map_apply(tables[ia], q, i, j, wx, wg)
    if wa == 0.0:
        return va
    return (1.0 - wa) * va + wa * map_apply(tables[ib], q, i, j, wx, wg)


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_interp_many(tables, xi, gamma, abar, xi_max, da):
    """Every table of the layered map at each point ``(xi[k], gamma[k], abar[k])``,
    ``(n_q, n)`` (:func:`map_interp_many` with the layers)."""
    nq = tables.shape[1]
    out = np.empty((nq, xi.size))
    for k in range(xi.size):
        i, j, wx, wg = map_stencil(xi[k], gamma[k], xi_max, tables.shape[2], tables.shape[3])
        ia, ib, wa = oil_map_layer(abar[k], da, tables.shape[0])
        for q in range(nq):
            out[q, k] = oil_map_apply(tables, q, ia, ib, wa, i, j, wx, wg)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def oil_film_viscosity(eta0, einf, rc, m, thin, w_abs, radius, clearance, eps):
    """The one viscosity of the mobility method's film: the Cross law at the Couette
    rate of the least film, ``|w_rel| R / (c (1 - eps))`` (``eta0`` without ``thin``)."""
    if not thin:
        return eta0
    h_min = clearance * (1.0 - min(eps, 0.999))
    return oil_cross(eta0, einf, w_abs * radius / h_min, rc, m)


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_velocity_oil(tables, xi_max, da, oil, ex, ey, wx, wy, w_rel):
    """:func:`mobility_velocity` with the engine's oil: the map's layer at ``abar =
    alpha |W| / R^2`` (Barus) and the scale ``c^2/(eta R^4)`` with the film's Cross
    viscosity at the least film (:func:`oil_film_viscosity`). ``oil = (eta0, einf,
    rc, m, thin, radius, clearance, alpha)``."""
    eta0, einf, rc, m, thin, radius, clearance, alpha = oil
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
    eta = oil_film_viscosity(eta0, einf, rc, m, thin > 0.0, abs(w_rel), radius, clearance, eps)
    scale = clearance * clearance / (eta * radius**4)
    i, j, cx, cg = map_stencil(xi, gamma, xi_max, tables.shape[2], tables.shape[3])
    ia, ib, wa = oil_map_layer(alpha * wm / (radius * radius), da, tables.shape[0])
    mag = scale * wm * math.exp(oil_map_apply(tables, MAP_LOG_M, ia, ib, wa, i, j, cx, cg))
    ang = phi + oil_map_apply(tables, MAP_TURN, ia, ib, wa, i, j, cx, cg)
    return vx + mag * math.cos(ang), vy + mag * math.sin(ang)


def mobility_velocity_oil_ref(tables, xi_max, da, oil, ex, ey, wx, wy, w_rel):
    """Reference of :func:`mobility_velocity_oil`: :func:`map_interp_ref` on the two
    layers, blended in numpy; the Cross law of solver.lubrication.oil."""
    eta0, einf, rc, m, thin, radius, clearance, alpha = oil
    v = np.array([-0.5 * w_rel * ey, 0.5 * w_rel * ex])
    wm = math.hypot(wx, wy)
    if wm == 0.0:
        return tuple(v)
    eps = math.hypot(ex, ey)
    psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
    phi = math.atan2(wy, wx)
    xi = -math.log1p(-min(eps, 1.0 - 1e-12))
    g = phi - psi
    eta = eta0
    if thin:
        eta = float(cross(eta0, einf, abs(w_rel) * radius / (clearance * (1 - min(eps, 0.999))),
                          rc, m))  # fmt: skip
    n_a = tables.shape[0]
    f = min(max(alpha * wm / radius**2 / da, 0.0), n_a - 1.0) if n_a > 1 else 0.0
    ia = min(int(f), max(n_a - 2, 0))
    wa = f - ia

    def read(q):
        va = map_interp_ref(tables[ia], q, xi, g, xi_max)
        if wa == 0.0:
            return va
        return (1 - wa) * va + wa * map_interp_ref(tables[ia + 1], q, xi, g, xi_max)

    mag = clearance**2 / (eta * radius**4) * wm * math.exp(read(MAP_LOG_M))
    ang = phi + read(MAP_TURN)
    return tuple(v + mag * np.array([math.cos(ang), math.sin(ang)]))


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_residual_oil(tables, xi_max, da, oil, p, ex, ey):
    """:func:`mobility_residual` with :func:`mobility_velocity_oil` (``p`` without its
    first entry, the scale, which the oil sets)."""
    _, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd = p
    edx = (ex - hx) / bdt
    edy = (ey - hy) / bdt
    ax = (edx - hdx) / bdt - 2.0 * om * edy - omd * ey - om * om * ex
    ay = (edy - hdy) / bdt + 2.0 * om * edx + omd * ex - om * om * ey
    vx, vy = mobility_velocity_oil(
        tables, xi_max, da, oil, ex, ey, wx - m * c * ax, wy - m * c * ay, w_rel
    )
    return edx - vx, edy - vy


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_cycles_oil(tables, xi_max, da, oil, c, m, load_x, load_y, w_rel, om, omd, dt,
                        substeps, eps_max, cap, orbit_tol, max_cycles, newton_tol,
                        max_newton):  # fmt: skip
    """:func:`mobility_cycles` with the engine's oil (:func:`mobility_velocity_oil`):
    the same fixed-step BDF2, chord Newton and cycle test (:func:`_mobility_march`); the
    same returns.
    Reference: :func:`mobility_cycles` itself, which it equals on a one-layer map
    without shear thinning (``tests/solver/bearings/test_kernels.py``)."""
    return _mobility_march(np.zeros((1, 1, 1)), tables, xi_max, da, oil, True, 0.0, c, m, load_x,
                           load_y, w_rel, om, omd, dt, substeps, eps_max, cap, orbit_tol,
                           max_cycles, newton_tol, max_newton)  # fmt: skip


# --- steady journal ---
#
# The steady journal bearing of solver.bearings.journal (POST /v1/bearings/steady):
# its full-width film on a uniform grid, ambient at both ends, periodic round the
# journal, the journal turning, assembled, solved by ``psor_rb`` and integrated in one
# call. Plain reference: the same film through solver.lubrication.reynolds
# (``journal_film``, ``solve``, ``load``, ``friction``, ``edge_flows(method="wall")``);
# tests/solver/bearings/test_journal.py holds the two together.


@njit(cache=True, nogil=True, error_model="numpy")
def _wall_flux(p, cx, wz, x, row, inward):
    """Wall flux out of the edge ``row`` (0 or nx - 1): ``-A dp/dn`` with the pressure's
    second-order one-sided slope on the non-uniform ``x`` (``_wall_slope``) and the
    conductance of each column (uniform in ``x``), integrated over the edge."""
    nz = p.shape[1]
    if row == 0:
        d1, d2 = x[1] - x[0], x[2] - x[1]
        i0, i1, i2 = 0, 1, 2
    else:
        n = x.shape[0]
        d1, d2 = x[n - 1] - x[n - 2], x[n - 2] - x[n - 3]
        i0, i1, i2 = n - 1, n - 2, n - 3
    c0 = -(2.0 * d1 + d2) / (d1 * (d1 + d2))
    c1 = (d1 + d2) / (d1 * d2)
    c2 = -d1 / (d2 * (d1 + d2))
    q = 0.0
    for j in range(nz):
        slope = inward * (c0 * p[i0, j] + c1 * p[i1, j] + c2 * p[i2, j])
        q += -cx[j] * slope * wz[j]
    return q


@njit(cache=True, nogil=True, error_model="numpy")
def journal_steady_film(
    eps, clearance, viscosity, radius, speed, x, wx, dx, cos_faces, cos_nodes, sin_nodes, wz,
    dz, p, omega, rtol, max_sweeps, check_every,
):  # fmt: skip
    """The steady journal's film at eccentricity ratio ``eps``, the journal turning at
    ``speed`` [rad/s]: ``h = c (1 + eps cos theta)`` exact on every face, conductances
    ``h^3/(12 eta)``, Couette content ``h``, ambient (0) at both axial ends, Reynolds
    cavitation at 0, by :func:`psor_rb` from the warm ``p`` (``(nx, nz)``, out: the
    solution). Returns ``(F_r, F_t, p_max, F_f, Q, omega, sweeps, error, status)``: the
    film force on the journal along and across the line of centres (``-integral p (cos,
    sin) dA``), the peak, the friction force on the journal surface against its
    motion (Couette over the full film plus ``integral (h/2) dp/dz dA``) and the side
    flow through both ends by the wall fluxes."""
    nx = wx.shape[0]
    nz = wz.shape[0]
    nk = nz // 2
    u = speed * radius
    k = 1.0 / (12.0 * viscosity)
    hz = np.empty(nz)
    cz = np.empty(nz)
    cx = np.empty(nz)
    for j in range(nz):
        hz[j] = clearance * (1.0 + eps * cos_faces[j])
        cz[j] = hz[j] ** 3 * k
        hn = clearance * (1.0 + eps * cos_nodes[j])
        cx[j] = hn**3 * k
    shape = (2, nx + 2, nk)
    axm = np.zeros(shape)
    axp = np.zeros(shape)
    azm = np.zeros(shape)
    azp = np.zeros(shape)
    iap = np.zeros(shape)
    b = np.zeros(shape)
    pk = np.zeros(shape)
    for i in range(nx):
        for j in range(nz):
            c = (i + j) % 2
            s = j // 2
            if i == 0 or i == nx - 1:  # the ends: prescribed ambient, uncoupled
                iap[c, i + 1, s] = 1.0
                continue
            xm = cx[j] * wz[j] / dx[i - 1]
            xp = cx[j] * wz[j] / dx[i]
            jm = (j - 1) % nz
            zm = cz[jm] * wx[i] / dz[jm]
            zp = cz[j] * wx[i] / dz[j]
            axm[c, i + 1, s] = xm
            axp[c, i + 1, s] = xp
            azm[c, i + 1, s] = zm
            azp[c, i + 1, s] = zp
            iap[c, i + 1, s] = 1.0 / (xm + xp + zm + zp)
            fe = 0.5 * u * hz[j] * wx[i]
            fw = 0.5 * u * hz[jm] * wx[i]
            b[c, i + 1, s] = -(fe - fw)
            pk[c, i + 1, s] = max(p[i, j], 0.0)
    sweeps, omega, rel, status = psor_rb(
        pk, axm, axp, azm, azp, iap, b, omega, True, rtol, 0.0, max_sweeps, check_every
    )
    f_r = 0.0
    f_t = 0.0
    p_max = -np.inf
    for i in range(nx):
        for j in range(nz):
            v = pk[(i + j) % 2, i + 1, j // 2]
            p[i, j] = v
            a = wx[i] * wz[j]
            f_r -= v * cos_nodes[j] * a
            f_t -= v * sin_nodes[j] * a
            p_max = max(p_max, v)
    fric = 0.0
    for i in range(nx):
        row = 0.0
        for j in range(nz):
            row += viscosity * u / hz[j] * dz[j] + 0.5 * hz[j] * (p[i, (j + 1) % nz] - p[i, j])
        fric += row * wx[i]
    q = -_wall_flux(p, cx, wz, x, 0, 1.0) + _wall_flux(p, cx, wz, x, nx - 1, -1.0)
    return f_r, f_t, p_max, fric, q, omega, sweeps, rel, status


# --- bearing film ---
#
# The finite-difference film of solver.bearings (FD method): the dynamically loaded
# journal's half-width film in the line-of-centres frame, assembled, solved by
# ``psor_rb`` and integrated in one call, so that a Newton iteration of the orbit
# costs the red-black sweeps and little else; and the Newton matrix the mobility map
# gives. Plain references: :meth:`solver.bearings.BearingFilm.solve` (the film
# through solver.lubrication.reynolds) and ``mobility_newton_parts_ref``;
# tests/solver/bearings/test_kernels.py holds each pair together.


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_solve(
    eps, u_r, u_t, clearance, viscosity, radius, cos_faces, cos_nodes, sin_nodes, wx, wz, dx,
    dz, p, omega, rtol, max_sweeps, check_every,
):  # fmt: skip
    """The film of :class:`solver.bearings.BearingFilm` at eccentricity ratio ``eps``
    and squeeze velocity ``(u_r, u_t)``: Reynolds cavitation at ambient (gauge 0),
    symmetry at the mid-plane ``x = 0``, ambient at the edge (the last ``x`` row),
    periodic round the journal.

    .. math:: \\nabla\\cdot\\Big(\\frac{h^3}{12\\eta}\\nabla p\\Big)
              = u_r\\cos\\theta + u_t\\sin\\theta, \\qquad h = c(1 + \\varepsilon\\cos\\theta)

    The 5-point finite volumes of :func:`solver.lubrication.reynolds._stencil_2d`
    (conductances ``h^3/(12 eta)`` on the faces times the face width over the node
    spacing), packed for :func:`psor_rb` as ``_pack`` does. ``p`` ``(nx, nz)`` is the
    warm start in and the solution out; ``omega`` the starting SOR factor. Returns
    ``(F_r, F_t, p_max, T_p, omega, sweeps, error, status)``: the film force on the
    journal along and across the line of centres (``integral p (cos, sin) dA`` over
    the whole width), the peak pressure, the pressure-gradient torque
    ``-2 R integral -(h/2) dp dx`` (the ``friction`` of the kernels with no sliding),
    and PSOR's figures. No motion, no pressure: zeros, ``omega`` nan.

    The fixed-viscosity case of :func:`bearing_film_solve_oil`.
    """
    out = bearing_film_solve_oil(
        eps, u_r, u_t, clearance, radius, viscosity, viscosity, 1.0, 1.0, False, 0.0, 0.0,
        False, cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, p, omega, rtol, max_sweeps,
        check_every,
    )  # fmt: skip
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7]


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_conductances(eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces,
                         cos_nodes):  # fmt: skip
    """The film's gaps and conductances: ``(hz, cz, cx, etaz)``, the gap and
    ``h^3/(12 eta)`` on the z-faces, ``h^3/(12 eta)`` at the nodes (the x-faces take
    their node's), and the viscosity on the z-faces: ``eta0``, or with ``thin`` the
    Cross law (:func:`oil_cross`) at the Couette rate ``|w_rel| R / h``."""
    nz = cos_faces.shape[0]
    hz = np.empty(nz)
    cz = np.empty(nz)
    cx = np.empty(nz)
    etaz = np.empty(nz)
    k = 1.0 / (12.0 * eta0)
    for j in range(nz):
        hz[j] = clearance * (1.0 + eps * cos_faces[j])
        hn = clearance * (1.0 + eps * cos_nodes[j])
        if thin:
            ef = oil_cross(eta0, einf, w_abs * radius / hz[j], rc, m)
            en = oil_cross(eta0, einf, w_abs * radius / hn, rc, m)
            etaz[j] = ef
            cz[j] = hz[j] ** 3 / (12.0 * ef)
            cx[j] = hn**3 / (12.0 * en)
        else:
            etaz[j] = eta0
            cz[j] = k * hz[j] ** 3
            cx[j] = k * hn**3
    return hz, cz, cx, etaz


_BARUS_AQ = -math.expm1(-BARUS_HOLD)
_BARUS_GAIN = math.exp(BARUS_HOLD)


@njit(cache=True, nogil=True, error_model="numpy")
def barus_ap(aq):
    """``alpha p`` of the reduced pressure ``alpha q`` (dimensionless) under Barus's law
    held beyond ``alpha p = BARUS_HOLD``: ``-ln(1 - alpha q)`` up to ``alpha q = 1 -
    exp(-BARUS_HOLD)``, then linear with the slope ``exp(BARUS_HOLD)``; the inverse of
    ``alpha q = integral_0^p alpha exp(-alpha min(p', p_L)) dp'``."""
    if aq <= _BARUS_AQ:
        return -math.log1p(-aq)
    return BARUS_HOLD + (aq - _BARUS_AQ) * _BARUS_GAIN


@njit(cache=True, nogil=True, error_model="numpy")
def barus_pressure(q, alpha):
    """The pressure from the reduced pressure ``q`` the film equation solves for (exact
    for ``eta = eta_s exp(alpha min(p, p_L))``, ``p_L = BARUS_HOLD/alpha``):
    :func:`barus_ap` over ``alpha``; ``q`` itself without piezoviscosity."""
    if alpha == 0.0:
        return q
    return barus_ap(alpha * q) / alpha


@njit(cache=True, nogil=True, error_model="numpy")
def barus_slope(q, alpha):
    """``dp/dq = exp(alpha min(p, p_L))`` at the reduced pressure ``q``."""
    if alpha == 0.0:
        return 1.0
    aq = alpha * q
    if aq <= _BARUS_AQ:
        return 1.0 / (1.0 - aq)
    return _BARUS_GAIN


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_fraction(p, hn, direction):
    """Film fraction of the cavitated zone, ``(nx, nz)``: per axial row, walking round
    the journal in the ``direction`` (+1, -1) of the oil's transport from a full-film
    node (``p > 0``), a cavitated node carries the Couette flow of the last full one,
    ``theta = min(1, h_r/h)``; full nodes 1. A row without any full node is a full
    film; the edge row (ambient, prescribed) takes the row inside it."""
    nx = p.shape[0]
    nz = p.shape[1]
    theta = np.ones((nx, nz))
    for i in range(nx - 1):
        js = -1
        for j in range(nz):
            if p[i, j] > 0.0:
                js = j
                break
        if js < 0:
            continue
        h_r = hn[js]
        for t in range(1, nz + 1):
            j = (js + direction * t) % nz
            if p[i, j] > 0.0:
                h_r = hn[j]
            else:
                theta[i, j] = min(1.0, h_r / hn[j])
    if nx >= 2:
        for j in range(nz):
            theta[nx - 1, j] = theta[nx - 2, j]
    return theta


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_solve_oil(
    eps, u_r, u_t, clearance, radius, eta0, einf, rc, m, thin, w_abs, alpha, frac, cos_faces,
    cos_nodes, sin_nodes, wx, wz, dx, dz, p, omega, rtol, max_sweeps, check_every,
):  # fmt: skip
    """:func:`bearing_film_solve` with the engine's oil: the viscosity on the faces by
    the Cross law at ``|w_rel| R/h`` (``thin``; ``w_abs = |w_rel|``), Barus
    piezoviscosity ``alpha`` by the reduced pressure (``p`` holds ``q``, the forces,
    the peak and the pressure torque take :func:`barus_pressure`), and the Couette
    integral ``C = integral theta eta_face / h dA`` over the whole width (the Couette
    torque is ``w_rel R^2 C``; the shear takes no pressure factor, see
    solver.lubrication.oil.barus) with the film fraction of the cavitated zone
    (``frac``; :func:`bearing_film_fraction`, transport along ``-sign(u_t)``) or the
    full film, and the side flow out of both edges ``Q`` [m^3/s].

    Returns ``(F_r, F_t, p_max, T_p, omega, sweeps, error, status, C, Q)``.
    """
    nx = wx.shape[0]
    nz = wz.shape[0]
    nk = nz // 2
    if u_r == 0.0 and u_t == 0.0:
        p[:, :] = 0.0
        hz, cz, cx, etaz = bearing_conductances(
            eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes
        )
        c0 = 0.0
        for i in range(nx):
            for j in range(nz):
                c0 += etaz[j] / hz[j] * dz[j] * wx[i]
        return 0.0, 0.0, 0.0, 0.0, np.nan, 0, 0.0, OK, 2.0 * c0, 0.0
    hz, cz, cx, etaz = bearing_conductances(
        eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes
    )
    shape = (2, nx + 2, nk)
    axm = np.zeros(shape)
    axp = np.zeros(shape)
    azm = np.zeros(shape)
    azp = np.zeros(shape)
    iap = np.zeros(shape)
    b = np.zeros(shape)
    pk = np.zeros(shape)
    for i in range(nx):
        for j in range(nz):
            c = (i + j) % 2
            s = j // 2
            if i == nx - 1:  # the edge: prescribed ambient, uncoupled
                iap[c, i + 1, s] = 1.0
                continue
            xm = cx[j] * wz[j] / dx[i - 1] if i > 0 else 0.0
            xp = cx[j] * wz[j] / dx[i]
            zm = cz[(j - 1) % nz] * wx[i] / dz[(j - 1) % nz]
            zp = cz[j] * wx[i] / dz[j]
            axm[c, i + 1, s] = xm
            axp[c, i + 1, s] = xp
            azm[c, i + 1, s] = zm
            azp[c, i + 1, s] = zp
            iap[c, i + 1, s] = 1.0 / (xm + xp + zm + zp)
            g = (u_r * cos_nodes[j] + u_t * sin_nodes[j]) * (wx[i] * wz[j])
            b[c, i + 1, s] = -g
            pk[c, i + 1, s] = max(p[i, j], 0.0)
    sweeps, omega, rel, status = psor_rb(
        pk, axm, axp, azm, azp, iap, b, omega, True, rtol, 0.0, max_sweeps, check_every
    )
    f_r = 0.0
    f_t = 0.0
    p_max = -np.inf
    pp = np.empty((nx, nz))  # the pressure (Barus's from the reduced one)
    for i in range(nx):
        for j in range(nz):
            v = pk[(i + j) % 2, i + 1, j // 2]
            p[i, j] = v
            pv = barus_pressure(v, alpha)
            pp[i, j] = pv
            a = wx[i] * wz[j]
            f_r += pv * (2.0 * cos_nodes[j]) * a
            f_t += pv * (2.0 * sin_nodes[j]) * a
            p_max = max(p_max, pv)
    strip = 0.0
    for i in range(nx):
        row = 0.0
        for j in range(nz):
            row += -0.5 * hz[j] * (pp[i, (j + 1) % nz] - pp[i, j])
        strip += row * wx[i]
    # the Couette integral and the side flow
    direction = -1 if u_t >= 0.0 else 1
    couette = 0.0
    if frac:
        hn = np.empty(nz)
        for j in range(nz):
            hn[j] = clearance * (1.0 + eps * cos_nodes[j])
        theta = bearing_film_fraction(p, hn, direction)
    else:
        theta = np.ones((nx, nz))
    for i in range(nx):
        for j in range(nz):
            th = theta[i, j] if direction > 0 else theta[i, (j + 1) % nz]
            couette += th * etaz[j] / hz[j] * dz[j] * wx[i]
    side = 0.0
    if nx >= 2:
        for j in range(nz):
            side += cx[j] * wz[j] / dx[nx - 2] * (p[nx - 2, j] - p[nx - 1, j])
    return (
        f_r, f_t, p_max, -2.0 * radius * strip, omega, sweeps, rel, status, 2.0 * couette,
        2.0 * side,
    )  # fmt: skip


@njit(cache=True, nogil=True, error_model="numpy")
def _newton_parts(ux, uy, dw, de, kmat, dfe):
    """The Newton matrix of :func:`mobility_newton_parts` and
    :func:`mobility_newton_parts_oil` from the map's squeeze velocities ``(ux, uy)`` at
    the load, the load moved by ``dw`` along each axis and the eccentricity ratio moved
    by ``de``: ``(ok, K, dF/d eps)`` into ``kmat`` and ``dfe``."""
    a11 = (ux[1] - ux[0]) / dw
    a21 = (uy[1] - uy[0]) / dw
    a12 = (ux[2] - ux[0]) / dw
    a22 = (uy[2] - uy[0]) / dw
    det = a11 * a22 - a12 * a21
    if det == 0.0 or not math.isfinite(det):
        return False, kmat, dfe
    i11, i12, i21, i22 = a22 / det, -a12 / det, -a21 / det, a11 / det
    kmat[0, 0], kmat[0, 1], kmat[1, 0], kmat[1, 1] = -i11, -i12, -i21, -i22
    gx = (ux[3] - ux[0]) / de
    gy = (uy[3] - uy[0]) / de
    dfe[0] = i11 * gx + i12 * gy
    dfe[1] = i21 * gx + i22 * gy
    return True, kmat, dfe


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_newton_parts(tables, xi_max, scale, eps_map_max, eps, f_r, f_t):
    """Newton matrix of the FD orbit from the mobility map of the same film, in the
    line-of-centres frame: the map gives ``u = g(W, eps)`` with ``W = -F``, so
    ``dF/du = -(dg/dW)^-1`` and ``dF/d eps = (dg/dW)^-1 dg/d eps`` (one-sided
    differences, ``1e-6 |W|`` and ``1e-6``). ``scale = c^3/(eta R^4)``. Returns
    ``(ok, K (2, 2), dF/d eps (2,))``; not ok without a load or with a singular
    ``dg/dW``. Reference: :func:`mobility_newton_parts_ref`."""
    kmat = np.zeros((2, 2))
    dfe = np.zeros(2)
    wx0 = -f_r
    wy0 = -f_t
    wm = math.hypot(wx0, wy0)
    if wm == 0.0:
        return False, kmat, dfe
    dw = 1e-6 * wm
    e3 = min(eps + 1e-6, eps_map_max)
    de = e3 - eps
    ux = np.empty(4)
    uy = np.empty(4)
    for n in range(4):
        wx = wx0 + (dw if n == 1 else 0.0)
        wy = wy0 + (dw if n == 2 else 0.0)
        e = e3 if n == 3 else eps
        xi = -math.log1p(-min(e, 1.0 - 1e-15))
        gam = math.atan2(wy, wx)
        i, j, cxw, cgw = map_stencil(xi, gam, xi_max, tables.shape[1], tables.shape[2])
        mag = scale * math.hypot(wx, wy) * math.exp(map_apply(tables, MAP_LOG_M, i, j, cxw, cgw))
        ang = gam + map_apply(tables, MAP_TURN, i, j, cxw, cgw)
        ux[n] = mag * math.cos(ang)
        uy[n] = mag * math.sin(ang)
    return _newton_parts(ux, uy, dw, de, kmat, dfe)


def mobility_newton_parts_ref(tables, xi_max, scale, eps_map_max, eps, f_r, f_t):
    """Reference of :func:`mobility_newton_parts`: the four map reads by
    :func:`map_interp_ref`, numpy's inverse."""
    w = -np.array([f_r, f_t])
    wm = math.hypot(w[0], w[1])
    if wm == 0.0:
        return False, np.zeros((2, 2)), np.zeros(2)
    dw = 1e-6 * wm
    ws = np.vstack([w, w + np.array([dw, 0.0]), w + np.array([0.0, dw]), w])
    es = [eps, eps, eps, min(eps + 1e-6, eps_map_max)]
    u = []
    for (wx, wy), e in zip(ws, es, strict=True):
        xi = -math.log1p(-min(e, 1.0 - 1e-15))
        gam = math.atan2(wy, wx)
        mag = (
            scale
            * math.hypot(wx, wy)
            * math.exp(map_interp_ref(tables, MAP_LOG_M, xi, gam, xi_max))
        )
        ang = gam + map_interp_ref(tables, MAP_TURN, xi, gam, xi_max)
        u.append([mag * math.cos(ang), mag * math.sin(ang)])
    u = np.array(u)
    inv = np.linalg.inv(np.column_stack([(u[1] - u[0]) / dw, (u[2] - u[0]) / dw]))
    return True, -inv, inv @ ((u[3] - u[0]) / (es[3] - eps))


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_newton_parts_oil(tables, da, xi_max, scale, eps_map_max, eps, f_r, f_t,
                              abar_per_load):  # fmt: skip
    """:func:`mobility_newton_parts` on a layered map (:func:`oil_map_apply`), each
    perturbed load reading its own layer ``abar = abar_per_load |W|``; on a one-layer
    map with ``abar_per_load`` 0 the same numbers."""
    kmat = np.zeros((2, 2))
    dfe = np.zeros(2)
    wx0 = -f_r
    wy0 = -f_t
    wm = math.hypot(wx0, wy0)
    if wm == 0.0:
        return False, kmat, dfe
    dw = 1e-6 * wm
    e3 = min(eps + 1e-6, eps_map_max)
    de = e3 - eps
    ux = np.empty(4)
    uy = np.empty(4)
    for n in range(4):
        wx = wx0 + (dw if n == 1 else 0.0)
        wy = wy0 + (dw if n == 2 else 0.0)
        e = e3 if n == 3 else eps
        xi = -math.log1p(-min(e, 1.0 - 1e-15))
        gam = math.atan2(wy, wx)
        w = math.hypot(wx, wy)
        i, j, cxw, cgw = map_stencil(xi, gam, xi_max, tables.shape[2], tables.shape[3])
        ia, ib, wa = oil_map_layer(abar_per_load * w, da, tables.shape[0])
        mag = scale * w * math.exp(oil_map_apply(tables, MAP_LOG_M, ia, ib, wa, i, j, cxw, cgw))
        ang = gam + oil_map_apply(tables, MAP_TURN, ia, ib, wa, i, j, cxw, cgw)
        ux[n] = mag * math.cos(ang)
        uy[n] = mag * math.sin(ang)
    return _newton_parts(ux, uy, dw, de, kmat, dfe)


@njit(cache=True, nogil=True, error_model="numpy")
def _dense_solve(a, b):
    """``a x = b`` for a small dense ``a`` and several columns ``b`` (Gaussian
    elimination with partial pivoting; ``a`` and ``b`` are overwritten)."""
    n = a.shape[0]
    m = b.shape[1]
    for c in range(n):
        piv = c
        for r in range(c + 1, n):
            if abs(a[r, c]) > abs(a[piv, c]):
                piv = r
        if piv != c:
            for q in range(n):
                a[c, q], a[piv, q] = a[piv, q], a[c, q]
            for q in range(m):
                b[c, q], b[piv, q] = b[piv, q], b[c, q]
        d = a[c, c]
        for r in range(c + 1, n):
            f = a[r, c] / d
            if f != 0.0:
                for q in range(c, n):
                    a[r, q] -= f * a[c, q]
                for q in range(m):
                    b[r, q] -= f * b[c, q]
    for c in range(n - 1, -1, -1):
        for q in range(m):
            s = b[c, q]
            for r in range(c + 1, n):
                s -= a[c, r] * b[r, q]
            b[c, q] = s / a[c, c]
    return b


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_stiffness(
    eps, clearance, viscosity, cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, cavitated
):  # fmt: skip
    """The fixed-viscosity case of :func:`bearing_film_stiffness_oil`."""
    ones = np.ones((wx.shape[0], wz.shape[0]))
    return bearing_film_stiffness_oil(
        eps, clearance, 1.0, viscosity, viscosity, 1.0, 1.0, False, 0.0, cos_faces,
        cos_nodes, sin_nodes, wx, wz, dx, dz, cavitated, ones,
    )  # fmt: skip


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_stiffness_oil(
    eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes, sin_nodes,
    wx, wz, dx, dz, cavitated, weight,
):  # fmt: skip
    """``dF/du`` (2 x 2) of the film of :func:`bearing_film_solve` on a fixed cavitated
    set (``(nx, nz)`` mask; the edge row is ambient): on that set the pressure is
    linear in the squeeze velocity, ``p = u_r P_r + u_t P_t`` with ``M P_k = -s_k dA``
    on the free nodes (``s = cos, sin``), and ``K[m, k] = integral P_k w_m dA`` with
    ``w = 2 (cos, sin)``, the superposition of
    :func:`solver.lubrication.reynolds.superpose` without finite differences.

    ``M`` is periodic block tridiagonal round the journal (one block of the
    ``nx - 1`` free rows per column); the last column is eliminated by its Schur
    complement after a block Thomas sweep over the others. Pinned nodes (edge,
    cavitated) are identity rows with their couplings dropped (their pressure is 0).
    Returns the 2 x 2 matrix; non-finite entries if ``M`` is singular.

    With the oil (:func:`bearing_film_solve_oil`) the conductances are the Cross law's
    (:func:`bearing_conductances`) and each node's response is weighted by ``weight``,
    ``dp/dq`` under Barus (:func:`barus_slope`; ones without).
    """
    nx = wx.shape[0]
    nz = wz.shape[0]
    nb = nx - 1
    _, cz, cx, _ = bearing_conductances(
        eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes
    )
    free = np.empty((nb, nz), dtype=np.bool_)
    for i in range(nb):
        for j in range(nz):
            free[i, j] = not cavitated[i, j]
    # blocks: D[j] (nb x nb), couplings to the previous and next column (diagonal)
    dia = np.zeros((nz, nb, nb))
    lo = np.zeros((nz, nb))  # -M[(i, j), (i, j - 1)]
    up = np.zeros((nz, nb))  # -M[(i, j), (i, j + 1)]
    rhs = np.zeros((nz, nb, 2))
    for j in range(nz):
        jm = (j - 1) % nz
        jp = (j + 1) % nz
        for i in range(nb):
            if not free[i, j]:
                dia[j, i, i] = 1.0
                continue
            xm = cx[j] * wz[j] / dx[i - 1] if i > 0 else 0.0
            xp = cx[j] * wz[j] / dx[i]
            zm = cz[jm] * wx[i] / dz[jm]
            zp = cz[j] * wx[i] / dz[j]
            dia[j, i, i] = xm + xp + zm + zp
            if i > 0 and free[i - 1, j]:
                dia[j, i, i - 1] = -xm
            if i < nb - 1 and free[i + 1, j]:
                dia[j, i, i + 1] = -xp
            if free[i, jm]:
                lo[j, i] = -zm
            if free[i, jp]:
                up[j, i] = -zp
            a = wx[i] * wz[j]
            rhs[j, i, 0] = -cos_nodes[j] * a
            rhs[j, i, 1] = -sin_nodes[j] * a
    # block Thomas on columns 0..nz-2 with two extra right sides per block column:
    # the coupling to the last column (B) and the loads
    n1 = nz - 1
    ncol = nb + 2
    dmod = np.empty((n1, nb, nb))
    y = np.zeros((n1, nb, ncol))  # (D'^-1) [B | r] per block after elimination
    sup = np.zeros((n1, nb, nb))  # D'^-1 U
    for j in range(n1):
        a = dia[j].copy()
        r = np.zeros((nb, nb + ncol))
        for i in range(nb):
            if j < n1 - 1:
                r[i, i] = up[j, i]  # U_j couples to column j + 1
            if j == 0:
                r[i, nb + i] += lo[0, i]  # row 0 couples to the last column
            if j == n1 - 1:
                r[i, nb + i] += up[j, i]  # row n1 - 1 couples to the last column
            r[i, 2 * nb] = rhs[j, i, 0]
            r[i, 2 * nb + 1] = rhs[j, i, 1]
        if j > 0:
            # subtract L_j (diag lo[j]) times the previous block's solution
            for i in range(nb):
                li = lo[j, i]
                if li != 0.0:
                    for q in range(nb):
                        a[i, q] -= li * sup[j - 1, i, q]
                    for q in range(ncol):
                        r[i, nb + q] -= li * y[j - 1, i, q]
        _dense_solve(a, r)
        dmod[j] = a
        for i in range(nb):
            for q in range(nb):
                sup[j, i, q] = r[i, q]
            for q in range(ncol):
                y[j, i, q] = r[i, nb + q]
    # back substitution: Y_j -= (D'^-1 U_j) Y_{j+1}
    for j in range(n1 - 2, -1, -1):
        for i in range(nb):
            for q in range(ncol):
                s = 0.0
                for t in range(nb):
                    s += sup[j, i, t] * y[j + 1, t, q]
                y[j, i, q] -= s
    # Schur complement of the last column: S = D_n - C Y_B, z = S^-1 (r_n - C Y_r)
    last = nz - 1
    s_mat = dia[last].copy()
    r_last = np.zeros((nb, 2))
    for i in range(nb):
        r_last[i, 0] = rhs[last, i, 0]
        r_last[i, 1] = rhs[last, i, 1]
        cu = up[last, i]  # couples to column 0
        cl = lo[last, i]  # couples to column n1 - 1
        for q in range(nb):
            s_mat[i, q] -= cu * y[0, i, q] + cl * y[n1 - 1, i, q]
        for q in range(2):
            r_last[i, q] -= cu * y[0, i, nb + q] + cl * y[n1 - 1, i, nb + q]
    zsol = _dense_solve(s_mat, r_last)
    kmat = np.zeros((2, 2))
    for j in range(nz):
        for i in range(nb):
            a = wx[i] * wz[j]
            for q in range(2):
                if j == last:
                    v = zsol[i, q]
                else:
                    v = y[j, i, nb + q]
                    for t in range(nb):
                        v -= y[j, i, t] * zsol[t, q]
                v = v * weight[i, j]
                kmat[0, q] += v * (2.0 * cos_nodes[j]) * a
                kmat[1, q] += v * (2.0 * sin_nodes[j]) * a
    return kmat


FD_STEP_STATE = 9
"""Length of the state vector of :func:`bearing_fd_step`: ``omega, k_eps, stale,
have_k, have_dk, solves, sweeps, error, film status``."""


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_fd_step(
    ex, ey, hex_, hey, hdx, hdy, bdt, lx, ly, w_rel, om, omd, mass, newton_tol, max_newton, cap,
    clearance, viscosity, radius, cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, rtol,
    max_sweeps, check_every, omega_start, p, state, kmat, dkmat, use_map, tables, xi_max,
    map_scale, eps_map_max,
):  # fmt: skip
    """One implicit BDF2 step of the FD orbit: Newton on ``e`` for
    ``F(e, u) + W - m c a(e) = 0`` with ``de/dt = (e - h_e)/bdt``, each residual one
    film (:func:`bearing_film_solve`), the Newton matrix from the mobility map
    (:func:`mobility_newton_parts`) or, where that stops contracting, from the
    superposition (:func:`bearing_film_stiffness`). Reference:
    :meth:`solver.bearings._FdStepper.step_ref` (the same iteration in numpy on the
    film of solver.lubrication.reynolds).

    ``(ex, ey)`` is the predictor, ``(hex_, hey)``, ``(hdx, hdy)`` the BDF history of
    ``e`` and ``de/dt``, ``(lx, ly)`` the load, ``w_rel, om, omd`` the relative speed
    and the shell frame's speed and acceleration. Carried from step to step: ``p``
    (the warm pressure), ``state`` (:data:`FD_STEP_STATE` values), ``kmat``, ``dkmat``
    (the superposition's ``dF/du`` and its ``eps`` derivative). Returns
    ``(status, e_x, e_y, de_x/dt, de_y/dt, p_max, T_p)``: status 0 converged, 1 Newton
    did not (the step is to be retried shorter), 2 a film solve failed (its status,
    sweeps and error in ``state[8], state[6], state[7]``).

    The fixed-viscosity case of :func:`bearing_fd_step_oil`.
    """
    out = bearing_fd_step_oil(
        ex, ey, hex_, hey, hdx, hdy, bdt, lx, ly, w_rel, om, omd, mass, newton_tol, max_newton,
        cap, clearance, radius, viscosity, viscosity, 1.0, 1.0, False, 0.0, False, cos_faces,
        cos_nodes, sin_nodes, wx, wz, dx, dz, rtol, max_sweeps, check_every, omega_start, p,
        state, kmat, dkmat, use_map,
        tables.reshape(1, tables.shape[0], tables.shape[1], tables.shape[2]), 1.0, xi_max,
        map_scale, eps_map_max,
    )  # fmt: skip
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6]


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_fd_step_oil(
    ex, ey, hex_, hey, hdx, hdy, bdt, lx, ly, w_rel, om, omd, mass, newton_tol, max_newton, cap,
    clearance, radius, eta0, einf, rc, m, thin, alpha, frac, cos_faces, cos_nodes, sin_nodes,
    wx, wz, dx, dz, rtol, max_sweeps, check_every, omega_start, p, state, kmat, dkmat, use_map,
    tables, da, xi_max, map_scale, eps_map_max,
):  # fmt: skip
    """One implicit BDF2 step of the FD orbit: Newton on ``e`` for
    ``F(e, u) + W - m c a(e) = 0`` with ``de/dt = (e - h_e)/bdt``, each residual one
    film (:func:`bearing_film_solve`), the Newton matrix from the mobility map
    (:func:`mobility_newton_parts`) or, where that stops contracting, from the
    superposition (:func:`bearing_film_stiffness`). Reference:
    :meth:`solver.bearings._FdStepper.step_ref` (the same iteration in numpy on the
    film of solver.lubrication.reynolds).

    ``(ex, ey)`` is the predictor, ``(hex_, hey)``, ``(hdx, hdy)`` the BDF history of
    ``e`` and ``de/dt``, ``(lx, ly)`` the load, ``w_rel, om, omd`` the relative speed
    and the shell frame's speed and acceleration. Carried from step to step: ``p``
    (the warm pressure), ``state`` (:data:`FD_STEP_STATE` values), ``kmat``, ``dkmat``
    (the superposition's ``dF/du`` and its ``eps`` derivative). Returns
    ``(status, e_x, e_y, de_x/dt, de_y/dt, p_max, T_p)``: status 0 converged, 1 Newton
    did not (the step is to be retried shorter), 2 a film solve failed (its status,
    sweeps and error in ``state[8], state[6], state[7]``).

    The oil as in :func:`bearing_film_solve_oil` (Cross ``thin``, Barus ``alpha``, the
    film fraction ``frac``); ``p`` then holds the reduced pressure. The Newton matrix
    from the layered map of :func:`oil_map_apply` (``tables`` ``(n_abar, 4+, n_xi,
    n_g)``, layers ``da`` apart in ``alpha |W| / R^2``) with ``map_scale =
    c^3/(eta0 R^4)`` scaled to the Cross viscosity at the least film; the
    superposition weighted by ``dp/dq`` (:func:`barus_slope`). Returns also the Couette
    integral ``C`` and the side flow ``Q`` of the accepted film: ``(status, e_x, e_y,
    de_x/dt, de_y/dt, p_max, T_p, C, Q)``.
    """
    w_abs = abs(w_rel)
    abar_per_load = alpha / (radius * radius)
    c = clearance
    a_acc = c * (1.0 / bdt**2 - om * om)  # d(acc)/de = [[a, -b], [b, a]]
    b_acc = c * (2.0 * om / bdt + omd)
    du_a = c / bdt  # d(U)/de = [[du_a, du_b], [-du_b, du_a]]
    du_b = 0.5 * c * w_rel
    last = np.inf
    for it in range(max_newton):
        edx = (ex - hex_) / bdt
        edy = (ey - hey) / bdt
        ux = c * (edx + 0.5 * w_rel * ey)
        uy = c * (edy - 0.5 * w_rel * ex)
        eps = math.hypot(ex, ey)
        psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
        cq = math.cos(psi)
        sq = math.sin(psi)
        u_r = cq * ux + sq * uy
        u_t = -sq * ux + cq * uy
        omega = state[0] if math.isfinite(state[0]) else omega_start
        fr, ft, p_max, t_p, omega, sweeps, rel, st, c_int, q_side = bearing_film_solve_oil(
            eps, u_r, u_t, clearance, radius, eta0, einf, rc, m, thin, w_abs, alpha, frac,
            cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, p, omega, rtol, max_sweeps,
            check_every,
        )  # fmt: skip
        state[0] = omega
        state[6] = sweeps
        state[7] = rel
        if st != OK:
            state[8] = st
            return 2, ex, ey, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        state[5] += 1.0
        fx = cq * fr - sq * ft
        fy = sq * fr + cq * ft
        accx = c * ((edx - hdx) / bdt - 2.0 * om * edy - omd * ey - om * om * ex)
        accy = c * ((edy - hdy) / bdt + 2.0 * om * edx + omd * ex - om * om * ey)
        rx = fx + lx - mass * accx
        ry = fy + ly - mass * accy
        ok = False
        if use_map and not (state[2] > 0.0 and it > 0):
            scale = map_scale
            if thin:
                h_min = clearance * (1.0 - min(eps, 0.999))
                scale = map_scale * eta0 / oil_cross(eta0, einf, w_abs * radius / h_min, rc, m)
            ok, k_loc, dfdeps = mobility_newton_parts_oil(
                tables, da, xi_max, scale, eps_map_max, eps, fr, ft, abar_per_load
            )
        if not ok:
            if it == 0 or state[2] > 0.0 or state[3] == 0.0:
                k_eps = state[1]
                drift = abs(eps - k_eps) > 0.05 * (1.0 - k_eps) + 0.01
                weight = np.ones(p.shape)
                if alpha > 0.0:
                    for i in range(p.shape[0]):
                        for j in range(p.shape[1]):
                            weight[i, j] = barus_slope(p[i, j], alpha)
                kk = bearing_film_stiffness_oil(
                    eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces,
                    cos_nodes, sin_nodes, wx, wz, dx, dz, p <= 0.0, weight,
                )  # fmt: skip
                kmat[:, :] = kk
                state[3] = 1.0
                if drift or it >= 2 or state[4] == 0.0:
                    d = 1e-5 * (1.0 - eps) + 1e-8
                    k2 = bearing_film_stiffness_oil(
                        eps + d, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces,
                        cos_nodes, sin_nodes, wx, wz, dx, dz, p <= 0.0, weight,
                    )  # fmt: skip
                    dkmat[:, :] = (k2 - kk) / d
                    state[4] = 1.0
                    state[1] = eps
            k_loc = kmat.copy()
            dfdeps = np.empty(2)
            dfdeps[0] = dkmat[0, 0] * u_r + dkmat[0, 1] * u_t
            dfdeps[1] = dkmat[1, 0] * u_r + dkmat[1, 1] * u_t
        state[2] = 0.0
        # k_s = q k_loc q^T, q = [[cq, -sq], [sq, cq]]
        t11 = cq * k_loc[0, 0] - sq * k_loc[1, 0]
        t12 = cq * k_loc[0, 1] - sq * k_loc[1, 1]
        t21 = sq * k_loc[0, 0] + cq * k_loc[1, 0]
        t22 = sq * k_loc[0, 1] + cq * k_loc[1, 1]
        s11 = t11 * cq - t12 * sq
        s12 = t11 * sq + t12 * cq
        s21 = t21 * cq - t22 * sq
        s22 = t21 * sq + t22 * cq
        # dF/de: the eps derivative along q[:, 0], the turn of the frame along q[:, 1]
        gx = cq * dfdeps[0] - sq * dfdeps[1]
        gy = sq * dfdeps[0] + cq * dfdeps[1]
        j11 = gx * cq
        j12 = gx * sq
        j21 = gy * cq
        j22 = gy * sq
        if eps > 1e-9:
            vx = -fy - (s11 * (-uy) + s12 * ux)  # z x F - k_s (z x U)
            vy = fx - (s21 * (-uy) + s22 * ux)
            j11 += vx * (-sq) / eps
            j12 += vx * cq / eps
            j21 += vy * (-sq) / eps
            j22 += vy * cq / eps
        j11 += s11 * du_a + s12 * (-du_b) - mass * a_acc
        j12 += s11 * du_b + s12 * du_a - mass * (-b_acc)
        j21 += s21 * du_a + s22 * (-du_b) - mass * b_acc
        j22 += s21 * du_b + s22 * du_a - mass * a_acc
        det = j11 * j22 - j12 * j21
        if det == 0.0 or not math.isfinite(det):
            break
        dex = -(j22 * rx - j12 * ry) / det
        dey = -(-j21 * rx + j11 * ry) / det
        nx_ = ex + dex
        ny_ = ey + dey
        n_new = math.hypot(nx_, ny_)
        if n_new > cap:
            f = max(0.0, cap - eps) / max(n_new - eps, 1e-300) * 0.9
            nx_ = ex + dex * f
            ny_ = ey + dey * f
        size = math.hypot(dex, dey)
        if size < newton_tol:
            return 0, nx_, ny_, (nx_ - hex_) / bdt, (ny_ - hey) / bdt, p_max, t_p, c_int, q_side
        # a Jacobian that no longer contracts fast is refreshed at the next iterate
        state[2] = 1.0 if size > 0.3 * last else 0.0
        last = size
        ex = nx_
        ey = ny_
    state[2] = 1.0
    return 1, ex, ey, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
