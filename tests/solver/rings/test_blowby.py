"""The orifice-volume labyrinth of the ring pack (solver.rings.blowby); its kernels against
their references: tests/solver/rings/test_kernels.py."""

import numpy as np
import pytest

from solver.params import InputError
from solver.rings.blowby import LINEAR_BAND, orifice_mass_flow, solve_labyrinth

KAPPA = 1.35
GAS = {"cd": 0.65, "gas_constant": 287.0, "temperature": 400.0, "kappa": KAPPA}


def test_choked_flow_does_not_see_the_downstream_pressure():
    # critical ratio (2/(k+1))^(k/(k-1)) = 0.537 for kappa = 1.35
    m = orifice_mass_flow(10e5, np.array([1e5, 3e5, 5e5]), 1e-7, 0.65, 287.0, 400.0, KAPPA)
    assert m[0] == pytest.approx(m[1], rel=1e-14)
    assert m[1] == pytest.approx(m[2], rel=1e-14)
    assert orifice_mass_flow(10e5, 6e5, 1e-7, 0.65, 287.0, 400.0, KAPPA) < m[0]


def test_the_flow_is_antisymmetric_and_vanishes_at_equal_pressures():
    f = orifice_mass_flow(np.array([2e5, 1e5]), np.array([1e5, 2e5]), 1e-7, 0.65, 287.0, 400.0, 1.4)
    assert f[0] == -f[1]
    assert orifice_mass_flow(3e5, 3e5, 1e-7, 0.65, 287.0, 400.0, 1.4) == 0.0
    # the linear band near r = 1 meets the isentropic law
    r = 1.0 - LINEAR_BAND
    inside = orifice_mass_flow(1e5, 1e5 * (r + 1e-9), 1.0, 1.0, 1.0, 1.0, 1.4)
    outside = orifice_mass_flow(1e5, 1e5 * (r - 1e-9), 1.0, 1.0, 1.0, 1.0, 1.4)
    assert inside == pytest.approx(outside, rel=1e-4)  # slope d ln(psi)/dr = 1/(2 band)


def pulse(n: int = 720) -> np.ndarray:
    deg = np.arange(n) * 720.0 / n
    return 1e5 + 30e5 * np.exp(-(((deg - 370.0) / 25.0) ** 2))


def test_mass_is_conserved_over_the_periodic_cycle():
    lab = solve_labyrinth(pulse(), 1e5, [1e-7, 1.5e-7, 5e-7], [0.5e-6, 0.6e-6], 8.3e-5, **GAS)
    means = lab.flows.mean(axis=1)
    # backward Euler conserves the mass exactly; the cycle repeats to 1e-7 of the peak
    assert means == pytest.approx(np.full(3, means[0]), rel=1e-5)
    assert means[0] > 0.0


def test_small_volumes_follow_the_quasi_steady_chain_between_its_ends():
    """Volumes 1e-4 of the default: the lands hold no gas, their pressures lie
    between the cylinder and crankcase pressures at every step (with large volumes
    they lag, and late in the expansion a land can exceed the falling cylinder
    pressure: the reverse flow of real ring packs)."""
    p = pulse()
    lab = solve_labyrinth(p, 1e5, [1e-7, 1.5e-7, 5e-7], [0.5e-10, 0.6e-10], 8.3e-5, **GAS)
    lo = np.minimum(p, 1e5)
    hi = np.maximum(p, 1e5)
    for land in lab.pressures:
        assert np.all(land >= lo * (1 - 1e-9))
        assert np.all(land <= hi * (1 + 1e-9))
    # quasi-steady: the flow through every ring is the same at each step
    # (to the small storage left, under 1 % at the steepest pressure rise)
    assert lab.flows[0] == pytest.approx(lab.flows[2], rel=1e-2, abs=1e-6 * lab.flows[0].max())


def test_inputs_outside_their_range_are_refused():
    with pytest.raises(InputError):
        solve_labyrinth(pulse(), 1e5, [1e-7, -1e-7], [1e-6], 1e-4, **GAS)
    with pytest.raises(InputError):
        solve_labyrinth(pulse(), 1e5, [1e-7, 1e-7], [], 1e-4, **GAS)
    with pytest.raises(InputError):
        solve_labyrinth(pulse(), 1e5, [1e-7, 1e-7], [0.0], 1e-4, **GAS)
