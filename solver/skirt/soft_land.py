"""A skirt land on a Winkler bed, quasi-static: how a local compliance changes the film
(docs/model.md §Local compliance, quasi-static).

The skirt's own film (:mod:`solver.skirt.model`) is rigid or gives in one mode per
land. This module answers the question that mode leaves open, what a *local*
compliance does (docs/validation.md, "A local compliance, quasi-static"): each node
of a land gives radially by the film's and the asperities' pressure on it over a
Winkler modulus ``k`` [Pa/m], uniform or growing towards the skirt's top (``bed``),

.. math:: h = h_{rigid} + (p + P_c(h))/k,

and the film is the steady smooth Reynolds film of that gap (no squeeze), cavitated
by the Reynolds conditions,

.. math:: p \\ge 0,\\quad G(p) \\ge 0,\\quad p\\,G(p) = 0,\\qquad
          G = \\nabla\\cdot\\Big(\\frac{U h}{2}\\,\\hat z
              - \\frac{h^3}{12\\eta}\\nabla p\\Big),

solved for the pressure with the gap's dependence on it, as one nonlinear
complementarity problem (a semi-smooth Newton method on ``min(p, G/s)``), not by a
fixed point on the gap: where the give is many times the film (a hoop stiffness of
``E t/R^2 ~ 1e11`` Pa/m against pressures of MPa), such an iteration's factor
``(dp/dh)/k`` is far above one. Each node's gap from its pressure is
:func:`solver.skirt.kernels.skirt_winkler_gaps`. :func:`carry_side_force` finds the
skirt's two eccentricities at which both lands carry a side force at the pin with no
moment about it, the quasi-static balance of paper Eq. 4 without the inertia, squeeze
and friction moments.

The rigid land is the same problem with ``k = inf``. The fluid terms hold the gap
above ``H_FLOOR`` roughness heights, as the skirt's film does. Couette flow through a
z-face takes the rigid gap at the face and the give of the node upstream (the give's
transport is convection dominated, a cell Peclet number ``U dz / (2 k h^3/12 eta)`` of
tens).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize as opt
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from solver.errors import ConvergenceError, InputError
from solver.lubrication import roughness as rough
from solver.lubrication.kernels import OK
from solver.skirt import kernels as kern
from solver.skirt.model import H_FLOOR, SkirtParams

__all__ = [
    "HOOP_STIFFNESS",
    "LandFilm",
    "SkirtBalance",
    "carry_side_force",
    "hoop_stiffness",
    "land_film",
]

_NEWTON_ITERATIONS = 80


def hoop_stiffness(modulus: float, wall: float, radius: float) -> float:
    """Winkler modulus of a thin ring under radial pressure, ``k = E t / R^2`` [Pa/m]
    (the membrane stiffness of a cylinder, Timoshenko & Woinowsky-Krieger §114): the
    stiff end of a skirt wall's local give, which also bends."""
    return modulus * wall / radius**2


HOOP_STIFFNESS = hoop_stiffness(70e9, 2.5e-3, 0.0755 / 2.0)
"""2.5 mm of aluminium (70 GPa) at the paper engine's bore: 1.2e11 Pa/m."""


@dataclass(frozen=True)
class LandFilm:
    """The steady film of one land at eccentricities ``e_top``, ``e_bottom`` [m].

    p : film pressure on the nodes [Pa], shape (nx, nz); h : the gap [m]
    load : the land's radial force on the skirt, ``sum (p + P_c) cos(th) dA`` [N]
    moment : its moment about the pin, ``sum (p + P_c) cos(th) (z - a) dA`` [N m]
    friction : the shear force on the skirt along the liner's motion [N]
    least_gap : the least gap [m]; peak_pressure : [Pa]; contact_load : the
        asperities' part of ``load`` [N]; newton : semi-smooth Newton iterations
    """

    p: np.ndarray
    h: np.ndarray
    load: float
    moment: float
    friction: float
    least_gap: float
    peak_pressure: float
    contact_load: float
    newton: int


class _LandGrid:
    """The thrust land's grid and rigid gap (the anti-thrust land is its mirror)."""

    def __init__(self, params: SkirtParams, nx: int, nz: int):
        g = params.geometry
        if nx < 5 or nz < 5:
            raise InputError("soft_land.grid", (nx, nz), ">= 5 nodes each way")
        self.params = params
        half = 0.5 * math.radians(g.arc_deg)
        self.th = np.linspace(-half, half, nx)
        self.z = np.linspace(0.0, g.length, nz)
        self.dx = g.radius * (self.th[1] - self.th[0])
        self.dz = float(self.z[1] - self.z[0])
        wx = np.full(nx, self.dx)
        wx[[0, -1]] *= 0.5
        wz = np.full(nz, self.dz)
        wz[[0, -1]] *= 0.5
        self.area = np.outer(wx, wz)
        self.cos = np.cos(self.th)[:, None]
        ovality = 0.25 * g.ovality * (1.0 - np.cos(2.0 * self.th))
        self.h_fixed = g.clearance + g.drop(self.z)[None, :] + ovality[:, None]
        self.arm = (self.z - g.pin_height)[None, :]
        self.shape = (nx, nz)
        self.free = np.zeros(self.shape, bool)
        self.free[1:-1, 1:-1] = True  # the land's edges are at ambient pressure
        self.eta = params.lubricant.viscosity
        asp = params.surfaces.asperities()
        self.asperities = asp
        self.kpc = asp.pressure_coefficient * asp.composite_modulus
        self.table = kern.skirt_gt_table()
        self.sigma = params.surfaces.sigma

    def moduli(self, stiffness: float, bed: str) -> np.ndarray | None:
        """The bed's modulus at each node [Pa/m]; None for a rigid land. ``uniform``:
        ``k`` everywhere; ``free_edge``: ``k (L/z)^2``, held below ``1e3 k`` at the
        top (the ring belt), which under a uniform pressure gives the shape ``(z/L)^2``
        of the one-mode land (docs/model.md §Skirt compliance)."""
        if bed not in ("uniform", "free_edge"):
            raise InputError("soft_land.bed", bed, "uniform | free_edge")
        if not stiffness > 0.0:
            raise InputError("soft_land.stiffness", stiffness, "> 0")
        if math.isinf(stiffness):
            return None
        if bed == "uniform":
            return np.full(self.shape, stiffness)
        s2 = np.maximum((self.z / self.params.geometry.length) ** 2, 1e-3)
        return np.broadcast_to(stiffness / s2, self.shape).copy()

    def rigid_gap(self, e_top: float, e_bottom: float) -> np.ndarray:
        """``h = C + f(z) + g(th) - e(z) cos th``, ``e`` linear from top to bottom."""
        s = self.z / self.params.geometry.length
        e = e_top * (1.0 - s) + e_bottom * s
        return self.h_fixed - e[None, :] * self.cos


def _gaps(land: _LandGrid, p: np.ndarray, hr: np.ndarray, k: np.ndarray | None):
    """Each node's gap and its slope ``dh/dp``: on a Winkler bed of moduli ``k`` (a
    node's each) the film's and the asperities' pressure both give, ``h = h_r + (p +
    P_c(h))/k`` (:func:`solver.skirt.kernels.skirt_winkler_gaps`); a rigid land's
    (``k`` None) gap is ``h_r``."""
    if k is None:
        return hr, np.zeros_like(hr)
    b = np.ascontiguousarray((hr + p / k).ravel())
    h, dhdp = np.empty_like(b), np.empty_like(b)
    kk = np.ascontiguousarray(k.ravel())
    if kern.skirt_winkler_gaps(land.table, land.kpc, land.sigma, kk, b, h, dhdp) != OK:
        raise ConvergenceError("soft land: a node's give did not settle in 200 steps")
    return h.reshape(hr.shape), dhdp.reshape(hr.shape)


def _outflow(land: _LandGrid, p: np.ndarray, hr: np.ndarray, k: np.ndarray | None, speed: float):
    """Net outflow ``G`` of every node's cell [m^3/s], its Jacobian and the nodes'
    gaps (``speed``: the liner's velocity along +z relative to the skirt). The fluid
    terms hold the gap above ``H_FLOOR`` roughness heights, as the skirt's film does."""
    n = p.size
    h, dh = _gaps(land, p, hr, k)
    give, floor = h - hr, H_FLOOR * land.sigma
    idx = np.arange(n).reshape(land.shape)
    g = np.zeros(n)
    rows: list[np.ndarray] = []
    cols: list[np.ndarray] = []
    vals: list[np.ndarray] = []

    def face(a: tuple, b: tuple, ratio: float, width: float, couette: bool):
        ia, ib = idx[a].ravel(), idx[b].ravel()
        pa, pb = p[a].ravel(), p[b].ravel()
        hf = 0.5 * (h[a] + h[b]).ravel()
        held = hf > floor
        hf = np.maximum(hf, floor)
        c = hf**3 / (12.0 * land.eta) * ratio
        dc = np.where(held, 1.5 * hf**2 / (12.0 * land.eta) * ratio, 0.0)  # per dh_a, dh_b
        q = c * (pa - pb)  # from a to b
        dq_a = c + dc * dh[a].ravel() * (pa - pb)
        dq_b = -c + dc * dh[b].ravel() * (pa - pb)
        if couette and speed != 0.0:
            up = a if speed > 0.0 else b
            hc = 0.5 * (hr[a] + hr[b]).ravel() + give[up].ravel()
            du = np.where(hc > floor, 0.5 * speed * width * dh[up].ravel(), 0.0)
            q = q + 0.5 * speed * width * np.maximum(hc, floor)
            if speed > 0.0:
                dq_a = dq_a + du
            else:
                dq_b = dq_b + du
        np.add.at(g, ia, q)
        np.add.at(g, ib, -q)
        for j, d in ((ia, dq_a), (ib, dq_b)):
            rows.extend([ia, ib])
            cols.extend([j, j])
            vals.extend([d, -d])

    sl = slice(None)
    face((slice(0, -1), sl), (slice(1, None), sl), land.dz / land.dx, land.dz, False)
    face((sl, slice(0, -1)), (sl, slice(1, None)), land.dx / land.dz, land.dx, True)
    jac = sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    )
    return g.reshape(land.shape), jac, h


def _solve(
    land: _LandGrid, hr: np.ndarray, k: np.ndarray | None, speed: float, p0: np.ndarray | None
):
    """The complementarity problem ``p >= 0, G >= 0, p G = 0`` on the free nodes by
    the semi-smooth Newton method on ``min(p, G / s)`` with a backtracking line search
    on its norm (``s``: a conductance scale, so both parts are pressures)."""
    free = land.free.ravel()
    h_scale = max(float(np.mean(np.abs(hr))), 1e-7)
    s = h_scale**3 / (12.0 * land.eta)
    p = np.zeros(land.shape) if p0 is None else np.maximum(p0, 0.0).copy()
    if p0 is None and k is not None:
        # a start that keeps every overlapped node open by a tenth of the clearance
        p = np.where(land.free, np.maximum(k * (0.1 * h_scale - hr), 0.0), 0.0)

    def merit(pv: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, sp.csr_matrix]:
        g, jac, _ = _outflow(land, pv, hr, k, speed)
        f = np.minimum(pv.ravel(), g.ravel() / s)[free]
        return float(np.linalg.norm(f)), f, g.ravel(), jac

    norm, f, g, jac = merit(p)
    for it in range(_NEWTON_ITERATIONS + 1):
        p_ref = max(float(p.max()), 1.0)
        # at least one step: from a warm start within the tolerance it takes the film
        # to round-off, so that differences of nearby states (the balance's Jacobian)
        # see the change of state and not the tolerance
        tol = 1e-9 * p_ref * math.sqrt(f.size)
        if norm <= tol and (it > 0 or norm == 0.0):
            return p, it
        if it == _NEWTON_ITERATIONS:
            break
        active = (p.ravel() <= g / s)[free]  # min takes p: the row is p itself
        j_free = jac[free][:, free].tocsr() / s
        eye = sp.identity(int(free.sum()), format="csr")
        rows_p = sp.diags(active.astype(float))
        rows_g = sp.diags((~active).astype(float))
        m = (rows_p @ eye + rows_g @ j_free).tocsc()
        try:
            step = -spla.spsolve(m, f)
        except RuntimeError as exc:  # a singular system: say so, never guess
            raise ConvergenceError(f"soft land: Newton system singular ({exc})") from exc
        if not np.all(np.isfinite(step)):
            raise ConvergenceError("soft land: Newton step not finite")
        t = 1.0
        while True:
            trial = p.copy()
            trial.ravel()[free] += t * step
            trial = np.maximum(trial, 0.0)
            n_trial, f_trial, g_trial, jac_trial = merit(trial)
            if n_trial < (1.0 - 1e-4 * t) * norm or n_trial <= tol:
                break
            t *= 0.5
            if t < 1e-6:
                raise ConvergenceError(
                    f"soft land: Newton stalled at a residual of {norm:.2e} Pa (peak "
                    f"{float(p.max()):.2e} Pa): no step along its direction lowers it"
                )
        p, norm, f, g, jac = trial, n_trial, f_trial, g_trial, jac_trial
    raise ConvergenceError(
        f"soft land: the film did not converge in {_NEWTON_ITERATIONS} Newton steps "
        f"(residual {norm:.2e} Pa against a peak of {p_ref:.2e} Pa)"
    )


def land_film(
    params: SkirtParams,
    e_top: float,
    e_bottom: float,
    speed: float,
    stiffness: float = math.inf,
    nx: int = 31,
    nz: int = 29,
    start: np.ndarray | None = None,
    bed: str = "uniform",
    _land: _LandGrid | None = None,
) -> LandFilm:
    """The thrust land's steady film at ``e_top``, ``e_bottom`` [m] (+ towards the
    land), the liner sliding at ``speed`` [m/s] past the skirt along +z (from the
    skirt's top to its bottom: the piston moving up), on a Winkler bed of
    ``stiffness`` [Pa/m] (``inf``: rigid) spread as ``bed`` (:meth:`_LandGrid.moduli`);
    ``start``: a pressure to start from."""
    if not (math.isfinite(speed)):
        raise InputError("soft_land.speed", speed, "finite")
    land = _land or _LandGrid(params, nx, nz)
    k = land.moduli(stiffness, bed)
    hr = land.rigid_gap(e_top, e_bottom)
    p, its = _solve(land, hr, k, speed, start)
    _, _, h = _outflow(land, p, hr, k, speed)
    pc = rough.asperity_pressure(h / land.sigma, land.asperities)
    weight = land.cos * land.area
    total = p + pc
    dpdz = np.gradient(p, land.dz, axis=1)
    h_fluid = np.maximum(h, H_FLOOR * land.sigma)
    tau = land.eta * speed / h_fluid - 0.5 * h_fluid * dpdz
    mu = params.surfaces.boundary_friction
    friction = float(np.sum(tau * land.area)) + math.copysign(
        mu * float(np.sum(pc * land.area)), speed
    )
    return LandFilm(
        p=p,
        h=h,
        load=float(np.sum(total * weight)),
        moment=float(np.sum(total * weight * land.arm)),
        friction=friction,
        least_gap=float(h.min()),
        peak_pressure=float(p.max()),
        contact_load=float(np.sum(pc * weight)),
        newton=its,
    )


@dataclass(frozen=True)
class SkirtBalance:
    """Both lands at the eccentricities ``e_top``, ``e_bottom`` [m] (+ towards thrust)
    that carry a side force at the pin with no moment about it; the anti-thrust
    land's film is the thrust land's at ``-e`` (mirror images)."""

    thrust: LandFilm
    anti_thrust: LandFilm
    e_top: float
    e_bottom: float

    @property
    def load(self) -> float:
        """Net radial force of the films on the skirt, + from the thrust land [N]."""
        return self.thrust.load - self.anti_thrust.load

    @property
    def friction(self) -> float:
        """Shear force of both lands on the skirt along the liner's motion [N]."""
        return self.thrust.friction + self.anti_thrust.friction

    @property
    def contact_load(self) -> float:
        """The asperities' load on both lands [N]."""
        return self.thrust.contact_load + self.anti_thrust.contact_load

    @property
    def least_gap(self) -> float:
        return min(self.thrust.least_gap, self.anti_thrust.least_gap)

    @property
    def peak_pressure(self) -> float:
        return max(self.thrust.peak_pressure, self.anti_thrust.peak_pressure)


def carry_side_force(
    params: SkirtParams,
    side_force: float,
    speed: float,
    stiffness: float = math.inf,
    nx: int = 31,
    nz: int = 29,
    start: tuple[float, float] | None = None,
    bed: str = "uniform",
) -> SkirtBalance:
    """The skirt's eccentricities at which its two lands carry ``side_force`` [N, +
    towards thrust] at the pin with no moment about it, and their films there
    (quasi-static; ``start``: eccentricities to start from)."""
    if not math.isfinite(side_force):
        raise InputError("soft_land.side_force", side_force, "finite")
    land = _LandGrid(params, nx, nz)
    c = params.geometry.clearance
    scale = max(abs(side_force), 1.0)
    cache: dict[int, np.ndarray | None] = {1: None, -1: None}

    def films(e_t: float, e_b: float) -> tuple[LandFilm, LandFilm]:
        out = []
        for side in (1, -1):
            try:
                film = land_film(
                    params, side * e_t, side * e_b, speed, stiffness, start=cache[side],
                    bed=bed, _land=land,
                )  # fmt: skip
            except ConvergenceError:
                # a start from a far state of the search can lead Newton astray
                film = land_film(
                    params, side * e_t, side * e_b, speed, stiffness, bed=bed, _land=land
                )
            cache[side] = film.p
            out.append(film)
        return out[0], out[1]

    def residual(x: np.ndarray) -> np.ndarray:
        thrust, anti = films(*(c * x))
        return np.array(
            [
                (thrust.load - anti.load - side_force) / scale,
                (thrust.moment - anti.moment) / (scale * params.geometry.length),
            ]
        )

    # the balance from each start in turn until one meets it (hybr's trust region
    # can leave for states whose film does not converge, or stall)
    sign = 1.0 if side_force >= 0.0 else -1.0
    starts = [
        (0.9 * sign, 0.9 * sign),
        (0.5 * sign, 0.5 * sign),
        (0.0, 0.0),
        (1.2 * sign, 0.8 * sign),
    ]
    if start is not None:
        starts.insert(0, (start[0] / c, start[1] / c))
    why = ""
    for x0 in starts:
        cache[1] = cache[-1] = None
        try:
            sol = opt.root(residual, np.array(x0), method="hybr", options={"xtol": 1e-10})
        except ConvergenceError as exc:
            why = str(exc)
            continue
        # judged by the balance itself: hybr can stall at its xtol with the balance met
        if np.max(np.abs(sol.fun)) <= 1e-6:
            break
        why = f"{sol.message.strip()}; residual {np.max(np.abs(sol.fun)):.1e}"
    else:
        raise ConvergenceError(
            f"soft land: no balance for {side_force:.1f} N at {speed:.2f} m/s from "
            f"{len(starts)} starts (the last: {' '.join(why.split())})"
        )
    e_t, e_b = c * sol.x
    thrust, anti = films(float(e_t), float(e_b))
    return SkirtBalance(thrust, anti, float(e_t), float(e_b))
