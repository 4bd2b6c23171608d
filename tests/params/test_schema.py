"""`fabkit schema` read by a real JSON Schema validator: the presets validate, and every malformed
fixture that a schema can catch fails, for the reason a user would expect."""

from __future__ import annotations

import json
import math
import tomllib

import pytest

from fabkit.params import preset_names
from fabkit.params.load import preset_text
from tests.conftest import FIXTURES

jsonschema = pytest.importorskip("jsonschema")

# what a schema cannot see: bytes that are not TOML (or not UTF-8), relations between fields
# (checked by the validator and the design rules), a unit's magnitude inside a string, and NaN
# (JSON has none; every comparison with it is false, so no bound refuses it)
NOT_FOR_A_SCHEMA = {
    "syntax",
    "duplicate-key",
    "not-utf8",
    "both-cone-angles",
    "flaps-not-multiple-of-slots",
    "length-range-reversed",
    "margin-eats-bed",
    "port-inside-out",
    "absurd-size-with-unit",
    "nan",
}


@pytest.fixture(scope="module")
def validator(tmp_path_factory):
    from fabkit.cli import main

    path = tmp_path_factory.mktemp("schema") / "schema.json"
    assert main(["schema", "-o", str(path)]) == 0
    schema = json.loads(path.read_text("utf-8"))
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)  # the schema itself is valid draft 2020-12
    return cls(schema)


def _walk(node):
    if isinstance(node, dict):
        yield node
        for value in node.values():
            yield from _walk(value)
    elif isinstance(node, list):
        for value in node:
            yield from _walk(value)


def test_only_standard_bound_keywords(validator):
    nodes = list(_walk(validator.schema))
    assert not [n for n in nodes if {"gt", "ge", "lt", "le"} & set(n)]
    keywords = {k for n in nodes for k in n}
    assert {"minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum", "enum"} <= keywords


@pytest.mark.parametrize("preset", preset_names("link"))
def test_presets_validate(validator, preset):
    assert list(validator.iter_errors(tomllib.loads(preset_text(preset)))) == []


@pytest.mark.parametrize("preset", preset_names("continuum"))
def test_continuum_presets_validate_against_their_own_schema(preset):
    from fabkit.params.document import json_schema

    schema = json_schema("continuum")
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    validator = cls(schema)
    assert list(validator.iter_errors(tomllib.loads(preset_text(preset)))) == []
    assert not validator.is_valid({"spines": {"modulus": "26 parsec"}})
    assert validator.is_valid({"spines": {"modulus": "0.026 GPa"}, "discs": {"count": 12}})


def test_unit_strings_and_counts_with_units_validate(validator):
    data = {"flaps": {"diameter": "4.5 cm", "turns": "29 loops"}, "jamming": {"pressure": "0.8 bar"}}
    assert list(validator.iter_errors(data)) == []


@pytest.mark.parametrize("value", [-3, 0, 5, "-3 mm", "40,5 mm", "4 kg", 1001])
def test_a_bad_diameter_is_invalid(validator, value):
    # diameter: > 5 mm, <= 1000 mm
    assert not validator.is_valid({"flaps": {"diameter": value}})


def test_a_diameter_just_inside_its_bounds_is_valid(validator):
    for value in (5.000001, 1000, "1 m"):
        assert validator.is_valid({"flaps": {"diameter": value}})


def _malformed():
    for path in sorted((FIXTURES / "malformed").glob("*.toml")):
        if path.stem not in NOT_FOR_A_SCHEMA:
            yield path


@pytest.mark.parametrize("path", list(_malformed()), ids=lambda p: p.stem)
def test_malformed_fixtures_are_invalid(validator, path):
    data = tomllib.loads(path.read_text("utf-8"))
    errors = list(validator.iter_errors(data))
    assert errors, f"{path.name} validates against the schema"


def test_the_excluded_fixtures_are_the_ones_a_schema_cannot_catch(validator):
    assert NOT_FOR_A_SCHEMA <= {p.stem for p in (FIXTURES / "malformed").glob("*.toml")}
    assert validator.is_valid({"flaps": {"diameter": math.nan}})  # why nan is excluded
    assert validator.is_valid({"flaps": {"inclination": 12.75, "strip_curvature": 11}})
