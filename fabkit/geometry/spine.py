"""Layout of the flexible spine and the terminations, as numbers (docs/spine.md). No CAD here.

Spine frame: z along the link axis, z = 0 at the link-side face of the proximal termination's end
support. The (segments + 1) gaps and the segments alternate up to the distal end support.

Ligament model (chapter, "Flexible Spine"): at each 120 deg position a gap is bridged by a beam
pair. Each beam, of length B, is seated in one body at the rim (radius D_s/2) at the body's
mid-plane (w/2 inside its face) and runs inwards across the gap to the face of the neighbouring
body: it spans G + w/2 along the axis and sqrt(B^2 - (G + w/2)^2) radially, so its tip is at radius
D_s/2 - sqrt(B^2 - (G + w/2)^2): at full compression (G = G_c) this is the chapter's central gap g.
One beam of the pair rises from the lower body, the other descends from the upper body; they lie
side by side (tangentially) and fuse where they cross, like the leaves of a magazine spring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fabkit.params.model import LinkDesign

PAIR_FUSION_MM = 0.4
"""Tangential overlap of the two beams of a pair, so that they fuse where they cross."""


@dataclass(frozen=True)
class Beam:
    """A straight beam in the radial-axial plane of its ligament (mm, rad)."""

    start_r: float
    start_z: float
    end_r: float
    end_z: float
    angle: float  # azimuth of the ligament
    offset: float  # tangential offset of the beam's centre plane

    @property
    def length(self) -> float:
        return math.hypot(self.end_r - self.start_r, self.end_z - self.start_z)


@dataclass(frozen=True)
class SpineLayout:
    gap: float
    segment_bottoms: tuple[float, ...]  # z of each segment's lower face
    proximal_support: tuple[float, float]  # z range of the proximal end support
    distal_support: tuple[float, float]
    beams: tuple[Beam, ...]

    @property
    def length(self) -> float:
        """From the proximal to the distal end of the end supports."""
        return self.distal_support[1] - self.proximal_support[0]


def tip_radius(design: LinkDesign, gap: float) -> float:
    s = design.spine
    return s.segment_diameter / 2 - math.sqrt(s.beam_length**2 - (gap + s.segment_height / 2) ** 2)


def beam_pair(design: LinkDesign, lower_top: float, upper_bottom: float, angle: float
              ) -> tuple[Beam, Beam]:
    s = design.spine
    gap = upper_bottom - lower_top
    r_rim, r_tip = s.segment_diameter / 2, tip_radius(design, gap)
    half = s.segment_height / 2
    shift = (s.beam_width - PAIR_FUSION_MM) / 2
    rising = Beam(r_rim, lower_top - half, r_tip, upper_bottom, angle, -shift)
    falling = Beam(r_rim, upper_bottom + half, r_tip, lower_top, angle, +shift)
    return rising, falling


def spine_layout(design: LinkDesign, gap: float) -> SpineLayout:
    """Every body and beam of the spine with all gaps equal to ``gap`` (mm)."""
    s = design.spine
    bottoms = tuple((k + 1) * gap + k * s.segment_height for k in range(s.segment_count))
    distal_start = s.segment_count * s.segment_height + (s.segment_count + 1) * gap
    faces = [(0.0, bottoms[0] if bottoms else distal_start)]
    faces += [(b + s.segment_height, nxt) for b, nxt in
              zip(bottoms, (*bottoms[1:], distal_start), strict=True)]
    beams = []
    for lower_top, upper_bottom in faces:
        for k in range(s.ligaments_per_gap):
            beams.extend(beam_pair(design, lower_top, upper_bottom,
                                   2 * math.pi * k / s.ligaments_per_gap))
    return SpineLayout(gap, bottoms, (-s.end_support, 0.0),
                       (distal_start, distal_start + s.end_support), tuple(beams))


@dataclass(frozen=True)
class TerminationLayout:
    """Radii and heights of a termination, z from the flange's underside (its print bed) up to the
    end support's face on the link side (mm)."""

    flange_radius: float
    flange_top: float
    collar_radius: float
    collar_top: float
    outer_seat_radius: float  # outer membrane seat, further down (chapter)
    outer_seat_top: float
    inner_seat_radius: float  # inner membrane, with the layers over it
    inner_seat_top: float
    support_radius: float
    support_top: float
    bore: float
    channel_radius: float  # radial position of the vacuum channel
    channel_diameter: float
    socket_depth: float
    bolt_depth: float
    pocket_radius: float  # the body is hollow inside the bolt circle, open to the flange side
    pocket_top: float


def termination_layout(design: LinkDesign, layer_stack: float) -> TerminationLayout:
    t, s, f = design.terminations, design.spine, design.flaps
    radius = f.diameter / 2
    min_wall = design.printer.min_wall_lines * design.printer.nozzle
    outer_seat = radius + layer_stack / 2
    inner_seat = radius - layer_stack / 2 - design.membranes.thickness
    channel_r = outer_seat - min_wall - t.port_channel_diameter / 2
    collar = max(outer_seat, channel_r + t.port_outer_diameter / 2) + t.wall
    flange = max(collar, t.bolt_circle_diameter / 2 + t.bolt_diameter / 2 + t.wall)
    support_top = t.length
    inner_top = support_top - s.end_support
    outer_top = inner_top - t.seat_length
    collar_top = outer_top - t.seat_length
    return TerminationLayout(
        flange_radius=flange, flange_top=t.flange_thickness, collar_radius=collar,
        collar_top=collar_top, outer_seat_radius=outer_seat, outer_seat_top=outer_top,
        inner_seat_radius=inner_seat, inner_seat_top=inner_top,
        support_radius=s.segment_diameter / 2, support_top=support_top, bore=s.bore,
        channel_radius=channel_r, channel_diameter=t.port_channel_diameter,
        socket_depth=max(collar_top - t.wall, 0.0),
        bolt_depth=min(8.0, max(collar_top - t.wall, 0.0)),
        pocket_radius=min(t.bolt_circle_diameter / 2 - t.bolt_diameter / 2 - t.wall,
                          channel_r - t.port_outer_diameter / 2 - t.wall,
                          inner_seat - 2 * t.wall),
        pocket_top=inner_top - t.wall)
