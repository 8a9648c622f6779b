import numpy as np
import pytest
from scipy.interpolate import BSpline

from quatspline.basis.cumulative import cumulative_basis, extend_knots, interpolation_weights


def _scipy_cumulative(knots, x, n):
    # Control j = -1..n has knots T_{j-2}..T_{j+2} = knots[j+1 : j+6].
    b = np.array(
        [
            np.nan_to_num(BSpline.basis_element(knots[j + 1 : j + 6], extrapolate=False)(x))
            for j in range(-1, n + 1)
        ]
    )
    return np.cumsum(b[::-1], axis=0)[::-1]  # row j+1: sum_{l >= j} B_l


@pytest.mark.parametrize("extension", ["repeat", "mirror"])
def test_cumulative_basis_matches_scipy_bspline(extension):
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.1, 3.0, 9))
    knots = extend_knots(t, extension)
    coeffs = cumulative_basis(knots)
    for i in range(t.size - 1):
        u = np.linspace(0, 1, 7)[1:-1]
        x = t[i] + u * (t[i + 1] - t[i])
        ref = _scipy_cumulative(knots, x, t.size)[i + 1 : i + 4]
        mine = np.array([np.polynomial.polynomial.polyval(u, coeffs[i, m]) for m in range(3)])
        # Both are double-precision evaluations of the same cubics.
        np.testing.assert_allclose(mine, ref, atol=1e-14)


def test_uniform_times_give_paper_weights_5_6_and_1_6():
    t = np.linspace(-80.0, 80.0, 33)
    a, b = interpolation_weights(cumulative_basis(extend_knots(t)))
    np.testing.assert_allclose(a, 5 / 6, rtol=0, atol=1e-15)
    np.testing.assert_allclose(b, 1 / 6, rtol=0, atol=1e-15)


def test_nonuniform_weights_differ_from_uniform():
    t = np.array([0.0, 1.0, 3.0, 3.5, 6.0])
    a, b = interpolation_weights(cumulative_basis(extend_knots(t)))
    assert not np.allclose(a[1:-1], 5 / 6)
    assert np.all((a > b) & (b > 0) & (a < 1))


def test_repeat_extension_repeats_end_spacings():
    t = np.array([0.0, 1.0, 3.0, 7.0])
    np.testing.assert_array_equal(
        extend_knots(t), [-3.0, -2.0, -1.0, 0.0, 1.0, 3.0, 7.0, 11.0, 15.0, 19.0]
    )
    np.testing.assert_array_equal(
        extend_knots(t, "mirror"), [-7.0, -3.0, -1.0, 0.0, 1.0, 3.0, 7.0, 11.0, 13.0, 14.0]
    )


def test_unknown_extension_is_a_value_error():
    with pytest.raises(ValueError, match="unknown knot extension 'wrap'"):
        extend_knots(np.arange(5.0), "wrap")
