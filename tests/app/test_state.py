"""The app's pages without a browser: the Reconfigure page's verdicts, synthesis and saved robot
file, the Design page's form, findings and build, the tendon robot's sliders, the zip."""

from __future__ import annotations

import io
import math
import tomllib
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("trimesh", reason="the reconfiguration scenes need trimesh (fabkit[reconfig])")

from fabkit.api import load_robot  # noqa: E402
from fabkit.app.design import DesignState, form_fields  # noqa: E402
from fabkit.app.reconfigure import ReconfigureState, robot_file_text  # noqa: E402
from fabkit.errors import ParameterError  # noqa: E402
from fabkit.params.load import load_any_design  # noqa: E402
from fabkit.reconfig.synthesis import SynthesisError  # noqa: E402


@pytest.fixture(scope="module")
def state() -> ReconfigureState:
    return ReconfigureState.open(None)


def _pose(robot, phi1: float, phi2: float) -> tuple[np.ndarray, np.ndarray]:
    """(P5, P6) of the robot at joint angles: P6 100 mm towards its distal joint."""
    pts = robot.fk_points(phi1, phi2)
    joint = 0.5 * (pts[3] + pts[4])
    return pts[5], pts[5] + 100.0 * (joint - pts[5]) / np.linalg.norm(joint - pts[5])


def test_a_pose_of_the_robot_is_green_with_a_certificate(state):
    for d1, d2 in ((0.0, 0.0), (1.0, 0.2), (-2.0, -0.4)):
        a1, a2 = state.robot.joint_angles()
        p5, p6 = _pose(state.robot, a1 + d1, a2 + d2)
        verdict = state.verdict(p5, p6)
        assert verdict.reachable and verdict.colour == (46, 158, 68), verdict.reason
        shape = verdict.shape
        assert shape is not None
        # the certificate: its joint point is where the target needs the distal joint, within limits
        ws = state.workspace
        assert np.linalg.norm(shape.joint_point - state.joint_for(p5, p6)) < 1e-3
        assert ws.length_min - 1e-6 <= shape.length <= ws.length_max + 1e-6
        assert shape.total_bend <= ws.bend_max + 1e-9


def test_red_says_why(state):
    ws = state.workspace
    # farther from the base than the longest link, its joint offset and the distal link together
    far = np.array([ws.length_max + ws.joint_offset + ws.reach + 500.0, 0.0, ws.base_height])
    v = state.verdict(far, far - [100.0, 0.0, 0.0])
    assert not v.reachable and v.word == "red" and v.reason.startswith("beyond reach")
    # P5 reachable, but the distal joint asked for 1.5 link lengths from the link's start
    start = np.array([0.0, 0.0, ws.base_height])
    joint = start + [0.0, 0.0, 1.5 * ws.length_max]
    p5 = joint + [ws.reach, 0.0, 0.0]
    if ws.contains(p5, "p5_free"):
        v = state.verdict(p5, p5 + (joint - p5) / ws.reach * 100.0)
        assert v.reason.startswith("beyond reach: the distal joint")
    # the distal joint straight below the link's start: within the longest link's reach, but a
    # link leaving the base upwards must turn 180 deg within half its length to get there
    joint = start - [0.0, 0.0, 0.3 * ws.length_min]
    assert np.linalg.norm(joint - start) < ws.length_max
    p5 = joint + [ws.reach, 0.0, 0.0]
    if ws.contains(p5, "p5_free") and not ws.contains(joint, "joint"):
        v = state.verdict(p5, p5 + (joint - p5) / ws.reach * 100.0)
        assert v.reason.startswith("outside the bend limit"), v.reason
    v = state.verdict([0.0, 0.0, 0.0], [0.0, 0.0, 0.5])
    assert not v.reachable and "at least 1 mm" in v.reason


def test_synthesis_steps_and_saves_a_robot_file_that_reaches_the_target(state, tmp_path):
    a1, a2 = state.robot.joint_angles()
    state.p5, state.p6 = _pose(state.robot, a1 + 0.5, a2)
    found = state.synthesize()
    assert len(found) >= 2 and state.chosen == 0
    assert [c.score for c in found] == sorted((c.score for c in found), reverse=True)
    assert state.step(1) is found[1] and state.step(-2) is found[-1]
    state.step(2)
    cand = state.candidate
    assert cand is found[1]
    files = state.save_files()
    assert files["scene.glb"][:4] == b"glTF"
    path = tmp_path / "robot.toml"
    path.write_bytes(files["robot.toml"])
    robot, spec, _ = load_robot(path)
    # the saved robot has the candidate's topology, and its end effector is at the target at the
    # candidate's joint angles (independently: the distances from the points)
    p = robot.points
    for (i, j), d in {(1, 3): cand.d13, (1, 4): cand.d14, (2, 3): cand.d23, (2, 4): cand.d24}.items():
        assert abs(np.linalg.norm(p[i] - p[j]) - d) < 1e-6
    assert np.linalg.norm(robot.fk(cand.phi1, cand.phi2) - state.p5) < 1e-6
    assert spec.link.segments is not None and len(spec.link.segments) == len(cand.link_shape.segments)
    starts, ends = state.guidance()
    assert starts.shape == ends.shape == (8, 3)
    assert np.allclose(ends[-1], cand.link_shape.centre_line(9)[-1])


def test_no_candidate_is_an_error_that_says_why(state):
    far = np.array([5000.0, 0.0, 0.0])
    state.p5, state.p6 = far, far + [0.0, 0.0, 100.0]
    with pytest.raises(SynthesisError, match="beyond reach"):
        state.synthesize()


def test_robot_file_refuses_pieces_and_one_arc_together(tmp_path):
    path = tmp_path / "r.toml"
    path.write_text("[link]\nlength = 600\nsegments = [[600, 60]]\n")
    with pytest.raises(ParameterError, match="link.segments: give the link's pieces or its length"):
        load_robot(path)
    path.write_text("[link]\nsegments = [[300, 0], [300, 60]]\ntwist = 0\n")
    robot, _, _ = load_robot(path)
    # a straight 300 mm and then a 60 deg arc of 300 mm (radius 286.5 mm), from 60 mm up
    r = 300.0 / math.radians(60)
    end = np.array([r * (1 - math.cos(math.radians(60))), 0.0, 60.0 + 300.0 + r * math.sin(math.radians(60))])
    t = np.array([math.sin(math.radians(60)), 0.0, math.cos(math.radians(60))])
    assert np.allclose(robot.points[5], end + (40.0 + 450.0) * t)
    path.write_text("[link]\nsegments = [[100, 60], [500, 0]]\n")  # radius 95 mm < the link's minimum
    with pytest.raises(ParameterError, match="below the link's minimum"):
        load_robot(path)


def test_robot_file_text_is_what_the_robot_loader_reads(state, tmp_path):
    state.p5, state.p6 = _pose(state.robot, *state.robot.joint_angles())
    cand = state.synthesize()[0]
    text = robot_file_text(state.spec, cand, None)
    assert "segments" in text and "length =" not in text


def test_the_form_is_the_parameter_model():
    from fabkit.params import LinkDesign
    from fabkit.params.document import field_help, iter_fields

    fields = {f.name: f for f in form_fields(LinkDesign)}
    infos = dict(iter_fields(LinkDesign))
    assert fields["flaps.flap_width"].label == "flap_width (mm)"
    assert fields["flaps.flap_width"].help == field_help(infos["flaps.flap_width"])
    assert "<= 500" in fields["flaps.flap_width"].help
    assert fields["flaps.inclination"].kind == "optional"
    assert fields["flaps.turns"].kind == "integer"
    assert set(fields) <= set(infos)


def test_findings_beside_their_fields_and_bad_values_as_the_command_line_says():
    state = DesignState.open()
    assert state.evaluate().ok
    state.set("flaps.flap_width", 13.0)
    ev = state.evaluate()
    assert not ev.ok and any(t.startswith("LJ121 error") for t in ev.by_field["flaps.flap_width"])
    state.set("flaps.flap_width", 600.0)
    ev = state.evaluate()
    assert ev.design is None
    assert ev.by_field["flaps.flap_width"] == ["flaps.flap_width: 600.0 mm must be at most 500 mm"]
    state.set("flaps.flap_width", "1.2 cm")  # read as a parameter file reads it
    assert state.evaluate().ok


def _zip_members(data: bytes) -> dict[str, bytes]:
    archive = zipfile.ZipFile(io.BytesIO(data))
    return {name: archive.read(name) for name in archive.namelist()}


def _folder(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def _same_files(data: bytes, folder: Path) -> None:
    got, expected = _zip_members(data), _folder(folder)
    assert sorted(got) == sorted(expected)
    assert [n for n in sorted(expected) if got[n] != expected[n]] == []


def test_build_is_fabkit_build_of_the_same_file(tmp_path, run_cli, monkeypatch):
    """Edited: the form's parameters are written as a parameter file, and the zip is the bundle
    `fabkit build` of that file writes."""
    monkeypatch.chdir(tmp_path)
    state = DesignState.open()
    state.set("flaps.flap_length", 44.0)
    data, command, target = state.build(Path("out"), "core")
    from fabkit.params.hashing import params_sha256

    edited = state.evaluate().design
    assert command == str(Path("out") / "designs" / f"tutorial-{params_sha256(edited)[:8]}.toml")
    assert (tmp_path / command).is_file() and target == Path("out") / "bundles" / "tutorial-001"
    code, _, err = run_cli("build", command, "--only", "core", "-o", "reference", "--quiet")
    assert code == 0, err
    _same_files(data, tmp_path / "reference")
    info = zipfile.ZipFile(io.BytesIO(data)).infolist()[0]
    assert info.date_time == (1980, 1, 1, 0, 0, 0)
    # the same files, the same zip
    again, _, _ = state.build(Path("out"), "core", number=2)
    assert again == data
    # the edited value's provenance note (the preset's 45 mm) is not carried over to 44 mm
    assert "flaps.flap_length" not in load_any_design(tmp_path / command).meta.provenance
    assert "flaps.flap_width" in load_any_design(tmp_path / command).meta.provenance


@pytest.mark.parametrize("source", ["preset", "file"])
def test_build_zip_is_fabkit_build_of_the_same_parameters(source, run_cli, tmp_path, monkeypatch):
    """Issue 25: "Build gives the bundle as a zip, byte-identical to what `fabkit build` writes for the same
    parameters": the page opened on the preset (`fabkit app`) or on a parameter file
    (`fabkit app --design FILE`), nothing edited, against `fabkit build` of that preset or file
    (the audit's test, tests/app/test_audit_25.py on h-audit); the command it names is that one."""
    monkeypatch.chdir(tmp_path)
    if source == "preset":
        state, args = DesignState.open(), ["--preset", "tutorial"]
    else:
        code, _, err = run_cli("new", "mine.toml")
        assert code == 0, err
        state, args = DesignState.open("mine.toml"), ["mine.toml"]
    data, command, _ = state.build(Path("out"), "core")
    assert command.split() == args
    assert not (tmp_path / "out" / "designs").exists()  # nothing edited: no file of its own
    code, _, err = run_cli("build", *args, "--only", "core", "-o", "reference", "--quiet")
    assert code == 0, err
    _same_files(data, tmp_path / "reference")


def test_an_edit_undone_builds_the_preset_again(tmp_path):
    """A value edited and set back to the opened one: the same parameters as opened, so Build
    builds the preset again (its provenance notes kept), as `fabkit build --preset`."""
    state = DesignState.open()
    opened = state.values["flaps.flap_length"]
    state.set("flaps.flap_length", opened + 1.0)
    assert state.build(tmp_path / "out", "core").command.startswith(str(tmp_path / "out" / "designs"))
    state.set("flaps.flap_length", opened)
    assert state.build(tmp_path / "out", "core", number=2).command == "--preset tutorial"


def test_a_file_changed_since_the_page_opened_builds_what_the_page_shows(run_cli, tmp_path, monkeypatch):
    """The page shows the file as it was opened; changed on disk since, Build builds what the page
    shows (written into out/designs), not the file's new contents, and names that file."""
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli("new", "mine.toml")
    assert code == 0, err
    state = DesignState.open("mine.toml")
    text = (tmp_path / "mine.toml").read_text()
    assert "flap_length = 45.0" in text
    (tmp_path / "mine.toml").write_text(text.replace("flap_length = 45.0", "flap_length = 44.0"))
    _, command, target = state.build(Path("out"), "core")
    assert command.startswith(str(Path("out") / "designs" / "mine-")) and command.endswith(".toml")
    params = tomllib.loads((tmp_path / target / "parameters.toml").read_text())
    assert params["flaps"]["flap_length"] == 45.0


def test_a_failing_design_is_not_built(tmp_path):
    from fabkit.errors import BuildError

    state = DesignState.open()
    state.set("flaps.flap_width", 13.0)
    with pytest.raises(BuildError, match="LJ121"):
        state.build(tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_tendon_sliders_move_the_model():
    pytest.importorskip("scipy", reason="the rod model needs scipy (fabkit[control])")
    from fabkit.app.tendon import TendonState

    state = TendonState.open()
    rest = state.last.tip_mm.copy()
    pulled = state.solve([5.0, 0.0, 0.0, 0.0])
    assert pulled.converged
    # tendon 1 runs at +x: pulling it bends the tip towards +x
    assert pulled.tip_mm[0] > rest[0] + 1.0
    with pytest.raises(Exception, match="tensions_n"):
        state.solve([-1.0, 0.0, 0.0, 0.0])


def test_save_is_for_the_target_shown(tmp_path):
    """Issue 25: "Save: the chosen configuration as a robot file": after Synthesize the user moves the
    target (the page keeps the old candidates and shows the new target); Save must not write a
    robot file that puts the end effector somewhere else than the target the page shows."""
    state = ReconfigureState.open(None)
    state.synthesize()
    moved = state.p5 + np.array([-40.0, 30.0, -20.0])
    state.p5, state.p6 = moved, state.p6 + np.array([-40.0, 30.0, -20.0])  # as the page sets them
    assert state.verdict().reachable  # still a good target: the user would save
    try:
        files = state.save_files()
    except SynthesisError:
        return  # refusing ("synthesize again") is right too
    cand = state.candidate
    assert cand is not None
    path = tmp_path / "robot.toml"
    path.write_bytes(files["robot.toml"])
    robot, _, _ = load_robot(path)
    reached = robot.fk(cand.phi1, cand.phi2)
    assert np.linalg.norm(reached - moved) < 0.01, (
        f"the saved robot puts the end effector at {np.round(reached, 1)}, the page shows {moved.round(1)}"
    )
