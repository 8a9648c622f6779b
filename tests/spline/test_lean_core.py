"""The library needs only numpy, scipy and PyYAML (pandas, matplotlib: the study extra)."""

import subprocess
import sys
import textwrap

BLOCKED = ("pandas", "matplotlib", "snakemake", "rerun", "quaternion", "hypothesis", "pytest")

SCRIPT = textwrap.dedent(
    """
    import importlib.abc, sys
    BLOCKED = {blocked!r}

    class Block(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in BLOCKED:
                raise ImportError(f"blocked for this test: {{name}}")
            return None

    sys.meta_path.insert(0, Block())
    import numpy as np
    import quatspline
    import quatspline.suspension
    from quatspline.suspension import DoubleWishbone, load_geometry, constant_angle_travel
    m = DoubleWishbone(load_geometry("configs/suspension/hmmwv_front.yaml"))
    t = constant_angle_travel(m, 33)
    s = quatspline.QuaternionBSpline(t, m.pose(t).rotation)
    assert s.residual < 1e-13
    s.save("{path}")
    back = quatspline.QuaternionBSpline.load("{path}")
    assert np.array_equal(back(t[3] + 0.5).as_quat(), s(t[3] + 0.5).as_quat())
    loaded = sorted(k for k in sys.modules if k.split(".")[0] in BLOCKED)
    assert not loaded, loaded
    print("lean")
    """
)


def test_library_imports_without_study_packages(tmp_path):
    code = SCRIPT.format(blocked=BLOCKED, path=tmp_path / "s.json")
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=120
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "lean"


def test_the_blocker_blocks():
    # The same finder makes an import of pandas fail: the test above can fail.
    code = SCRIPT.split("import numpy as np")[0] + "import pandas\n"
    code = code.format(blocked=BLOCKED)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode != 0 and "blocked for this test: pandas" in out.stderr
