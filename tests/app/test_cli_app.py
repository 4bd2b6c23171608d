"""`fabkit app` as a command: bad input is a clear error (exit 2, nothing written), it listens on
127.0.0.1 only unless told, serves nothing outside its client files, and Ctrl-C ends it with exit
130 and nothing left behind."""

from __future__ import annotations

import socket
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from tests.app.conftest import free_port

pytest.importorskip("viser", reason="fabkit app needs viser (fabkit[app])")


def test_port_in_use_is_an_input_error(run_cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        code, out, err = run_cli("app", "--port", port, "-o", "out")
    assert code == 2
    assert f"--port: {port} on 127.0.0.1 is in use" in err
    assert "Traceback" not in err and not any(tmp_path.iterdir())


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
    check_port("127.0.0.1", port)  # refused before: "--port: N on 127.0.0.1 is in use"


def test_bad_robot_file_is_an_input_error(run_cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    robot = tmp_path / "robot.toml"
    robot.write_text("[link]\nlength = -5\n")
    code, _, err = run_cli("app", str(robot), "--port", free_port(), "-o", "out")
    assert code == 2
    assert "link.length: -5 mm must be greater than 0 mm" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.toml"]


def test_bad_port_and_host(run_cli):
    code, _, err = run_cli("app", "--port", "70000")
    assert code == 2 and "70000 must be within 1 and 65535" in err
    code, _, err = run_cli("app", "--host", "no.such.host.invalid", "--port", free_port())
    assert code == 2 and "--host" in err


def _bound_addresses(port: int) -> set[str]:
    """The local addresses listening on ``port`` (/proc/net/tcp, IPv4, hex little-endian)."""
    out = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        address, hex_port = local.split(":")
        if int(hex_port, 16) == port and state == "0A":  # LISTEN
            out.add(socket.inet_ntoa(bytes.fromhex(address)[::-1]))
    return out


def test_localhost_only_nothing_outside_and_ctrl_c(running_app):
    port = int(running_app.url.rsplit(":", 1)[1])
    assert running_app.url.startswith("http://127.0.0.1:")
    assert _bound_addresses(port) == {"127.0.0.1"}
    with urllib.request.urlopen(running_app.url + "/") as page:
        assert b"<html" in page.read().lower()
    # the project's own files and the machine's are not served, however asked for
    for path in ("/../pyproject.toml", "/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2fetc/passwd", "/app.err"):
        with pytest.raises(urllib.error.HTTPError) as refused:
            urllib.request.urlopen(running_app.url + path)
        assert refused.value.code in (403, 404), path
    code, err = running_app.interrupt()
    assert code == 130
    assert "fabkit: interrupted; nothing left behind" in err
    assert "Traceback" not in err
    assert sorted(p.name for p in running_app.cwd.iterdir()) == ["app.err"]  # no output folder


def test_a_folder_that_is_not_a_model_is_an_input_error_naming_model(
    run_cli, tmp_path, monkeypatch, trained_model
):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "empty").mkdir()
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "model.json").write_text('{"format": "something else"}\n')
    # the model's own description with networks that are not a pickle
    (tmp_path / "damaged").mkdir()
    (tmp_path / "damaged" / "model.json").write_bytes((trained_model.folder / "model.json").read_bytes())
    (tmp_path / "damaged" / "model.joblib").write_bytes(b"not a pickle\n")
    before = sorted(p.name for p in tmp_path.iterdir())
    said = {
        "missing": "--model: missing: not a fabkit control model",
        "empty": "--model: empty: not a fabkit control model",
        "other": "--model: other/model.json: unknown format 'something else' (expected "
        "'fabkit-control-model/1')",
        "damaged": "--model: damaged/model.joblib: cannot be read",
    }
    for folder, message in said.items():
        code, _, err = run_cli("app", "--model", folder, "--port", free_port(), "-o", "out")
        assert code == 2, (folder, err)
        assert message in err, err
        assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written


def test_a_model_and_a_continuum_file_together_are_refused(run_cli, trained_model):
    code, _, err = run_cli(
        "app", "--model", trained_model.folder, "--continuum", trained_model.robot_file, "--port", free_port()
    )
    assert code == 2
    assert "--continuum: a model folder brings the robot it was trained on" in err
