"""`fabkit control ...`: JSON out, exit codes, nothing written on bad input."""

from __future__ import annotations

import json

import numpy as np

from fabkit.control import TendonRobot


def test_solve_tensions_and_lengths(run_cli, tmp_path):
    code, out, _ = run_cli("control", "solve", "--tensions", "2,0,0,0")
    data = json.loads(out)
    assert code == 0 and data["converged"] and data["tip_mm"][0] > 5
    png = tmp_path / "shape.png"
    code, out, _ = run_cli(
        "control", "solve", "chapter-continuum", "--lengths", "5 0 0 0", "--pull", "-o", png
    )
    assert code == 0 and png.read_bytes()[:4] == b"\x89PNG"
    assert len(json.loads(out)["shape_mm"]) == 23


def test_bad_input_exits_2_and_writes_nothing(run_cli, tmp_path):
    png = tmp_path / "shape.png"
    code, _, err = run_cli("control", "solve", "--tensions=-1,0,0,0", "-o", png)
    assert code == 2 and "--tensions: -1 N" in err and not png.exists()
    code, _, err = run_cli("control", "solve", "--lengths", "1,2,3")
    assert code == 2 and "3 values" in err
    bad = tmp_path / "bad.toml"
    bad.write_text("[spines]\ncompressibility = -1\n")
    code, _, err = run_cli("control", "solve", bad, "--tensions", "0,0,0,0")
    assert code == 2 and "spines.compressibility: -1 mm/N must be at least 0 mm/N" in err
    code, _, err = run_cli(
        "control", "babble", "-n", "10", "-o", tmp_path / "nofolder" / "x.parquet", "--workers", "0", "-q"
    )
    assert code == 3


def test_babble_train_evaluate(run_cli, tmp_path):
    data = tmp_path / "data.parquet"
    code, out, _ = run_cli("control", "babble", "-n", "300", "-o", data, "--workers", "0", "-q")
    assert code == 0 and json.loads(out)["samples"] == 300
    robot = TendonRobot.from_preset("chapter-continuum")
    rng = np.random.default_rng(1)
    lengths = robot.rest_lengths_mm - rng.uniform(0, 10, (30, 4))
    tips = robot.solve_batch(lengths).tip_mm + [1.0, 0.0, -2.0]
    real = tmp_path / "real.csv"
    from fabkit.control.learn import real_csv_bytes

    real.write_bytes(real_csv_bytes(lengths, tips))
    model = tmp_path / "model"
    code, out, err = run_cli("control", "train", data, "--real", real, "-o", model, "--max-iter", "40")
    assert code == 0, err
    targets = tmp_path / "targets.csv"
    targets.write_text("x_mm,y_mm,z_mm\n10,0,215\n0,-10,214\n")
    code, out, err = run_cli("control", "evaluate", model, "--targets", targets)
    assert code == 0, err
    assert set(json.loads(out)["policies"]) == {"inverse", "A_open", "B"}
    code, _, err = run_cli("control", "evaluate", tmp_path, "--targets", targets)
    assert code == 2
