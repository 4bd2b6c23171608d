"""The trim line on its own layer of the cut files (issue 10, item 10): read back from the DXF,
mapped back onto its piece and wound with the independent inextensible wrap, it lies on the two
trim planes, a layer tube's length apart (worked out here from the stack-up's parts)."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from fabkit.derived import derive
from fabkit.params import load_preset
from tests.geometry.test_inextensible_wrap import helix_wrap


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_trim_line_lies_on_the_trim_planes(preset):
    import ezdxf

    from fabkit.exporters.dxf import dxf_bytes
    from fabkit.generators.laser import flap_sheets, place_pieces

    design = load_preset(preset)
    d = derive(design)
    f, s, t = design.flaps, design.spine, design.terminations
    tube = (
        s.segment_count * s.segment_height
        + (s.segment_count + 1) * s.neutral_gap
        + 2 * (s.end_support + t.seat_length)
    )
    # the sewn loops are trimmed a seat and a clearance inside the tube's ends (issue 23: the seats
    # hold only the passive layers), the tube centred on the junction rows
    apart = tube - 2 * (t.seat_length + t.layer_clearance)
    sheets = place_pieces(design, d)
    drawings = flap_sheets(design, d, {}, sheets)
    radius, alpha = f.diameter / 2, math.radians(d.inclination_deg)
    heights = []
    for sheet, drawing in zip(sheets, drawings, strict=True):
        doc = ezdxf.read(io.StringIO(dxf_bytes(drawing).decode()))
        assert "TRIM" in doc.layers
        for e in doc.modelspace().query('LWPOLYLINE[layer=="TRIM"]'):
            pts = np.array([(x, y) for x, y, *_ in e.get_points("xy")])
            for piece in sheet:
                c, sn = math.cos(-piece.angle), math.sin(-piece.angle)
                local = (pts - [piece.dx, piece.dy]) @ np.array([[c, sn], [-sn, c]])
                r = np.hypot(local[:, 0], local[:, 1])
                if np.all(np.abs(r - piece.pattern.s) <= f.central_strip_height / 2 + f.flap_length + 1e-6):
                    offset = (piece.number - 1) * sheets[0][0].pattern.span
                    z = [
                        helix_wrap(p, offset, piece.pattern.s, radius, f.slot_hole_distance, alpha)[2]
                        for p in local
                    ]
                    heights.append(np.array(z))
                    break
            else:
                pytest.fail("a trim line lies on no piece")
    assert heights, "no trim line in the cut files"
    bottom = min(h.mean() for h in heights)
    planes = (bottom, bottom + apart)
    low = [h for h in heights if abs(h.mean() - planes[0]) < 1.0]
    high = [h for h in heights if abs(h.mean() - planes[1]) < 1.0]
    assert low and high and len(low) + len(high) == len(heights)
    for h in low:
        np.testing.assert_allclose(h, planes[0], atol=0.05)
    for h in high:
        np.testing.assert_allclose(h, planes[1], atol=0.05)
    assert d.layer_tube_length_mm == pytest.approx(tube)
    # the planes lie a clearance inside the seats, which the tube's ends bound
    assert planes[0] == pytest.approx(d.seat_low_top_mm + t.layer_clearance, abs=0.05)
