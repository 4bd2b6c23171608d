"""Every derived quantity against values computed by hand from the chapter's formulas."""

from __future__ import annotations

import math

import pytest

from fabkit.derived import derive
from fabkit.params import design_from_dict, load_preset


def test_tutorial_by_hand():
    d = derive(load_preset("tutorial"))
    # theta = (N-1) asin(D/phi) = 19 asin(5/50)
    assert d.bend_angle_max_deg == pytest.approx(19 * math.degrees(math.asin(0.1)))
    assert d.bend_angle_max_deg == pytest.approx(109.045, abs=1e-3)
    # l = (N-1)(d -+ D/2) + h
    assert d.length_min_mm == pytest.approx(19 * 7.0 + 16)
    assert d.length_max_mm == pytest.approx(19 * 12.0 + 16)
    assert d.length_neutral_mm == pytest.approx(19 * 9.5 + 16)
    # g = D_s/2 - sqrt(B^2 - (G_c + w/2)^2) = 21 - sqrt(16^2 - 5^2)
    assert d.spine_central_gap_mm == pytest.approx(21 - math.sqrt(256.0 - 25.0))
    assert d.spine_central_gap_mm == pytest.approx(5.8013, abs=1e-4)
    # the printed ligament: sin(Theta) = (4.1 + 4) / 16; seat (w/2) / sin, free G_n / sin
    sin = 8.1 / 16
    assert d.ligament_angle_deg == pytest.approx(math.degrees(math.asin(sin)))
    assert d.ligament_seat_depth_mm == pytest.approx(4 / sin)
    assert d.ligament_free_length_mm == pytest.approx(4.1 / sin)
    assert d.ligament_seat_depth_mm + d.ligament_free_length_mm == pytest.approx(16)
    # membranes: 1.2 MPa x pi d t x (244 - 196.5) / free length (blank less two 8 mm glued
    # seats), inner and outer; slack when shortened
    stack = 11 * 0.2
    inner = 1.2 * math.pi * (50 - stack - 0.2) * 0.2 * 47.5 / (d.inner_membrane_height_mm - 16)
    outer = 1.2 * math.pi * (50 + stack + 0.2) * 0.2 * 47.5 / (d.outer_membrane_height_mm - 16)
    assert d.inner_membrane_height_mm - 16 == pytest.approx(d.free_sheath_length_mm)
    assert d.membrane_force_min_n == 0.0
    assert d.membrane_force_max_n == pytest.approx(inner + outer)
    # alpha = asin(11/360); n = floor((16 + 90) cos(alpha) / 9.5) = floor(11.15)
    assert d.inclination_deg == pytest.approx(1.75098, abs=1e-5)
    assert d.overlap_layers == 11
    assert d.overlap_layers_extended == 8  # floor(105.95 / 12)
    # F = mu n P A with the tapered flap's area: tip 12 - 2 * 45 * tan(4 deg) = 5.7066 mm,
    # A = 45 * (12 + 5.7066) / 2 = 398.40 mm2 (the chapter's W L = 540 mm2 is 36 % more)
    tip = 12 - 90 * math.tan(math.radians(4))
    assert d.flap_area_mm2 == pytest.approx(45 * (12 + tip) / 2) == pytest.approx(398.398, abs=1e-3)
    assert d.friction_force_n == pytest.approx(0.4 * 11 * 100e3 * 398.398e-6, rel=1e-5)
    assert d.friction_force_extended_n == pytest.approx(0.4 * 8 * 100e3 * 398.398e-6, rel=1e-5)
    # layers in contact: radial step d sin(alpha) = 9.5 * 11/360, spread (h + 2L) sin(alpha)
    assert d.radial_step_mm == pytest.approx(9.5 * 11 / 360)
    assert d.loop_spread_mm == pytest.approx(106 * 11 / 360)
    assert d.rigid_total_mm == 14 * 8 + 2 * 10 == 132
    assert d.spine_length_min_mm == pytest.approx(132 + 15 * 1.0)
    assert d.spine_length_max_mm == pytest.approx(132 + 15 * 7.5)
    assert d.pieces == 10
    # development radius s = (phi/2)/sin(alpha) = 25 * 360/11
    assert d.development_radius_mm == pytest.approx(25 * 360 / 11)
    # hole pitch along the helix of radius 25 and pitch 9.5: 2 pi sqrt(25^2 + (9.5/2pi)^2) / 12
    assert d.hole_pitch_mm == pytest.approx(2 * math.pi * math.hypot(25, 9.5 / (2 * math.pi)) / 12)


def test_chapter_by_hand():
    d = derive(load_preset("chapter"))
    assert d.bend_angle_max_deg == pytest.approx(19 * math.degrees(math.asin(5 / 57)))
    assert d.strip_curvature_deg == pytest.approx(12.75)
    # 12.75 deg read as the strip's curvature: alpha = asin(12.75/360) = 2.03 deg
    assert d.inclination_deg == pytest.approx(math.degrees(math.asin(12.75 / 360)))
    assert d.overlap_layers == 11  # floor(106 cos(2.03 deg) / 9.5)
    tip = 13 - 90 * math.tan(math.radians(4))
    assert d.friction_force_n == pytest.approx(0.4 * 11 * 100e3 * 45 * (13 + tip) / 2 * 1e-6)
    assert d.layer_stack_mm == pytest.approx(11 * 0.18)
    # loops 9.5 sin(2.03 deg) = 0.34 mm apart against 0.18 mm sheets (2.1 mm at 12.75 deg)
    assert d.radial_step_mm == pytest.approx(9.5 * 12.75 / 360)


def test_flap_taper_minimum_closes_the_tip_gap_to_one_web():
    # a steep cone (the chapter's 12.75 deg read as the half-angle) needs a positive minimum taper
    chapter = load_preset("chapter")
    design = design_from_dict(
        {
            **chapter.model_dump(),
            "flaps": {**chapter.flaps.model_dump(), "strip_curvature": None, "inclination": 12.75},
        }
    )
    d = derive(design)
    at_min = design_from_dict(
        {**design.model_dump(), "flaps": {**design.flaps.model_dump(), "flap_taper": d.flap_taper_min_deg}}
    )
    assert derive(at_min).flap_tip_gap_mm == pytest.approx(design.laser.min_web, abs=1e-9)


def test_small_angle_self_consistency():
    # ERRATA 2.3: theta * phi ~ l_max - l_min = (N-1) D
    d = derive(load_preset("tutorial"))
    assert d.length_max_mm - d.length_min_mm == pytest.approx(19 * 5.0)
    assert math.radians(d.bend_angle_max_deg) * 50 == pytest.approx(95.0, rel=0.005)


def test_unevaluable_designs_give_nan_not_exceptions():
    d = derive(design_from_dict({"flaps": {"slot_length": 60}, "spine": {"beam_length": 4}}))
    assert math.isnan(d.bend_angle_max_deg)
    assert math.isnan(d.spine_central_gap_mm)
    assert d.as_dict()["bend_angle_max_deg"] is None
