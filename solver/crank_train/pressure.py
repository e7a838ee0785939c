"""Cylinder pressure over one 720 deg cycle (docs/model.md §Cylinder pressure).

Two sources, both phased to the true firing TDC of the offset crank train:

* :class:`~solver.params.MeasuredPressure`: a user trace, angles with firing TDC at
  360 deg, resampled with a periodic cubic spline (scipy ``CubicSpline``).
* :class:`~solver.params.SyntheticPressure`: a single-zone model. In the closed
  cycle (IVC to EVO) the first law with a constant polytropic index ``n`` and the
  apparent heat release ``Q`` integrates exactly as

  .. math:: d(p V^n) = (n - 1) V^{n-1} dQ, \\qquad
            Q(\\phi) = Q_f \\left[1 - e^{-a ((\\phi - \\phi_0)/\\Delta\\phi)^{m+1}}\\right]

  (Wiebe 1970; Heywood, *Internal Combustion Engine Fundamentals*, 2nd ed., §9.2).
  The open cycle is a cosine blow-down from EVO to exhaust pressure, the exhaust
  stroke at exhaust pressure, a cosine blend to intake pressure across the
  gas-exchange TDC and the intake stroke at intake pressure: continuous and periodic.
  The pressure is affine in the fuel energy ``Q_f``, so an IMEP target is met
  exactly and a peak target by a bracketed root search.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from solver.crank_train.kinematics import CrankGeometry, cylinder_volume, kinematics
from solver.params import (
    Combustion,
    FuelEnergy,
    ImepTarget,
    InputError,
    MeasuredPressure,
    PeakTarget,
    PressureSource,
    SyntheticPressure,
)

FINE_STEP_DEG = 0.1
"""Step of the internal grid of the synthetic model [deg]."""
OVERLAP_DEG = 10.0
"""Half width of the exhaust-to-intake blend around the gas-exchange TDC [deg]."""


T = "operating_point.pressure"
"""The solver path of the pressure source, in :class:`solver.params.OperatingPoint`."""


@dataclass(frozen=True)
class PressureTrace:
    """Absolute cylinder pressure ``p`` [Pa] over the crank angles asked for, and
    figures of the trace: ``peak_pressure`` [Pa], ``peak_deg_atdc``, ``imep`` [Pa]
    (net, over the whole cycle), ``fuel_energy`` [J] (synthetic only)."""

    p: np.ndarray
    info: dict[str, float] = field(default_factory=dict)


def cylinder_pressure(
    source: PressureSource, geom: CrankGeometry, theta: np.ndarray
) -> PressureTrace:
    """Pressure at crank angles ``theta`` [rad, 0..4 pi] for either source."""
    theta_deg = np.degrees(np.asarray(theta, dtype=float))
    # angle from the true firing TDC, in [-360, 360)
    phi = np.mod(theta_deg - 360.0 - math.degrees(geom.tdc) + 360.0, 720.0) - 360.0
    if isinstance(source, MeasuredPressure):
        p = measured_spline(source)(phi + 360.0)
        if np.any(p <= 0.0):
            raise InputError(
                "operating_point.pressure.pressure",
                float(p.min()),
                "> 0",
                "the spline of the trace "
                "goes below zero: give more points where the pressure changes fast",
            )
        info: dict[str, float] = {}
    else:
        fine_phi, fine_p, info = synthetic_cycle(source, geom)
        p = np.interp(phi, fine_phi, fine_p)
    info.update(_figures(phi, p, geom))
    return PressureTrace(p=p, info=info)


def measured_spline(trace: MeasuredPressure) -> CubicSpline:
    """Periodic cubic spline through a measured trace; angles with firing TDC at 360."""
    deg = np.asarray(trace.crank_deg, dtype=float)
    p = np.asarray(trace.pressure, dtype=float)
    if deg.shape != p.shape or deg.ndim != 1:
        raise InputError(T, f"{deg.size} angles, {p.size} pressures", "equal lengths")
    if deg.size < 8:
        raise InputError(f"{T}.crank_deg", deg.size, ">= 8 points")
    if not np.all(np.isfinite(deg)) or not np.all(np.isfinite(p)):
        raise InputError(T, "NaN or infinity", "finite numbers")
    if np.any(np.diff(deg) <= 0.0):
        i = int(np.argmax(np.diff(deg) <= 0.0))
        raise InputError(
            f"{T}.crank_deg", float(deg[i + 1]), f"> {deg[i]}", "angles must strictly increase"
        )
    if deg[0] < 0.0 or deg[-1] > 720.0:
        raise InputError(f"{T}.crank_deg", [float(deg[0]), float(deg[-1])], "within [0, 720]")
    if np.any(p <= 0.0):
        raise InputError(f"{T}.pressure", float(p.min()), "> 0 (absolute pressure)", unit="Pa")
    span = deg[-1] - deg[0]
    if span > 720.0 - 1e-9:
        # both ends given: they are the same instant of the cycle
        if abs(p[-1] - p[0]) > 1e-3 * max(p[0], p[-1]):
            raise InputError(
                f"{T}.pressure",
                [float(p[0]), float(p[-1])],
                "equal at 0 and 720 deg",
                "the trace must be periodic",
            )
        deg, p = deg[:-1], p[:-1]
    gap = deg[0] + 720.0 - deg[-1]
    if np.max(np.append(np.diff(deg), gap)) > 30.0:
        raise InputError(
            f"{T}.crank_deg", float(gap), "gaps <= 30 deg", "the trace must cover the cycle"
        )
    return CubicSpline(
        np.append(deg, deg[0] + 720.0),
        np.append(p, p[0]),
        bc_type="periodic",
        extrapolate="periodic",
    )


def synthetic_cycle(
    source: SyntheticPressure, geom: CrankGeometry
) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
    """The synthetic cycle on the fine grid: angles from firing TDC [deg], ``p`` [Pa]."""
    comb = source.combustion
    _check_combustion(comb)
    target = source.target
    if isinstance(target, PeakTarget) and target.peak_deg_atdc is not None:
        comb = _phase_for_peak_angle(comb, geom, target)
    phi, p_motored, p_unit = _affine_cycle(comb, geom)
    if isinstance(target, FuelEnergy):
        q = target.energy
    elif isinstance(target, ImepTarget):
        vol = _volume(geom, phi)
        imep_m = _imep(p_motored, vol, geom)
        imep_u = _imep(p_unit, vol, geom)
        q = (target.imep - imep_m) / imep_u
    else:
        q = _energy_for_peak(p_motored, p_unit, target.peak_pressure)
    if q < 0.0:
        raise InputError(
            *_target_path(target),
            "above the motored cycle",
            "the target is below what the engine reaches without combustion",
        )
    info = {"fuel_energy": q, "start_deg_atdc": comb.start_deg, "duration_deg": comb.duration_deg}
    return phi, p_motored + q * p_unit, info


def wiebe_fraction(phi: np.ndarray, comb: Combustion) -> np.ndarray:
    """Mass fraction burned, ``1 - exp(-a x^(m+1))`` with ``x = (phi - phi0)/dphi``."""
    x = np.clip((np.asarray(phi) - comb.start_deg) / comb.duration_deg, 0.0, None)
    return 1.0 - np.exp(-comb.wiebe_a * x ** (comb.wiebe_m + 1.0))


def _volume(geom: CrankGeometry, phi: np.ndarray) -> np.ndarray:
    theta = np.radians(phi + 360.0) + geom.tdc
    return cylinder_volume(geom, kinematics(geom, theta, 1.0).Y)


def _affine_cycle(
    comb: Combustion, geom: CrankGeometry
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``p = p_motored + Q_f p_unit`` on the fine grid ``phi`` in [-360, 360)."""
    n_pts = round(720.0 / FINE_STEP_DEG)
    phi = -360.0 + FINE_STEP_DEG * np.arange(n_pts)
    vol = _volume(geom, phi)
    n = comb.polytropic_index
    closed = (phi >= comb.ivc_deg) & (phi <= comb.evo_deg)
    pc, vc = phi[closed], vol[closed]
    xb = wiebe_fraction(pc, comb)
    # d(p V^n) = (n-1) V^(n-1) dQ, with dQ = Q_f dxb
    heat = (n - 1.0) * cumulative_trapezoid(vc ** (n - 1.0) * np.gradient(xb, pc), pc, initial=0.0)
    p_motored = np.empty(n_pts)
    p_unit = np.zeros(n_pts)
    p_motored[closed] = comb.intake_pressure * (vc[0] / vc) ** n
    p_unit[closed] = heat / vc**n
    # open cycle: blow-down, exhaust stroke, overlap blend, intake stroke
    pm_evo, pu_evo = p_motored[closed][-1], p_unit[closed][-1]
    after = phi > comb.evo_deg
    s = np.clip((phi - comb.evo_deg) / comb.blowdown_deg, 0.0, 1.0)
    w = 0.5 * (1.0 + np.cos(math.pi * s))  # 1 at EVO, 0 at the end of blow-down
    p_motored[after] = comb.exhaust_pressure + (pm_evo - comb.exhaust_pressure) * w[after]
    p_unit[after] = pu_evo * w[after]
    # gas-exchange TDC at phi = +-360: exhaust before, intake after
    before = phi < comb.ivc_deg
    d = phi[before] + 360.0  # 0 at the gas-exchange TDC, up to ivc + 360
    u = np.clip((d + OVERLAP_DEG) / (2.0 * OVERLAP_DEG), 0.0, 1.0)
    blend = 0.5 * (1.0 - np.cos(math.pi * u))  # 0 exhaust side, 1 intake side
    p_motored[before] = (
        comb.exhaust_pressure + (comb.intake_pressure - comb.exhaust_pressure) * blend
    )
    late = after & (phi > 360.0 - OVERLAP_DEG)
    u_late = (phi[late] - 360.0 + OVERLAP_DEG) / (2.0 * OVERLAP_DEG)
    p_motored[late] = comb.exhaust_pressure + (comb.intake_pressure - comb.exhaust_pressure) * (
        0.5 * (1.0 - np.cos(math.pi * u_late))
    )
    return phi, p_motored, p_unit


def _imep(p: np.ndarray, vol: np.ndarray, geom: CrankGeometry) -> float:
    """Net IMEP, the closed integral of p dV over the displacement (periodic trapezoid)."""
    dv = np.diff(np.append(vol, vol[0]))
    pm = 0.5 * (p + np.roll(p, -1))
    return float(np.sum(pm * dv) / geom.displacement)


def _energy_for_peak(p_motored: np.ndarray, p_unit: np.ndarray, peak: float) -> float:
    if peak <= p_motored.max():
        return -1.0
    hi = 1.0
    while (p_motored + hi * p_unit).max() < peak:
        hi *= 2.0
        if hi > 1e6:
            raise InputError(f"{T}.target.peak_pressure", peak, "reachable by combustion")
    return float(brentq(lambda q: (p_motored + q * p_unit).max() - peak, 0.0, hi, xtol=1e-9))


def _peak(phi: np.ndarray, p: np.ndarray) -> tuple[float, float]:
    """Peak value and its angle, refined by a parabola through the three top points."""
    i = int(np.argmax(p))
    if 0 < i < p.size - 1:
        a, b, c = p[i - 1], p[i], p[i + 1]
        den = a - 2.0 * b + c
        delta = 0.5 * (a - c) / den if den != 0.0 else 0.0
        h = phi[1] - phi[0]
        return float(b - 0.25 * (a - c) * delta), float(phi[i] + delta * h)
    return float(p[i]), float(phi[i])


def _phase_for_peak_angle(comb: Combustion, geom: CrankGeometry, target: PeakTarget) -> Combustion:
    """Shift the start of combustion so that the peak falls at ``peak_deg_atdc``."""
    from dataclasses import replace

    def peak_angle(start: float) -> float:
        trial = replace(comb, start_deg=start)
        phi, pm, pu = _affine_cycle(trial, geom)
        q = _energy_for_peak(pm, pu, target.peak_pressure)
        if q < 0.0:
            return _peak(phi, pm)[1] - float(target.peak_deg_atdc or 0.0)
        return _peak(phi, pm + q * pu)[1] - float(target.peak_deg_atdc or 0.0)

    lo, hi = -60.0, 40.0
    try:
        start = brentq(peak_angle, lo, hi, xtol=1e-3)
    except ValueError as exc:
        raise InputError(
            f"{T}.target.peak_deg_atdc",
            target.peak_deg_atdc,
            "reachable with the burn duration",
            f"no start of combustion in [{lo}, {hi}] deg ATDC puts the peak there",
        ) from exc
    return replace(comb, start_deg=float(start))


def _figures(phi: np.ndarray, p: np.ndarray, geom: CrankGeometry) -> dict[str, float]:
    order = np.argsort(phi)
    ph, pp = phi[order], p[order]
    peak, angle = _peak(ph, pp)
    return {
        "peak_pressure": peak,
        "peak_deg_atdc": angle,
        "imep": _imep(pp, _volume(geom, ph), geom),
    }


def _target_path(target: FuelEnergy | PeakTarget | ImepTarget) -> tuple[str, float]:
    """The solver path and SI value of a load target."""
    if isinstance(target, PeakTarget):
        return f"{T}.target.peak_pressure", target.peak_pressure
    if isinstance(target, ImepTarget):
        return f"{T}.target.imep", target.imep
    return f"{T}.target.energy", target.energy


def _check_combustion(comb: Combustion) -> None:
    checks = [
        ("intake_pressure", comb.intake_pressure, 0.1e5, 4.0e5, "Pa"),
        ("exhaust_pressure", comb.exhaust_pressure, 0.5e5, 4.0e5, "Pa"),
        ("polytropic_index", comb.polytropic_index, 1.05, 1.45, ""),
        ("duration_deg", comb.duration_deg, 5.0, 150.0, "deg"),
        ("start_deg", comb.start_deg, -90.0, 60.0, "deg"),
        ("ivc_deg", comb.ivc_deg, -260.0, -100.0, "deg"),
        ("evo_deg", comb.evo_deg, 90.0, 200.0, "deg"),
        ("blowdown_deg", comb.blowdown_deg, 5.0, 150.0, "deg"),
    ]
    for name, value, lo, hi, unit in checks:
        if not lo <= value <= hi:
            path = f"{T}.combustion.{name}"
            raise InputError(path, value, "[{}, {}]", bounds=(lo, hi), unit=unit)
    if comb.evo_deg + comb.blowdown_deg > 360.0 - OVERLAP_DEG:
        raise InputError(
            f"{T}.combustion.blowdown_deg",
            comb.blowdown_deg,
            f"<= {360.0 - OVERLAP_DEG - comb.evo_deg} deg",
            "blow-down must end before the exhaust TDC",
        )
