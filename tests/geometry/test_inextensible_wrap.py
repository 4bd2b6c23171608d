"""Holes land on slots on a wrap that does not stretch the Mylar (issue 10, item 2).

The wrap here is written independently of fabkit.geometry.flap_pattern.FlapPattern.wrap: the strip's
centre line, an arc of radius s in the development, is laid on the helix of radius R = phi/2 and
pitch d keeping its arc length; a point v across the strip goes along the unit vector of the cone
surface (spanned by the helix tangent and the cone's generator) perpendicular to the helix tangent,
found by Gram-Schmidt. Only the flat positions of holes and slots come from fabkit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from fabkit.checks.report import check_design
from fabkit.derived import derive
from fabkit.geometry.flap_pattern import pattern_pieces
from fabkit.params import design_from_dict, load_preset

ALIGN_MM = 0.1


def helix_wrap(
    flat: np.ndarray, offset_rad: float, s: float, radius: float, pitch: float, alpha: float
) -> np.ndarray:
    """(x, y) flat points, ``offset_rad`` of development angle before this piece -> 3D (mm)."""
    r = math.hypot(*flat)
    psi = math.atan2(flat[1], flat[0])  # a piece spans less than half a turn of the development
    psi = (psi + 2 * math.pi if psi < -1e-6 else psi) + offset_rad
    c = pitch / (2 * math.pi)
    u = s * psi  # arc length along the centre line
    theta = u / math.sqrt(radius**2 + c**2)
    centre = np.array([radius * math.cos(theta), radius * math.sin(theta), c * theta])
    tangent = np.array([-radius * math.sin(theta), radius * math.cos(theta), c])
    tangent /= np.linalg.norm(tangent)
    generator = np.array(
        [math.sin(alpha) * math.cos(theta), math.sin(alpha) * math.sin(theta), math.cos(alpha)]
    )
    across = generator - generator.dot(tangent) * tangent
    across /= np.linalg.norm(across)
    return centre + (r - s) * across


def landing_errors(design, pattern_turn=None) -> list[float]:
    """On-tube distance (arc at R, height) from every slot of loop k to the hole of loop k+1."""
    derived = derive(design)
    f = design.flaps
    radius, alpha = f.diameter / 2, math.radians(derived.inclination_deg)
    s = derived.development_radius_mm
    holes, slots = {}, {}
    offset = 0.0
    for p, pat in enumerate(pattern_pieces(design, derived)):
        for h in pat.holes:
            holes[(p * f.turns_per_piece + h.turn, h.flap)] = helix_wrap(
                np.array(h.centre), offset, s, radius, f.slot_hole_distance, alpha
            )
        for sl in pat.slots:
            slots[(p * f.turns_per_piece + sl.turn, sl.flap)] = helix_wrap(
                np.array(sl.centre), offset, s, radius, f.slot_hole_distance, alpha
            )
        offset += pat.span
    errors = []
    for (loop, flap), slot in slots.items():
        hole = holes.get((loop + 1, flap))
        if hole is None:
            continue
        dphi = math.remainder(math.atan2(hole[1], hole[0]) - math.atan2(slot[1], slot[0]), 2 * math.pi)
        errors.append(math.hypot(dphi * radius, hole[2] - slot[2]))
    return errors


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_holes_land_on_slots_without_stretching(preset):
    design = load_preset(preset)
    errors = landing_errors(design)
    assert len(errors) == design.flaps.slots_per_turn * (design.flaps.turns - 1)
    assert max(errors) <= ALIGN_MM


def test_the_stretching_pattern_missed_by_a_third_of_a_millimetre():
    """Regression: the pattern that turned 2 pi sin(alpha) per loop with holes d / cos(alpha) below
    their slots (the 3D wrap stretched it 0.18 % and sheared it) misses by about 0.29 mm when the
    strip keeps its length. Computed here from that old layout, on the same independent wrap."""
    f = load_preset("tutorial").flaps
    alpha = math.asin(f.strip_curvature / 360)
    radius = f.diameter / 2
    s = radius / math.sin(alpha)
    delta = 2 * math.pi * math.sin(alpha) / f.flaps_per_turn
    y_hole = 0.0
    y_slot = f.slot_hole_distance / math.cos(alpha)
    psi = 0.5 * delta
    slot = helix_wrap(
        np.array([(s + y_slot) * math.cos(psi), (s + y_slot) * math.sin(psi)]),
        0.0,
        s,
        radius,
        f.slot_hole_distance,
        alpha,
    )
    psi_next = psi + f.flaps_per_turn * delta
    hole = helix_wrap(
        np.array([(s + y_hole) * math.cos(psi_next), (s + y_hole) * math.sin(psi_next)]),
        0.0,
        s,
        radius,
        f.slot_hole_distance,
        alpha,
    )
    dphi = math.remainder(math.atan2(hole[1], hole[0]) - math.atan2(slot[1], slot[0]), 2 * math.pi)
    miss = math.hypot(dphi * radius, hole[2] - slot[2])
    assert miss == pytest.approx(0.28, abs=0.02) and miss > 2 * ALIGN_MM


@st.composite
def valid_designs(draw):
    slots = draw(st.sampled_from([2, 3, 4]))
    flaps = slots * draw(st.integers(2, 6))
    diameter = draw(st.floats(30, 90))
    pitch = math.pi * diameter / flaps
    data = {
        "flaps": {
            "diameter": diameter,
            "turns": draw(st.integers(3, 12)),
            "flaps_per_turn": flaps,
            "slots_per_turn": slots,
            "flap_width": pitch - draw(st.floats(1.2, 4.0)),
            "flap_length": draw(st.floats(20, 50)),
            "flap_taper": draw(st.floats(2, 12)),
            "inclination": draw(st.floats(0.5, 6)),
            "turns_per_piece": draw(st.integers(1, 3)),
            "slot_hole_distance": draw(st.floats(6, 10)),
            "slot_length": draw(st.floats(2, 4)),
        }
    }
    return design_from_dict(data)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(valid_designs())
def test_inextensible_alignment_for_random_valid_designs(design):
    report = check_design(design)
    assume(not [f for f in report.errors if f.code.startswith("LJ12")])
    assert max(landing_errors(design)) <= ALIGN_MM
