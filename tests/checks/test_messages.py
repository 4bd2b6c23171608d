"""A failed finding states what was found and what is needed, in every report format."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from fabkit.checks.formats import plural
from fabkit.checks.registry import Check

# tutorial preset: l_max = (N - 1)(d + D/2) + h = 19 * (9.5 + 2.5) + 16 = 244 mm (chapter formula)
NEEDS_350 = "longest link length 244 mm, needs >= 350 mm"


@pytest.fixture
def long_link(tmp_path):
    path = tmp_path / "long.toml"
    path.write_text("[requirements]\nlength_max = 350\n", "utf-8")
    return path


def test_failure_reads_as_found_and_needed_in_text(run_cli, long_link):
    code, out, _ = run_cli("check", long_link)
    assert code == 1
    assert NEEDS_350 in out
    assert "244 mm >= 350 mm" not in out  # the false statement of the first release


def test_failure_message_in_json_and_junit(run_cli, long_link):
    _, out, _ = run_cli("check", long_link, "--format", "json")
    messages = {f["message"] for f in json.loads(out)["findings"] if not f["passed"]}
    assert NEEDS_350 in messages
    _, out, _ = run_cli("check", long_link, "--format", "junit")
    failures = [f.get("message") for f in ET.fromstring(out.split("\n", 1)[1]).iter("failure")]
    assert NEEDS_350 in failures


def test_a_pass_keeps_the_comparison():
    assert Check("longest link length", 244.0, ">=", 230.0, "mm").sentence() == (
        "longest link length 244 mm >= 230 mm"
    )
    assert Check("overlapping layers", 3.0, ">=", 10.0).sentence() == ("overlapping layers 3, needs >= 10")


def test_plurals_read_right(run_cli):
    assert [plural(n, "note") for n in (0, 1, 2)] == ["0 notes", "1 note", "2 notes"]
    _, out, _ = run_cli("check", "--preset", "tutorial")
    last = out.strip().splitlines()[-1]
    for word in ("error", "warning", "note"):
        n = int(last.split(f" {word}")[0].split()[-1])
        assert f"{n} {word}{'' if n == 1 else 's'}" in last
