"""`fabkit check` hints carry the value that would pass, the same in the text, JSON and JUnit
reports; the value is checked against the formula worked by hand and by re-checking the design."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET

from fabkit.checks.report import check_design
from fabkit.params import load_preset
from tests.conftest import FIXTURES

RULES_DIR = FIXTURES / "rules"


def test_turns_hint_reaches_the_longest_length(run_cli):
    """Loops alone do not lengthen a link whose spine stays as it is (issue 23): the sewn tube is
    trimmed to the spine's span, so the junctions of loops added beyond it are cut and slide no
    more; no loop count is offered for the tutorial asked to reach 300 mm. With every junction
    free, (N - 1)(d + D/2) + h >= 300 would need N - 1 >= (300 - 16) / 12."""
    expected = math.ceil((300 - 16) / (9.5 + 2.5)) + 1
    rc, out, _ = run_cli("check", RULES_DIR / "LJ103.toml", "--format", "json")
    assert rc == 1
    finding = next(f for f in json.loads(out)["findings"] if f["code"] == "LJ103" and not f["passed"])
    assert "flaps.turns =" not in finding["hint"]
    base = load_preset("tutorial")
    longer = base.model_copy(
        update={
            "flaps": base.flaps.model_copy(update={"turns": expected}),
            "requirements": base.requirements.model_copy(update={"length_max": 300.0}),
        }
    )
    report = check_design(longer)
    # the trimmed loops, 191.5 mm, hold at most 191.5 / 9.5 = 20 loop pitches of junction rows
    assert report.derived.free_junctions <= 19 < expected - 1
    assert not next(f for f in report.findings if f.code == "LJ140" and "cuts" in f.what).passed
    assert not next(
        f for f in report.findings if f.code == "LJ103" and f.what == "longest link length"
    ).passed


def test_the_suggested_value_passes_when_applied(run_cli, tmp_path):
    rc, out, _ = run_cli("check", RULES_DIR / "TM502.toml", "--format", "json")
    finding = next(f for f in json.loads(out)["findings"] if f["code"] == "TM502")
    value = float(finding["hint"].split("terminations.length = ")[1].split()[0])
    text = (RULES_DIR / "TM502.toml").read_text()
    fixed = tmp_path / "fixed.toml"
    import tomllib

    import tomlkit

    data = tomllib.loads(text)
    data.setdefault("terminations", {})["length"] = value
    fixed.write_text(tomlkit.dumps(data))
    rc, out, _ = run_cli("check", fixed, "--format", "json")
    assert next(f for f in json.loads(out)["findings"] if f["code"] == "TM502")["passed"]


def test_text_json_and_junit_carry_the_same_hint(run_cli):
    path = RULES_DIR / "LJ103.toml"
    _, text, _ = run_cli("check", path)
    _, js, _ = run_cli("check", path, "--format", "json")
    _, junit, _ = run_cli("check", path, "--format", "junit")
    hint = next(f["hint"] for f in json.loads(js)["findings"] if f["code"] == "LJ103" and not f["passed"])
    assert hint in text
    failures = [e.text for e in ET.fromstring(junit.split("\n", 1)[1]).iter("failure")]
    assert any(hint in (t or "") for t in failures)
