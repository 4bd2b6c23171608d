"""The coupled length-bend envelope handed to the kinematics (issue 10, item 8)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fabkit.api import link_geometry
from fabkit.kinematics.link import LinkGeometry, LinkShapeError
from fabkit.params import load_preset


def feasible(design, length: float, bend_rad: float) -> bool:
    """Independent predicate: every loop pitch on both sides stays within the slot's travel.

    A bend theta over N - 1 loops tilts each loop by theta/(N-1); the side at +-phi/2 then has the
    pitch p +- (phi/2) sin(theta/(N-1)), p the centre line's pitch (l - h)/(N - 1)."""
    f = design.flaps
    n = f.turns - 1
    p = (length - f.central_strip_height) / n
    side = f.diameter / 2 * math.sin(abs(bend_rad) / n)
    lo, hi = f.slot_hole_distance - f.slot_length / 2, f.slot_hole_distance + f.slot_length / 2
    return lo - 1e-9 <= p - side and p + side <= hi + 1e-9


def largest_bend(design, length: float) -> float:
    """Bisection on the predicate (deg)."""
    if not feasible(design, length, 0.0):
        return 0.0
    a, b = 0.0, math.pi
    for _ in range(60):
        m = (a + b) / 2
        a, b = (m, b) if feasible(design, length, m) else (a, m)
    return math.degrees(a)


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_envelope_is_zero_at_both_ends_and_the_bend_limit_at_neutral(preset):
    design = load_preset(preset)
    link = link_geometry(design)
    assert link.max_bend_deg(link.length_min_mm) == pytest.approx(0.0, abs=1e-9)
    assert link.max_bend_deg(link.length_max_mm) == pytest.approx(0.0, abs=1e-9)
    neutral = (design.flaps.turns - 1) * design.flaps.slot_hole_distance + design.flaps.central_strip_height
    assert link.max_bend_deg(neutral) == pytest.approx(math.degrees(link.bend_angle_max_rad), abs=1e-6)
    for length, bend in link.envelope:
        assert bend == pytest.approx(largest_bend(design, length), abs=1e-6)
    lengths = np.linspace(link.length_min_mm, link.length_max_mm, 301)
    between = link.max_bend_deg(lengths)
    exact = np.array([largest_bend(design, x) for x in lengths])
    assert np.max(np.abs(between - exact)) < 0.5  # linear interpolation of 41 pairs


def test_full_length_refuses_the_full_bend():
    """The old hand-off accepted a 109 deg bend at 244 mm, where the outer side would need
    244 + 25 * 1.903 = 291.6 mm of a 244 mm maximum."""
    link = link_geometry(load_preset("tutorial"))
    assert 244.0 + 25.0 * link.bend_angle_max_rad == pytest.approx(291.6, abs=0.1)
    with pytest.raises(LinkShapeError, match="envelope"):
        link.check_shape(link.length_max_mm, link.bend_angle_max_rad)
    with pytest.raises(LinkShapeError, match="envelope"):
        link.check_shape(link.length_max_mm - 1.0, math.radians(30.0))
    link.check_shape(196.5, link.bend_angle_max_rad * 0.999)


def test_envelope_round_trips_through_json():
    link = link_geometry(load_preset("tutorial"))
    data = json.loads(link.to_json())
    assert len(data["envelope"]) == len(link.envelope) == 41
    assert LinkGeometry.from_dict(data) == link
    data["envelope"][3][0] = data["envelope"][2][0]
    with pytest.raises(ValueError, match="increase"):
        LinkGeometry.from_dict(data)
