"""The sewing-route guide as Drawing2D at 1:1: every cut piece with its holes numbered in stitch
order and the route drawn green (solid outside the tube, dashed inside), and how each piece joins
the next: beside every guide slot, in brackets, the stitch whose hole lies over it, so the first
loop of piece k+1 finds the slots of the last loop of piece k (``[25 P2]``)."""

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
    transform_point,
    transform_vertices,
)
from fabkit.geometry.contour import polyline_points
from fabkit.geometry.sewing import SewingRoute, Stitch, sewing_route
from fabkit.params.model import LinkDesign

MARGIN_MM = 12.0
GAP_MM = 10.0
"""Space between neighbouring pieces in the drawing of every piece."""
LABEL_MM = 3.0
"""Height of a piece's title ("P2: stitches 25-48, loops 3-4")."""


@dataclass(frozen=True)
class Join:
    """Piece ``piece`` + 1 (1-based ``piece``) sewn onto piece ``piece``: its first loop lies over
    the last loop of piece ``piece``. ``pairs``: (stitch of piece ``piece`` + 1 whose hole goes over
    a slot, the stitch of piece ``piece`` whose hole that slot leads)."""

    piece: int
    loop_under: int  # the last loop of piece ``piece`` (1-based, of the link)
    loop_over: int  # the first loop of piece ``piece + 1``
    pairs: tuple[tuple[int, int], ...]

    def text(self) -> str:
        over = ", ".join(f"{a} over the slot next to {b}" for a, b in self.pairs)
        return (
            f"P{self.piece} to P{self.piece + 1}: loop {self.loop_over} (P{self.piece + 1} L1) over "
            f"loop {self.loop_under}; stitches {over}."
        )


@dataclass(frozen=True)
class SewingGuide:
    drawing: Drawing2D  # every piece at 1:1 with the route and the slot labels
    route: SewingRoute
    notes: list[str]
    pieces: tuple[Drawing2D, ...] = ()  # each piece alone at 1:1 (the PDF's tiles)
    joins: tuple[Join, ...] = ()


def _slot_takes(design: LinkDesign, pieces: list, route: SewingRoute) -> dict[tuple[int, int, int], Stitch]:
    """(piece, turn, flap) of a slot -> the stitch whose hole lies over it: the hole of the same
    flap in the next loop, which is the first loop of the next piece after a piece's last loop."""
    f = design.flaps
    by_hole = {(s.piece, s.hole): s for s in route.stitches}
    out = {}
    for p, pattern in enumerate(pieces):
        for slot in pattern.slots:
            if slot.turn + 1 < pattern.turns:
                over = by_hole.get((p, (slot.turn + 1) * f.flaps_per_turn + slot.flap))
            else:
                over = by_hole.get((p + 1, slot.flap))
            if over is not None:
                out[(p, slot.turn, slot.flap)] = over
    return out


def _draw_piece(
    d: Drawing2D,
    design: LinkDesign,
    pattern,
    p: int,
    route: SewingRoute,
    takes: dict,
    angle: float,
    dx: float,
    dy: float,
) -> None:
    """Piece ``p`` (0-based) with its route, turned by ``angle`` and moved by (dx, dy) mm."""
    f = design.flaps
    d.add(Polyline(GUIDE_PART, transform_vertices(pattern.outline(), angle, dx, dy)))
    for slot in pattern.slots:
        d.add(Polyline(GUIDE_HOLES, transform_vertices(pattern.slot_outline(slot), angle, dx, dy)))
        over = takes.get((p, slot.turn, slot.flap))
        if over is None:
            continue
        psi = math.atan2(slot.centre[1], slot.centre[0]) + angle
        c = transform_point(slot.centre, angle, dx, dy)
        at = (
            c[0] + (f.slot_length / 2 + 3.0) * math.cos(psi),
            c[1] + (f.slot_length / 2 + 3.0) * math.sin(psi),
        )
        text = f"[{over.number}]" if over.piece == p else f"[{over.number} P{over.piece + 1}]"
        d.add(Text(GUIDE_TEXT, at, 1.8, text, math.degrees(psi) - 90, centred=True))
    stitches = [s for s in route.stitches if s.piece == p]
    centres = [transform_point(pattern.holes[s.hole].centre, angle, dx, dy) for s in stitches]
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


def _title(p: int, stitches: list[Stitch]) -> str:
    loops = sorted({s.loop for s in stitches})
    return f"P{p + 1}: stitches {stitches[0].number}-{stitches[-1].number}, loops {loops[0]}-{loops[-1]}"


def _stitches_a_piece(route: SewingRoute, pieces: int) -> str:
    """How many stitches each piece takes, counted on the route: "24 stitches a piece", or with
    the pieces that differ named ("24 stitches a piece, P11 12": a last piece of fewer loops)."""
    counts = [sum(1 for s in route.stitches if s.piece == p) for p in range(pieces)]
    usual = max(set(counts), key=lambda n: (counts.count(n), n))
    odd = [f"P{p + 1} {n}" for p, n in enumerate(counts) if n != usual]
    return ", ".join([f"{usual} stitches a piece", *odd])


def sewing_guide(design: LinkDesign, derived: Derived, metadata: dict[str, str]) -> SewingGuide:
    """Every piece at 1:1 with its stitches, the route and the joins between pieces: one
    drawing of all of them (pieces in rows, piece 1 top left) and one drawing per piece."""
    from fabkit.geometry.flap_pattern import pattern_pieces

    f = design.flaps
    route = sewing_route(design, derived)
    pieces = pattern_pieces(design, derived)
    takes = _slot_takes(design, pieces, route)
    angle = math.pi / 2 - pieces[0].span / 2  # every piece with its arc opening downwards
    boxes = []
    for pattern in pieces:
        pts = polyline_points(list(transform_vertices(pattern.outline(), angle, 0, 0)))
        boxes.append((pts[:, 0].min(), pts[:, 1].min(), pts[:, 0].max(), pts[:, 1].max()))
    cell_w = max(b[2] - b[0] for b in boxes)
    cell_h = max(b[3] - b[1] for b in boxes) + LABEL_MM + 3.0
    columns = max(1, min(len(pieces), round(math.sqrt(len(pieces) * cell_h / cell_w))))
    rows = math.ceil(len(pieces) / columns)
    width = columns * cell_w + (columns - 1) * GAP_MM + 2 * MARGIN_MM
    height = rows * cell_h + (rows - 1) * GAP_MM + 2 * MARGIN_MM
    d = Drawing2D(width, height, f"sewing route, all {len(pieces)} pieces (1:1)", metadata=dict(metadata))
    singles = []
    for p, (pattern, box) in enumerate(zip(pieces, boxes, strict=True)):
        stitches = [s for s in route.stitches if s.piece == p]
        row, col = divmod(p, columns)
        x0 = MARGIN_MM + col * (cell_w + GAP_MM)
        y0 = MARGIN_MM + (rows - 1 - row) * (cell_h + GAP_MM)
        _draw_piece(d, design, pattern, p, route, takes, angle, x0 - box[0], y0 - box[1])
        d.add(Text(GUIDE_TEXT, (x0, y0 + box[3] - box[1] + 3.0), LABEL_MM, _title(p, stitches)))
        one = Drawing2D(
            box[2] - box[0] + 2 * MARGIN_MM,
            box[3] - box[1] + 2 * MARGIN_MM + LABEL_MM + 3.0,
            f"sewing route, piece {p + 1} (1:1)",
            metadata=dict(metadata),
        )
        _draw_piece(one, design, pattern, p, route, takes, angle, MARGIN_MM - box[0], MARGIN_MM - box[1])
        one.add(
            Text(GUIDE_TEXT, (MARGIN_MM, MARGIN_MM + box[3] - box[1] + 3.0), LABEL_MM, _title(p, stitches))
        )
        singles.append(one)
    joins = []
    for p in range(len(pieces) - 1):
        last = pieces[p].turns - 1
        pairs = []
        for slot in pieces[p].slots:
            over = takes.get((p, slot.turn, slot.flap))
            if slot.turn == last and over is not None:
                beside = next(
                    s
                    for s in route.stitches
                    if s.piece == p and s.hole == last * f.flaps_per_turn + slot.flap
                )
                pairs.append((over.number, beside.number))
        loop_under = next(
            s.loop for s in route.stitches if s.piece == p and s.hole == last * f.flaps_per_turn
        )
        joins.append(Join(p + 1, loop_under, loop_under + 1, tuple(pairs)))
    notes = [
        f"Tie the line at stitch 1 (piece 1, loop 1) and sew a running stitch through every guide "
        f"hole in number order: {len(route.stitches)} stitches for {design.flaps.turns} loops on "
        f"{len(pieces)} pieces (P1-P{len(pieces)}, {_stitches_a_piece(route, len(pieces))}).",
        "Solid green: the line runs on the outside of the tube; dashed: on the inside.",
        f"Ringed holes (every {f.flaps_per_turn // f.slots_per_turn} holes, 120 deg) lie on a guide "
        "slot of the loop before: pass through hole and slot together, from the outside in. Beside "
        "each slot, in brackets, the stitch whose hole goes over it: [n P2] is on the next piece.",
        "Join each piece to the next as if it were its next loop: the first loop of piece k+1 over "
        "the last loop of piece k, P/L numbers in order:",
        *[j.text() for j in joins],
        f"Line: {route.line_mm / 1000:.2f} m ({route.route_mm / 1000:.2f} m of route, "
        f"+10 % slack, +2 x {150:.0f} mm to tie off).",
        f"Finally trim the extra flaps at the top and bottom of the tube (chapter) along the TRIM "
        f"line of the cut files: the trimmed loops are "
        f"{derived.trim_high_mm - derived.trim_low_mm:.1f} mm long and end "
        f"{design.terminations.layer_clearance:g} mm short of each "
        f"{design.terminations.seat_length:g} mm layer seat, which holds only the passive layers "
        f"(laser/passive-layers-*.dxf), so that all {derived.free_junctions} junctions slide "
        f'(docs/assembly.md, "Passive layers").',
    ]
    return SewingGuide(d, route, notes, tuple(singles), tuple(joins))
