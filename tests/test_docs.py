"""The generated docs are up to date, and CI runs the README's test command."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("docgen", ROOT / "scripts" / "docgen.py")
assert _spec is not None and _spec.loader is not None
docgen = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(docgen)
readme_with_reference, rules_markdown = docgen.readme_with_reference, docgen.rules_markdown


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
