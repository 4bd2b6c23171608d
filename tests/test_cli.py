"""The command line: presets, new, check, schema, build."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET

import pytest

from fabkit.bundle import MANIFEST_SCHEMA, STEPS, Product, step
from fabkit.params import design_from_dict, load_preset, preset_names
from tests.conftest import FIXTURES


def test_presets_lists_each_with_description(run_cli):
    code, out, _ = run_cli("presets")
    assert code == 0
    for name in preset_names():
        line = next(line for line in out.splitlines() if line.startswith(name))
        assert len(line.split(None, 1)[1]) > 20
    assert "(default)" in next(line for line in out.splitlines() if line.startswith("tutorial"))


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_new_writes_a_complete_commented_file_that_reads_back(run_cli, tmp_path, preset):
    path = tmp_path / "link.toml"
    code, _, _ = run_cli("new", path, "--preset", preset)
    assert code == 0
    text = path.read_text()
    design = design_from_dict(tomllib.loads(text))
    assert design.model_dump(exclude={"meta"}) == load_preset(preset).model_dump(exclude={"meta"})
    # the provenance notes are data, not only comments: the file reads back to them
    assert design.meta.provenance == load_preset(preset).meta.provenance != {}
    # every field line is preceded by a comment with its unit/bounds (the notes of
    # [meta.provenance] are no fields: its one comment says what they are)
    lines = text.splitlines()
    table = ""
    for i, line in enumerate(lines):
        if line.startswith("["):
            table = line
        elif "=" in line and not line.startswith("#") and table != "[meta.provenance]":
            comments = [x for x in lines[max(0, i - 2) : i] if x.startswith("#")]
            assert comments, f"no comment above {line!r}"
    assert "[mm; > 5, <= 1000]" in text


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_a_new_file_builds_the_parameters_of_its_preset(run_cli, tmp_path, monkeypatch, preset):
    """`fabkit new` + `fabkit build FILE` gives the parameters.toml of `fabkit build --preset`: the
    provenance notes (each value's `# source:` comment) survive the round trip. The file is
    named as the preset, so that its design's name is the preset's too."""
    monkeypatch.chdir(tmp_path)
    assert run_cli("new", f"{preset}.toml", "--preset", preset)[0] == 0
    for args, out in (([f"{preset}.toml"], "from-file"), (["--preset", preset], "from-preset")):
        code, _, err = run_cli("build", *args, "--only", "core", "-o", out, "--quiet")
        assert code == 0, err
    built = (tmp_path / "from-file" / "parameters.toml").read_text()
    assert built == (tmp_path / "from-preset" / "parameters.toml").read_text()
    notes = load_preset(preset).meta.provenance
    # a section's note, as a field's, is a comment beside it
    assert sum(line.startswith("# source: ") for line in built.splitlines()) == len(notes)


def test_new_refuses_to_overwrite(run_cli, tmp_path):
    path = tmp_path / "link.toml"
    path.write_text("keep")
    code, _, err = run_cli("new", path)
    assert code == 2 and "exists" in err and path.read_text() == "keep"


def test_check_json_has_the_documented_derived_keys(run_cli, tmp_path):
    dest = tmp_path / "drc.json"
    code, out, _ = run_cli("check", "--preset", "tutorial", "--format", "json", "-o", dest)
    assert code == 0 and out == ""
    data = json.loads(dest.read_text())
    assert data["schema"] == "fabkit.drc" and data["ok"] is True
    for key in (
        "bend_angle_max_deg",
        "length_min_mm",
        "length_max_mm",
        "spine_central_gap_mm",
        "friction_force_n",
        "overlap_layers",
    ):
        assert isinstance(data["derived"][key], int | float)
    finding = data["findings"][0]
    assert set(finding) >= {"code", "severity", "passed", "value", "limit", "where", "hint"}


def test_check_junit_is_valid_xml_with_failures(run_cli):
    code, out, _ = run_cli("check", FIXTURES / "rules" / "LJ101.toml", "--format", "junit")
    assert code == 1
    suite = ET.fromstring(out)
    assert suite.tag == "testsuite"
    failures = suite.findall("testcase/failure")
    assert int(suite.get("failures")) == len(failures) >= 1
    assert any(
        "LJ101" in case.get("name") for case in suite.findall("testcase") if case.find("failure") is not None
    )


def test_check_text_table(run_cli):
    code, out, _ = run_cli("check", "--preset", "chapter")
    assert code == 0
    assert "LJ101" in out and "passed, 0 errors" in out


def test_schema_is_json_and_accepts_unit_strings(run_cli):
    code, out, _ = run_cli("schema")
    schema = json.loads(out)
    flaps = schema["$defs"]["Flaps"]["properties"]
    kinds = {b["type"] for b in flaps["diameter"]["anyOf"]}
    assert kinds == {"number", "string"}
    assert {b["type"] for b in flaps["turns"]["anyOf"]} == {"integer", "string"}
    assert schema["$defs"]["Flaps"]["additionalProperties"] is False


def test_check_never_imports_cadquery_or_reportlab():
    code = (
        "import sys; from fabkit.cli import main; rc = main(['check', '--preset', 'tutorial',"
        " '--format', 'json', '-o', '/dev/null']);"
        "heavy = [m for m in ('cadquery', 'OCP', 'reportlab', 'trimesh', 'ezdxf', 'matplotlib',"
        " 'fabkit.cli.robot', 'fabkit.cli.size', 'fabkit.cli.reconfig', 'fabkit.cli.control',"
        " 'fabkit.kinematics', 'fabkit.reconfig', 'fabkit.control') if m in sys.modules];"
        " print(heavy); sys.exit(rc)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_lazy_command_groups_still_parse_and_list(run_cli):
    code, out, _ = run_cli("--help")
    assert code == 0 and all(name in out for name in ("robot", "reconfig", "control"))
    code, out, _ = run_cli("robot", "--help")
    assert code == 0 and "classify" in out


def test_python_dash_m_works():
    result = subprocess.run([sys.executable, "-m", "fabkit", "presets"], capture_output=True, text=True)
    assert result.returncode == 0 and "tutorial" in result.stdout


def _core_build(run_cli, target, *extra):
    return run_cli("build", "--preset", "tutorial", "-o", target, "--only", "core", "-q", *extra)


def test_build_writes_manifest_with_hashes(run_cli, tmp_path):
    target = tmp_path / "bundle"
    code, out, _ = run_cli("build", "--preset", "tutorial", "-o", target, "-q")
    assert code == 0
    manifest = json.loads((target / "manifest.json").read_text())
    assert manifest["schema"] == MANIFEST_SCHEMA and manifest["params_sha256"]
    roles = {f["role"] for f in manifest["files"]}
    assert {"drc", "parameters"} <= roles
    for entry in manifest["files"]:
        data = (target / entry["path"]).read_bytes()
        assert hashlib.sha256(data).hexdigest() == entry["sha256"]
        assert len(data) == entry["bytes"]
    assert "manifest.json" in out  # the closing table lists what was written
    written = {p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file()}
    assert written == {f["path"] for f in manifest["files"]} | {"manifest.json"}


def test_build_refuses_on_rule_error_unless_forced(run_cli, tmp_path):
    target = tmp_path / "bundle"
    code, _, err = run_cli("build", FIXTURES / "rules" / "LJ101.toml", "-o", target, "-q")
    assert code == 1 and not target.exists() and "nothing written" in err
    code, _, _ = run_cli("build", FIXTURES / "rules" / "LJ101.toml", "-o", target, "-q", "--force")
    assert code == 0
    assert json.loads((target / "manifest.json").read_text())["drc_ok"] is False


def test_build_never_overwrites_a_folder_that_is_not_a_bundle(run_cli, tmp_path):
    target = tmp_path / "thesis"
    target.mkdir()
    (target / "chapter1.tex").write_text("precious")
    code, _, err = run_cli("build", "--preset", "tutorial", "-o", target, "-q")
    assert code == 3 and "not a fabkit bundle" in err
    assert [p.name for p in target.iterdir()] == ["chapter1.tex"]


def test_rebuild_replaces_a_bundle(run_cli, tmp_path):
    target = tmp_path / "bundle"
    assert _core_build(run_cli, target)[0] == 0
    (target / "stale.txt").write_text("a user's file")
    assert _core_build(run_cli, target)[0] == 0
    assert (target / "stale.txt").read_text() == "a user's file"  # never removed unasked
    assert _core_build(run_cli, target, "--clean")[0] == 0
    assert not (target / "stale.txt").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["bundle"]


def test_default_build_goes_to_output_preset(run_cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, _ = run_cli("build", "--only", "core", "-q")
    assert code == 0 and (tmp_path / "output" / "tutorial" / "manifest.json").exists()


def test_failing_output_leaves_nothing(run_cli, tmp_path, monkeypatch):
    monkeypatch.setenv("FABKIT_WORKERS", "1")  # the test's step exists in this process only

    @step("exploding-test-output", "core", needs=("design",))
    def explode(design):
        yield Product("x", "x.txt", b"x")
        raise RuntimeError("generator failed half-way")

    try:
        code, _, err = _core_build(run_cli, tmp_path / "bundle")
    finally:
        del STEPS["exploding-test-output"]
    assert code == 4 and "generator failed half-way" in err
    assert list(tmp_path.iterdir()) == []


# SP210's failure is in the CAD parts: without the CAD stack those are not built at all
@pytest.mark.parametrize("code", ["LC401", pytest.param("SP210", marks=pytest.mark.cad)])
def test_forced_build_that_cannot_be_generated_exits_4_and_names_what_is_missing(code, run_cli, tmp_path):
    target = tmp_path / "bundle"
    rc, _, err = run_cli("build", FIXTURES / "rules" / f"{code}.toml", "-o", target, "--force", "-q")
    assert rc == 4 and code in err and "Traceback" not in err
    missing = json.loads((target / "not-built.json").read_text())["outputs"]
    lines = [line for line in err.splitlines() if line.startswith("fabkit: not built: ")]
    assert len(lines) == len(missing) >= 1  # one line each on stderr
    assert {m["step"] for m in missing} == {line.split()[3] for line in lines}
    # the core files are always made, and the manifest lists the record of what is missing
    manifest = json.loads((target / "manifest.json").read_text())
    assert {"drc.json", "parameters.toml", "not-built.json"} <= {f["path"] for f in manifest["files"]}
    assert [p.name for p in tmp_path.iterdir()] == ["bundle"]  # no temporary folder left


def test_a_partial_rebuild_keeps_the_record_of_what_is_still_missing(run_cli, tmp_path):
    """LC401's pieces fit no laser bed, so its forced build lacks the flap sheets and what needs
    them (laser and docs). Rebuilding only the core files leaves those missing: not-built.json
    (a core file, always rewritten) still lists them, and the command says so; rebuilding the
    laser group fails its sheets again (exit 4), the docs' record carried beside."""
    target, fixture = tmp_path / "bundle", FIXTURES / "rules" / "LC401.toml"

    def missing() -> list[tuple[str, str]]:
        return sorted(
            (m["step"], m["group"]) for m in json.loads((target / "not-built.json").read_text())["outputs"]
        )

    rc, _, _ = run_cli("build", fixture, "-o", target, "--force", "-q")
    first = missing()
    assert rc == 4 and {g for _, g in first} == {"laser", "docs"}
    rc, _, err = run_cli("build", fixture, "-o", target, "--force", "-q", "--only", "core")
    assert rc == 0 and missing() == first
    still = [
        line.split("): ")[1].split()[0]
        for line in err.splitlines()
        if line.startswith("fabkit: still not built")
    ]
    assert sorted(still) == [step for step, _ in first]
    manifest = json.loads((target / "manifest.json").read_text())
    assert "not-built.json" in {f["path"] for f in manifest["files"]}
    rc, _, err = run_cli("build", fixture, "-o", target, "--force", "-q", "--only", "laser")
    assert rc == 4 and missing() == first
    assert "fabkit: not built: flap-sheet-files (laser)" in err


@pytest.mark.cad
def test_forced_build_writes_every_output_that_can_be_made(run_cli, tmp_path):
    """PR304's fixture: a 40 x 40 mm bed holds no termination (78.7 mm across, measured in the
    print files' own STL below), so no print plate can be planned; every other output is made."""
    import trimesh

    target = tmp_path / "bundle"
    rc, out, err = run_cli("build", FIXTURES / "rules" / "PR304.toml", "-o", target, "--force", "-q")
    assert rc == 4 and "PR304" in err and "Traceback" not in err
    files = {p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file()}
    # what does not need a plate is there: laser sheets, the sewing route, every printed part
    assert {"laser/flap-sheet-01.dxf", "laser/membranes.dxf", "guides/sewing-route.pdf"} <= files
    for part in ("spine-disc", "spine-ligament", "termination-proximal", "termination-distal"):
        assert {f"print/{part}.3mf", f"print/{part}.step", f"print/{part}.stl"} <= files
    assert {"print/spine-assembly.3mf", "bom.csv", "previews/link.png"} <= files
    extent = trimesh.load(target / "print" / "termination-distal.stl").extents
    assert min(extent[:2]) > 40 - 2 * 5  # does not fit the bed less its margins: no plate
    assert not [f for f in files if f.startswith("print/plate-")]
    missing = {m["step"] for m in json.loads((target / "not-built.json").read_text())["outputs"]}
    assert "plate-files" in missing and "assembly-guide" not in missing
    # the guide is made without the plates it cannot list (the plates are optional to it)
    guide = (
        subprocess.run(
            ["pdftotext", str(target / "assembly-guide.pdf"), "-"], capture_output=True, text=True
        ).stdout
        if shutil.which("pdftotext")
        else ""
    )
    assert "Print plates" not in guide and (not guide or "Print list" in guide)
    for step_name in missing:
        assert f"fabkit: not built: {step_name} " in err
    assert "not-built.json" in out  # the closing table lists what was written


def test_output_to_a_pipe_is_written_into_not_replaced(run_cli, tmp_path):
    """``-o /dev/null`` or a FIFO: the text goes into it and it stays what it was (a rename onto
    /dev/null, as root, replaces the machine's /dev/null with a file)."""
    import os
    import stat
    import threading

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    code, _, err = run_cli("check", "--preset", "tutorial", "--format", "json", "-o", str(fifo))
    reader.join(timeout=30)
    assert code == 0, err
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert json.loads(received[0])["ok"] is True
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]
