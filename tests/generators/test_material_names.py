"""The sheet's thickness is a parameter (``flaps.sheet_thickness``, ``membranes.thickness``), not
part of a material's name (issue 28: the flap-sheet label read "0.2 mm Mylar (PET film) 0.2 mm"):
every label and list states it once, from the parameter."""

from __future__ import annotations

import pytest

from fabkit.derived import derive
from fabkit.generators.drawing import Text
from fabkit.generators.laser import flap_sheets
from fabkit.generators.maker import laser_settings
from fabkit.params import load_preset


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_flap_sheet_label_states_the_sheet_thickness_once(preset):
    design = load_preset(preset)
    t = f"{design.flaps.sheet_thickness:g} mm"
    assert not design.materials.sheet.name.endswith(" mm")  # the presets' names carry no size
    for sheet in flap_sheets(design, derive(design), {}):
        (label,) = [e.text for e in sheet.entities if isinstance(e, Text) and "kerf" in e.text]
        assert label.count(t) == 1 and f"{design.materials.sheet.name} {t}" in label


def test_a_changed_thickness_is_the_one_the_lists_name():
    design = load_preset("tutorial")
    thin = design.model_copy(
        update={
            "flaps": design.flaps.model_copy(update={"sheet_thickness": 0.125}),
            "membranes": design.membranes.model_copy(update={"thickness": 0.3}),
        }
    )
    assert thin.sheet_stock == "Mylar (PET film) 0.125 mm"
    assert thin.membrane_stock == "Latex sheet 0.3 mm"
    materials = {layer.material for layer in laser_settings(thin)}
    assert materials == {"Mylar (PET film) 0.125 mm", "Latex sheet 0.3 mm"}
