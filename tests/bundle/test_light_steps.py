"""The light first steps' thread (``fabkit.bundle.run._LightSteps``): what the build loop learns
from it, in the steps' order; a failed step's dependents skipped, its independent steps run;
nothing started after a stop."""

from __future__ import annotations

import threading

import pytest

from fabkit.bundle import STEPS, Product, step
from fabkit.bundle.run import _SKIPPED, _STARTED, _LightSteps

KIND = "light-steps-test"


@pytest.fixture
def steps():
    gate = threading.Event()
    ran: list[str] = []

    @step("lt-make", "core", needs=("x",), makes=("a",), kind=KIND)
    def make(x):
        ran.append("lt-make")
        return (x + 1,)

    @step("lt-fail", "core", needs=("x",), makes=("b",), kind=KIND)
    def fail(x):
        ran.append("lt-fail")
        raise RuntimeError("no b")

    @step("lt-needs-b", "core", needs=("b",), makes=("c",), kind=KIND)
    def needs_b(b):
        ran.append("lt-needs-b")
        return (b,)

    @step("lt-file", "core", needs=("a",), kind=KIND)
    def file(a):
        ran.append("lt-file")
        gate.wait(5)
        return [Product("x", "a.txt", str(a).encode())]

    names = ["lt-make", "lt-fail", "lt-needs-b", "lt-file"]
    try:
        yield [STEPS[n] for n in names], gate, ran
    finally:
        for n in names:
            del STEPS[n]


def _all(light: _LightSteps, timeout: float = 5.0) -> list:
    out: list = []
    while light.left:
        light.wait(timeout)
        out += light.done()
    return out


def test_outcomes_come_in_order_and_a_failure_skips_only_what_needs_it(steps):
    todo, gate, ran = steps
    gate.set()
    light = _LightSteps(todo, {"x": 1})
    light.start()
    outcomes = [(s.name, value, outcome) for s, value, outcome in _all(light)]
    started = [name for name, _, outcome in outcomes if outcome is _STARTED]
    assert started == ["lt-make", "lt-fail", "lt-file"]  # the skipped one never starts
    ends = [(name, value, outcome) for name, value, outcome in outcomes if outcome is not _STARTED]
    assert [name for name, _, _ in ends] == ["lt-make", "lt-fail", "lt-needs-b", "lt-file"]
    assert ends[0][1] == (2,)
    assert isinstance(ends[1][2], RuntimeError) and str(ends[1][2]) == "no b"
    assert ends[2][2] is _SKIPPED
    assert ends[3][1] == [Product("x", "a.txt", b"2")]
    assert ran == ["lt-make", "lt-fail", "lt-file"] and light.left == 0


def test_the_build_loop_hears_of_each_step_while_the_next_runs_and_a_stop_starts_nothing_more(steps):
    todo, gate, ran = steps
    light = _LightSteps([todo[0], todo[3], todo[1]], {"x": 1})
    light.start()
    seen: list = []
    while not any(s.name == "lt-file" and o is _STARTED for s, _, o in seen):
        light.wait(5)
        seen += light.done()
    # lt-make's artefact is in the loop's hands while lt-file still runs (held by the gate)
    assert any(s.name == "lt-make" and v == (2,) for s, v, _ in seen)
    light.stop()
    gate.set()
    light._thread.join(5)
    assert "lt-fail" not in ran  # stopped before it started
