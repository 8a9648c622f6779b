"""Pose files (bit-identical reload, corrupt and newer files) and the fit/eval commands."""

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

from quatspline import QuaternionBSpline
from quatspline.cli import main
from quatspline.pose import POSE_VERSION, PoseSpline
from quatspline.tables import read_table

EXAMPLE = REPO / "configs" / "tables" / "sedan_rig.csv"


@pytest.fixture(scope="module")
def table(suite_files):
    return read_table(suite_files[0])


@pytest.mark.parametrize("boundary", ["paper", "not-a-knot", "clamped"])
def test_pose_file_reloads_bit_identically(table, tmp_path, boundary):
    pose = PoseSpline.from_table(table, boundary)
    path = tmp_path / "pose.json"
    pose.save(path, metadata={"rig": "test"})
    back = PoseSpline.load(path)
    x = np.linspace(table.travel[0], table.travel[-1], 997)
    assert np.array_equal(back(x).as_quat(), pose(x).as_quat())
    for order in (0, 1, 2, 3):
        assert np.array_equal(back.wheel_centre(x, order), pose.wheel_centre(x, order))
        if order:
            assert np.array_equal(back(x, order, "space"), pose(x, order, "space"))
    assert back.position_bc == pose.position_bc and back.metadata == {"rig": "test"}
    # the file is the orientation spline's own: QuaternionBSpline.load reads it
    plain = QuaternionBSpline.load(path)
    assert np.array_equal(plain(x).as_quat(), pose(x).as_quat())
    assert plain.metadata["pose"]["version"] == POSE_VERSION


def test_pose_file_without_position(table, tmp_path):
    pose = PoseSpline(table.travel, table.rotation)
    pose.save(tmp_path / "p.json")
    back = PoseSpline.load(tmp_path / "p.json")
    assert not back.has_position and back.metadata is None


def _edit(path, change):
    doc = json.loads(path.read_text())
    change(doc["metadata"]["pose"])
    path.write_text(json.dumps(doc))


@pytest.mark.parametrize(
    "change, match",
    [
        (lambda p: p.update(version=POSE_VERSION + 1), "newer than this quatspline reads"),
        (lambda p: p.update(format="other"), "corrupt pose data: metadata 'pose' has format"),
        (lambda p: p["position"].pop("coefficients"), "corrupt pose data: 'coefficients'"),
        (lambda p: p["position"]["breakpoints"].reverse(), "breakpoints differ"),
        (lambda p: p["position"].update(coefficients=[[1.0]]), r"coefficients of shape \(1, 1\)"),
    ],
)
def test_corrupt_or_newer_pose_files(table, tmp_path, change, match):
    path = tmp_path / "p.json"
    PoseSpline.from_table(table).save(path)
    _edit(path, change)
    with pytest.raises(ValueError, match=match):
        PoseSpline.load(path)


def test_fit_then_eval_matches_the_library(tmp_path, capsys):
    spline = tmp_path / "s.json"
    assert main(["fit", str(EXAMPLE), "-o", str(spline), "--boundary", "paper"]) == 0
    assert "40 points" in capsys.readouterr().out
    pose = PoseSpline.from_table(read_table(EXAMPLE), "paper")
    x = np.linspace(-80.0, 80.0, 7)
    for order, frame in ((0, "body"), (1, "space"), (2, "body"), (3, "body")):
        out = tmp_path / f"o{order}.csv"
        args = ["eval", str(spline), "--grid", "-80", "80", "7", "--order", str(order)]
        assert main([*args, "--frame", frame, "-o", str(out)]) == 0
        df = pd.read_csv(out)
        np.testing.assert_array_equal(df.travel_mm, x)
        if order == 0:
            q = df[["qx", "qy", "qz", "qw"]].to_numpy()
            ref = pose(x).as_quat()
            np.testing.assert_array_equal(np.abs(q), np.abs(ref))  # up to the sign (continuous)
            assert list(df.columns[-3:]) == ["wc_x", "wc_y", "wc_z"]
        else:
            rate = df.iloc[:, 1:4].to_numpy()
            np.testing.assert_array_equal(rate, pose(x, order, frame))
            assert df.columns[1].endswith(f"_{frame}")
        np.testing.assert_array_equal(df.iloc[:, -3:].to_numpy(), pose.wheel_centre(x, order))
    # stdout, --at
    assert main(["eval", str(spline), "--at", "-12.5", "30"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "travel_mm,qx,qy,qz,qw,wc_x,wc_y,wc_z" and len(lines) == 3


def test_eval_errors(tmp_path, capsys):
    spline = tmp_path / "s.json"
    main(["fit", str(EXAMPLE), "-o", str(spline)])
    assert main(["eval", str(spline), "--at", "120"]) == 2
    err = capsys.readouterr().err
    # the command names its own flag, not the library's keyword
    assert "outside the data range" in err and "pass --extrapolate" in err
    assert "extrapolate=True" not in err
    assert main(["eval", str(spline), "--grid", "0", "1", "x"]) == 2
    assert "--grid NUM must be a positive integer" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert main(["eval", str(bad), "--at", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(bad) in err


def test_eval_extrapolates_with_its_flag(tmp_path, capsys):
    spline = tmp_path / "s.json"
    main(["fit", str(EXAMPLE), "-o", str(spline)])
    out = tmp_path / "x.csv"
    assert main(["eval", str(spline), "--at", "-85", "85", "--extrapolate", "-o", str(out)]) == 0
    pose = PoseSpline.load(spline)
    pose.orientation.extrapolate = pose.position.extrapolate = True
    df = pd.read_csv(out)
    ref = pose(np.array([-85.0, 85.0]))
    np.testing.assert_array_equal(np.abs(df[["qx", "qy", "qz", "qw"]]), np.abs(ref.as_quat()))
    np.testing.assert_array_equal(df.iloc[:, -3:], pose.wheel_centre(np.array([-85.0, 85.0])))
    assert main(["eval", str(spline), "--at", "85"]) == 2  # the file itself is unchanged
    capsys.readouterr()


def test_suite_datapoints_fit_as_they_are(suite_files, tmp_path):
    assert main(["fit", str(suite_files[0]), "-o", str(tmp_path / "s.json")]) == 0
    assert (
        main(["fit", str(suite_files[0]), "-o", str(tmp_path / "c.json"), "--boundary", "clamped"])
        == 0
    )


def test_the_command_needs_no_pandas(tmp_path):
    code = (
        "import sys; from quatspline.cli import main; "
        f"rc = main(['check', {str(EXAMPLE)!r}, '--json']); "
        f"rc += main(['fit', {str(EXAMPLE)!r}, '-o', {str(tmp_path / 's.json')!r}]); "
        f"rc += main(['eval', {str(tmp_path / 's.json')!r}, '--at', '0']); "
        "assert rc == 0; assert 'pandas' not in sys.modules, 'pandas imported'; "
        "assert 'matplotlib' not in sys.modules"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_readme_own_table_commands(tmp_path):
    text = (REPO / "README.md").read_text()
    block = text.split("<!-- own-table -->", 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    (tmp_path / "configs").symlink_to(REPO / "configs")
    outputs = []
    for line in block.strip().splitlines():
        cmd = line.split("  #", 1)[0].split()
        assert cmd[0] == "quatspline"
        proc = subprocess.run(
            [sys.executable, "-m", "quatspline", *cmd[1:]],
            cwd=tmp_path,
            capture_output=True,
            text=True,
        )
        assert proc.returncode == 0, (line, proc.stderr)
        outputs.append(proc.stdout)
    assert "estimated max error" in outputs[0]
    assert json.loads(outputs[1])["max_error_rad"] > 0
    assert outputs[3].splitlines()[0] == "travel_mm,qx,qy,qz,qw,wc_x,wc_y,wc_z"
    rates = pd.read_csv(tmp_path / "rates.csv")
    assert list(rates.columns[:4]) == ["travel_mm", "wx_space", "wy_space", "wz_space"]
