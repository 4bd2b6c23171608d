"""Layout of the flexible spine, as numbers (docs/spine.md). No CAD here; the terminations' radii
and heights are derived quantities (:mod:`fabkit.derived.termination`).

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

from fabkit.derived import beam_tip_radius
from fabkit.derived.quantities import PAIR_FUSION_MM
from fabkit.params.model import LinkDesign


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


def beam_pair(design: LinkDesign, lower_top: float, upper_bottom: float, angle: float) -> tuple[Beam, Beam]:
    s = design.spine
    gap = upper_bottom - lower_top
    r_rim, r_tip = s.segment_diameter / 2, beam_tip_radius(s, gap)
    if not math.isfinite(r_tip):
        raise ValueError(
            f"a {s.beam_length:g} mm beam cannot span a {gap:g} mm gap "
            f"(it needs more than gap + segment height / 2)"
        )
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
    faces += [
        (b + s.segment_height, nxt) for b, nxt in zip(bottoms, (*bottoms[1:], distal_start), strict=True)
    ]
    beams: list[Beam] = []
    for lower_top, upper_bottom in faces:
        for k in range(s.ligaments_per_gap):
            beams.extend(beam_pair(design, lower_top, upper_bottom, 2 * math.pi * k / s.ligaments_per_gap))
    return SpineLayout(
        gap, bottoms, (-s.end_support, 0.0), (distal_start, distal_start + s.end_support), tuple(beams)
    )
