"""`quatspline export`: what it writes, and one line with exit status 2 for bad input."""

import json
import os

import numpy as np
import pytest
from export_build import needs_cc

from quatspline.cli import main
from quatspline.export import c_sources, to_c
from quatspline.export.c_text import default_name
from quatspline.pose import PoseSpline


def one_line_error(capsys, *argv, match):
    assert main(["export", *map(str, argv)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("quatspline export: error: "), err
    assert match in err, err
    return err


def test_writes_the_c_files_with_the_default_name(tables, tmp_path, capsys):
    src = tmp_path / "my-rig 2.json"
    src.write_bytes(tables["sedan"].read_bytes())
    assert main(["export", str(src), "--c", str(tmp_path / "c")]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1 and "40 points" in out and "camber and toe" in out
    assert sorted(p.name for p in (tmp_path / "c").iterdir()) == ["my_rig_2.c", "my_rig_2.h"]
    header = (tmp_path / "c" / "my_rig_2.h").read_text()
    for decl in ("int my_rig_2_rotation(double t, double q[4]);",
                 "int my_rig_2_rate(double t, int order, int frame, double v[3]);",
                 "int my_rig_2_wheel_center(double t, int order, double c[3]);",
                 "int my_rig_2_alignment(double t, double *camber_deg, double *toe_deg);"):
        assert decl in header  # fmt: skip
    assert "does not extrapolate" in header


def test_a_bare_curve_has_no_wheel_centre_or_alignment(tables):
    texts = c_sources(PoseSpline.load(tables["bare"]), "bare")
    header = texts["bare.h"]
    assert "bare_EXTRAPOLATE 1" in header and "end segments' polynomials" in header
    assert "wheel_center(" not in header and "alignment(" not in header


@pytest.mark.parametrize(
    "stem,name",
    [("sedan", "sedan"), ("my-rig 2", "my_rig_2"), ("2024_front", "t2024_front"),
     ("int", "int_table"), ("---", "table")],
)  # fmt: skip
def test_default_names_are_c_identifiers(stem, name):
    assert default_name(stem) == name


def test_missing_file(tmp_path, capsys):
    one_line_error(capsys, tmp_path / "nope.json", "--c", tmp_path, match="no such file")


@pytest.mark.parametrize("name", ["9lives", "a-b", "_x", "double", "a" * 49, "é"])
def test_a_name_that_is_not_a_c_identifier(tables, tmp_path, capsys, name):
    one_line_error(capsys, tables["sedan"], "--c", tmp_path, "--name", name, match="--name")
    assert not list(tmp_path.iterdir())


def test_a_json_that_is_no_spline(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"hello": 1}')
    one_line_error(capsys, bad, "--c", tmp_path / "c", match="not a quatspline spline file")
    bad.write_text("not json")
    one_line_error(capsys, bad, "--c", tmp_path / "c", match="invalid JSON")
    assert not (tmp_path / "c").exists()


def test_a_newer_format_version(tables, tmp_path, capsys):
    doc = json.loads(tables["sedan"].read_text())
    doc["version"] = 99
    newer = tmp_path / "newer.json"
    newer.write_text(json.dumps(doc))
    one_line_error(capsys, newer, "--c", tmp_path / "c", match="newer")


def test_a_bare_map_has_no_wheel_centre_or_alignment(tmp_path, capsys):
    from scipy.spatial.transform import Rotation

    from quatspline import QuaternionSurface

    t, r = np.linspace(-50, 50, 5), np.linspace(-20, 20, 4)
    angles = np.stack(np.meshgrid(t, r, indexing="ij"), -1).reshape(-1, 2) * 1e-3
    QuaternionSurface(t, r, Rotation.from_euler("xz", angles)).save(tmp_path / "map.json")
    assert main(["export", str(tmp_path / "map.json"), "--c", str(tmp_path / "c")]) == 0
    assert "5 x 4 map" in capsys.readouterr().out
    header = (tmp_path / "c" / "map.h").read_text()
    assert "int map_rotation(double t, double r, double q[4]);" in header
    assert "wheel_center(" not in header and "alignment(" not in header


def test_nothing_to_do_and_a_bad_fmu_name(tables, tmp_path, capsys):
    one_line_error(capsys, tables["sedan"], match="nothing to do")
    one_line_error(capsys, tables["sedan"], "--fmu", tmp_path / "x.zip", match=".fmu")


def test_an_unwritable_path_leaves_nothing(tables, tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    one_line_error(capsys, tables["sedan"], "--c", blocker / "sub", match="cannot write")
    one_line_error(capsys, tables["sedan"], "--fmu", blocker / "x.fmu", match="cannot write")
    assert [p.name for p in tmp_path.iterdir()] == ["file"]


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root ignores permissions")
def test_a_read_only_directory(tables, tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        one_line_error(capsys, tables["sedan"], "--c", ro, match="cannot write")
        assert not list(ro.iterdir())
    finally:
        ro.chmod(0o700)


def test_a_failed_rename_leaves_neither_file(tables, tmp_path, monkeypatch):
    calls = []
    real = os.replace

    def failing(a, b):
        calls.append(b)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        return real(a, b)

    monkeypatch.setattr(os, "replace", failing)
    with pytest.raises(ValueError, match="No space left"):
        to_c(PoseSpline.load(tables["sedan"]), tmp_path, "sedan")
    assert len(calls) == 2 and not list(tmp_path.iterdir())


@needs_cc
def test_fmu_and_c_in_one_call(tables, tmp_path, capsys):
    assert main(["export", str(tables["design"]), "--c", str(tmp_path / "c"), "--fmu",
                 str(tmp_path / "d.fmu"), "--name", "design8"]) == 0  # fmt: skip
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 2 and "FMI 2.0 FMU design8" in out[1]
    assert (tmp_path / "c" / "design8.c").is_file() and (tmp_path / "d.fmu").is_file()


def test_fit_refuses_a_zero_spin_axis(tmp_path, capsys):
    from export_build import REPO

    table = REPO / "configs/tables/sedan_rig.csv"
    assert main(["fit", str(table), "-o", str(tmp_path / "s.json"), "--spin-axis", "0", "0",
                 "0"]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--spin-axis" in err
    assert not (tmp_path / "s.json").exists()
