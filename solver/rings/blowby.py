"""Blow-by through the ring pack: an orifice-volume labyrinth (docs/model.md §Blow-by).

The gas spaces of the ring pack are a chain: the cylinder above ring 1, the land
volume between rings ``k`` and ``k + 1`` (the land's annulus with the groove behind
the lower ring), the crankcase below the last ring. Each ring's end gap is an
orifice between its two neighbours; each land volume is isothermal at the
ring-pack gas temperature ``T`` (Namazian & Heywood 1982, SAE 820088, whose
crevice gas sits at the wall temperature), so its mass is ``p V / (R T)`` and

.. math:: \\frac{V_k}{R T} \\frac{dp_k}{dt} = \\dot m_k - \\dot m_{k+1}

with ``m_k`` the flow through ring ``k`` (positive towards the crankcase). The
orifice flow is compressible, isentropic to the throat, with a discharge
coefficient and choking (:func:`orifice_mass_flow`). The chain is integrated over
the cycle implicitly (backward Euler, Newton on the tridiagonal system of the land
pressures at each step) and whole cycles are repeated until the land pressures
repeat (:func:`solve_labyrinth`). Not modelled: the flow through the ring face
and the groove flanks when a ring lifts or flutters, and the gas cooling in the
gaps; the ring films do not change the gas flow, so the labyrinth is solved
before the films.

The numba kernels (the orifice with its derivatives, one cycle of the chain) are the
blow-by section of :mod:`solver.lubrication.kernels`; :func:`orifice_mass_flow` is the
vectorised reference of its orifice.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.components import ConvergenceError
from solver.params import InputError
from solver.rings import kernels

__all__ = [
    "LINEAR_BAND",
    "STANDARD_DENSITY",
    "Labyrinth",
    "orifice_mass_flow",
    "solve_labyrinth",
]

LINEAR_BAND = kernels.BLOWBY_LINEAR_BAND
"""Pressure ratios within this of 1 use a straight line to zero flow instead of the
isentropic law, whose slope is infinite at equal pressures (Newton needs a finite
Jacobian). The flow there is below 1.5 % of the choked flow."""

STANDARD_DENSITY = 1.0e5 / (287.05 * 293.15)
"""Density of the blow-by gas at 1 bar and 20 °C, air-like [kg/m^3]: the reference
of the volume flow ``RingsExtras.blowby_volume_flow``."""


def _psi_ref(r: np.ndarray, kappa: float) -> np.ndarray:
    """Dimensionless mass flux ``psi(r)`` of the orifice, ``r = p_down/p_up <= 1``."""
    r = np.asarray(r, float)
    rc = (2.0 / (kappa + 1.0)) ** (kappa / (kappa - 1.0))
    choked = math.sqrt(kappa) * (2.0 / (kappa + 1.0)) ** ((kappa + 1.0) / (2.0 * (kappa - 1.0)))

    def sub(x):
        k = 2.0 * kappa / (kappa - 1.0)
        return np.sqrt(np.maximum(k * (x ** (2.0 / kappa) - x ** ((kappa + 1.0) / kappa)), 0.0))

    edge = float(sub(1.0 - LINEAR_BAND))
    return np.where(
        r <= rc, choked, np.where(r >= 1.0 - LINEAR_BAND, edge * (1.0 - r) / LINEAR_BAND, sub(r))
    )


def orifice_mass_flow(
    p1, p2, area: float, cd: float, gas_constant: float, temperature: float, kappa: float
) -> np.ndarray:
    """Mass flow through a ring end gap from side 1 to side 2 [kg/s] (negative back).

    .. math::
        \\dot m = \\frac{C_d A p_u}{\\sqrt{R T}} \\psi(r), \\quad r = p_d/p_u, \\qquad
        \\psi = \\sqrt{\\tfrac{2\\kappa}{\\kappa - 1}(r^{2/\\kappa} - r^{(\\kappa+1)/\\kappa})}
        \\;(r > r_c), \\qquad
        \\psi = \\sqrt{\\kappa}\\,(\\tfrac{2}{\\kappa+1})^{\\frac{\\kappa+1}{2(\\kappa-1)}}
        \\;(r \\le r_c = (\\tfrac{2}{\\kappa+1})^{\\kappa/(\\kappa-1)})

    (isentropic nozzle to the throat, choked below the critical ratio; the
    upstream gas at ``T``, isothermal labyrinth). Within :data:`LINEAR_BAND` of
    ``r = 1`` the flux falls linearly to zero.

    Parameters
    ----------
    p1, p2 : array_like
        Pressures on the two sides [Pa], absolute
    area : float
        Flow area of the gap [m^2]
    cd : float
        Discharge coefficient [-]
    gas_constant : float
        Specific gas constant R [J/(kg K)]
    temperature : float
        Gas temperature T [K]
    kappa : float
        Ratio of specific heats [-]

    References
    ----------
    Namazian, M., Heywood, J. B., "Flow in the piston-cylinder-ring crevices of a
    spark-ignition engine", SAE 820088 (1982); any gas-dynamics text for the nozzle.
    """
    p1 = np.asarray(p1, float)
    p2 = np.asarray(p2, float)
    hi = np.maximum(p1, p2)
    lo = np.minimum(p1, p2)
    r = np.where(hi > 0.0, lo / np.where(hi > 0.0, hi, 1.0), 1.0)
    m = cd * area * hi / math.sqrt(gas_constant * temperature) * _psi_ref(r, kappa)
    return np.where(p1 >= p2, m, -m)


@dataclass(frozen=True)
class Labyrinth:
    """The periodic gas state of the ring pack over one cycle.

    pressures : land pressures ``(n_rings - 1, n_steps)`` [Pa], land ``k`` between
        rings ``k + 1`` and ``k + 2`` (1-based rings)
    flows : mass flow through each ring's gap ``(n_rings, n_steps)`` [kg/s],
        positive towards the crankcase; the last row is the blow-by
    cycles : cycles integrated until the trace repeated
    residual : largest change of a land pressure between the last two cycles over
        the largest cylinder pressure [-]
    """

    pressures: np.ndarray
    flows: np.ndarray
    cycles: int
    residual: float

    @property
    def blowby(self) -> np.ndarray:
        """Mass flow past the last ring into the crankcase [kg/s]."""
        return self.flows[-1]


def solve_labyrinth(
    p_top: np.ndarray,
    p_bottom: float,
    areas,
    volumes,
    dt: float,
    *,
    cd: float,
    gas_constant: float,
    temperature: float,
    kappa: float,
    tol: float = 1e-7,
    max_cycles: int = 200,
) -> Labyrinth:
    """Land pressures and gap flows over a periodic cycle.

    Parameters
    ----------
    p_top : ndarray
        Cylinder pressure above ring 1 at each step of one cycle [Pa]
    p_bottom : float
        Crankcase pressure below the last ring [Pa]
    areas : sequence of float
        Gap flow area of each ring, top first [m^2], ``>= 0``
    volumes : sequence of float
        Gas volume between consecutive rings [m^3], ``len(areas) - 1`` values ``> 0``
    dt : float
        Time step [s] (the crank step over the crank speed)
    cd, gas_constant, temperature, kappa : float
        Discharge coefficient [-], R [J/(kg K)], T [K], ratio of specific heats [-]
    tol : float
        Periodicity: stop when no land pressure changes between two cycles by more
        than ``tol`` times the peak cylinder pressure
    max_cycles : int
        Raise :class:`~solver.components.ConvergenceError` beyond this

    Backward Euler in time is first order but unconditionally stable and keeps
    every land pressure inside the range of its neighbours' (the flows increase
    monotonically with the pressure differences), so no step is too coarse for
    small volumes: they follow the quasi-steady chain of orifices.
    """
    p_top = np.ascontiguousarray(p_top, dtype=float)
    areas = np.ascontiguousarray(areas, dtype=float)
    volumes = np.ascontiguousarray(volumes, dtype=float)
    if areas.ndim != 1 or areas.size < 1:
        raise InputError("gap areas", areas.shape, "one per ring, >= 1 ring")
    if volumes.shape != (areas.size - 1,):
        raise InputError("land volumes", volumes.shape, f"({areas.size - 1},): one per land")
    if not np.all(np.isfinite(areas) & (areas >= 0.0)):
        raise InputError("gap areas", areas.tolist(), ">= 0 m^2")
    if not np.all(np.isfinite(volumes) & (volumes > 0.0)):
        raise InputError("land volumes", volumes.tolist(), "> 0 m^3")
    if not np.all(p_top > 0.0) or not p_bottom > 0.0:
        raise InputError("gas pressures", float(min(p_top.min(), p_bottom)), "> 0 Pa")
    for name, v in (("cd", cd), ("gas_constant", gas_constant), ("temperature", temperature)):
        if not (math.isfinite(v) and v > 0.0):
            raise InputError(name, v, "> 0")
    if not 1.0 < kappa < 2.0:
        raise InputError("kappa", kappa, "1 < kappa < 2")
    n = p_top.size
    m = volumes.size
    coef = cd * areas / math.sqrt(gas_constant * temperature)
    cap = volumes / (gas_constant * temperature)
    pressures = np.empty((m, n))
    flows = np.empty((areas.size, n))
    p0 = np.full(m, float(p_bottom))
    scale = float(p_top.max())
    prev = None
    residual = math.inf
    for cycle in range(1, max_cycles + 1):
        status, step = kernels.labyrinth_cycle(
            p_top, float(p_bottom), coef, cap, dt, kappa, p0, pressures, flows
        )
        if status:
            raise ConvergenceError(
                f"blow-by: the land pressures did not converge at step {step} of cycle {cycle}"
            )
        if m == 0:
            return Labyrinth(pressures, flows, cycle, 0.0)
        if prev is not None:
            residual = float(np.max(np.abs(pressures - prev))) / scale
            if residual <= tol:
                return Labyrinth(pressures.copy(), flows.copy(), cycle, residual)
        prev = pressures.copy()
        p0 = pressures[:, -1].copy()
    raise ConvergenceError(
        f"blow-by: the land pressures did not repeat within {max_cycles} cycles "
        f"(last change {residual:.2e} of the peak pressure)"
    )
