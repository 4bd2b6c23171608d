"""Rebuilds lose nothing: a user's files are kept, `--only` rebuilds inside the bundle, another
design's bundle is not replaced unless asked, and the bundle root gets the umask's permissions."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import stat
from pathlib import Path

import pytest


def _laser(run_cli, target: Path, *extra: str, design: str | Path | None = None):
    source = [str(design)] if design else ["--preset", "tutorial"]
    return run_cli("build", *source, "-o", target, "--only", "laser", "-q", *extra)


def _files(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def _manifest(folder: Path) -> dict:
    return json.loads((folder / "manifest.json").read_text("utf-8"))


def _listed(folder: Path) -> set[str]:
    return {f["path"] for f in _manifest(folder)["files"]}


@pytest.fixture
def laser_bundle(run_cli, tmp_path):
    target = tmp_path / "bundle"
    code, _, err = _laser(run_cli, target)
    assert code == 0, err
    return target


def test_files_a_user_added_are_kept(run_cli, laser_bundle):
    (laser_bundle / "notes.txt").write_text("cut at 12 % power", "utf-8")
    (laser_bundle / "laser" / "settings.txt").write_text("kerf measured 0.14 mm", "utf-8")
    code, _, err = _laser(run_cli, laser_bundle)
    assert code == 0, err
    assert (laser_bundle / "notes.txt").read_text("utf-8") == "cut at 12 % power"
    assert (laser_bundle / "laser" / "settings.txt").read_text("utf-8") == "kerf measured 0.14 mm"
    assert "kept 2 files of yours" in err and "notes.txt" in err
    assert {"notes.txt", "laser/settings.txt"}.isdisjoint(_listed(laser_bundle))


def test_clean_removes_them(run_cli, laser_bundle):
    (laser_bundle / "notes.txt").write_text("x", "utf-8")
    code, _, err = _laser(run_cli, laser_bundle, "--clean")
    assert code == 0, err
    assert not (laser_bundle / "notes.txt").exists()
    on_disk = set(_files(laser_bundle)) - {"manifest.json"}
    assert on_disk == _listed(laser_bundle)


def test_a_user_file_where_the_build_writes_is_refused(run_cli, tmp_path):
    target = tmp_path / "bundle"
    assert run_cli("build", "--preset", "tutorial", "-o", target, "--only", "core", "-q")[0] == 0
    (target / "laser").mkdir()
    (target / "laser" / "flap-sheet-01.dxf").write_text("my own sheet", "utf-8")
    before = _files(target)
    code, _, err = _laser(run_cli, target)
    assert code == 3 and "laser/flap-sheet-01.dxf" in err and "--clean" in err
    assert _files(target) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bundle"]
    code, _, err = _laser(run_cli, target, "--clean")
    assert code == 0, err
    assert (target / "laser" / "flap-sheet-01.dxf").read_bytes() != b"my own sheet"


def test_a_file_changed_since_the_build_is_refused(run_cli, laser_bundle):
    (laser_bundle / "parameters.toml").write_text("# my edits\n", "utf-8")
    before = _files(laser_bundle)
    code, _, err = _laser(run_cli, laser_bundle)
    assert code == 3 and "parameters.toml" in err and "changed" in err
    assert _files(laser_bundle) == before
    code, _, err = _laser(run_cli, laser_bundle, "--clean")
    assert code == 0, err
    entry = next(f for f in _manifest(laser_bundle)["files"] if f["path"] == "parameters.toml")
    data = (laser_bundle / "parameters.toml").read_bytes()
    assert hashlib.sha256(data).hexdigest() == entry["sha256"]


def test_only_keeps_the_other_groups_with_one_manifest(run_cli, laser_bundle):
    laser_files = {p: b for p, b in _files(laser_bundle).items() if p.startswith(("laser/", "guides/"))}
    assert laser_files
    code, _, err = run_cli("build", "--preset", "tutorial", "-o", laser_bundle, "--only", "core", "-q")
    assert code == 0, err
    after = _files(laser_bundle)
    assert {p: after[p] for p in laser_files} == laser_files  # byte for byte
    manifest = _manifest(laser_bundle)
    assert set(laser_files) <= _listed(laser_bundle)
    for entry in manifest["files"]:  # the one manifest describes every file as it is
        assert hashlib.sha256(after[entry["path"]]).hexdigest() == entry["sha256"]
    assert set(after) - {"manifest.json"} == _listed(laser_bundle)


@pytest.mark.cad
def test_only_laser_on_a_full_bundle_keeps_print_previews_guide_and_bom(run_cli, tmp_path, full_bundles):
    target = tmp_path / "bundle"
    shutil.copytree(full_bundles["tutorial"], target)
    before = _files(target)
    code, _, err = _laser(run_cli, target)
    assert code == 0, err
    after = _files(target)
    assert set(after) == set(before)
    kept = [
        p for p in before if p.startswith(("print/", "previews/")) or p in ("assembly-guide.pdf", "bom.csv")
    ]
    assert any(p.startswith("print/") for p in kept) and "bom.csv" in kept
    assert all(after[p] == before[p] for p in kept)
    assert set(after) - {"manifest.json"} == _listed(target)


def test_only_refuses_when_the_parameters_differ(run_cli, tmp_path, laser_bundle):
    other = tmp_path / "other.toml"
    other.write_text('[meta]\nname = "tutorial"\n\n[membranes]\nglue_overlap = 11\n', "utf-8")
    before = _files(laser_bundle)
    code, _, err = run_cli("build", other, "-o", laser_bundle, "--only", "core", "-q")
    assert code == 3 and "other parameters" in err and "mix two designs" in err
    assert _files(laser_bundle) == before
    # without --only the whole bundle is rebuilt from the new parameters
    code, _, err = run_cli("build", other, "-o", laser_bundle, "--only", "core", "--only", "laser", "-q")
    assert code == 0, err


def test_another_designs_bundle_is_not_replaced_unless_asked(run_cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert run_cli("new", "a.toml")[0] == 0 and run_cli("new", "b.toml")[0] == 0
    for name in ("a", "b"):  # named after their files: each builds into its own folder
        code, _, err = run_cli("build", f"{name}.toml", "--only", "core", "-q")
        assert code == 0, err
    assert _manifest(tmp_path / "output" / "a")["design"] == "a"
    assert _manifest(tmp_path / "output" / "b")["design"] == "b"
    before = _files(tmp_path / "output" / "a")
    code, _, err = run_cli("build", "b.toml", "-o", "output/a", "--only", "core", "-q")
    assert code == 3 and "design 'a'" in err and "--replace" in err
    assert _files(tmp_path / "output" / "a") == before
    code, _, err = run_cli("build", "b.toml", "-o", "output/a", "--only", "core", "-q", "--replace")
    assert code == 0, err
    assert _manifest(tmp_path / "output" / "a")["design"] == "b"


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o002])
def test_the_bundle_root_gets_the_umasks_permissions(run_cli, tmp_path, umask):
    old = os.umask(umask)
    try:
        code, _, err = run_cli(
            "build", "--preset", "tutorial", "-o", tmp_path / "bundle", "--only", "core", "-q"
        )
    finally:
        os.umask(old)
    assert code == 0, err
    # what `mkdir` gives under this umask, measured beside it
    probe = tmp_path / "probe"
    old = os.umask(umask)
    try:
        probe.mkdir()
    finally:
        os.umask(old)
    expected = stat.S_IMODE(probe.stat().st_mode)
    assert expected == 0o777 & ~umask
    assert stat.S_IMODE((tmp_path / "bundle").stat().st_mode) == expected
    files = [p for p in (tmp_path / "bundle").rglob("*") if p.is_file()]
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o666 & ~umask for p in files)
