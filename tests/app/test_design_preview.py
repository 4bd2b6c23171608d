"""The Design page's pictures of the design being edited: the laser sheets and the assembled link,
made live (no Build) by the steps `fabkit build` makes them with, so byte for byte the files of
the bundle `fabkit build` writes for the same parameters; an edit while they are made supersedes
them; a design whose pictures cannot be made says why and the page goes on."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pytest

from fabkit.app.design import PREVIEWS, DesignState, LivePreview, preview
from fabkit.bundle import STEPS  # declares the steps
from fabkit.bundle.graph import plan_artefacts
from fabkit.bundle.workers import cad_available


def _files(folder: Path, under: str, suffix: str) -> dict[str, bytes]:
    return {p.stem: p.read_bytes() for p in sorted((folder / under).glob(f"*{suffix}"))}


def test_only_the_steps_that_make_the_pictures_run():
    steps = plan_artefacts(["sheet_previews"])
    names = [s.name for s in steps]
    assert names[-1] == "sheet-previews"
    assert not any(s.writes_files for s in steps)
    # every step's needs are made by an earlier step or are the build's inputs
    made = {"design", "derived", "report", "source", "provenance", "options"}
    for s in steps:
        assert set(s.needs) <= made, s.name
        made |= set(s.makes)
    # the laser sheets need no printed part
    assert not {"spine-parts", "terminations"} & set(names)
    with pytest.raises(ValueError, match="cannot make"):
        plan_artefacts(["link_glb"], unavailable=["spine_parts"])
    with pytest.raises(ValueError, match="no link step makes"):
        plan_artefacts(["no_such_thing"])
    assert set(PREVIEWS) <= {a for s in STEPS.values() for a in s.makes}


def test_the_laser_sheets_shown_are_the_bundles_previews(tmp_path, run_cli, monkeypatch):
    monkeypatch.chdir(tmp_path)
    state = DesignState.open()
    state.set("flaps.flap_length", 47.0)  # an edited design, not the preset's
    design = state.evaluate().design
    shown = preview(design, "sheet_previews", cad=False)
    path = tmp_path / "edited.toml"
    from fabkit.params.document import parameter_file

    path.write_text(parameter_file(design))
    code, _, err = run_cli(
        "build", str(path), "--only", "laser", "--only", "docs", "-o", "reference", "--quiet"
    )
    assert code == 0, err
    reference = tmp_path / "reference"
    # every sheet the laser cutter gets is pictured, and the sewing route
    cut = sorted(_files(reference, "laser", ".dxf"))
    sheets = [stem for stem in cut if stem.startswith(("flap-sheet", "membranes", "passive-layers"))]
    assert sheets and sorted(shown) == sorted([*sheets, "sewing-route"])
    written = _files(reference, "previews", ".png")
    for stem, data in shown.items():
        assert written[stem] == data, stem


@pytest.mark.slow
def test_the_assembled_link_shown_is_the_bundles_glb(tmp_path, run_cli, monkeypatch):
    if not cad_available():
        pytest.skip("the assembled link needs the CAD stack (fabkit[print])")
    monkeypatch.chdir(tmp_path)
    state = DesignState.open()
    design = state.evaluate().design
    shown = preview(design, "link_glb")
    from fabkit.params.document import parameter_file

    path = tmp_path / "design.toml"
    path.write_text(parameter_file(design))
    code, _, err = run_cli("build", str(path), "--only", "print", "-o", "reference", "--quiet")
    assert code == 0, err
    assert shown == (tmp_path / "reference" / "print" / "link-assembly.glb").read_bytes()
    import trimesh

    scene = trimesh.load(trimesh.util.wrap_as_stream(shown), file_type="glb")
    assert len(scene.geometry) >= 3  # terminations and spine at least


class _Recorder:
    def __init__(self) -> None:
        self.shown: list[tuple[str, object]] = []
        self.failures: list[tuple[str, BaseException]] = []
        self.event = threading.Event()

    def show(self, which: str, value: object) -> None:
        self.shown.append((which, value))
        self.event.set()

    def failed(self, which: str, exc: BaseException) -> None:
        self.failures.append((which, exc))
        self.event.set()


def _wait(live: LivePreview, edits: int, recorder: _Recorder, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while live.shown < edits and not recorder.failures and time.monotonic() < deadline:
        time.sleep(0.05)


def test_the_newest_edit_wins():
    recorder = _Recorder()
    live = LivePreview(recorder.show, recorder.failed, cad=False)
    try:
        assert live.previews == ("sheet_previews",)
        state = DesignState.open()
        designs = []
        for length in (43.0, 45.0, 47.0):
            state.set("flaps.flap_length", length)
            designs.append(state.evaluate().design)
            live.request(designs[-1])
        _wait(live, 3, recorder)
        assert not recorder.failures
        assert live.shown == 3
        # the last pictures shown are the last design's; the superseded ones were dropped, not
        # queued: at most the one being drawn when the edits came is shown before it
        assert recorder.shown[-1][1] == preview(designs[-1], "sheet_previews", cad=False)
        assert len(recorder.shown) <= 2
    finally:
        live.close()
    live._thread.join(timeout=30)
    assert not live._thread.is_alive()


def test_pictures_that_cannot_be_drawn_say_why_and_the_next_edit_draws():
    recorder = _Recorder()
    live = LivePreview(recorder.show, recorder.failed, cad=False)
    try:
        live.request("not a design")
        assert recorder.event.wait(30)
        assert recorder.failures and recorder.failures[0][0] == "sheet_previews"
        recorder.failures.clear()
        recorder.event.clear()
        live.request(DesignState.open().evaluate().design)
        _wait(live, 2, recorder)
        assert live.shown == 2 and not recorder.failures
    finally:
        live.close()


def _design_page(server, output: Path):
    from fabkit.app.design import DesignPage
    from fabkit.app.server import AppConfig

    return DesignPage(server, AppConfig(output=output))  # a server has a tab's GUI and scene


def test_two_tabs_build_without_mixing_their_bundles(tmp_path):
    """Issue 25: "Several browser tabs at once each have their own state": a tab edits a value and
    builds, then another tab builds its own (unedited) design. Each tab numbers its builds from 1,
    so today the second build replaces the first tab's out/bundles/tutorial-001 (the folder the
    first tab's status names), and after a build of another group it is refused ("built from
    other parameters ... build into another folder with -o", which a page has no way to give)."""
    viser = pytest.importorskip("viser", reason="fabkit app needs viser (fabkit[app])")

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        first, second = _design_page(server, tmp_path / "out"), _design_page(server, tmp_path / "out")
        first.state.set("flaps.flap_length", 44.0)
        assert first.refresh().ok
        for page in (first, second):
            page.only.value = "core"
        first.build()
        second.build()  # into out/bundles/tutorial-001 as well
        folders = sorted(p.name for p in (tmp_path / "out" / "bundles").iterdir())
        assert len(folders) == 2, folders
    finally:
        server.stop()


def test_the_page_s_pictures_are_replaced_not_piled_up(tmp_path):
    """An edit redraws the laser sheets in place: one picture per sheet of the design as edited."""
    viser = pytest.importorskip("viser", reason="fabkit app needs viser (fabkit[app])")

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        page = _design_page(server, tmp_path / "out")
        page.live.previews = ("sheet_previews",)  # the laser sheets only: no CAD in this test
        page.set_visible(True)
        _wait(page.live, 1, _Recorder())
        first = dict(page.images)
        assert sorted(first) == sorted(preview(page.evaluation.design, "sheet_previews", cad=False))
        page.inputs["flaps.flap_length"].value = 47.0  # the form's callback runs, as a browser's edit
        deadline = time.monotonic() + 60
        while page.live.shown < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert page.live.shown == 2
        assert len(page.pictures._children) == len(page.images) == len(first)
        assert all(page.images[stem] is first[stem] for stem in first)  # the same image, redrawn
    finally:
        page.close()
        server.stop()
