"""The spine's elastic model and the holding capacity against calculations written here
(issue 10, items 6 and 7): a small direct-stiffness frame model of one beam, a rigid-disc rotation
summed ligament by ligament, and the flap area measured on the written DXF."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from fabkit.derived import derive
from fabkit.params import load_preset


def frame_element(e: float, area: float, inertia: float, x0, x1) -> tuple[np.ndarray, np.ndarray]:
    """Global stiffness (6 x 6) of a 2D Euler-Bernoulli frame element and its dof order."""
    dx, dz = x1[0] - x0[0], x1[1] - x0[1]
    length = math.hypot(dx, dz)
    c, s = dx / length, dz / length
    a, b = e * area / length, e * inertia / length**3
    k = np.array(
        [
            [a, 0, 0, -a, 0, 0],
            [0, 12 * b, 6 * b * length, 0, -12 * b, 6 * b * length],
            [0, 6 * b * length, 4 * b * length**2, 0, -6 * b * length, 2 * b * length**2],
            [-a, 0, 0, a, 0, 0],
            [0, -12 * b, -6 * b * length, 0, 12 * b, -6 * b * length],
            [0, 6 * b * length, 2 * b * length**2, 0, -6 * b * length, 4 * b * length**2],
        ]
    )
    t = np.zeros((6, 6))
    rot = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    t[:3, :3] = t[3:, 3:] = rot
    return t.T @ k @ t


def fe_beam_axial_stiffness(e, width, thickness, length, angle, elements=8) -> float:
    """Clamp one end of the inclined beam, move the other along z by 1 mm without rotating it,
    and return the z reaction (N/mm)."""
    nodes = [
        (length * math.cos(angle) * i / elements, length * math.sin(angle) * i / elements)
        for i in range(elements + 1)
    ]
    n = 3 * len(nodes)
    k = np.zeros((n, n))
    for i in range(elements):
        dofs = list(range(3 * i, 3 * i + 6))
        k[np.ix_(dofs, dofs)] += frame_element(
            e, width * thickness, width * thickness**3 / 12, nodes[i], nodes[i + 1]
        )
    u = np.zeros(n)
    fixed = [0, 1, 2, n - 3, n - 2, n - 1]
    u[n - 2] = 1.0  # end z, unit displacement
    free = [i for i in range(n) if i not in fixed]
    u[free] = np.linalg.solve(k[np.ix_(free, free)], -k[np.ix_(free, fixed)] @ u[fixed])
    return float((k @ u)[n - 2])


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_beam_stiffness_against_a_frame_model(preset):
    design = load_preset(preset)
    s = design.spine
    d = derive(design)
    angle = math.asin((s.neutral_gap + s.segment_height / 2) / s.beam_length)
    fe = fe_beam_axial_stiffness(
        design.materials.flexible.modulus, s.beam_width, s.beam_thickness, s.beam_length, angle
    )
    assert d.beam_axial_stiffness_n_per_mm == pytest.approx(fe, rel=1e-9)
    # the spine: 2 beams x 3 ligaments per gap, 15 gaps in series
    gaps = s.segment_count + 1
    k_gap = 2 * s.ligaments_per_gap * fe
    assert d.spine_axial_stiffness_n_per_mm == pytest.approx(1 / (gaps / k_gap), rel=1e-9)
    # forces to the sheath's ends: the spine at neutral is rigid + 15 G_n long
    neutral = 14 * 8 + 2 * 10 + gaps * s.neutral_gap
    assert d.spine_force_to_min_n == pytest.approx(
        d.spine_axial_stiffness_n_per_mm * (neutral - d.length_min_mm)
    )
    assert d.reshape_force_n == pytest.approx(d.spine_axial_stiffness_n_per_mm * (d.length_max_mm - neutral))


def test_bend_stiffness_by_rotating_a_disc():
    design = load_preset("tutorial")
    s = design.spine
    d = derive(design)
    k_lig = 2 * d.beam_axial_stiffness_n_per_mm
    tip = s.segment_diameter / 2 - math.sqrt(s.beam_length**2 - (s.neutral_gap + s.segment_height / 2) ** 2)
    r_l = (s.segment_diameter / 2 + tip) / 2
    phi = 1e-4
    # rotate the upper disc by phi about the x axis (rotation matrix), ligaments at 120 deg
    rot = np.array([[1, 0, 0], [0, math.cos(phi), -math.sin(phi)], [0, math.sin(phi), math.cos(phi)]])
    moment = 0.0
    for k in range(s.ligaments_per_gap):
        beta = 2 * math.pi * k / s.ligaments_per_gap + 0.3  # any phase
        p = np.array([r_l * math.cos(beta), r_l * math.sin(beta), 0.0])
        dz = (rot @ p - p)[2]
        force = np.array([0.0, 0.0, -k_lig * dz])
        moment += np.cross(p, force)[0]
    k_gap = -moment / phi
    assert d.spine_bend_stiffness_nmm_per_rad == pytest.approx(k_gap / (s.segment_count + 1), rel=1e-6)
    assert d.spine_bend_moment_nm == pytest.approx(
        d.spine_bend_stiffness_nmm_per_rad * math.radians(d.bend_angle_max_deg) * 1e-3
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
