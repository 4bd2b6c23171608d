"""The audit of issue 25 (`fabkit app`, /work/notes/audit-25.md): one test per gap found, each
asserting what the issue asks for. They fail on the code audited; each says which sentence of
the issue it checks."""

from __future__ import annotations

import io
import socket
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("trimesh", reason="the reconfiguration scenes need trimesh (fabkit[reconfig])")

from fabkit.api import load_robot  # noqa: E402
from fabkit.app.design import DesignState  # noqa: E402
from fabkit.app.reconfigure import ReconfigureState  # noqa: E402
from fabkit.reconfig.synthesis import SynthesisError  # noqa: E402

TIME_WAIT = "06"
"""A TCP socket's state in /proc/net/tcp after it closed first."""


def _states(port: int) -> set[str]:
    """The states of the IPv4 TCP sockets whose local port is ``port``."""
    out = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        if int(local.split(":")[1], 16) == port:
            out.add(state)
    return out


def _leave_in_time_wait() -> int:
    """A port that nothing listens on, with a connection of a server that closed first in
    TIME_WAIT on it: what a browser tab leaves after `fabkit app` stopped with Ctrl-C."""
    server = socket.socket()
    # as asyncio's server (viser's) does: its connections' TIME_WAIT then lets a listener with
    # SO_REUSEADDR bind the port again, and refuses one without
    server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    server.bind(("127.0.0.1", 0))
    server.listen()
    port = server.getsockname()[1]
    client = socket.create_connection(("127.0.0.1", port))
    accepted, _ = server.accept()
    accepted.close()  # the server's side closes first: it is the one left in TIME_WAIT
    time.sleep(0.05)
    client.close()
    server.close()
    return int(port)


def test_a_port_in_time_wait_is_not_in_use():
    """Issue 25: "fabkit app ... --port": Ctrl-C, then start it again on the same port while a tab was open
    (the browser's connection is in TIME_WAIT for 60 s): the port can be listened on (asyncio's
    server, viser's, sets SO_REUSEADDR), so `check_port` must not refuse it as "in use"."""
    from fabkit.cli.app import check_port

    port = _leave_in_time_wait()
    if TIME_WAIT not in _states(port):
        pytest.skip("this kernel left no TIME_WAIT socket")
    with socket.socket() as listener:  # what the server itself does: it can listen there
        listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        listener.bind(("127.0.0.1", port))
        listener.listen()
    check_port("127.0.0.1", port)  # refuses today: "--port: N on 127.0.0.1 is in use"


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


def _zip_members(data: bytes) -> dict[str, bytes]:
    archive = zipfile.ZipFile(io.BytesIO(data))
    return {name: archive.read(name) for name in archive.namelist()}


def _folder(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


@pytest.mark.parametrize("source", ["preset", "file"])
def test_build_zip_is_fabkit_build_of_the_same_parameters(source, run_cli, tmp_path, monkeypatch):
    """Issue 25: "Build gives the bundle as a zip, byte-identical to what `fabkit build` writes for the same
    parameters": the page opened on the preset (`fabkit app`) or on a parameter file
    (`fabkit app --design FILE`), nothing edited, against `fabkit build` of that preset or file."""
    monkeypatch.chdir(tmp_path)
    if source == "preset":
        state, args = DesignState.open(), ["--preset", "tutorial"]
    else:
        code, _, err = run_cli("new", "mine.toml")
        assert code == 0, err
        state, args = DesignState.open("mine.toml"), ["mine.toml"]
    data, _, _ = state.build(Path("out"), "core")
    code, _, err = run_cli("build", *args, "--only", "core", "-o", "reference", "--quiet")
    assert code == 0, err
    got, expected = _zip_members(data), _folder(tmp_path / "reference")
    assert sorted(got) == sorted(expected)
    assert [n for n in sorted(expected) if got[n] != expected[n]] == []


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


@pytest.mark.slow
def test_pictures_of_a_second_build_replace_the_first(tmp_path):
    """Issue 25: "the laser sheets as pictures": after a second build the page shows that build's
    pictures, not both builds' one after the other (the pictures are the bundle's previews: the
    docs group makes them)."""
    viser = pytest.importorskip("viser", reason="fabkit app needs viser (fabkit[app])")

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        page = _design_page(server, tmp_path / "out")
        page.only.value = "docs"
        page.build()
        once = len(page.pictures._children)
        assert once > 0
        page.build()
        assert len(page.pictures._children) == once
    finally:
        server.stop()
