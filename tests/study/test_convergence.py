"""Convergence-order study: table, fitted orders, the one-order loss, figures."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from quatspline import angle_between
from quatspline.study.studies.convergence import (
    ORDER_COLUMNS,
    TABLE_COLUMNS,
    convergence_orders,
    convergence_table,
    figure_convergence,
)
from quatspline.study.studies.methods import fit_method
from quatspline.suspension import DoubleWishbone, load_geometry

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "suspension" / "hmmwv_front.yaml"
METHODS = [
    ("quatspline", "paper"),
    ("quatspline", "clamped"),
    ("rotvec-cubic-not-a-knot", None),
    ("scipy-slerp", None),
]


@pytest.fixture(scope="module")
def model():
    return DoubleWishbone(load_geometry(CONFIG))


@pytest.fixture(scope="module")
def small(model):
    # 2001 samples: >= 15 per data interval, so the sampled maxima are within
    # a few per cent of the true ones and the slopes are not sampling noise
    return convergence_table(model, ns=(33, 65, 129), n_samples=2001, methods=METHODS)


@pytest.fixture(scope="module")
def orders(small):
    return convergence_orders(small).set_index(["method", "boundary"])


def test_table_shape(small):
    assert tuple(small.columns[: len(TABLE_COLUMNS)]) == TABLE_COLUMNS
    assert len(small) == 3 * len(METHODS)
    assert set(small.boundary) == {"paper", "clamped", "not-a-knot", "none"}
    assert np.all(small.interior_max_abs_err_rad <= small.max_abs_err_rad)
    assert np.all(small.core_max_abs_err_rad <= small.interior_max_abs_err_rad)
    ratio = small.max_theta_e / small.max_abs_err_rad  # 1 / mean spacing angle
    assert np.allclose(ratio.groupby(small.n).transform("min"), ratio, rtol=1e-12)


def test_orders(orders):
    assert tuple(orders.reset_index().columns) == ORDER_COLUMNS
    # Bands are +-0.3 around the measured values (n = 33..129, 2001 samples):
    # pre-asymptotic blending of the next error term moves slopes by ~0.2.
    qs_paper = orders.loc[("quatspline", "paper")]
    qs_clamped = orders.loc[("quatspline", "clamped")]
    peer = orders.loc[("rotvec-cubic-not-a-knot", "not-a-knot")]
    # end condition of the paper: O(h^2) boundary layer, reaching into the interior
    assert 1.7 < qs_paper.order_abs < 2.3 and 1.7 < qs_paper.order_interior_abs < 2.3
    # theta_e is the abs error over a spacing angle ~ 1/n: one order less
    assert qs_paper.order_max == pytest.approx(qs_paper.order_abs - 1, abs=0.05)
    # away from the ends the product form is third order, the peer fourth order
    assert 3.0 < qs_clamped.order_core_abs < 3.8
    assert 3.7 < peer.order_core_abs < 4.3
    assert peer.order_core_abs - qs_clamped.order_core_abs > 0.3
    assert 1.7 < orders.loc[("scipy-slerp", "none")].order_abs < 2.3
    assert set(orders.n_fit) == {"33,65,129"}


def path(t, wander):
    ang = np.sin(t) + 0.3 * t
    axis = np.stack([np.ones_like(t), wander * np.sin(2 * t), wander * np.cos(3 * t)], axis=1)
    return Rotation.from_rotvec(axis / np.linalg.norm(axis, axis=1)[:, None] * ang[:, None])


@pytest.mark.parametrize("wander, order", [(0.0, 4.0), (0.3, 3.0)])
def test_non_commuting_factors_cost_one_order(wander, order):
    # Fixed axis: the product form reduces to a scalar cubic spline (order 4,
    # the same curve as the rotvec peer); wandering axis: order 3 away from
    # the ends. Local slope between n = 257 and 513 on the middle half; 0.15:
    # measured 4.01 and 3.03.
    s = np.linspace(1.0, 3.0, 4001)
    errs = {}
    for method in ("quatspline", "rotvec-cubic-not-a-knot"):
        e = []
        for n in (257, 513):
            t = np.linspace(0.0, 4.0, n)
            f = fit_method(method, t, path(t, wander), boundary="not-a-knot")
            e.append(np.max(angle_between(f(s), path(s, wander))))
        errs[method] = e
    slope = np.log(errs["quatspline"][0] / errs["quatspline"][1]) / np.log(513 / 257)
    assert slope == pytest.approx(order, abs=0.15)
    peer = np.log(errs["rotvec-cubic-not-a-knot"][0] / errs["rotvec-cubic-not-a-knot"][1])
    assert peer / np.log(513 / 257) == pytest.approx(4.0, abs=0.15)


def test_orders_exact_power_law_and_floor():
    n = np.array([9, 33, 65, 129, 257, 513])
    err = 1e-3 * (n / 33.0) ** -3.0
    err[-1] = 1e-16  # at the round-off floor: must be skipped
    df = pd.DataFrame(
        {
            "method": "m",
            "boundary": "b",
            "n": n,
            "max_theta_e": err * n,
            "interior_max_theta_e": err * n,
            "max_abs_err_rad": err,
            "interior_max_abs_err_rad": err,
            "core_max_abs_err_rad": err,
        }
    )
    o = convergence_orders(df).iloc[0]
    assert o.order_abs == pytest.approx(3.0, abs=1e-12)
    assert o.order_core_abs == pytest.approx(3.0, abs=1e-12)
    assert o.order_max == pytest.approx(2.0, abs=1e-12)
    assert o.n_fit == "33,65,129,257"


def test_convergence_figure(small, tmp_path):
    files = figure_convergence(small, tmp_path / "conv")
    assert [p.suffix for p in files] == [".png", ".pdf", ".csv"]
    assert all(p.stat().st_size > 0 for p in files)
