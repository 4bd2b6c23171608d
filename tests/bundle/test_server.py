"""The workers' server tells the build when it can fork workers (fabkit.bundle.ready), so the
build runs its light steps until then instead of waiting on the server."""

from __future__ import annotations

import os
import time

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
