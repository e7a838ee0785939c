"""Crank-train forces and bearing loads (paper Fig. 2, docs/model.md §Forces).

Two-mass con-rod: ``m_rec = m_rod * f`` at the small end and ``m_rot = m_rod (1 - f)``
at the big end, ``f`` the rod's CG distance from the big end over its length.
With ``F_gas = (p - p_cc) A`` pushing the piston towards the crank, the axial force
on the pin (positive towards the crank) and the force along the rod (positive in
compression) are

.. math:: F_{ax} = F_{gas} - (m_{pis} + m_{pin} + m_{rec}) \\ddot Y (+ F_f\\ \\text{skirt}),
          \\qquad F_{rod} = F_{ax} / \\cos\\beta

and the side force pressing the piston to the thrust side is
``F_side = F_ax tan(beta)`` (the liner answers with ``-F_side``).

The rod pushes the crank pin with ``-F_rod u``, ``u = (sin b, cos b)`` the unit vector
from crank pin to wrist pin; the big end's rotating mass adds its centrifugal force
``m_rot rc w^2`` outwards along the crank. At constant crank speed there is no
tangential inertia. The con-rod bearing load is the force of the crank pin on the
big end, reported in the rod frame (the shell turns with the rod).

Main bearings: the statically determinate method (paper ref. 6): each throw is
simply supported on its two neighbouring mains, so with the throw midway each main
takes half of each adjacent throw's force (lever rule). Each throw's force is its
rod load on the pin plus its own rotating unbalance minus its counterweights.
The main-bearing load is the force of the journal on the block.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.crank_train.kinematics import CrankGeometry, Kinematics
from solver.params import Crankshaft, Masses


@dataclass(frozen=True)
class CylinderForces:
    """Forces of one cylinder over its own cycle angle [N, N m].

    gas_force, axial_force, side_force, rod_force as in the module docstring;
    pin_load_x, pin_load_y : force of the rod on the crank pin in the block frame
        (centrifugal force of the rotating rod mass included);
    conrod_load_x, conrod_load_y : force of the crank pin on the big end in the rod
        frame: ``y`` along the rod towards the small end, ``x`` across it
        (``x`` equals the block ``x`` when the rod is upright);
    crank_torque : torque of the cylinder on the crankshaft in the sense of rotation.
    """

    gas_force: np.ndarray
    axial_force: np.ndarray
    side_force: np.ndarray
    rod_force: np.ndarray
    pin_load_x: np.ndarray
    pin_load_y: np.ndarray
    conrod_load_x: np.ndarray
    conrod_load_y: np.ndarray
    crank_torque: np.ndarray


def cylinder_forces(
    geom: CrankGeometry,
    kin: Kinematics,
    masses: Masses,
    pressure: np.ndarray,
    crankcase_pressure: float,
    piston_friction: np.ndarray | float = 0.0,
) -> CylinderForces:
    """Forces of one cylinder (docs/model.md §Gas and inertia forces, §Side force);
    ``piston_friction``, the skirt's and the rings' friction on the piston, positive
    towards the crank."""
    gas = (np.asarray(pressure) - crankcase_pressure) * geom.piston_area
    axial = gas - masses.reciprocating * kin.Ydd + piston_friction
    cb, sb = np.cos(kin.beta), np.sin(kin.beta)
    rod = axial / cb
    side = axial * np.tan(kin.beta)
    rc, w = geom.crank_radius, kin.omega
    # crank-pin radial unit vector (from the crank axis) in the block frame
    rx, ry = -np.sin(kin.theta), np.cos(kin.theta)
    centrifugal = masses.rod_rotating * rc * w * w
    pin_x = -rod * sb + centrifugal * rx
    pin_y = -rod * cb + centrifugal * ry
    # the crank pin pushes the big end with the opposite force; rod frame axes
    # e_y = (sin b, cos b) along the rod, e_x = (cos b, -sin b) across it
    big_x, big_y = -pin_x, -pin_y
    conrod_x = big_x * cb - big_y * sb
    conrod_y = big_x * sb + big_y * cb
    # torque about the crank axis, positive in the sense of rotation (theta growing),
    # which turns the crank pin from +y towards -x: that is the +z sense here
    arm_x, arm_y = rc * rx, rc * ry
    torque = arm_x * pin_y - arm_y * pin_x
    return CylinderForces(gas, axial, side, rod, pin_x, pin_y, conrod_x, conrod_y, torque)


def firing_phase_deg(crankshaft: Crankshaft) -> dict[int, float]:
    """Crank angle by which each cylinder's cycle lags cylinder 1's, firing 720/n apart."""
    step = 720.0 / crankshaft.n_cylinders
    return {cyl: k * step for k, cyl in enumerate(crankshaft.firing_order)}


@dataclass(frozen=True)
class MainBearingLoads:
    """Load of each main journal on the block, block frame, over cylinder 1's angle.

    x[j], y[j] for mains j = 0..n (front to rear) [N].
    """

    x: np.ndarray
    y: np.ndarray

    @property
    def magnitude(self) -> np.ndarray:
        return np.asarray(np.hypot(self.x, self.y))


def main_bearing_loads(
    geom: CrankGeometry,
    masses: Masses,
    crankshaft: Crankshaft,
    theta: np.ndarray,
    omega: float,
    cylinder1: CylinderForces,
) -> MainBearingLoads:
    """Main-bearing loads by the statically determinate method.

    Every cylinder runs cylinder 1's cycle, lagging it by its firing phase, so its
    pin load at ``theta`` is cylinder 1's at ``theta - phase``: on a uniform grid
    whose step divides the firing interval that is a roll of the arrays. The throw
    of cylinder ``k`` points along ``theta - phase_k`` (cylinders 360 deg apart in
    the cycle share a throw direction).
    """
    n = crankshaft.n_cylinders
    step = theta[1] - theta[0]
    phases = firing_phase_deg(crankshaft)
    rc, w = geom.crank_radius, omega
    rotating = crankshaft.throw_unbalance + masses.rod_rotating * rc
    net_unbalance = crankshaft.throw_unbalance - crankshaft.counterweight_ratio * rotating
    throws_x = np.empty((n, theta.size))
    throws_y = np.empty((n, theta.size))
    for cyl in range(1, n + 1):
        lag = math.radians(phases[cyl])
        shift = round(lag / step)
        theta_k = theta - lag
        # crank unbalance and counterweights rotate with the throw
        throws_x[cyl - 1] = np.roll(cylinder1.pin_load_x, shift) - net_unbalance * w * w * np.sin(
            theta_k
        )
        throws_y[cyl - 1] = np.roll(cylinder1.pin_load_y, shift) + net_unbalance * w * w * np.cos(
            theta_k
        )
    # main j (0..n) carries half of throw j-1 and half of throw j (throws midway)
    share = np.zeros((n + 1, n))
    for t in range(n):
        share[t, t] = 0.5
        share[t + 1, t] = 0.5
    return MainBearingLoads(share @ throws_x, share @ throws_y)
