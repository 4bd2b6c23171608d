"""Babbling on Dask, the table, calibration, the networks, the GP and the policies (small sizes)."""

from __future__ import annotations

import numpy as np
import pytest

from fabkit.bundle.writer import write_folder
from fabkit.cluster import dask_client
from fabkit.control import TendonRobot
from fabkit.control.babble import BabbleSpec, babble, columns, read_table, table_bytes
from fabkit.control.benchmark import STAND_IN, run_benchmark, stand_in_robot
from fabkit.control.learn import (
    ControlModel,
    DataError,
    calibrate_modulus,
    read_real_csv,
    real_csv_bytes,
    with_modulus_factor,
)

ROBOT = TendonRobot.from_preset("chapter-continuum")
SPEC = BabbleSpec(walk_length=40)


def test_babbling_on_a_local_cluster_matches_one_process(tmp_path):
    local = babble(ROBOT, 100, seed=7, spec=SPEC)
    with dask_client(workers=2, processes=False) as cl:
        remote = babble(ROBOT, 100, seed=7, spec=SPEC, dask_client=cl)
    assert list(local.columns) == columns(4) and len(local) == 100
    np.testing.assert_allclose(remote[["x_mm", "y_mm", "z_mm"]], local[["x_mm", "y_mm", "z_mm"]])
    assert local["converged"].all()
    # the chapter's (u_i, p_i, p_{i+1}): p_i of a step is p_{i+1} of the one before
    walk = local[local["walk"] == 0]
    np.testing.assert_allclose(walk["x0_mm"].to_numpy()[1:], walk["x_mm"].to_numpy()[:-1])
    # canonical lengths: a slack tendon's length is its just-taut length
    slack = local["tau1_n"] == 0
    assert (local.loc[slack, "C1_mm"] <= local.loc[slack, "L1_mm"] + 1e-9).all()
    path = tmp_path / "data.parquet"
    path.write_bytes(table_bytes(local, path.suffix))
    np.testing.assert_allclose(read_table(path)["z_mm"], local["z_mm"])


def test_calibration_finds_the_modulus_of_a_stiffer_robot():
    real = with_modulus_factor(ROBOT, 1.4)
    rng = np.random.default_rng(0)
    lengths = real.rest_lengths_mm - rng.uniform(0, 12, (12, 4))
    tips = real.solve_batch(lengths).tip_mm
    factor, rms = calibrate_modulus(ROBOT, lengths, tips)
    assert factor == pytest.approx(1.4, rel=0.01) and rms < 0.2


def test_real_csv_round_trip_and_errors(tmp_path):
    lengths = ROBOT.rest_lengths_mm - np.arange(20).reshape(5, 4)
    tips = np.arange(15.0).reshape(5, 3)
    (tmp_path / "real.csv").write_bytes(real_csv_bytes(lengths, tips))
    got_l, got_t, before = read_real_csv(tmp_path / "real.csv", 4)
    np.testing.assert_allclose(got_l, lengths)
    np.testing.assert_allclose(before[1:], tips[:-1])
    (tmp_path / "bad.csv").write_text("L1_mm,L2_mm,x_mm\n1,2,3\n")
    with pytest.raises(DataError, match="missing column.*L3_mm"):
        read_real_csv(tmp_path / "bad.csv", 4)


def test_benchmark_pipeline_small_and_policy_a_beats_the_inverse_alone(tmp_path):
    said: list[str] = []
    report = run_benchmark(ROBOT, n_sim=600, n_real=60, n_targets=12, seed=3, max_iter=60, log=said.append)
    # progress on every phase, and on each network and policy within training and evaluation
    for phase in ("1/4, calibration", "2/4, babbling", "3/4, training", "4/4, evaluation"):
        assert sum(phase in m for m in said) >= 2, phase
    assert sum("training " in m and "epochs in" in m for m in said) == 3
    assert sum("evaluation " in m and "policy" in m for m in said) == 5
    for name in ("inverse", "A", "A_open", "B", "C"):
        assert report[name]["mean_mm"] > 0 and report[name]["p90_mm"] >= report[name]["mean_mm"] * 0.5
    assert report["A"]["mean_mm"] < report["inverse"]["mean_mm"]
    model: ControlModel = report["_objects"]["model"]
    write_folder(tmp_path / "model", model.files())
    again = ControlModel.load(tmp_path / "model")
    t = report["_objects"]["targets"][:3]
    np.testing.assert_allclose(again.policy_inverse(t, t), model.policy_inverse(t, t))


def test_stand_in_carries_the_builds_tendon_radius_play():
    """Item 5: the stand-in's tendons run off their nominal radius by up to the hole play, (hole -
    wire) / 2 = (1.5 - 0.5) / 2 mm, as STAND_IN places them."""
    real = stand_in_robot(ROBOT, STAND_IN)
    play = (ROBOT.design.discs.tendon_hole_diameter - ROBOT.design.tendons.diameter) / 2
    radii = np.linalg.norm(real.model.tendon_offsets[:, :2], axis=1)
    np.testing.assert_allclose(
        radii - ROBOT.design.tendons.radius, np.array(STAND_IN.tendon_radius_play) * play
    )
    assert np.all(np.abs(radii - ROBOT.design.tendons.radius) <= play + 1e-12)


def test_stand_in_differs_from_the_model():
    real = stand_in_robot(ROBOT, STAND_IN)
    a = ROBOT.solve_lengths(ROBOT.rest_lengths_mm - [6, 0, 0, 0]).tip_mm
    b = real.solve_lengths(real.rest_lengths_mm - [6, 0, 0, 0]).tip_mm
    assert np.linalg.norm(a - b) > 5
