"""Timing of a pose solve: the exact closed form vs the Exudyn rebuild, same travels, same run.

Skipped in the normal run; ``pytest tests/engines --benchmark-only``. No timing is asserted.
"""

from pathlib import Path

import numpy as np
import pytest

from quatspline.suspension import load_model

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs" / "suspension"
TRAVEL = np.linspace(-80.0, 80.0, 500)  # the pipeline's truth samples


@pytest.mark.parametrize("geometry", ["hmmwv_front", "bmw_e90_front"])
@pytest.mark.parametrize("method", ["closed-form", "exudyn"])
def test_bench_poses(benchmark, geometry, method):
    model = load_model(CONFIG_DIR / f"{geometry}.yaml")
    benchmark.group = f"poses {geometry} n=500"
    benchmark.extra_info.update(kind="poses", method=method, n=TRAVEL.size)
    if method == "closed-form":
        benchmark(model.pose, TRAVEL)
    else:
        pytest.importorskip("exudyn")
        from quatspline.engines.exudyn import ExudynCorner

        corner = ExudynCorner(model.geometry)
        benchmark.pedantic(corner.solve, args=(TRAVEL,), rounds=3, iterations=1)
