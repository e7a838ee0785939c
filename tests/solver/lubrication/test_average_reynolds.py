"""The average Reynolds equation with the real Patir-Cheng factors tends to the smooth one.

Patir & Cheng's fits approach their smooth limits only exponentially: at H = 6,
``1 - phi_z = 0.9 exp(-0.56 * 6) = 3 %`` and ``Phi_s = 1.126 exp(-1.5) = 0.25``, so
the average equation is *not* the smooth one to 1e-6 at H = 6 (issue 3 asks for
that; the fits do not allow it). What holds, and is tested here: the difference
from the smooth pressure shrinks monotonically with H, stays below the largest
``1 - phi_z`` plus the shear-flow term it comes from, and is below 1e-6 once the
shear-flow factor has decayed below 1e-6 (Phi_s(60) = 3e-7).
"""

import itertools

import numpy as np
import pytest

from solver.lubrication import reynolds as rey
from solver.lubrication.roughness import expected_gap, phi_s, phi_z

B, H0, K, ETA, U = 5e-3, 10e-6, 1.0, 0.01, 5.0


def gap(z):
    return H0 * (1.0 + K * (1.0 - z / B))


def pressure(sigma: float | None) -> np.ndarray:
    grid = rey.Grid1D.uniform(B, 200)
    if sigma is None:
        return rey.solve(rey.film_1d(grid, gap, ETA, U)).p
    hf = rey.face_values(grid, gap)
    H = hf / sigma
    pb = rey.film_1d(
        grid, gap, ETA, U,
        phi_z=phi_z(H), phi_s=phi_s(H, 1.0, sigma, 0.0), sigma=sigma,
        h_t=lambda z: sigma * expected_gap(gap(z) / sigma),
    )  # fmt: skip
    return rey.solve(pb).p


@pytest.mark.parametrize("h_min_over_sigma", [6.0, 10.0, 20.0, 40.0, 60.0])
def test_the_average_pressure_tends_to_the_smooth_pressure(h_min_over_sigma):
    smooth = pressure(None)
    sigma = H0 / h_min_over_sigma
    rough = pressure(sigma)
    diff = np.max(np.abs(rough - smooth)) / smooth.max()
    factor_gap = 1.0 - phi_z(h_min_over_sigma) + phi_s(h_min_over_sigma, 1.0, 1.0, 0.0)
    print(f"H_min = {h_min_over_sigma}: max |p - p_smooth| / p_max = {diff:.2e}")
    # the pressure moves by no more than the factors' departure from their limits
    assert diff < 2.0 * factor_gap
    if h_min_over_sigma >= 60.0:
        assert diff < 1e-6


def test_the_difference_shrinks_monotonically_with_h():
    smooth = pressure(None)
    diffs = [np.max(np.abs(pressure(H0 / H) - smooth)) for H in (4.0, 6.0, 10.0, 20.0, 40.0)]
    assert all(a > b for a, b in itertools.pairwise(diffs))
