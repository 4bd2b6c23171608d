"""Ctrl-C at any moment of a real `python -m fabkit build`: exit 130, one line, nothing left."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("cadquery", reason="the CAD import is the moment under test (fabkit[print])")

ROOT = Path(__file__).resolve().parents[1]


def _start(cwd: Path, group: bool = False) -> subprocess.Popen:
    # faulthandler: should the crash below come back, the child prints where it happened
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONFAULTHANDLER": "1"}
    return subprocess.Popen(
        [sys.executable, "-m", "fabkit", "build", "--preset", "tutorial", "-o", "bundle"],
        cwd=cwd,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=group,
    )


def _entry_point_ready(proc: subprocess.Popen) -> None:
    """Wait until the entry point has taken SIGTERM (the kernel's ``SigCgt`` mask in
    ``/proc/PID/status``: Python itself catches SIGINT but never SIGTERM, and
    :func:`fabkit.__main__.run` takes both as its first act). Before that moment an interrupt is
    the interpreter's own (while ``site`` loads: its traceback, exit 1), after it fabkit's."""
    bit = 1 << (signal.SIGTERM - 1)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        assert proc.poll() is None, "the command ended before taking SIGTERM"
        with contextlib.suppress(FileNotFoundError, ProcessLookupError):
            status = Path(f"/proc/{proc.pid}/status").read_text()
            caught = next(line.split()[1] for line in status.splitlines() if line.startswith("SigCgt:"))
            if int(caught, 16) & bit:
                return
        time.sleep(0.001)
    raise AssertionError("the entry point never took SIGTERM")


def _read_until(proc: subprocess.Popen, marker: str) -> str:
    seen = ""
    deadline = time.monotonic() + 120
    while marker not in seen and time.monotonic() < deadline:
        line = proc.stderr.readline()
        if not line:
            break
        seen += line
    assert marker in seen, seen
    return seen


# (progress line to wait for, extra delay in s). The build imports cadquery once, before its first
# step (workers fork from it, or from a server that imports it), 1 to 3.5 s: "building" + 0 s to
# + 1.2 s land in that import and in the starting of the workers, where an interrupt used to leave
# a half-started worker that printed a traceback after the build had exited (and, once on CI, a
# SIGSEGV); "parts" + 0.3 s while the CAD workers run; "masses" in the documents.
MOMENTS = [
    ("building", 0.0),
    ("building", 0.4),
    ("building", 0.8),
    ("building", 1.2),
    ("parts", 0.3),
    ("masses", 0.0),
]
IDS = [f"{marker}+{delay}s" for marker, delay in MOMENTS]


@pytest.mark.parametrize(("marker", "delay"), MOMENTS, ids=IDS)
def test_sigint_exits_130_and_leaves_nothing(tmp_path, marker, delay):
    proc = _start(tmp_path)
    seen = _read_until(proc, marker)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    rest = proc.stderr.read()
    code = proc.wait(timeout=60)
    stderr = seen + rest
    assert code == 130, stderr
    assert stderr.strip().splitlines()[-1] == "fabkit: interrupted; nothing left behind", stderr
    assert "Error" not in stderr and "Traceback" not in stderr, stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []


@pytest.mark.parametrize("delay", [0.0, 0.05, 0.1, 0.2])
def test_sigint_while_the_command_line_itself_loads(tmp_path, delay):
    """Before the first progress line: while fabkit imports its command line and starts."""
    proc = _start(tmp_path)
    _entry_point_ready(proc)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert stderr.strip().splitlines()[-1] == "fabkit: interrupted; nothing left behind", stderr
    assert "Traceback" not in stderr and "Error" not in stderr, stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []


# a moment while the workers run, named by a step's progress line (a fixed delay after one can
# outlast a fast build: the tutorial's whole build takes 2.5 s on a quiet machine)
WORKER_MOMENTS = [("parts", 0.0), ("parts", 0.3), ("plates", 0.0)]


@pytest.mark.parametrize(("marker", "delay"), WORKER_MOMENTS, ids=[f"{m}+{d}s" for m, d in WORKER_MOMENTS])
def test_ctrl_c_in_a_terminal_reaches_every_process_of_the_build(tmp_path, marker, delay):
    """A terminal sends SIGINT to the whole process group: the build's worker processes too."""
    proc = _start(tmp_path, group=True)
    seen = _read_until(proc, marker)
    time.sleep(delay)
    os.killpg(proc.pid, signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait(timeout=60) == 130, seen + rest
    assert (seen + rest).strip().splitlines()[-1] == "fabkit: interrupted; nothing left behind"
    assert "Traceback" not in rest and "Error" not in rest, rest
    assert sorted(p.name for p in tmp_path.iterdir()) == []


@pytest.mark.parametrize("delay", [0.0, 0.02, 0.1, 0.3, 1.0])
def test_ctrl_c_in_a_terminal_while_the_worker_server_imports_cadquery(tmp_path, delay):
    """``fabkit build`` starts the workers' server first thing; a terminal's Ctrl-C reaches it
    too, in the middle of its imports: the build handles it, the server prints nothing."""
    proc = _start(tmp_path, group=True)
    _entry_point_ready(proc)
    time.sleep(delay)
    os.killpg(proc.pid, signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait(timeout=60) == 130, rest
    time.sleep(0.5)  # what a server would print comes after the build has gone
    assert rest.strip().splitlines()[-1] == "fabkit: interrupted; nothing left behind", rest
    assert "Traceback" not in rest and "Error" not in rest, rest
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_sigint_during_the_cad_import_of_a_rebuild_keeps_the_old_bundle(tmp_path):
    (tmp_path / "bundle").mkdir()
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "fabkit",
            "build",
            "--preset",
            "tutorial",
            "-o",
            "bundle",
            "-q",
            "--only",
            "laser",
        ],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
    )
    assert proc.returncode == 0, proc.stderr
    before = {
        p.relative_to(tmp_path): p.read_bytes() for p in (tmp_path / "bundle").rglob("*") if p.is_file()
    }
    proc = _start(tmp_path)
    _read_until(proc, "building")
    time.sleep(0.5)  # in the CAD import
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=60) == 130
    after = {p.relative_to(tmp_path): p.read_bytes() for p in (tmp_path / "bundle").rglob("*") if p.is_file()}
    assert after == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bundle"]


SWALLOWED = """
import os, signal, sys, time
import fabkit.checks.report as report
from fabkit.cli import main

checked = report.check_design


def check_design(design):
    # what a library's optional import does to a Ctrl-C that lands in an extension module's
    # initialisation: reported as an ImportError, and that one swallowed
    try:
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1)
        except KeyboardInterrupt as exc:
            raise ImportError("interrupted in the extension's initialisation") from exc
    except ImportError:
        pass
    return checked(design)


report.check_design = check_design
sys.exit(main(["build", "--preset", "tutorial", "-o", "bundle", "--only", "laser"]))
"""


def test_an_interrupt_swallowed_where_it_landed_still_stops_the_build(tmp_path):
    run = subprocess.run(
        [sys.executable, "-c", SWALLOWED],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 130, run.stderr
    assert run.stderr.strip().splitlines()[-1] == "fabkit: interrupted; nothing left behind", run.stderr
    assert "Traceback" not in run.stderr, run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []
