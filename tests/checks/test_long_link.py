"""Issue 11: no false errors on a long link. A 40 mm link with a 120 deg bend and a 250-350 mm
length range passes `fabkit check` on the default Prusa MK3S and ULS VLS 3.50 when every part it
prints and every piece it cuts fits; the findings that do fail name the field a user changes."""

from __future__ import annotations

from pathlib import Path

import pytest

from fabkit.checks import check_design
from fabkit.derived import derive
from fabkit.params import design_from_dict, load_design
from fabkit.params.model import LinkDesign

LONG_LINK = Path(__file__).parents[1] / "fixtures" / "designs" / "link-40mm-120deg.toml"


@pytest.fixture(scope="module")
def design() -> LinkDesign:
    return load_design(LONG_LINK)


def test_the_long_link_meets_its_requirements_and_passes_check(design, run_cli):
    d = derive(design)
    assert design.flaps.diameter == 40 and d.bend_angle_max_deg >= 120
    assert d.length_min_mm <= 250 and d.length_max_mm >= 350
    code, out, _ = run_cli("check", LONG_LINK)
    assert code == 0, out
    errors = [f for f in check_design(design).findings if not f.passed and f.severity.value == "error"]
    assert errors == []


def test_the_old_false_errors_would_have_fired(design):
    """What the rules compared before: the spine's neutral length with the bed, the blank upright."""
    d, pr = derive(design), design.printer
    assert d.spine_length_neutral_mm > max(pr.build_x, pr.build_y)
    assert d.outer_membrane_height_mm > d.laser_usable_height_mm


def test_what_is_printed_in_one_piece_fits_measured_on_the_cad_parts(design):
    cq = pytest.importorskip("cadquery")
    from fabkit.generators.parts import bounds, spine_disc, spine_ligament

    pr = design.printer
    d = derive(design)
    lig = bounds(spine_ligament(design).solid).size
    # the closed form of derived matches the CAD part (independent: OCCT's bounding box)
    assert sorted(lig[:2]) == pytest.approx([d.ligament_print_width_mm, d.ligament_print_length_mm], abs=1e-3)
    assert lig[2] == pytest.approx(d.ligament_print_height_mm, abs=1e-3)
    bed = sorted((pr.build_x, pr.build_y))
    assert sorted(lig[:2])[1] <= bed[1] and lig[2] <= pr.build_z
    disc = bounds(spine_disc(design).solid).size
    assert max(disc[:2]) <= bed[0] and disc[2] <= pr.build_z
    assert cq is not None


def test_membrane_blanks_are_turned_onto_the_sheet(design):
    from fabkit.generators.drawing import CUT_OUTER, entity_points
    from fabkit.generators.laser import membrane_sheets

    d = derive(design)
    lz = design.laser
    sheets = membrane_sheets(design, d, {})
    outlines = [entity_points(e) for s in sheets for e in s.on(CUT_OUTER)]
    assert len(outlines) == 2
    for pts in outlines:
        size = pts.max(axis=0) - pts.min(axis=0)
        assert size[0] > size[1]  # turned: its length along the bed's width
        assert pts.min() >= lz.margin - 1e-9
        assert pts[:, 0].max() <= lz.bed_width - lz.margin + 1e-9
        assert pts[:, 1].max() <= lz.bed_height - lz.margin + 1e-9
    sizes = sorted(tuple(sorted(p.max(axis=0) - p.min(axis=0))) for p in outlines)
    assert sizes[1] == pytest.approx(
        sorted((d.outer_membrane_width_mm + lz.kerf, d.outer_membrane_height_mm + lz.kerf))
    )


@pytest.mark.parametrize(
    ("code", "section", "values", "where"),
    [
        ("LC402", "flaps", {"slot_width": 0.3}, "flaps.slot_width"),
        ("LC402", "flaps", {"guide_hole_diameter": 0.3}, "flaps.guide_hole_diameter"),
        ("LC404", "spine", {"segment_count": 60}, "spine.segment_count"),
        ("LC404", "flaps", {"diameter": 180.0, "flap_width": 30.0}, "flaps.diameter"),
        ("PR304", "terminations", {"length": 250.0}, "terminations.length"),
        ("PR304", "spine", {"segment_diameter": 230.0, "bore": 12.0}, "spine.segment_diameter"),
    ],
)
def test_each_failing_comparison_names_the_field_to_change(code, section, values, where):
    design = design_from_dict({section: values})
    failed = [f for f in check_design(design).findings if f.code == code and not f.passed]
    assert failed and {f.where for f in failed} == {where}
