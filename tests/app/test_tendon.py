"""The Tendon robot page with a trained model folder (tests/app/conftest.py makes one with `fabkit
control babble` and `fabkit control train` on a 10-disc robot): the page takes the model's robot,
a reachable target gets tendon lengths whose shape is what any solve of them gives and whose tip
is near the target, a target beyond reach is refused with its reason, and the page says so
instead of stopping.

The targets are tips the robot reaches under known tendon lengths (a forward solve), so what is
expected does not depend on the policy. The tolerance is policy C's e_c (15 mm, the chapter's mean
goal error of policy A): the error above which fabkit's own policies deem a command failed.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np
import pytest

pytest.importorskip("scipy", reason="the rod model needs scipy (fabkit[control])")

from fabkit.app.tendon import TendonState  # noqa: E402
from fabkit.control.learn import E_C_MM  # noqa: E402
from fabkit.control.robot import ControlInputError, TendonRobot  # noqa: E402
from tests.app.conftest import SHORT_DISCS  # noqa: E402

# the model's robot: 10 discs 10 mm thick with 10 mm between them, 9 pitches of 20 mm
SHORT_LENGTH_MM = (SHORT_DISCS - 1) * (10.0 + 10.0)
# pulls (mm, from the rest lengths) inside the babbled range, -2..14 mm (BabbleSpec's defaults)
PULLS = [(6.0, 0.0, 2.0, 0.0), (0.0, 9.0, 0.0, 3.0), (4.0, 4.0, 12.0, 0.0), (-1.0, 0.0, 0.0, 11.0)]


@pytest.fixture(scope="module")
def robot(trained_model) -> TendonRobot:
    """The robot the model was trained on, from its parameter file (not from the model folder)."""
    return TendonRobot.from_file(trained_model.robot_file)


def _targets(robot: TendonRobot) -> list[np.ndarray]:
    return [robot.solve_lengths(robot.rest_lengths_mm - np.array(p)).tip_mm for p in PULLS]


def test_the_page_takes_the_model_s_robot(trained_model):
    state = TendonState.open(model=str(trained_model.folder))
    assert state.policy is not None
    assert state.robot.design.discs.count == SHORT_DISCS
    assert state.robot.model.length_mm == pytest.approx(SHORT_LENGTH_MM)
    assert state.reach_mm == pytest.approx(SHORT_LENGTH_MM)
    # unloaded, upright: the tip on the axis, a little below the spine's length (its own weight)
    tip = state.last.tip_mm
    assert np.allclose(tip[:2], 0.0, atol=1e-6) and SHORT_LENGTH_MM - 2.0 < tip[2] <= SHORT_LENGTH_MM
    assert TendonState.open().robot.model.length_mm == pytest.approx(11 * 20.0)  # the preset's


def test_a_reachable_target_gets_lengths_whose_shape_reaches_it(trained_model, robot):
    state = TendonState.open(model=str(trained_model.folder))
    rest = robot.rest_lengths_mm
    low, high = rest - 0.5 * SHORT_LENGTH_MM, rest + SHORT_LENGTH_MM  # the robot's length limits
    for pulls, target in zip(PULLS, _targets(robot), strict=True):
        start = state.solve(np.zeros(robot.tendons)).tip_mm
        assert np.linalg.norm(start - target) > 10.0, pulls  # a move worth the name
        lengths, result = state.reach_for(target)
        assert lengths.shape == (robot.tendons,)
        assert np.all(lengths >= low) and np.all(lengths <= high), (pulls, lengths)
        # the shape is what an independent solve of those lengths gives, from cold
        cold = robot.solve_lengths(lengths)
        assert cold.converged and result.converged
        np.testing.assert_allclose(result.shape_mm, cold.shape_mm, atol=1e-6)
        miss = np.linalg.norm(result.tip_mm - target)
        assert miss < np.linalg.norm(start - target), pulls
        assert miss < E_C_MM, (pulls, miss)


def test_a_slider_after_a_policy_target_solves(trained_model, robot):
    """Regression: the tension solve after a policy's target was warm-started from the length
    solve's unknowns (10 numbers where tension control has 6) and failed with a ValueError."""
    state = TendonState.open(model=str(trained_model.folder))
    _, result = state.reach_for(_targets(robot)[0])
    again = state.solve(result.tensions_n)  # the same tensions give the same shape
    assert again.converged
    np.testing.assert_allclose(again.tip_mm, result.tip_mm, atol=1e-3)
    assert state.solve(result.tensions_n + 0.5).converged


def test_a_target_beyond_reach_is_refused_and_says_why(trained_model):
    state = TendonState.open(model=str(trained_model.folder))
    before = state.last
    far = [0.0, 0.0, 2.0 * SHORT_LENGTH_MM]
    with pytest.raises(ControlInputError) as refused:
        state.reach_for(far)
    assert str(refused.value) == (
        "target: [0.0, 0.0, 360.0] mm is 360.0 mm from the robot's base, beyond its reach (its length, "
        "180 mm)"
    )
    assert state.last is before  # nothing moved
    for bad in ([np.nan, 0.0, 0.0], [1.0, 2.0]):
        with pytest.raises(ControlInputError, match="target: give three finite numbers"):
            state.reach_for(bad)
    with pytest.raises(Exception, match="start fabkit app with --model FOLDER"):
        TendonState.open().reach_for([0.0, 0.0, 100.0])


# the page on a real viser server (its GUI and scene are a tab's), without a browser ---------------


@pytest.fixture
def page(trained_model) -> Iterator:
    viser = pytest.importorskip("viser", reason="fabkit app needs viser (fabkit[app])")
    from fabkit.app.server import AppConfig
    from fabkit.app.tendon import TendonPage
    from tests.app.conftest import free_port

    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    try:
        yield TendonPage(server, AppConfig(model=str(trained_model.folder)))
    finally:
        server.stop()


def _readout(page) -> tuple[str, str]:
    """(colour, text) of the readout's box."""
    html = page.readout.content
    colour = re.search(r'data-colour="(\w+)"', html).group(1)
    return colour, re.sub(r"<[^>]+>", "", html).replace("&#x27;", "'")


def _numbers(text: str, before: str) -> np.ndarray:
    return np.array([float(x) for x in re.search(rf"{before} \[([^\]]*)\]", text).group(1).split(",")])


def test_the_page_types_a_target_moves_the_gizmo_and_the_sliders(page, robot):
    from fabkit.app.scene import MM

    target = _targets(robot)[1]
    page.target_mm.value = tuple(float(x) for x in target)  # as typed: its callback runs
    colour, text = _readout(page)
    assert colour == "green", text
    np.testing.assert_allclose(_numbers(text, "target"), target, atol=0.051)
    lengths = _numbers(text, "policy lengths")
    cold = robot.solve_lengths(lengths)
    # the readout's tip is the tip of its lengths (shown to 0.01 mm and 0.1 mm)
    assert np.abs(_numbers(text, "tip") - cold.tip_mm).max() < 0.06 + 0.01
    miss = float(re.search(r"the tip ([\d.]+) mm from it", text).group(1))
    assert abs(miss - np.linalg.norm(cold.tip_mm - target)) < 0.2 and miss < E_C_MM
    np.testing.assert_allclose(page.target.position, target * MM, atol=1e-9)
    # the sliders show the tensions of that shape (to 0.01 N, within the sliders' range)
    shown = np.array([s.value for s in page.sliders])
    np.testing.assert_allclose(shown, np.clip(cold.tensions_n, 0.0, page.state.max_tension), atol=0.01)
    # and pulling one of them then moves the model from there (a tension solve)
    page.sliders[0].value = shown[0] + 2.0
    colour, text = _readout(page)
    assert colour == "green" and "policy" not in text, text
    assert _numbers(text, "tip")[0] > cold.tip_mm[0] + 1.0  # tendon 1 runs at +x


def test_the_gizmo_dragged_goes_into_the_typed_target(page, robot):
    from fabkit.app.scene import MM

    target = _targets(robot)[2]
    page.target.position = tuple(target * MM)  # where a drag leaves it; then its callback
    page.dragged()
    np.testing.assert_allclose(page.target_mm.value, target, atol=1e-3)
    colour, text = _readout(page)
    assert colour == "green" and "policy lengths" in text, text


def test_the_page_says_why_a_target_is_out_of_reach(page, robot, trained_model):
    page.target_mm.value = (0.0, 0.0, 400.0)
    colour, text = _readout(page)
    assert colour == "red"
    assert text.startswith("target: [0.0, 0.0, 400.0] mm is 400.0 mm from the robot's base, beyond its reach")
    # within the sphere but not reachable: the robot's tip cannot come back to its own base; the
    # policy's command is shown with how far its tip stays, in red
    page.target_mm.value = (0.0, 0.0, 0.0)
    colour, text = _readout(page)
    assert colour == "red" and "out of the policy's reach" in text, text
    cold = robot.solve_lengths(_numbers(text, "policy lengths"))
    miss = float(re.search(r"the tip ([\d.]+) mm from it", text).group(1))
    assert miss > E_C_MM and abs(miss - np.linalg.norm(cold.tip_mm)) < 0.2
    assert "internal error" not in text
