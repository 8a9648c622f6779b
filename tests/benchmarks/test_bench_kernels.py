"""The quaternion kernels against the np.stack/np.concatenate forms they replaced.

Run with ``pytest tests/benchmarks/test_bench_kernels.py --benchmark-only``. The free-link
Newton of the robustness map calls ``mul``, ``exp`` and ``log`` on 13-row batches tens of
thousands of times; ``n`` is the batch size. Both forms give the same values bit for bit
(``exp``'s old form computes the small-angle series and the closed form for every angle and
picks per angle; the new one skips the series where no angle of the batch is small).
"""

import numpy as np
import pytest

from quatspline.rotations import quaternion


def _mul_stacked(p, q):
    px, py, pz, pw = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qx, qy, qz, qw = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
            pw * qw - px * qx - py * qy - pz * qz,
        ],
        axis=-1,
    )


def _exp_concatenated(phi):
    # The general path: both branches of the half-angle terms, picked per angle.
    x2 = quaternion.dot3(phi, phi)
    small = x2 < 1e-6
    x = np.sqrt(np.where(small, 1.0, x2))
    c = np.where(small, 1.0 - x2 / 8.0 + x2 * x2 / 384.0, np.cos(0.5 * x))
    k = np.where(small, 0.5 - x2 / 48.0 + x2 * x2 / 3840.0, np.sin(0.5 * x) / x) * 1.0
    return np.concatenate([phi * k[..., None], c[..., None]], axis=-1)


def _batch(n):
    rng = np.random.default_rng(0)
    return rng.uniform(-1.0, 1.0, (n, 3)), rng.standard_normal((n, 4))


@pytest.mark.parametrize("n", [13, 1000])
@pytest.mark.parametrize("method", ["one buffer", "np.stack"])
def test_bench_mul(benchmark, method, n):
    _, p = _batch(n)
    q = np.roll(p, 1, axis=0)
    f = quaternion.mul if method == "one buffer" else _mul_stacked
    benchmark.group = f"quaternion mul n={n}"
    benchmark.extra_info.update(kind="quaternion mul", method=method, n=n)
    assert np.array_equal(benchmark(f, p, q), _mul_stacked(p, q))


@pytest.mark.parametrize("n", [13, 1000])
@pytest.mark.parametrize("method", ["one buffer", "np.concatenate, both branches"])
def test_bench_exp(benchmark, method, n):
    phi, _ = _batch(n)
    f = quaternion.exp if method == "one buffer" else _exp_concatenated
    benchmark.group = f"quaternion exp n={n}"
    benchmark.extra_info.update(kind="quaternion exp", method=method, n=n)
    assert np.array_equal(benchmark(f, phi), _exp_concatenated(phi))
