"""Robustness map of eq. (14), the library's Newton and scipy on synthetic paths."""

import numpy as np
import pytest

from quatspline.metrics import angle_between, successive_angles
from quatspline.study.studies.robustness import (
    CURVE_TOL,
    STATUSES,
    TABLE_COLUMNS,
    figure_robustness,
    robustness_table,
    solve_case,
    synthetic_path,
)


@pytest.mark.parametrize("step_deg, ratio", [(5, 1), (90, 10), (178, 100)])
def test_synthetic_path(step_deg, ratio):
    t, r = synthetic_path(15, np.deg2rad(step_deg), ratio, seed=3)
    assert t.shape == (15,) and len(r) == 15 and np.all(np.diff(t) > 0)
    # exact steps and spacing ratio, up to rounding of the products
    np.testing.assert_allclose(successive_angles(r), np.deg2rad(step_deg), rtol=1e-12)
    h = np.diff(t)
    assert h.max() / h.min() == pytest.approx(ratio, rel=1e-12)
    # non-commuting: the step axis turns by 14..27 degrees between steps
    axes = (r[:-1].inv() * r[1:]).as_rotvec()
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    turn = np.rad2deg(np.arccos(np.clip(np.sum(axes[1:] * axes[:-1], axis=1), -1, 1)))
    assert np.all((turn > 13.0) & (turn < 28.0))
    t2, r2 = synthetic_path(15, np.deg2rad(step_deg), ratio, seed=3)
    assert np.array_equal(t, t2) and np.max(angle_between(r, r2)) == 0.0


def test_synthetic_path_rejects_bad_input():
    for args in [(2, 0.1, 1, 0), (10, 0.0, 1, 0), (10, np.pi, 1, 0), (10, 0.1, 0.5, 0)]:
        with pytest.raises(ValueError):
            synthetic_path(*args)


@pytest.mark.parametrize("solver", ["fixed-point", "newton"])
@pytest.mark.parametrize("ratio", [1, 2])
def test_small_steps_converge(solver, ratio):
    t, r = synthetic_path(12, np.deg2rad(5), ratio, seed=0)
    out = solve_case(t, r, solver)
    assert out["status"] == "converged"
    assert out["residual_rad"] <= CURVE_TOL
    assert out["max_link_rad"] < np.pi
    if solver == "fixed-point":
        assert 0.3 < out["contraction"] < 0.6  # measured 0.47-0.50
    else:
        assert np.isnan(out["contraction"]) and out["iterations"] <= 5


@pytest.mark.parametrize("step_deg, ratio", [(178, 1), (170, 2), (170, 10)])
def test_near_half_turn_steps(step_deg, ratio):
    # The shortest-arc eq. (14) finds no curve and must say so (ConvergenceError,
    # caught by solve_case); Newton with free links fits these (links beyond pi),
    # checked by evaluating the curve at the data.
    t, r = synthetic_path(12, np.deg2rad(step_deg), ratio, seed=0)
    out = solve_case(t, r, "fixed-point")
    assert out["status"] in ("ConvergenceError", "diverged")
    assert out["contraction"] > 0.95  # not contracting: stalls or moves away
    out = solve_case(t, r, "newton")
    assert out["status"] == "converged" and out["residual_rad"] <= CURVE_TOL
    assert out["max_link_rad"] > np.pi
    out = solve_case(t, r, "RotationSpline")
    assert out["status"] == "converged"


def test_table_and_figure(tmp_path):
    df = robustness_table(steps_deg=(5, 178), ratios=(1, 5), n=8, seeds=(0,))
    assert tuple(df.columns) == TABLE_COLUMNS
    assert len(df) == 2 * 2 * 1 * 3
    assert set(df.solver) == {"fixed-point", "newton", "RotationSpline"}
    assert set(df.status) <= set(STATUSES) and "wrong-curve" not in set(df.status)
    conv = df[df.status == "converged"]
    assert np.all(conv.residual_rad <= CURVE_TOL)
    fixed = conv[conv.solver == "fixed-point"]
    assert np.all(fixed.max_link_rad < np.pi)
    assert df[df.solver != "fixed-point"].contraction.isna().all()
    small = df[(df.step_deg == 5) & (df.spacing_ratio == 1)]
    assert set(small.status) == {"converged"}
    assert not (df[(df.step_deg == 178) & (df.solver == "fixed-point")].status == "converged").any()
    assert (df[(df.step_deg == 178) & (df.solver == "newton")].status == "converged").any()
    files = figure_robustness(df, tmp_path / "robustness")
    assert [p.suffix for p in files] == [".png", ".pdf", ".csv"]
