import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from quatspline import rotation_angle
from quatspline.rotations import quaternion
from quatspline.rotations.so3_functions import LinkFunctions

vec = arrays(np.float64, 3, elements=st.floats(-3.0, 3.0))


@given(vec)
def test_exp_matches_scipy_and_log_inverts_it(v):
    if np.linalg.norm(v) >= np.pi - 1e-6:
        v = v / np.linalg.norm(v) * 3.0
    q = quaternion.exp(v)
    ref = Rotation.from_rotvec(v).as_quat()
    assert min(np.abs(q - ref).max(), np.abs(q + ref).max()) < 1e-15
    np.testing.assert_allclose(quaternion.log(q), v, atol=2e-15)
    np.testing.assert_allclose(quaternion.log(-q), v, atol=2e-15)  # shortest arc


def test_small_angle_series_are_continuous_with_closed_forms():
    # Either side of the series threshold the results agree to rounding.
    for t2 in (0.999e-6, 1.001e-6):
        v = np.array([np.sqrt(t2), 0.0, 0.0])
        assert abs(quaternion.exp(v)[0] - np.sin(v[0] / 2)) < 1e-17
        assert abs(quaternion.log(quaternion.exp(v))[0] - v[0]) < 1e-18


@given(vec, vec)
def test_mul_rotate_and_matrix_match_scipy(a, b):
    qa, qb = Rotation.from_rotvec(a), Rotation.from_rotvec(b)
    prod = quaternion.mul(qa.as_quat(), qb.as_quat())
    assert rotation_angle(quaternion.mul(quaternion.conj(prod), (qa * qb).as_quat())) < 1e-15
    np.testing.assert_allclose(quaternion.rotate(qa.as_quat(), b), qa.apply(b), atol=1e-14)
    np.testing.assert_allclose(
        quaternion.rotate_inv(qa.as_quat(), b), qa.inv().apply(b), atol=1e-14
    )
    np.testing.assert_allclose(quaternion.as_matrix(qa.as_quat()), qa.as_matrix(), atol=1e-15)


def test_right_jacobians_against_complex_step():
    rng = np.random.default_rng(0)
    for phi in [rng.normal(size=3), 1e-5 * rng.normal(size=3), np.array([2.9, 0.3, -0.2])]:
        h = 1e-30
        # exp(phi + i h e_k) = exp(phi) exp(i h J_r e_k): J_r e_k = Im log(exp(phi)^-1 exp(.)) / h
        cols = []
        for k in range(3):
            d = np.zeros(3, complex)
            d[k] = 1j * h
            rel = quaternion.mul(
                quaternion.conj(quaternion.exp(phi)).astype(complex), quaternion.exp(phi + d)
            )
            cols.append(np.imag(quaternion.log(rel)) / h)
        jr = np.array(cols).T
        np.testing.assert_allclose(quaternion.right_jacobian(phi), jr, atol=1e-14)
        np.testing.assert_allclose(quaternion.right_jacobian_inv(phi) @ jr, np.eye(3), atol=1e-13)


@given(vec, st.floats(0.0, 1.0))
def test_link_polynomials_match_dense_matrices(v, s):
    if np.linalg.norm(v) >= 3.0:
        v = v / np.linalg.norm(v) * 3.0
    f = LinkFunctions(v[None])
    a, b, c = f.coefficients(np.array([s]))
    rot = Rotation.from_rotvec(s * v).as_matrix()
    np.testing.assert_allclose(f.matrix((np.ones(1), a, b))[0], rot, atol=1e-14)
    jr = f.matrix((np.array([s]), -b, c))[0]
    np.testing.assert_allclose(jr, s * quaternion.right_jacobian(s * v), atol=1e-14)
    a1, b1, _ = f.coefficients(1.0)
    np.testing.assert_allclose(
        f.matrix(f.jr_inv(a1, b1))[0], quaternion.right_jacobian_inv(v), atol=1e-12
    )
    prod = f.matrix(f.mul((np.ones(1), a, b), f.jr_inv(a1, b1)))[0]
    np.testing.assert_allclose(prod, rot @ quaternion.right_jacobian_inv(v), atol=1e-12)


batch = arrays(np.float64, (6, 3), elements=st.floats(-3.0, 3.0))


@given(batch)
def test_batches_without_small_angles_take_the_same_values(v):
    # exp and log skip the series where no angle of the batch is small; the values
    # must be bit-for-bit those of the general path (a small angle appended).
    tiny = np.array([[1e-5, 0.0, 0.0]])
    big = v[np.sum(v * v, axis=1) >= 1e-5]
    if big.size == 0:
        return
    mixed = np.concatenate([big, tiny])
    assert np.array_equal(quaternion.exp(big), quaternion.exp(mixed)[:-1])
    assert np.array_equal(quaternion.exp(big, 0.7), quaternion.exp(mixed, 0.7)[:-1])
    q = quaternion.exp(mixed)
    assert np.array_equal(quaternion.log(q[:-1]), quaternion.log(q)[:-1])
