"""`fabkit reconfig workspace | synth`: outputs, exit codes, nothing written on bad input."""

from __future__ import annotations

import json

import trimesh


def test_workspace_writes_a_watertight_stl(run_cli, tmp_path):
    out = tmp_path / "ws.stl"
    code, stdout, err = run_cli("reconfig", "workspace", "--chapter-limits", "-o", out, "--segments", "32")
    assert code == 0, err
    mesh = trimesh.load(out, force="mesh")
    mesh.merge_vertices()
    assert mesh.is_watertight
    summary = json.loads(stdout)
    assert abs(mesh.volume * 1e-9 - summary["volume_m3"]) < 0.01 * summary["volume_m3"]
    assert summary["limits"]["r_min_mm"] == 110.0


def test_workspace_png(run_cli, tmp_path):
    out = tmp_path / "ws.png"
    code, _, err = run_cli("reconfig", "workspace", "--chapter-limits", "--which", "joint", "-o", out)
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_input_exits_2_and_writes_nothing(run_cli, tmp_path):
    cases = [
        (["reconfig", "workspace", "-o", tmp_path / "ws.txt"], "-o"),
        (["reconfig", "workspace", "--r-min", "0", "-o", tmp_path / "a.stl"], "--r-min"),
        (["reconfig", "workspace", "--length-min", "800", "-o", tmp_path / "b.stl"], "--length-max"),
        (["reconfig", "workspace", "--bend-max", "400", "-o", tmp_path / "c.stl"], "--bend-max"),
        (
            ["reconfig", "synth", "--p5", "0", "0", "500", "--p6", "0", "0", "500", "-o", tmp_path / "d"],
            "--p6",
        ),
        (["reconfig", "synth", "--p5", "0", "0", "nan", "--p6", "0", "0", "1", "-o", tmp_path / "e"], "--p5"),
    ]
    for args, field in cases:
        code, _, err = run_cli(*args)
        assert code == 2, (args, err)
        assert field in err, (field, err)
    assert list(tmp_path.iterdir()) == []


def test_synth_writes_scene_index_and_pictures(run_cli, tmp_path):
    out = tmp_path / "synth"
    code, stdout, err = run_cli(
        "reconfig",
        "synth",
        "--chapter-limits",
        "--p5",
        "-736.9",
        "-73.7",
        "663.1",
        "--p6",
        "-600",
        "-60",
        "640",
        "-o",
        out,
        "--n-dihedral",
        "8",
        "--grid",
        "12",
        "--segments",
        "24",
    )
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == [
        "candidates.json",
        "overview.png",
        "reachable.png",
        "scene.glb",
    ]
    index = json.loads((out / "candidates.json").read_text())
    assert index["schema"] == "fabkit.reconfig-synthesis" and index["candidates"]
    assert json.loads(stdout)["best"]["candidate"] == index["candidates"][0]["candidate"]


def test_synth_beyond_reach_exits_1_and_says_so(run_cli, tmp_path):
    out = tmp_path / "none"
    code, _, err = run_cli(
        "reconfig",
        "synth",
        "--chapter-limits",
        "--p5",
        "3000",
        "0",
        "0",
        "--p6",
        "2900",
        "0",
        "0",
        "-o",
        out,
        "--n-dihedral",
        "8",
    )
    assert code == 1
    assert "beyond reach" in err and "no candidate" in err
    assert not out.exists()


def test_unwritable_output_exits_3(run_cli, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run_cli(
        "reconfig", "workspace", "--chapter-limits", "-o", blocker / "ws.stl", "--segments", "16"
    )
    assert code == 3, err
    assert "cannot write" in err
