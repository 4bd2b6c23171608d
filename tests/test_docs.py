"""The docs run: every python and sh block of README.md and docs/*.md (tests/doc_blocks.py says how
and how a block is marked), the excerpts of output they show are what the commands print, the
generated docs are up to date, and CI runs the README's test command."""

from __future__ import annotations

import importlib.util
import os
import re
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
        if b.cad and LIGHT:
            light_skipped.append(b)
            printed, left_out = None, True
            continue
        if b.file:
            (tmp / b.file).write_text(b.text + "\n", "utf-8")
            continue
        if b.output:
            if b.output_file:
                shown, text = b.output_file, (tmp / b.output_file).read_text("utf-8")
            elif printed is None:
                assert left_out, f"{where}: an output block must come right after a shell block"
                continue  # the output of a block the light install left out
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
        pytest.skip(
            f"the light install leaves out {where}: the CAD stack (fabkit-malleable[print]) is not installed"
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
