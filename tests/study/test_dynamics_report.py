"""The dynamics study's derived tables: speed-ups over exact, the report's sentence, the
errors against time (the error figure's data)."""

import numpy as np
import pandas as pd
import pytest

from quatspline.study.report.dynamics import DYNAMICS_TITLE, dynamics_section, headline
from quatspline.study.studies.dynamics import SUMMARY_COLUMNS, speedup_table, trajectory_errors


def _summary():
    rows = []
    for g, cost in (("hmmwv_front", 3.0), ("bmw_e90_front", 2.0)):
        rows += [
            (g, "bump", "exact", 0.0, 0.0, 0.0, cost, ""),
            (g, "bump", "table:paper-n33", 1e-6, 2e-9, 1e-4, cost / 3, ""),
            (g, "bump", "exudyn", 1e-2, 1e-5, 0.5, cost / 2, "arm mass"),
        ]
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS)


def test_speed_up_is_exact_over_each_row_of_its_case():
    s = speedup_table(_summary())
    assert list(s.speed_up_over_exact) == pytest.approx([1.0, 3.0, 2.0, 1.0, 3.0, 2.0])
    assert "note" not in s.columns


def test_the_report_section_names_the_speed_up_and_the_error():
    assert headline(_summary()) == (
        "paper-n33 3.0-3.0x faster than the exact kinematics, trajectory within 1e-06 mm and "
        "2e-09 rad"
    )
    intro, table = dynamics_section(_summary())
    assert "Exudyn's full multibody corner" in intro and "0.01 mm" in intro
    assert list(table.columns)[-1] == "speed-up" and len(table) == 6
    assert DYNAMICS_TITLE == "What the table buys"


def test_trajectory_errors_against_exact():
    t = np.linspace(0.0, 1.0, 5)
    q = np.tile([0.0, 0.0, 0.0, 1.0], (5, 1))
    turned = np.tile([0.0, 0.0, np.sin(5e-7), np.cos(5e-7)], (5, 1))  # 1e-6 rad about z
    frames = []
    for name, dz, quat in (("exact", 0.0, q), ("table:a", 1e-3, turned)):
        frames.append(pd.DataFrame({
            "kinematics": name, "time_s": t, "travel_mm": t + dz, "qx": quat[:, 0],
            "qy": quat[:, 1], "qz": quat[:, 2], "qw": quat[:, 3], "spring_force_N": 2 * t + dz,
        }))  # fmt: skip
    err = trajectory_errors(pd.concat(frames, ignore_index=True))
    assert set(err.kinematics) == {"table:a"} and len(err) == 5
    np.testing.assert_allclose(err.travel_err_mm, 1e-3, rtol=1e-9)
    np.testing.assert_allclose(err.angle_err_rad, 1e-6, rtol=1e-9)
