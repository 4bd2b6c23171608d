"""The docs run: every python and sh block of README.md and docs/*.md (tests/doc_blocks.py says how
and how a block is marked), the excerpts of output they show are what the commands print, the
generated docs are up to date, and CI runs the README's test command."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests import doc_blocks
from tests.conftest import LIGHT
from tests.doc_blocks import Block, MarkerError, commands, matches, parse, script

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("docgen", ROOT / "scripts" / "docgen.py")
assert _spec is not None and _spec.loader is not None
docgen = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(docgen)
readme_with_reference, rules_markdown = docgen.readme_with_reference, docgen.rules_markdown

DOCS = doc_blocks.docs(ROOT)
_OTHER_SPELLINGS = {"bash", "shell", "console", "shell-session", "zsh", "py", "python3", "pycon", "ipython"}


def _name(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def _blocks(path: Path) -> list[Block]:
    return parse(path.read_text("utf-8"), _name(path))


@pytest.mark.parametrize("path", DOCS, ids=_name)
def test_every_python_and_shell_block_runs_or_says_why_not(path):
    for b in _blocks(path):
        assert b.lang not in _OTHER_SPELLINGS, (
            f"{_name(path)}:{b.line}: write ```sh or ```python, the blocks the tests run (```text for "
            "a synopsis or an output that is not checked)"
        )
        if b.lang in doc_blocks.RUN_LANGS and not b.runs:
            assert b.skip or b.file or b.output, f"{_name(path)}:{b.line}"


def _fabkit_path(tmp: Path) -> str:
    """The PATH for a doc's shell commands: the installed ``fabkit`` command first, or a
    ``fabkit`` that runs ``python -m fabkit`` where the command is not installed."""
    bin_dir = Path(sys.executable).parent
    if not (bin_dir / "fabkit").exists():
        bin_dir = tmp / ".bin"
        bin_dir.mkdir()
        (bin_dir / "fabkit").write_text(f'#!/bin/sh\nexec "{sys.executable}" -m fabkit "$@"\n')
        (bin_dir / "fabkit").chmod(0o755)
    return os.pathsep.join([str(bin_dir), os.environ.get("PATH", "")])


def _tail(text: str, lines: int = 40) -> str:
    return "\n".join(text.rstrip().split("\n")[-lines:])


def _run_doc(path: Path, tmp: Path) -> tuple[int, list[Block]]:
    """Run the doc's blocks in ``tmp``; return how many ran and those the light install skipped
    (they need the CAD stack)."""
    name = _name(path)
    blocks = _blocks(path)
    env = dict(os.environ, PATH=_fabkit_path(tmp))
    light_skipped: list[Block] = []
    ran = 0
    printed: tuple[str, str] | None = None  # (the command, what it printed) for an output block
    left_out = False  # the block before an output block was left out (light install)
    for b in blocks:
        where = f"{name}:{b.line}"
        if b.skip:
            continue
        if (b.cad and LIGHT) or (b.slicer and shutil.which("prusa-slicer") is None):
            light_skipped.append(b)
            printed, left_out = None, True
            continue
        if b.file:
            (tmp / b.file).write_text(b.text + "\n", "utf-8")
            continue
        if b.output:
            if left_out:
                continue  # the output of a block left out (light install, no PrusaSlicer)
            if b.output_file:
                shown, text = b.output_file, (tmp / b.output_file).read_text("utf-8")
            elif printed is None:
                raise AssertionError(f"{where}: an output block must come right after a shell block")
            else:
                shown, text = printed
            assert matches(b.text, text), (
                f"{where}: the excerpt is not what `{shown}` gives:\n{_tail(text, 80)}\n"
            )
            continue
        printed, left_out = None, False  # an output block may follow this block only if it is sh
        if b.lang != "sh":
            continue
        ran += 1
        for c in commands(b):
            started = time.perf_counter()
            result = subprocess.run(
                ["bash", "-c", c.text], cwd=tmp, env=env, capture_output=True, text=True, timeout=600
            )
            said = f"{name}:{c.line}: `{c.text}` ({time.perf_counter() - started:.1f} s)"
            assert result.returncode == b.exit, (
                f"{said} exited {result.returncode}, the doc expects {b.exit}:\n"
                f"{_tail(result.stdout)}\n{_tail(result.stderr)}"
            )
            printed = (c.text, result.stdout + result.stderr)
            if c.expected is not None:
                assert matches(c.expected, printed[1]), (
                    f"{said}: the transcript is not what it prints:\n{printed[1]}\n"
                )
    code = script(blocks, {b.line for b in light_skipped})
    if code.strip():
        ran += sum(b.lang == "python" and b.runs and b not in light_skipped for b in blocks)
        file = tmp / (path.name.replace(".", "_") + ".py")
        file.write_text(code, "utf-8")
        result = subprocess.run(
            [sys.executable, file.name], cwd=tmp, env=env, capture_output=True, text=True, timeout=600
        )
        assert result.returncode == 0, (
            f"{name}: its python blocks, run as one script, exit {result.returncode} (line numbers are "
            f"{name}'s):\n{_tail(result.stderr)}"
        )
    return ran, light_skipped


def _runnable() -> list:
    params = []
    for path in DOCS:
        try:
            blocks = _blocks(path)
        except MarkerError:
            blocks = []  # test_every_python_and_shell_block_runs_or_says_why_not says why
        if any(b.runs for b in blocks):
            marks = [pytest.mark.slow] if any(b.slow for b in blocks) else []
            params.append(pytest.param(path, marks=marks, id=_name(path)))
    return params


@pytest.mark.parametrize("path", _runnable())
def test_the_doc_runs(path, tmp_path):
    ran, skipped = _run_doc(path, tmp_path)
    if skipped:
        where = ", ".join(f"{_name(path)}:{b.line}" for b in skipped)
        cad = LIGHT and any(b.cad for b in skipped)
        slicer = any(b.slicer and not (LIGHT and b.cad) for b in skipped)
        needs = [
            name
            for name, left in (("the CAD stack (fabkit-malleable[print])", cad), ("PrusaSlicer", slicer))
            if left
        ]
        pytest.skip(
            f"left out {where}: {' and '.join(needs)} not installed"
            + (f"; the other {ran} blocks ran and passed" if ran else "")
        )


def test_an_excerpt_is_what_was_printed_in_that_order():
    printed = "wrote x.toml\n  bend angle   163.9 deg >= 120 deg\n  shortest length 190 mm\n  done\n"
    assert matches("  bend angle   163.9 deg >= 120 deg\n  shortest length 190 mm", printed)
    assert matches("wrote x.toml\n...\n  done", printed)
    assert matches("  bend angle ... >= 120 deg", printed)
    assert not matches("  bend angle   221 deg >= 120 deg", printed)  # a stale number
    assert not matches("  shortest length 190 mm\n  bend angle   163.9 deg >= 120 deg", printed)  # order
    assert not matches("wrote x.toml\n  done", printed)  # lines between, and no "..." for them


def test_a_marker_that_cannot_be_read_is_refused():
    with pytest.raises(MarkerError, match="reason"):
        parse("<!-- doctest: skip -->\n```sh\nfabkit build\n```\n")
    with pytest.raises(MarkerError, match="unknown"):
        parse("<!-- doctest: quick -->\n```sh\nfabkit build\n```\n")
    with pytest.raises(MarkerError, match="right before"):
        parse("<!-- doctest: slow -->\n\n```sh\nfabkit build\n```\n")
    (b,) = parse("<!-- doctest: skip (needs a scheduler, on the network), slow -->\n```sh\nfabkit x\n```\n")
    assert b.skip == "needs a scheduler, on the network" and b.slow and not b.runs


def test_a_transcript_is_commands_and_what_they_print():
    (b,) = parse(
        '```sh\n$ fabkit robot fk \\\n    --phi1 30  # deg\n  "phi1_deg": 30.0,\n$ fabkit presets\n```'
    )
    fk, presets = commands(b)
    assert (fk.text, fk.line) == ("fabkit robot fk      --phi1 30  # deg", 2)
    assert fk.expected == '  "phi1_deg": 30.0,\n'
    assert (presets.text, presets.line, presets.expected) == ("fabkit presets", 5, None)


def test_design_rules_doc_is_generated_from_the_registry():
    assert (ROOT / "docs" / "design-rules.md").read_text() == rules_markdown(), "run python scripts/docgen.py"


def test_readme_parameter_reference_is_current():
    readme = (ROOT / "README.md").read_text()
    assert readme == readme_with_reference(readme), "run python scripts/docgen.py"
    assert "`spine.compressed_gap`" in readme


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```sh\n(.*?)\n```", readme, re.S)
    test_command = next(b for b in blocks if "pytest" in b)
    ci = Path(ROOT / ".ci" / "run").read_text()
    assert test_command in ci.splitlines()


def test_public_contract_names_exist():
    from fabkit.params.document import iter_fields

    names = {name for name, _ in iter_fields()}
    assert {
        "flaps.turns",
        "flaps.diameter",
        "flaps.slot_length",
        "flaps.slot_hole_distance",
        "flaps.central_strip_height",
        "flaps.flap_length",
        "flaps.flap_width",
        "flaps.flaps_per_turn",
        "jamming.friction_coefficient",
        "jamming.pressure",
        "spine.segment_count",
        "spine.segment_height",
        "spine.segment_diameter",
        "spine.beam_length",
        "spine.compressed_gap",
    } <= names


def _readme_file_table() -> list[tuple[list[str], list[str]]]:
    """The rows of the README's "What `fabkit build` makes" table: (path patterns, roles)."""
    readme = (ROOT / "README.md").read_text()
    table = readme.split("| folder / file | role | what it is |")[1].split("\n\n")[0]
    rows = []
    for line in table.strip().split("\n")[1:]:
        first, roles = line.strip("|").split(" | ")[:2]
        paths = [t for t in re.findall(r"`([^`]+)`", first) if "/" in t or t.count(".") == 1]
        paths = [t for t in paths if not t.startswith(".")]  # "(each `.step`, ...)" names suffixes
        suffixes = re.findall(r"`(\.\w+)`", first)
        rows.append((paths, re.findall(r"`([^`]+)`", roles), suffixes))
    return rows


def _glob(pattern: str) -> str:
    return re.sub(r"-NN\.", "-[0-9][0-9].", re.sub(r"-N\.", "-[0-9]*.", pattern))


@pytest.mark.cad
def test_readme_file_table_lists_every_file_a_build_writes(full_bundles):
    """Every file of a real build's manifest (and the manifest) matches a row of the README's file
    table with its role, and every row but the forced build's record names a file the build wrote
    (issue 28: the plates, the end supports, the link assembly and the slicer profiles were missing)."""
    import fnmatch
    import json

    rows = _readme_file_table()
    for preset, bundle in full_bundles.items():
        files = json.loads((bundle / "manifest.json").read_text())["files"]
        files = [*files, {"path": "manifest.json", "role": "manifest"}]
        used = set()
        for f in files:
            found = [
                i
                for i, (paths, _, suffixes) in enumerate(rows)
                for p in paths
                if fnmatch.fnmatch(f["path"], _glob(p))
                and (not p.endswith(".*") or any(f["path"].endswith(s) for s in suffixes))
            ]
            assert found, f"{preset}: {f['path']} is not in the README's file table"
            assert f["role"] in rows[found[0]][1], f"{preset}: {f['path']}: role {f['role']} is not its row's"
            used.update(found)
        unused = [rows[i][0] for i in range(len(rows)) if i not in used and rows[i][1] != ["not-built"]]
        assert not unused, f"{preset}: rows of the README's file table name no file it built: {unused}"


def test_readme_documentation_list_names_every_doc():
    readme = (ROOT / "README.md").read_text()
    listed = set(re.findall(r"^- \[docs/([\w-]+\.md)\]", readme.split("## Documentation")[1], re.M))
    assert listed == {p.name for p in (ROOT / "docs").glob("*.md")}


def test_readme_documents_every_option_of_fabkit_build():
    """Every option `fabkit build --help` lists is in the README's synopsis of the command, and the
    options of a rebuild and the line it prints about the user's own files are explained (issue 28:
    --clean, --replace and "kept N files of yours" were only in --help)."""
    from pathlib import PurePosixPath

    from fabkit.bundle.rebuild import Rebuild, kept_notice

    readme = (ROOT / "README.md").read_text()
    (synopsis,) = [line for line in readme.split("\n") if line.startswith("| `fabkit build [")]
    run = subprocess.run([sys.executable, "-m", "fabkit", "build", "--help"], capture_output=True, text=True)
    options = run.stdout.split("options:")[1]
    helps = [re.findall(r"(--?[a-z][a-z-]*)", m) for m in re.findall(r"^  (-[^ ].*?)(?:  |$)", options, re.M)]
    assert {"--clean", "--replace"} <= {f for group in helps for f in group}
    for group in helps:
        if "--help" in group:
            continue
        assert any(f"[{f}" in synopsis or f"{f} " in synopsis.split("[", 1)[1] for f in group), group
    section = readme.split("### Building into a bundle again")[1].split("\n#")[0]
    assert "`--clean`" in section and "`--replace`" in section
    notice = kept_notice(Rebuild(user_files=[PurePosixPath("notes.txt"), PurePosixPath("photo.jpg")]))
    assert f"`{notice}`" in " ".join(section.split())
