"""The sewing-route guide as a Drawing2D at 1:1: the first cut piece with its holes numbered in
stitch order and the route drawn green, solid outside the tube and dashed inside."""

from __future__ import annotations

import math
from dataclasses import dataclass

from fabkit.derived import Derived
from fabkit.generators.drawing import (
    GUIDE_HOLES,
    GUIDE_PART,
    GUIDE_TEXT,
    ROUTE_INSIDE,
    ROUTE_OUTSIDE,
    Circle,
    Drawing2D,
    Polyline,
    Text,
    transform_vertices,
)
from fabkit.geometry.contour import polyline_points
from fabkit.geometry.sewing import SewingRoute, sewing_route
from fabkit.params.model import LinkDesign

MARGIN_MM = 12.0


@dataclass(frozen=True)
class SewingGuide:
    drawing: Drawing2D  # piece 1 at 1:1 with the route
    route: SewingRoute
    notes: list[str]


def sewing_guide(design: LinkDesign, derived: Derived, metadata: dict[str, str]) -> SewingGuide:
    from fabkit.geometry.flap_pattern import pattern_pieces

    route = sewing_route(design, derived)
    pattern = pattern_pieces(design, derived)[0]
    angle = math.pi / 2 - pattern.span / 2
    outline = transform_vertices(pattern.outline(), angle, 0, 0)
    pts = polyline_points(list(outline))
    dx, dy = MARGIN_MM - pts[:, 0].min(), MARGIN_MM - pts[:, 1].min()
    width = float(pts[:, 0].max() - pts[:, 0].min() + 2 * MARGIN_MM)
    height = float(pts[:, 1].max() - pts[:, 1].min() + 2 * MARGIN_MM)
    d = Drawing2D(width, height, "sewing route, piece 1 (1:1)", metadata=dict(metadata))
    d.add(Polyline(GUIDE_PART, transform_vertices(pattern.outline(), angle, dx, dy)))

    def place(p):
        c, s = math.cos(angle), math.sin(angle)
        return (c * p[0] - s * p[1] + dx, s * p[0] + c * p[1] + dy)

    for slot in pattern.slots:
        d.add(Polyline(GUIDE_HOLES, transform_vertices(pattern.slot_outline(slot), angle, dx, dy)))
    stitches = [s for s in route.stitches if s.piece == 0]
    centres = [place(pattern.holes[s.hole].centre) for s in stitches]
    for s, c in zip(stitches, centres, strict=True):
        d.add(Circle(GUIDE_HOLES, c, pattern.holes[s.hole].diameter / 2))
        psi = pattern.flap_angle(s.hole) + angle
        label = (c[0] - 3.2 * math.cos(psi), c[1] - 3.2 * math.sin(psi))
        d.add(Text(GUIDE_TEXT, label, 2.2, str(s.number), math.degrees(psi) - 90, centred=True))
        if s.through_slot:
            d.add(Circle(ROUTE_OUTSIDE, c, pattern.holes[s.hole].diameter / 2 + 1.2))
    for k in range(len(centres) - 1):
        layer = ROUTE_INSIDE if stitches[k].to_inside else ROUTE_OUTSIDE
        d.add(Polyline(layer, ((*centres[k], 0.0), (*centres[k + 1], 0.0)), closed=False))
    per_piece = len(stitches)
    notes = [
        f"Tie the line at stitch 1 (piece 1, loop 1) and sew a running stitch through every guide "
        f"hole in number order: {len(route.stitches)} stitches for {design.flaps.turns} loops.",
        "Solid green: the line runs on the outside of the tube; dashed: on the inside.",
        f"Ringed holes (every {design.flaps.flaps_per_turn // design.flaps.slots_per_turn} holes, "
        "120 deg) lie on the guide slot of the loop before: pass through hole and slot together, "
        "from the outside in.",
        f"Piece k continues the numbering: its first stitch is {per_piece} (k - 1) + 1.",
        f"Line: {route.line_mm / 1000:.2f} m ({route.route_mm / 1000:.2f} m of route, "
        f"+10 % slack, +2 x {150:.0f} mm to tie off).",
        f"Finally trim the extra flaps at the top and bottom of the tube (chapter) along the TRIM "
        f"line of the cut files: the trimmed tube is {derived.layer_tube_length_mm:.1f} mm long, "
        f"so that it covers both {design.terminations.seat_length:g} mm layer seats "
        f"(docs/assembly.md).",
    ]
    return SewingGuide(d, route, notes)
