"""The spine's elastic model and the holding capacity against calculations written here
(issue 10, items 6 and 7; issue 23): the printed ligament's seat depth, free length and crossing
measured on the layout, the spine's bending summed ligament by ligament, and the flap area
measured on the written DXF. The finite-element check of the printed ligament is
tests/exporters/test_ligament_fe.py."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from fabkit.derived import derive
from fabkit.params import load_preset


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_ligament_geometry_measured_on_the_layout(preset):
    """Seat depth and free length where the layout's rising beam crosses its body's face, and
    the crossing where the two beams' centre lines meet."""
    from fabkit.geometry.spine import spine_layout

    design = load_preset(preset)
    s = design.spine
    d = derive(design)
    layout = spine_layout(design, s.neutral_gap)
    rising, falling = layout.beams[0], layout.beams[1]
    face = 0.0  # the proximal end support's face; the first gap above it
    frac = (face - rising.start_z) / (rising.end_z - rising.start_z)
    assert frac * rising.length == pytest.approx(d.ligament_seat_depth_mm)
    assert (1 - frac) * rising.length == pytest.approx(d.ligament_free_length_mm)
    exit_r = rising.start_r + frac * (rising.end_r - rising.start_r)
    assert exit_r == pytest.approx(d.ligament_exit_radius_mm)
    # the centre lines cross at the gap's mid-plane, half the free length from each face
    t = np.linalg.solve(
        [[rising.end_r - rising.start_r, -(falling.end_r - falling.start_r)],
         [rising.end_z - rising.start_z, -(falling.end_z - falling.start_z)]],
        [falling.start_r - rising.start_r, falling.start_z - rising.start_z],
    )  # fmt: skip
    assert rising.start_z + t[0] * (rising.end_z - rising.start_z) == pytest.approx(s.neutral_gap / 2)
    assert (t[0] - frac) * rising.length == pytest.approx(d.ligament_free_length_mm / 2)
    # the tips land in the neighbouring body's bore, clear of it down to full compression
    assert d.ligament_tips_free == 1
    assert rising.end_r + s.beam_thickness / 2 < s.bore / 2


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_spine_from_the_ligament(preset):
    from fabkit.derived.stiffness import ligament_frame

    design = load_preset(preset)
    s = design.spine
    d = derive(design)
    gaps = s.segment_count + 1
    assert d.spine_axial_stiffness_n_per_mm == pytest.approx(
        s.ligaments_per_gap * d.ligament_axial_stiffness_n_per_mm / gaps
    )
    neutral = 14 * 8 + 2 * 10 + gaps * s.neutral_gap
    assert d.spine_force_to_min_n == pytest.approx(
        d.spine_axial_stiffness_n_per_mm * (neutral - d.length_min_mm)
    )
    assert d.spine_force_to_max_n == pytest.approx(
        d.spine_axial_stiffness_n_per_mm * (d.length_max_mm - neutral)
    )
    # bending: turn the upper disc by phi about a diameter at an arbitrary azimuth; a ligament at
    # beta to it sees the turn phi cos(beta) about its tangent and phi sin(beta) about its radius
    theta = math.radians(d.ligament_angle_deg)
    _, k_t, k_r = ligament_frame(
        design.materials.flexible.modulus,
        d.ligament_leg_mm,
        s.beam_width,
        s.beam_thickness,
        theta,
        (s.beam_width - 0.4) / 2,
        d.ligament_exit_radius_mm - s.neutral_gap / 2 / math.tan(theta),
    )
    assert k_t == pytest.approx(d.ligament_turn_stiffness_nmm_per_rad)
    k_gap = 0.0
    for k in range(s.ligaments_per_gap):
        beta = 2 * math.pi * k / s.ligaments_per_gap + 0.3
        k_gap += k_t * math.cos(beta) ** 2 + k_r * math.sin(beta) ** 2
    assert d.spine_bend_stiffness_nmm_per_rad == pytest.approx(k_gap / gaps, rel=1e-9)
    assert d.spine_bend_moment_nm == pytest.approx(
        d.spine_bend_stiffness_nmm_per_rad * math.radians(d.bend_angle_max_deg) * 1e-3
    )


def test_a_ligament_in_a_rigid_plastic_trips_the_hand_force():
    """The chevron's stiffness scales with the modulus."""
    base = load_preset("tutorial")
    data = base.model_dump(exclude_none=True)
    data["materials"]["flexible"]["modulus"] = 260.0
    from fabkit.params import design_from_dict

    stiff = derive(design_from_dict(data))
    assert stiff.ligament_axial_stiffness_n_per_mm == pytest.approx(
        10 * derive(base).ligament_axial_stiffness_n_per_mm
    )


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_holding_force_agrees_with_the_flap_area_on_the_dxf(preset):
    import ezdxf
    import ezdxf.path
    from shapely.geometry import Point, Polygon

    from fabkit.exporters.dxf import dxf_bytes
    from fabkit.generators.drawing import CUT_OUTER
    from fabkit.generators.laser import flap_sheets, place_pieces

    design = load_preset(preset)
    d = derive(design)
    sheets = place_pieces(design, d)
    piece = sheets[0][0]
    doc = ezdxf.read(io.StringIO(dxf_bytes(flap_sheets(design, d, {}, sheets)[0]).decode()))
    outline = None
    apex = np.array(piece.to_sheet((0.0, 0.0)))
    for e in doc.modelspace().query(f'LWPOLYLINE[layer=="{CUT_OUTER.name}"]'):
        pts = np.array([(v.x, v.y) for v in ezdxf.path.make_path(e).flattening(0.005)])
        poly = Polygon(pts)
        if outline is None or abs(np.hypot(*(pts.mean(0) - apex)) - piece.pattern.s) < abs(
            np.hypot(*(np.array(outline.centroid.coords[0]) - apex)) - piece.pattern.s
        ):
            outline = poly
    assert outline is not None and outline.is_valid
    # undo the kerf compensation, then keep what lies beyond the strip's outer edge
    drawn = outline.buffer(-design.laser.kerf / 2, join_style="mitre")
    strip_out = piece.pattern.s + design.flaps.central_strip_height / 2
    flaps = drawn.difference(Point(apex).buffer(strip_out, quad_segs=8192))
    areas = sorted(g.area for g in getattr(flaps, "geoms", [flaps]) if g.area > 1.0)
    assert len(areas) == piece.pattern.n_flaps
    measured = float(np.median(areas))
    assert measured == pytest.approx(d.flap_area_mm2, rel=5e-3)
    j = design.jamming
    force = j.friction_coefficient * d.overlap_layers * j.pressure * 1e3 * measured * 1e-6
    assert d.friction_force_n == pytest.approx(force, rel=5e-3)
    assert d.friction_force_n < 0.8 * (
        j.friction_coefficient
        * d.overlap_layers
        * j.pressure
        * design.flaps.flap_width
        * design.flaps.flap_length
        * 1e-3
    )
