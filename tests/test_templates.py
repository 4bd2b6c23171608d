"""The templates in templates/ are valid inputs that pass their checks."""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_minimal_link_template_passes_its_rules(run_cli):
    code, out, err = run_cli("check", ROOT / "templates" / "link-minimal.toml", "--format", "json")
    assert code == 0, err
    data = json.loads(out)
    assert data["design"] == "my-link" and data["ok"]


def test_robot_template_is_the_default_robot(run_cli):
    _, from_file, _ = run_cli("robot", "classify", ROOT / "templates" / "robot-chapter.toml")
    _, default, _ = run_cli("robot", "classify")
    assert json.loads(from_file) == json.loads(default)
