"""The continuum design file: presets, units, errors that name field, value and limit; the CR rules."""

from __future__ import annotations

import pytest

from fabkit.control.params import ContinuumDesign, design_from_dict, load_preset, preset_names
from fabkit.control.rules import RULES, check_continuum
from fabkit.params.load import ParameterError


def test_preset_carries_the_chapters_numbers_and_provenance():
    assert "chapter-continuum" in preset_names()
    d = load_preset("chapter-continuum")
    assert (d.discs.count, d.discs.spacing, d.spines.count, d.tendons.count) == (12, 10.0, 4, 4)
    assert (d.spines.compressibility, d.spines.compression_limit) == (0.2, 20.0)
    assert "chapter" in d.meta.provenance["spines.compressibility"]
    assert check_continuum(d).ok


def test_quantities_accept_units():
    d = design_from_dict({"discs": {"diameter": "4.2 cm"}, "spines": {"modulus": "30000 kPa"}})
    assert d.discs.diameter == pytest.approx(42.0)
    assert d.spines.modulus == pytest.approx(30.0)


@pytest.mark.parametrize(
    "data, words",
    [
        ({"discs": {"count": 1}}, ["discs.count", "1", "at least 2"]),
        ({"spines": {"compressibility": -0.1}}, ["spines.compressibility", "-0.1 mm/N", "at least 0 mm/N"]),
        ({"tendons": {"radius": 25.0}}, ["tendons.radius", "25 mm", "disc radius"]),
        ({"discs": {"diametr": 40}}, ["discs.diametr", "did you mean 'discs.diameter'"]),
        ({"discs": {"diameter": "4 parsec"}}, ["discs.diameter", "parsec"]),
    ],
)
def test_bad_values_name_field_value_and_limit(data, words):
    with pytest.raises(ParameterError) as info:
        design_from_dict(data)
    text = str(info.value)
    for w in words:
        assert w in text


def test_unknown_preset_suggests_a_name():
    with pytest.raises(ParameterError, match="did you mean 'chapter-continuum'"):
        load_preset("chapter-continum")


FAILING = {
    "CR501": {"tendons": {"radius": 19.0}},
    "CR502": {"spines": {"radius": 7.0}},
    "CR503": {"spines": {"angle_offset": 0.0, "radius": 14.0}},
    "CR504": {"discs": {"socket_diameter": 2.9}},
    "CR505": {"discs": {"thickness": 1.0, "spacing": 19.0}},
    "CR506": {"spines": {"compressibility": 0.6}},
    "CR507": {"tendons": {"max_tension": 60.0}},
    "CR508": {"discs": {"tendon_hole_diameter": 0.6}},
    "CR509": {"base": {"diameter": 33.0}},
    "CR510": {"connector": {"width": 23.0}},
}


@pytest.mark.parametrize("code", sorted(RULES))
def test_every_rule_has_a_fixture_that_triggers_it(code):
    design = design_from_dict(FAILING[code])
    failed = {f.code for f in check_continuum(design).failed()}
    assert code in failed
    assert check_continuum(ContinuumDesign()).ok
