import numpy as np
import pandas as pd
import pytest
import yaml

from quatspline.study.report.claims import Evidence, evaluate_claims, interval_maxima, verdict
from quatspline.study.report.markdown import markdown_table

PM = {"variant": "nonuniform", "boundary": "paper", "solver": "fixed-point"}


def _synthetic(level33=1e-4, level98=1e-6, argmax=-79.0, flat=True, jump=1e-14, fp_ok=True):
    """A small synthetic study: 1 geometry, n = 33, 49, 98, chosen error levels."""
    rows, errors, travel = [], {}, {}
    for n, level in ((33, level33), (49, 3e-5), (98, level98)):
        tr = np.linspace(-80, 80, n)
        x = np.linspace(-80, 80, 2001)
        # interior error: constant level (flat) or decaying 100x towards the middle
        shape = np.ones_like(x) if flat else 1.0 + 99.0 * (np.abs(x) / 80.0) ** 4
        te = level * shape * np.abs(np.sin(np.pi * (x - tr[0]) / (tr[1] - tr[0])))
        te[np.argmin(np.abs(x - argmax))] = 100 * level  # the largest error
        errors[("g", n)] = pd.DataFrame({**PM, "travel_mm": x, "theta_e": te})
        travel[("g", n)] = tr
        rows.append(
            {
                "geometry": "g",
                "n": n,
                **PM,
                "interior_max_err": level,
                "argmax_travel_mm": argmax,
                "datapoint_max_err": 1e-13,
                "velocity_jump": jump,
                "acceleration_jump": jump,
                "jerk_jump": 1.0,
                "iterations": 20,
                "converged": fp_ok,
            }
        )
    return Evidence(pd.DataFrame(rows), errors, travel, PM, "g")


@pytest.fixture(scope="module")
def claims():
    with open("paper/claims.yaml") as fh:
        return yaml.safe_load(fh)["claims"]


def _verdicts(claims, ev):
    return dict(zip(*evaluate_claims(claims, ev)[["id", "verdict"]].to_numpy().T, strict=True))


def test_a_study_matching_the_paper_reproduces_every_claim(claims):
    v = _verdicts(claims, _synthetic())
    assert v == {c["id"]: "reproduced" for c in claims}


def test_each_claim_can_fail(claims):
    assert _verdicts(claims, _synthetic(level33=1e-2))["interior_level_n33"] == "not"
    assert _verdicts(claims, _synthetic(level33=3e-4))["interior_level_n33"] == "partly"
    assert _verdicts(claims, _synthetic(level98=5e-5))["interior_level_n98"] == "not"
    assert _verdicts(claims, _synthetic(argmax=0.0))["largest_error_near_the_ends"] == "not"
    assert _verdicts(claims, _synthetic(flat=False))["interior_error_roughly_constant"] == "not"
    assert _verdicts(claims, _synthetic(jump=1e-3))["c2_continuity"] == "not"
    assert _verdicts(claims, _synthetic(fp_ok=False))["fixed_point_converges"] == "not"


def test_verdict_thresholds():
    assert verdict(1.0, 2.0, 10.0) == "reproduced"
    assert verdict(5.0, 2.0, 10.0) == "partly"
    assert verdict(50.0, 2.0, 10.0) == "not"
    assert verdict(np.nan, 2.0, 10.0) == "not"
    assert verdict(0.6, 1.0, 0.5, higher_is_better=True) == "partly"


def test_interval_maxima():
    m = interval_maxima(
        np.array([0.1, 0.5, 1.5, 2.9]),
        np.array([1.0, 3.0, 2.0, 5.0]),
        np.array([0.0, 1.0, 2.0, 3.0]),
    )
    np.testing.assert_array_equal(m, [3.0, 2.0, 5.0])


def test_unknown_check_is_a_value_error():
    with pytest.raises(ValueError, match="unknown check 'magic'"):
        evaluate_claims(
            [{"id": "x", "check": "magic", "quote": "", "reproduced": 1, "partly": 1}], _synthetic()
        )


def test_markdown_table_formats():
    t = markdown_table(pd.DataFrame({"a": [1, 2], "b": [0.000123456, np.nan], "c": ["x|y", True]}))
    assert t.splitlines() == [
        "| a | b | c |",
        "|---|---|---|",
        "| 1 | 0.000123 | x/y |",
        "| 2 | n/a | yes |",
    ]


def test_claims_a_partial_grid_cannot_test_are_not_tested(claims):
    full = _synthetic()
    keep = full.summary.n == 33
    ev = Evidence(
        full.summary[keep],
        {k: v for k, v in full.errors.items() if k[1] == 33},
        {k: v for k, v in full.travel.items() if k[1] == 33},
        PM,
        "g",
    )
    table = evaluate_claims(claims, ev).set_index("id")
    for cid, n in (("interior_level_n49", 49), ("interior_level_n98", 98)):
        assert table.loc[cid, "verdict"] == "not tested"
        assert f"n = {n} is not in the grid" in table.loc[cid, "detail"]
    assert table.loc["interior_level_n33", "verdict"] == "reproduced"
    assert "not" not in set(table.verdict)  # nothing untestable counts as not reproduced
    no_fp = Evidence(full.summary.assign(solver="newton"), {}, {}, PM, "g")
    t = evaluate_claims(claims, no_fp).set_index("id")
    assert t.loc["fixed_point_converges", "verdict"] == "not tested"
    assert "no fixed-point fits" in t.loc["fixed_point_converges", "detail"]
    # without the paper's method every method check is untested, with the reason
    assert set(t.drop("fixed_point_converges").verdict) == {"not tested"}
    assert "the paper's method" in t.loc["c2_continuity", "detail"]
