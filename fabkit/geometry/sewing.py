"""The sewing route: a running stitch through the guide holes, loop after loop (chapter, tutorial
"Layer Jamming").

The line is tied at hole 1 of loop 1 and runs through every guide hole in order, one pass per hole,
passes alternating outside -> inside and inside -> outside, so the segments between holes alternate
between the outside and the inside of the tube. After the 12 holes of a circumference the route
continues into the next loop, whose holes lie on the guide slots of the loop before every 120 deg:
at those holes the pass goes through the hole and the slot beneath together. With an even number of
holes between slots every slot pass has the same sense (outside -> inside), so the line enters
the tube at every slot and holds its tongue from the inside. Lengths are measured on the 3D wrap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fabkit.derived import Derived
from fabkit.geometry.flap_pattern import pattern_pieces
from fabkit.params.model import LinkDesign

TIE_OFF_MM = 150.0
"""Line left at each end to tie off (a surgeon's knot with a hand to hold: about 15 cm)."""
SLACK = 0.10
"""Extra line for tension, knots and mistakes, as a fraction of the route."""


@dataclass(frozen=True)
class Stitch:
    number: int  # 1-based, in stitch order along the whole link
    piece: int  # 0-based piece
    hole: int  # hole index within its piece
    loop: int  # 1-based loop of the link
    through_slot: bool  # the pass also goes through the previous loop's slot
    to_inside: bool  # the pass goes from the outside to the inside of the tube


@dataclass(frozen=True)
class SewingRoute:
    stitches: list[Stitch]
    route_mm: float  # along the wrapped holes, passes included
    line_mm: float  # what to cut: route + tie-offs + slack


def sewing_route(design: LinkDesign, derived: Derived) -> SewingRoute:
    f = design.flaps
    every = f.flaps_per_turn // f.slots_per_turn
    stitches: list[Stitch] = []
    points = []
    number = 0
    for p, pattern in enumerate(pattern_pieces(design, derived)):
        for hole in pattern.holes:
            loop = p * f.turns_per_piece + hole.turn + 1
            through = loop > 1 and hole.flap % every == 0
            stitches.append(Stitch(number + 1, p, hole.index, loop, through, number % 2 == 0))
            points.append(pattern.wrap(np.array(hole.centre), piece=p))
            number += 1
    pts = np.array(points)
    along = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
    passes = sum((2 if s.through_slot else 1) * f.sheet_thickness for s in stitches)
    route = along + passes
    return SewingRoute(stitches, route, route * (1 + SLACK) + 2 * TIE_OFF_MM)
