import numpy as np
from cases import smooth_path
from hypothesis import given
from hypothesis import strategies as st

from quatspline.basis.cumulative import cumulative_basis, extend_knots, interpolation_weights
from quatspline.fit import fixed_point as _sweep
from quatspline.rotations import quaternion
from quatspline.rotations import quaternion_floats as qf


def _reference_sweep(q, data, a, b):
    # The same update on numpy arrays with the differentiable reference kernels.
    q = q.copy()
    for i in range(data.shape[0]):
        c = i + 1
        step = quaternion.log(quaternion.mul(quaternion.conj(q[c]), q[c + 1]))
        x = quaternion.mul(
            quaternion.mul(quaternion.conj(q[c - 1]), data[i]), quaternion.exp(step, -b[i])
        )
        q[c] = quaternion.mul(q[c - 1], quaternion.exp(quaternion.log(x), 1.0 / a[i]))
    return q


@given(n=st.integers(3, 25), seed=st.integers(0, 1000), step=st.floats(1e-5, 0.5))
def test_scalar_sweep_equals_the_array_reference(n, seed, step):
    t, r = smooth_path(n, seed=seed, step=step)
    data = r.as_quat() * np.where(np.arange(n) % 3 == 1, -1.0, 1.0)[:, None]  # sign flips
    a, b = interpolation_weights(cumulative_basis(extend_knots(t)))
    q = np.concatenate([data[:1], data, data[-1:]])
    ref = _reference_sweep(q, data, a, b)
    mine = [tuple(x) for x in q.tolist()]
    _sweep.sweep(mine, [tuple(x) for x in data.tolist()], a.tolist(), b.tolist())
    # Same operations in a different order: equal to a few ulps of O(1) components.
    np.testing.assert_allclose(np.array(mine), ref, rtol=0, atol=1e-14)


def _helper_sweep(q, data, a, b):
    # The sweep by _sweep's helper functions, one call per operation.
    for i in range(len(data)):
        c = i + 1
        step = qf.log(qf.mul(qf.conj(q[c]), q[c + 1]))
        x = qf.mul(qf.mul(qf.conj(q[c - 1]), data[i]), qf.exp(step, -b[i]))
        q[c] = qf.mul(q[c - 1], qf.exp(qf.log(x), 1.0 / a[i]))


@given(n=st.integers(3, 25), seed=st.integers(0, 1000), step=st.floats(1e-5, 0.5))
def test_written_out_sweep_is_bitwise_the_helper_sweep(n, seed, step):
    t, r = smooth_path(n, seed=seed, step=step)
    data = r.as_quat() * np.where(np.arange(n) % 3 == 1, -1.0, 1.0)[:, None]
    a, b = interpolation_weights(cumulative_basis(extend_knots(t)))
    q = np.concatenate([data[:1], data, data[-1:]])
    data_list = [tuple(x) for x in data.tolist()]
    mine = [tuple(x) for x in q.tolist()]
    ref = list(mine)
    for _ in range(3):
        _sweep.sweep(mine, data_list, a.tolist(), b.tolist())
        _helper_sweep(ref, data_list, a.tolist(), b.tolist())
    assert mine == ref
