"""The continuum design file on the link's parameter machinery: presets, units, errors that name
field, value and limit. Its rules' fixtures are tests/fixtures/rules/CR5xx.toml
(tests/checks/test_rules.py)."""

from __future__ import annotations

import pytest

from fabkit.checks import check_design
from fabkit.params import ContinuumDesign, LinkDesign, load_design, preset_names
from fabkit.params import design_from_dict as _design_from_dict
from fabkit.params import load_preset as _load_preset
from fabkit.params.document import parameter_file
from fabkit.params.load import ParameterError


def design_from_dict(data: dict) -> ContinuumDesign:
    return _design_from_dict(data, "test", ContinuumDesign)


def load_preset(name: str) -> ContinuumDesign:
    return _load_preset(name, ContinuumDesign)


def test_preset_carries_the_chapters_numbers_and_provenance():
    assert "chapter-continuum" in preset_names()
    d = load_preset("chapter-continuum")
    assert (d.discs.count, d.discs.spacing, d.spines.count, d.tendons.count) == (12, 10.0, 4, 4)
    assert (d.spines.target_compressibility, d.spines.compression_limit) == (0.2, 20.0)
    assert "chapter" in d.meta.provenance["spines.target_compressibility"]
    assert d.meta.kind == "continuum"
    assert check_design(d).ok


def test_the_continuum_preset_lives_with_the_link_presets():
    assert preset_names("continuum") == ["chapter-continuum"]
    assert "chapter-continuum" not in preset_names("link")
    with pytest.raises(ParameterError, match="'chapter-continuum' is a continuum design"):
        _load_preset("chapter-continuum")  # a link preset is asked for


def test_a_continuum_file_is_not_a_link_and_a_link_file_not_a_continuum_robot():
    with pytest.raises(ParameterError, match="meta.kind: 'continuum' is not a link design"):
        _design_from_dict({"meta": {"kind": "continuum"}}, "test", LinkDesign)
    with pytest.raises(ParameterError, match="meta.kind: 'link' is not a continuum-robot design"):
        design_from_dict({"meta": {"kind": "link"}})


def test_the_parameter_file_reads_back_to_the_same_design(tmp_path):
    d = load_preset("chapter-continuum")
    text = parameter_file(d)
    assert text.startswith("# fabkit continuum design 'chapter-continuum'")
    assert "# source: chapter: c_spine = 0.2 mm/N" in text  # provenance beside the value, as the link's
    path = tmp_path / "robot.toml"
    path.write_text(text)
    back = load_design(path, ContinuumDesign)
    assert back.model_dump(exclude={"meta"}) == d.model_dump(exclude={"meta"})
    assert (back.meta.name, back.meta.description, back.meta.kind) == (
        d.meta.name,
        d.meta.description,
        "continuum",
    )
    # the provenance notes read back as data too (so that building the file gives the same
    # parameters.toml as building the preset)
    assert back.meta.provenance == d.meta.provenance != {}
    assert parameter_file(back) == text


def test_quantities_accept_units():
    d = design_from_dict(
        {
            "discs": {"diameter": "4.2 cm"},
            "spines": {"modulus": "30000 kPa"},
            "tendons": {"modulus": "200 GPa"},
            "base": {"tip_mass": "0.05 kg"},
        }
    )
    assert d.discs.diameter == pytest.approx(42.0)
    assert d.spines.modulus == pytest.approx(30.0)
    assert d.tendons.modulus == pytest.approx(200_000.0)
    assert d.base.tip_mass == pytest.approx(50.0)


@pytest.mark.parametrize(
    "data, words",
    [
        ({"discs": {"count": 1}}, ["discs.count", "1", "at least 2"]),
        (
            {"spines": {"target_compressibility": -0.1}},
            ["spines.target_compressibility", "-0.1 mm/N", "greater than 0 mm/N"],
        ),
        ({"spines": {"ring_diameter": 9.0}}, ["spines.ring_diameter", "9 mm", "discs.spacing"]),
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
