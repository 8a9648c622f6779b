"""Contraction factor of an iteration from its residual history."""

import numpy as np
import pytest

from quatspline.study.studies.robustness import solve_case, synthetic_path
from quatspline.study.studies.solver_study import contraction_factor


@pytest.mark.parametrize("rho", [0.1, 0.475, 0.9, 0.999])
def test_geometric_sequence(rho):
    k = np.arange(int(np.log(1e-15) / np.log(rho)) + 1)
    hist = 1e-2 * rho**k
    assert contraction_factor(hist, tol=1e-20) == pytest.approx(rho, rel=1e-12)


def test_transient_and_roundoff_tail_are_ignored():
    # fast transient (x 1e-3 in one sweep), linear phase 0.5, then round-off noise at tol
    linear = 1e-4 * 0.5 ** np.arange(30)
    hist = np.r_[0.1, linear[linear > 1e-13], [3e-15, 8e-15, 2e-15]]
    assert contraction_factor(hist, tol=1e-14) == pytest.approx(0.5, rel=1e-12)


def test_divergence_and_degenerate_histories():
    assert contraction_factor(1e-3 * 1.02 ** np.arange(50)) == pytest.approx(1.02, rel=1e-12)
    assert np.isnan(contraction_factor([]))
    assert np.isnan(contraction_factor([1e-3]))
    assert np.isnan(contraction_factor([1e-3, 1e-17]))  # converged in one sweep
    # too fast for a linear phase: falls back to all pairs above the floor
    assert contraction_factor([1e-2, 1e-6, 1e-16]) == pytest.approx(1e-4)


def test_fixed_point_matches_linearised_spectral_radius():
    # Small steps on uniform knots: eq. (15) linearises to the scalar sweep
    # e_i <- -e_{i-1}/5 + e_i/5 - e_{i+1}/5 (new e_{i-1}, ends fixed); the
    # measured factor must be its spectral radius. 5e-3: non-linear terms of
    # the 1-degree steps and the finite linear phase (measured 5e-4).
    n = 40
    times, rot = synthetic_path(n, np.deg2rad(1.0), 1.0, seed=0)
    lower = np.diag(np.full(n - 1, -0.2), -1)
    upper = np.diag(np.full(n, 0.2)) + np.diag(np.full(n - 1, -0.2), 1)
    sweep = np.linalg.solve(np.eye(n) - lower, upper)
    radius = np.max(np.abs(np.linalg.eigvals(sweep)))
    out = solve_case(times, rot, "fixed-point")
    assert out["status"] == "converged"
    assert out["contraction"] == pytest.approx(radius, abs=5e-3)
