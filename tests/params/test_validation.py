"""Malformed parameter files: exit code 2, a message that names the field, nothing written."""

from __future__ import annotations

import pytest

from fabkit.params import ParameterError, design_from_dict, load_preset
from tests.conftest import FIXTURES

MALFORMED = {
    "syntax": "TOML syntax error",
    "unknown-section": "did you mean 'flaps'",
    "unknown-key": "did you mean 'flaps.diameter'",
    "int-as-string": "flaps.turns",
    "int-as-float": "flaps.turns",
    "bool-as-number": "flaps.diameter",
    "wrong-unit": "flaps.diameter: unit 'kg'",
    "not-a-quantity": "flaps.diameter",
    "nan": "flaps.diameter: nan is not a finite number",
    "infinite": "jamming.pressure: inf is not a finite number",
    "negative": "flaps.flap_length: -4 mm must be greater than 0 mm",
    "zero": "flaps.diameter: 0 mm must be greater than 5 mm",
    "million-turns": "flaps.turns: 1000000 loops must be at most 500 loops",
    "absurd-size-with-unit": "flaps.diameter: '50 m' (= 50000 mm) must be at most 1000 mm",
    "both-cone-angles": "flaps.inclination and flaps.strip_curvature",
    "flaps-not-multiple-of-slots": "flaps.flaps_per_turn (13)",
    "length-range-reversed": "requirements.length_min (300 mm)",
    "bad-choice": "terminations.vacuum_end",
    "section-as-value": "flaps",
    "array-as-number": "flaps.diameter",
    "negative-density": "materials.rigid.density: -1 g/cm3 must be greater than 0 g/cm3",
    "path-in-name": "meta.name",
    "margin-eats-bed": "laser.margin (60 mm)",
    "port-inside-out": "terminations.port_inner_diameter (8 mm)",
    "duplicate-key": "TOML syntax error",
    "unknown-material-key": "did you mean 'materials.rigid.density'",
    "not-utf8": "not UTF-8",
}


def test_every_malformed_fixture_is_listed():
    assert {p.stem for p in (FIXTURES / "malformed").glob("*.toml")} == set(MALFORMED)
    assert len(MALFORMED) >= 20


@pytest.mark.parametrize("name", sorted(MALFORMED))
@pytest.mark.parametrize("command", ["check", "build"])
def test_malformed_file_exit_2_names_field_writes_nothing(name, command, run_cli, tmp_path):
    out = tmp_path / "bundle"
    args = [command, FIXTURES / "malformed" / f"{name}.toml"]
    if command == "build":
        args += ["-o", out]
    code, stdout, stderr = run_cli(*args)
    assert code == 2
    assert MALFORMED[name] in stderr
    assert "Traceback" not in stderr
    assert stdout == ""
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_missing_file_is_input_error(run_cli, tmp_path):
    code, _, err = run_cli("check", tmp_path / "nope.toml")
    assert code == 2 and "cannot read" in err


def test_oversized_file_refused_before_parsing(run_cli, tmp_path):
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * 1_100_000)
    code, _, err = run_cli("check", big)
    assert code == 2 and "larger than a parameter file may be" in err


def test_unknown_preset_suggests(run_cli):
    code, _, err = run_cli("check", "--preset", "tutorail")
    assert code == 2 and "did you mean 'tutorial'" in err


def test_file_and_preset_together_is_usage_error(run_cli):
    code, _, err = run_cli("check", FIXTURES / "rules" / "LJ101.toml", "--preset", "chapter")
    assert code == 2 and "not both" in err


def test_unknown_option_is_usage_error(run_cli):
    code, _, _ = run_cli("check", "--frobnicate")
    assert code == 2


def test_units_are_converted_to_canonical():
    d = design_from_dict(
        {
            "flaps": {"diameter": "4.5 cm", "strip_curvature": "0.2 rad"},
            "jamming": {"pressure": "0.8 bar"},
            "requirements": {"holding_force": "0.1 kN"},
        }
    )
    assert d.flaps.diameter == pytest.approx(45.0)
    assert d.flaps.strip_curvature == pytest.approx(11.459, abs=1e-3)
    assert d.jamming.pressure == pytest.approx(80.0)
    assert d.requirements.holding_force == pytest.approx(100.0)


def test_inclination_alone_replaces_the_default_curvature():
    d = design_from_dict({"flaps": {"inclination": 12.75}})
    assert d.flaps.strip_curvature is None and d.flaps.inclination == 12.75


def test_model_defaults_are_the_tutorial_preset():
    tutorial = load_preset("tutorial")
    assert design_from_dict({"meta": tutorial.meta.model_dump()}) == tutorial


def test_error_lists_every_problem_at_once():
    with pytest.raises(ParameterError) as info:
        design_from_dict({"flaps": {"turns": 0, "diameter": -1}, "spine": {"bogus": 1}})
    text = " | ".join(info.value.messages)
    assert "flaps.turns" in text and "flaps.diameter" in text and "spine.bogus" in text
