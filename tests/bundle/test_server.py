"""The workers' server tells the build when it can fork workers (fabkit.bundle.ready), so the
build runs its light steps until then instead of waiting on the server."""

from __future__ import annotations

import os
import time

import pytest

from fabkit.bundle.graph import GROUPS, INPUTS, plan
from fabkit.bundle.run import _context, _first_steps


def test_the_server_says_when_it_is_ready_and_leaves_the_environment_alone():
    before = os.environ.get("FABKIT_SERVER_READY")
    _, ready = _context(plan(GROUPS, "link", ()))
    assert os.environ.get("FABKIT_SERVER_READY") == before
    deadline = time.monotonic() + 120  # the server imports cadquery: seconds, more on a busy machine
    while not ready() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert ready()


def test_the_first_steps_are_light_and_need_only_the_inputs_and_each_other():
    steps = plan(GROUPS, "link", ())
    first = _first_steps(steps)
    made = set(INPUTS)
    assert first and all(not s.heavy for s in first)
    for s in first:
        assert set(s.needs) <= made, s.name
        made |= set(s.makes)
    assert {"place-pieces", "sewing-guide"} <= {s.name for s in first}


def test_workers_take_the_costliest_chain_first():
    """The chain of a step is its cost plus the costliest chain of the steps that need what it
    makes: worked by hand on a small graph, and on the tutorial's plan the print model outranks
    the plates and the assembly guide outranks the files that only write bytes made before."""
    from fabkit.bundle.graph import Step
    from fabkit.bundle.run import _chains

    def s(name, needs=(), makes=(), cost=0.05):
        return Step(name, "core", tuple(needs), tuple(makes), lambda: None, cost=cost)

    steps = [
        s("a", makes=("x",), cost=1.0),
        s("b", needs=("x",), makes=("y",), cost=0.1),
        s("c", makes=("z",), cost=0.5),
        s("file-1", needs=("y",), cost=0.2),
        s("file-2", needs=("y", "z"), cost=0.3),
    ]
    chain = _chains(steps)
    assert chain["file-2"] == pytest.approx(0.3) and chain["b"] == pytest.approx(0.1 + 0.3)
    assert chain["a"] == pytest.approx(1.0 + 0.1 + 0.3) and chain["c"] == pytest.approx(0.5 + 0.3)

    real = _chains(plan(GROUPS, "link", ()))
    assert real["termination-estimates"] > real["plates"] and real["spine-estimates"] > real["plate-3mfs"]
    assert real["assembly-guide"] > max(real[n] for n in ("plate-files", "bom-file", "print-report-file"))


def test_a_script_that_builds_when_imported_is_told_to_guard_its_build(tmp_path):
    """The build's workers import the main module again (multiprocessing's forkserver): a script
    that builds outside ``if __name__ == "__main__":`` would build again in each of them. Each
    worker ends quietly, and the build says once what to do, instead of a BrokenProcessPool."""
    import subprocess
    import sys

    script = tmp_path / "unguarded.py"
    script.write_text('import fabkit\nfabkit.build_bundle(fabkit.load_preset("tutorial"), "bundle")\n')
    env = dict(os.environ, FABKIT_WORKERS="2")
    result = subprocess.run(
        [sys.executable, script.name], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 1, result.stderr
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("fabkit.errors.BuildError: the build's worker processes import the main module")
    assert str(script) in last and 'if __name__ == "__main__":' in last and last.endswith("nothing written")
    assert "BrokenProcessPool" not in result.stderr
    assert result.stderr.count("Traceback") == 1  # the script's own; none from the workers
    assert sorted(p.name for p in tmp_path.iterdir()) == ["unguarded.py"]
