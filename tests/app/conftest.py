"""A real `fabkit app` process for the tests of tests/app/: started on a free port in a folder of
its own, its URL read from its first line, stopped with Ctrl-C (SIGINT) at the end; and a trained
model folder for the Tendon robot page, made the way a user makes one."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class RunningApp:
    proc: subprocess.Popen
    url: str
    cwd: Path
    output: Path

    def interrupt(self, timeout: float = 60) -> tuple[int, str]:
        """Ctrl-C; (exit code, stderr)."""
        self.proc.send_signal(signal.SIGINT)
        self.proc.communicate(timeout=timeout)
        return self.proc.returncode, self.stderr()

    def stderr(self) -> str:
        return (self.cwd / "app.err").read_text()


def start_app(cwd: Path, *args: str, wait: float = 240) -> RunningApp:
    """`fabkit app ARGS --port FREE -o out` in ``cwd``; returns once it printed its URL."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    port = free_port()
    with open(cwd / "app.err", "w") as err:  # a file: a pipe nobody reads could fill and stop it
        proc = subprocess.Popen(
            [sys.executable, "-m", "fabkit", "app", *args, "--port", str(port), "-o", "out"],
            cwd=cwd,
            env=env,
            stdout=subprocess.PIPE,
            stderr=err,
            text=True,
        )
    deadline = time.monotonic() + wait
    assert proc.stdout is not None
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            proc.communicate()
            raise AssertionError(f"fabkit app ended ({proc.returncode}): {(cwd / 'app.err').read_text()}")
        if line.startswith("fabkit app: http"):
            url = line.split()[2]
            return RunningApp(proc, url, cwd, cwd / "out")
    proc.kill()
    raise AssertionError("fabkit app printed no URL")


@contextmanager
def app_running(cwd: Path, *args: str) -> Iterator[RunningApp]:
    """`fabkit app ARGS` (:func:`start_app`), stopped by Ctrl-C (or killed) at the end."""
    pytest.importorskip("viser", reason="fabkit app needs viser (fabkit[app])")
    pytest.importorskip("trimesh", reason="the reconfiguration scenes need trimesh (fabkit[reconfig])")
    app = start_app(cwd, *args)
    try:
        yield app
    finally:
        if app.proc.poll() is None:
            app.proc.send_signal(signal.SIGINT)
            try:
                app.proc.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                app.proc.kill()
                app.proc.communicate()


@pytest.fixture
def running_app(tmp_path: Path) -> Iterator[RunningApp]:
    with app_running(tmp_path) as app:
        yield app


# the model folder: a robot of its own and the smallest training that still gives a usable policy
SHORT_DISCS = 10
"""The model's robot has 10 discs where the preset has 12: 9 pitches of 20 mm, a 180 mm spine
(the preset's 11 give 220 mm), so a page that took the preset instead of the model's robot shows."""
MODEL_SAMPLES = 2000
MODEL_EPOCHS = 200
"""2000 babbling samples and at most 200 epochs: measured on the shared 2-core machine (load 3-6),
about 15 s for both commands, and the inverse network then puts the model's tip within 3.7 mm of
30 targets drawn over the babbled range (mean 1.1 mm); 1000 samples and 100 epochs missed by up to
12.5 mm, 1500 and 150 by up to 6 mm."""


def short_robot_file(folder: Path) -> Path:
    """The chapter-continuum preset with 10 discs, as a parameter file."""
    text = (ROOT / "fabkit" / "params" / "presets" / "chapter-continuum.toml").read_text("utf-8")
    assert text.count("\ncount = 12\n") == 1  # the discs' count; spines and tendons have 4
    path = folder / "short-continuum.toml"
    path.write_text(text.replace("\ncount = 12\n", f"\ncount = {SHORT_DISCS}\n"), "utf-8")
    return path


@dataclass(frozen=True)
class TrainedModel:
    folder: Path
    """What `fabkit control train -o` wrote."""
    robot_file: Path
    """The parameter file of the robot it was trained on."""


@pytest.fixture(scope="session")
def trained_model(tmp_path_factory) -> TrainedModel:
    """A model folder made by the commands a user runs: `fabkit control babble` on the 10-disc robot,
    its own solves as the "real" samples (the page shows the model, so the error model has nothing
    to learn), then `fabkit control train`. Once per session."""
    pytest.importorskip("sklearn", reason="training needs scikit-learn (fabkit[control])")
    pytest.importorskip("pyarrow", reason="the babbling table is Parquet (fabkit[control])")
    import numpy as np

    from fabkit.cli import main
    from fabkit.control.learn import real_csv_bytes
    from fabkit.control.robot import TendonRobot

    work = tmp_path_factory.mktemp("control-model")
    robot_file = short_robot_file(work)
    data, real, folder = work / "data.parquet", work / "real.csv", work / "model"
    babble = ["control", "babble", str(robot_file), "-n", str(MODEL_SAMPLES), "-o", str(data)]
    assert main([*babble, "--workers", "0", "-q"]) == 0
    robot = TendonRobot.from_file(robot_file)
    lengths = robot.rest_lengths_mm - np.random.default_rng(1).uniform(0.0, 10.0, (20, robot.tendons))
    real.write_bytes(real_csv_bytes(lengths, robot.solve_batch(lengths).tip_mm))
    train = ["control", "train", str(data), "--robot", str(robot_file), "--real", str(real)]
    assert main([*train, "-o", str(folder), "--max-iter", str(MODEL_EPOCHS)]) == 0
    return TrainedModel(folder, robot_file)
