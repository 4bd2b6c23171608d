"""The flap pattern's 3D wrap: holes land on slots, circumferences close, overlaps as reported."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from fabkit.checks.report import check_design
from fabkit.derived import derive
from fabkit.geometry.contour import polyline_points
from fabkit.geometry.flap_pattern import FlapPattern, pattern_pieces
from fabkit.params import design_from_dict, load_preset

ALIGN_MM = 0.1


def on_tube(p: np.ndarray, radius: float) -> np.ndarray:
    """(arc length at the tube radius, height): where a point lands on the tube surface."""
    theta = np.unwrap(np.arctan2(p[..., 1], p[..., 0]))
    return np.stack([theta * radius, p[..., 2]], axis=-1)


def hole_on_slot_errors(design) -> list[float]:
    """For every slot of loop k, the distance to the hole of loop k+1 that must land on it."""
    derived = derive(design)
    f = design.flaps
    pieces = pattern_pieces(design, derived)
    holes, slots = {}, {}
    for p, pat in enumerate(pieces):
        for h in pat.holes:
            holes[(p * f.turns_per_piece + h.turn, h.flap)] = pat.wrap(np.array(h.centre), p)
        for s in pat.slots:
            slots[(p * f.turns_per_piece + s.turn, s.flap)] = pat.wrap(np.array(s.centre), p)
    errors = []
    for (loop, flap), slot in slots.items():
        if (loop + 1, flap) not in holes:
            continue  # the last loop's slots have no loop above them
        hole = holes[(loop + 1, flap)]
        dtheta = math.remainder(math.atan2(hole[1], hole[0]) - math.atan2(slot[1], slot[0]), 2 * math.pi)
        errors.append(math.hypot(dtheta * f.diameter / 2, hole[2] - slot[2]))
    return errors


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_every_hole_lands_on_its_slot(preset):
    design = load_preset(preset)
    errors = hole_on_slot_errors(design)
    # 3 slots per loop, every loop but the last; the joins between pieces included
    assert len(errors) == design.flaps.slots_per_turn * (design.flaps.turns - 1)
    assert max(errors) <= ALIGN_MM


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_each_circumference_closes_after_its_holes(preset):
    design = load_preset(preset)
    derived = derive(design)
    pat = FlapPattern(design, derived)
    n = design.flaps.flaps_per_turn
    pts = np.array([pat.wrap(np.array(h.centre)) for h in pat.holes])
    theta = np.unwrap(np.arctan2(pts[:, 1], pts[:, 0]))
    # hole n is hole 0 one full turn and one loop pitch later
    assert theta[n] - theta[0] == pytest.approx(2 * math.pi, abs=1e-9)
    assert pts[n, 2] - pts[0, 2] == pytest.approx(design.flaps.slot_hole_distance, abs=1e-9)
    np.testing.assert_allclose(np.diff(theta[: n + 1]), 2 * math.pi / n, atol=1e-12)
    # the strip centre line of one turn (n flap pitches), wrapped, is one circumference around
    # the tube (its 3D length is the helix's, the flat arc's: nothing stretches)
    psi = np.linspace(0, n * pat.delta, 2001)
    line = pat.wrap(np.column_stack([pat.s * np.cos(psi), pat.s * np.sin(psi)]))
    horizontal = np.linalg.norm(np.diff(line[:, :2], axis=0), axis=1).sum()
    assert horizontal == pytest.approx(math.pi * design.flaps.diameter, rel=1e-5)
    length = np.linalg.norm(np.diff(line, axis=0), axis=1).sum()
    assert length == pytest.approx(pat.s * n * pat.delta, rel=1e-5)


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_overlap_count_of_the_wrap_is_the_reported_one(preset):
    design = load_preset(preset)
    derived = derive(design)
    pat = FlapPattern(design, derived)
    f = design.flaps
    half = (f.central_strip_height / 2 + f.flap_length) * math.cos(pat.alpha)
    # the loops' axial extents at one azimuth, from the wrap of each turn's strip centre line
    centres = (
        np.array([pat.wrap(np.array([pat.s * math.cos(psi), pat.s * math.sin(psi)]))[2] for psi in [0.0]])
        + f.slot_hole_distance * np.arange(f.turns)[:, None]
    )
    # stations far enough from both ends of the link that every loop that could cover them exists
    stations = np.linspace(centres[0, 0] + half, centres[-1, 0] - half, 997)
    counts = ((stations[None] >= centres - half) & (stations[None] <= centres + half)).sum(0)
    assert counts.min() == derived.overlap_layers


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
            "inclination": draw(st.floats(0.5, 14)),
            "turns_per_piece": draw(st.integers(1, 3)),
            "slot_hole_distance": draw(st.floats(6, 10)),
            "slot_length": draw(st.floats(2, 4)),
        }
    }
    return design_from_dict(data)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(valid_designs())
def test_alignment_holds_for_random_valid_designs(design):
    report = check_design(design)
    assume(not [f for f in report.errors if f.code.startswith("LJ12")])
    assert max(hole_on_slot_errors(design)) <= ALIGN_MM
    outline = Polygon(polyline_points(FlapPattern(design, report.derived).outline()))
    assert outline.is_valid  # neighbouring flaps never touch


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_outline_is_a_simple_polygon_with_its_holes_inside(preset):
    design = load_preset(preset)
    pat = FlapPattern(design, derive(design))
    poly = Polygon(polyline_points(pat.outline()))
    assert poly.is_valid
    from shapely.geometry import Point

    for h in pat.holes:
        assert poly.contains(Point(h.centre).buffer(h.diameter / 2 + design.laser.min_web))
