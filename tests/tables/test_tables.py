import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from quatspline.cli import main
from quatspline.metrics import angle_between
from quatspline.tables import MATRIX_COLUMNS, TableError, read_table


def test_suite_datapoints_load_as_they_are(suite_files):
    path, _ = suite_files
    df = pd.read_csv(path)
    t = read_table(path)
    assert len(t) == 33
    np.testing.assert_array_equal(t.travel, df.travel_mm.to_numpy())
    np.testing.assert_array_equal(t.rotation.as_quat(), df[["qx", "qy", "qz", "qw"]].to_numpy())
    np.testing.assert_array_equal(t.wheel_centre, df[["wc_x", "wc_y", "wc_z"]].to_numpy())
    np.testing.assert_array_equal(t.body_rate, df[["wx_body", "wy_body", "wz_body"]].to_numpy())


def _write(df, path, comment=None, na_rep="NaN"):
    with open(path, "w") as fh:
        if comment:
            fh.write(comment)
        df.to_csv(fh, index=False, float_format="%.17g", na_rep=na_rep)
    return path


@pytest.fixture
def suite(suite_files):
    df = pd.read_csv(suite_files[0])
    return df, Rotation.from_quat(df[["qx", "qy", "qz", "qw"]].to_numpy())


@pytest.mark.parametrize("sep", [";", "\t"])
def test_semicolon_and_tab_tables_read_as_commas_do(suite_files, tmp_path, sep):
    df = pd.read_csv(suite_files[0])
    path = tmp_path / "locale.csv"
    with open(path, "w") as fh:
        fh.write("# exported by a spreadsheet, a comment line with, commas\n")
        df.to_csv(fh, index=False, sep=sep, float_format="%.17g")
    t, ref = read_table(path), read_table(suite_files[0])
    np.testing.assert_array_equal(t.travel, ref.travel)
    np.testing.assert_array_equal(t.rotation.as_quat(), ref.rotation.as_quat())
    np.testing.assert_array_equal(t.wheel_centre, ref.wheel_centre)
    # the command reads it too
    assert main(["check", str(path)]) == 0


def test_a_decimal_comma_is_named(suite_files, tmp_path):
    df = pd.read_csv(suite_files[0])
    path = tmp_path / "comma.csv"
    df.to_csv(path, index=False, sep=";", decimal=",")
    with pytest.raises(TableError, match=r"line 2, column 'travel_mm': '-80(,0)?' is not a number "
                       r"\(a decimal comma\? write numbers with a decimal point\)"):
        read_table(path)


def test_other_orientation_formats_give_the_same_rotations(suite, tmp_path):
    df, rot = suite
    base = pd.DataFrame({"stroke": df.travel_mm})
    m = rot.as_matrix().reshape(-1, 9)
    mat = base.assign(**{c: m[:, k] for k, c in enumerate(MATRIX_COLUMNS)})
    eul = base.assign(
        **dict(zip(["yaw", "pitch", "roll"], rot.as_euler("ZYX", degrees=True).T, strict=True))
    )
    q = rot.as_quat()
    sf = base.assign(e0=q[:, 3], e1=q[:, 0], e2=q[:, 1], e3=q[:, 2])
    tables = [
        read_table(_write(mat, tmp_path / "m.csv", "# made by a test\n"), time_column="stroke"),
        read_table(
            _write(eul, tmp_path / "e.csv"),
            time_column="stroke",
            euler="ZYX",
            columns=["yaw", "pitch", "roll"],
            degrees=True,
        ),
        read_table(
            _write(sf, tmp_path / "q.csv"),
            time_column="stroke",
            scalar_first=True,
            columns=["e0", "e1", "e2", "e3"],
        ),
    ]
    for t in tables:
        np.testing.assert_array_equal(t.travel, df.travel_mm.to_numpy())
        assert angle_between(t.rotation, rot).max() < 1e-14  # round-off of the conversions
        assert t.wheel_centre is None


def _corrupt(df, kind):
    df = df[["travel_mm", "qx", "qy", "qz", "qw", "wc_x", "wc_y", "wc_z"]].copy()
    if kind == "decreasing":
        df.loc[5, "travel_mm"] = df.loc[4, "travel_mm"]
    elif kind in ("nan", "empty"):
        df.loc[7, "qy"] = np.nan
    elif kind == "text":
        df["qz"] = df["qz"].astype(object)
        df.loc[2, "qz"] = "0.1o"
    elif kind == "misnamed":
        df = df.rename(columns={"qw": "q_w"})
    elif kind == "partial_wc":
        df = df.drop(columns="wc_z")
    elif kind == "few":
        df = df.iloc[:1]
    elif kind == "zero":
        df.loc[3, ["qx", "qy", "qz", "qw"]] = 0.0
    return df


@pytest.mark.parametrize(
    "kind, match",
    [
        ("decreasing", r"line 7, column 'travel_mm'.*strictly increasing"),
        ("nan", r"line 9, column 'qy': NaN \(not a finite number\)"),
        ("empty", r"line 9, column 'qy': empty cell \(a missing value\)"),
        ("text", r"line 4, column 'qz': '0.1o' is not a number"),
        ("misnamed", r"missing column 'qw' \(quaternion, scalar-last\); did you mean 'q_w'\?"),
        ("partial_wc", r"has wc_x, wc_y but not wc_z"),
        ("few", r"1 data rows, need at least 2"),
        ("zero", r"line 5: zero quaternion"),
    ],
)
def test_bad_tables_name_the_file_and_line_or_column(suite, tmp_path, kind, match):
    na_rep = "" if kind == "empty" else "NaN"
    path = _write(_corrupt(suite[0], kind), tmp_path / f"{kind}.csv", na_rep=na_rep)
    with pytest.raises(TableError, match=match) as exc:
        read_table(path)
    assert str(exc.value).startswith(str(path))


def test_unreadable_files(tmp_path):
    (tmp_path / "bin.csv").write_bytes(b"travel_mm,qx\n\xff\xfe\x00")
    (tmp_path / "empty.csv").write_text("# only a comment\n")
    (tmp_path / "ragged.csv").write_text("travel_mm,qx,qy,qz,qw\n0,0,0,0,1\n1,0,0,1\n")
    (tmp_path / "dup.csv").write_text("travel_mm,qx,qx,qz,qw\n0,0,0,0,1\n")
    cases = {
        tmp_path / "missing.csv": "no such file",
        tmp_path: "is a directory",
        tmp_path / "bin.csv": "not a UTF-8 text file",
        tmp_path / "empty.csv": r"empty file \(no header row\)",
        tmp_path / "ragged.csv": "line 3: 4 fields, the header has 5",
        tmp_path / "dup.csv": "column 'qx' appears more than once",
    }
    for path, match in cases.items():
        with pytest.raises(TableError, match=match):
            read_table(path)


def test_a_matrix_that_is_not_a_rotation(suite, tmp_path):
    df, rot = suite
    m = rot.as_matrix().reshape(-1, 9)
    m[4] *= 1.001  # scaled: |R^T R - I| = 2e-3
    mat = pd.DataFrame(
        {"travel_mm": df.travel_mm, **{c: m[:, k] for k, c in enumerate(MATRIX_COLUMNS)}}
    )
    with pytest.raises(TableError, match=r"line 6: r11..r33 is not a rotation matrix"):
        read_table(_write(mat, tmp_path / "m.csv"))


@pytest.mark.parametrize("kind", ["decreasing", "nan", "misnamed", "few"])
def test_cli_bad_table_one_line(suite, tmp_path, capsys, kind):
    path = _write(_corrupt(suite[0], kind), tmp_path / f"{kind}.csv")
    for cmd in (["check", str(path)], ["fit", str(path), "-o", str(tmp_path / "s.json")]):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith(f"quatspline {cmd[0]}: error: {path}")
    assert not (tmp_path / "s.json").exists()


def test_console_script_bad_table_no_traceback(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("travel_mm,qx,qy,qz,qw\n0,0,0,0,1\n-1,0,0,0,1\n")
    proc = subprocess.run(
        [sys.executable, "-m", "quatspline", "check", str(path)], capture_output=True, text=True
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr == (
        f"quatspline check: error: {path}, line 3, column 'travel_mm': travel -1.0 after 0.0 "
        "(line 2); travel must be strictly increasing\n"
    )
