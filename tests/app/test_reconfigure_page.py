"""The Reconfigure page on a real viser server (its scene and GUI are a tab's), without a browser:
what the scene shows of each candidate as the user steps through them."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest


@pytest.fixture(scope="module")
def page() -> Iterator:
    viser = pytest.importorskip("viser", reason="fabkit app needs viser (fabkit[app])")
    pytest.importorskip("trimesh", reason="the reconfiguration scenes need trimesh (fabkit[reconfig])")
    from fabkit.app.server import AppConfig, ReconfigurePage, Shared
    from tests.app.conftest import free_port

    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    try:
        page = ReconfigurePage(server, Shared(AppConfig()))
        page.synthesize()
        yield page
    finally:
        server.stop()


def _matrix(wxyz) -> np.ndarray:
    """A unit quaternion's rotation (Hamilton, scalar first), written out."""
    w, x, y, z = np.asarray(wxyz, float) / np.linalg.norm(wxyz)
    return np.array(
        [
            [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
        ]
    )


@pytest.mark.parametrize("step", [0, 1, 5])
def test_the_distal_link_shown_is_at_the_chosen_candidate_s_pose(page, step):
    from fabkit.app.scene import MM

    page.show(step)
    cand = page.state.candidate
    handle = page.distal_handle
    local = np.asarray(page.distal_local.vertices, float)
    shown = local @ _matrix(handle.wxyz).T + np.asarray(handle.position) / MM
    # where the candidate puts the distal link: its end effector P5 and its joint axis P3 P4
    p3, p4, p5 = cand.points[3], cand.points[4], cand.points[5]
    assert np.linalg.norm(shown - p5, axis=1).min() < 1.0 + 42.0  # the tube ends in P5's ball
    pose = cand.distal_pose()
    np.testing.assert_allclose(shown, local @ pose[:3, :3].T + pose[:3, 3], atol=1e-3)
    # the shown link spans the axis: its cylinder's vertices reach both joint points' sides
    axis = (p4 - p3) / np.linalg.norm(p4 - p3)
    span = (shown - p3) @ axis
    assert span.min() < 1.0 and span.max() > np.linalg.norm(p4 - p3) - 1.0
    # one distal link in the scene, whichever candidate: the others' are not drawn at all
    assert handle.visible


def test_stepping_shows_one_candidate_at_a_time(page):
    page.show(1)
    visible = [rank for rank, handles in page.candidate_handles.items() if all(h.visible for h in handles)]
    assert visible == [page.state.chosen]


def test_moving_the_target_drops_the_candidates_and_a_failed_synthesis_leaves_none(page):
    from fabkit.reconfig.synthesis import SynthesisError

    page.synthesize()
    assert page.state.candidates and "candidates" in page.handles["candidates"].content
    p5 = np.asarray(page.handles["p5"].value, float)
    page.handles["p5"].value = tuple(p5 + np.array([-40.0, 30.0, -20.0]))  # typed: its callback runs
    assert page.state.candidates == [] and page.candidate_handles == {}
    assert "Synthesize" in page.handles["candidates"].content
    with pytest.raises(SynthesisError, match="synthesize"):
        page.state.save_files()
    # synthesized again for the new target, then a target nothing reaches: none are left
    page.synthesize()
    assert page.state.candidates
    page.state.p5 = np.array([3000.0, 0.0, 500.0])
    with pytest.raises(SynthesisError):
        page.synthesize()
    assert page.state.candidates == [] and page.handles["candidates"].content == ""
    page.handles["p5"].value = tuple(p5)
    page.synthesize()  # the module's other tests step through these


def test_a_candidate_s_meshes_are_sent_when_it_is_first_shown(page):
    page.synthesize()
    assert list(page.candidate_handles) == [0]
    page.show(3)
    assert sorted(page.candidate_handles) == [0, 3]
    page.show(-3)
    assert sorted(page.candidate_handles) == [0, 3] and page.state.chosen == 0
