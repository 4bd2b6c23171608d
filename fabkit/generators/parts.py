"""Printable parts as cadquery solids: spine disc, ligament (beam pair), the spine assembly and the
two terminations (docs/spine.md). Nothing is written here; exporters turn solids into STEP, 3MF
and STL bytes.

Every solid is in millimetres in its print orientation: discs and terminations stand on their
end face (z up), a ligament lies on its side (the plane of its beams on the bed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cadquery as cq
import numpy as np

from fabkit.derived import Derived
from fabkit.generators.mesh import Mesh, mesh_of
from fabkit.geometry.spine import Beam, SpineLayout, spine_layout
from fabkit.params.model import LinkDesign


@dataclass
class Part:
    """One printable body (or, for an assembly, one body of it)."""

    name: str
    role: str
    material: str  # "rigid" or "flexible"
    solid: cq.Shape
    count: int = 1  # how many the link needs
    orientation: str = ""
    template: str = ""  # bodies with the same template are one solid translated by ``offset``
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class Assembly:
    name: str
    role: str
    bodies: list[Part] = field(default_factory=list)


def beam_solid(design: LinkDesign, beam: Beam) -> cq.Shape:
    """A beam as a box of length B, thickness t (in its radial-axial plane) and width b (tangential)."""
    s = design.spine
    dr, dz = beam.end_r - beam.start_r, beam.end_z - beam.start_z
    length = math.hypot(dr, dz)
    box = cq.Solid.makeBox(length, s.beam_width, s.beam_thickness,
                           pnt=cq.Vector(0, -s.beam_width / 2, -s.beam_thickness / 2))
    tilt = math.degrees(math.atan2(dz, dr))  # from +r towards +z
    box = box.rotate(cq.Vector(), cq.Vector(0, 1, 0), -tilt)
    box = box.translate(cq.Vector(beam.start_r, beam.offset, beam.start_z))
    return box.rotate(cq.Vector(), cq.Vector(0, 0, 1), math.degrees(beam.angle))


def _ring(outer: float, inner: float, z0: float, height: float) -> cq.Shape:
    solid = cq.Solid.makeCylinder(outer, height, cq.Vector(0, 0, z0))
    return solid.cut(cq.Solid.makeCylinder(inner, height, cq.Vector(0, 0, z0)))


def _fuse(shapes: list[cq.Shape]) -> cq.Shape:
    out = shapes[0]
    if len(shapes) > 1:
        out = out.fuse(*shapes[1:]).clean()
    return out


def spine_bodies(design: LinkDesign, gap: float) -> tuple[list[cq.Shape], list[cq.Shape],
                                                           SpineLayout]:
    """Rigid bodies (end supports and discs, seated) and ligaments (beam pairs) at ``gap``.

    Discs are identical, so one is modelled and copied; so is one beam pair per ligament angle."""
    s = design.spine
    layout = spine_layout(design, gap)
    r_out, r_in = s.segment_diameter / 2, s.bore / 2
    pairs = [_fuse([beam_solid(design, b) for b in layout.beams[2 * k:2 * k + 2]])
             for k in range(s.ligaments_per_gap)]  # the pairs of the first gap, at z from 0
    pitch = s.segment_height + gap

    def pairs_at(index: int) -> list[cq.Shape]:
        return [p.translate(cq.Vector(0, 0, index * pitch)) for p in pairs]

    def seated(z0: float, height: float, gaps: list[int]) -> cq.Shape:
        body = _ring(r_out, r_in, z0, height)
        cutters = [p for g in gaps for p in pairs_at(g)]
        return body.cut(*cutters).clean()

    rigid = [seated(-s.end_support, s.end_support, [0])]
    if s.segment_count:
        disc = seated(layout.segment_bottoms[0], s.segment_height, [0, 1])
        rigid += [disc.translate(cq.Vector(0, 0, k * pitch)) for k in range(s.segment_count)]
    rigid.append(seated(layout.distal_support[0], s.end_support, [s.segment_count]))
    ligaments = [p for g in range(s.segment_count + 1) for p in pairs_at(g)]
    return rigid, ligaments, layout


def spine_disc(design: LinkDesign) -> Part:
    s = design.spine
    rigid, _, layout = spine_bodies(design, s.neutral_gap) if s.segment_count else ([], [], None)
    disc = rigid[1].translate(cq.Vector(0, 0, -layout.segment_bottoms[0]))
    return Part("spine-disc", "spine-disc", "rigid", disc, s.segment_count,
                "flat on a face; seats for the ligaments at 120 deg")


def spine_ligament(design: LinkDesign) -> Part:
    """One beam pair at neutral gap, laid on its side for printing (the chapter: TPU printed on its
    side is strongest)."""
    s = design.spine
    layout = spine_layout(design, s.neutral_gap)
    pair = _fuse([beam_solid(design, b) for b in layout.beams[:2]])
    on_side = pair.rotate(cq.Vector(), cq.Vector(1, 0, 0), 90)
    bb = on_side.BoundingBox()
    on_side = on_side.translate(cq.Vector(-bb.xmin, -bb.ymin, -bb.zmin))
    return Part("spine-ligament", "spine-ligament", "flexible", on_side,
                (s.segment_count + 1) * s.ligaments_per_gap, "on its side")


def spine_assembly(design: LinkDesign, gap: float | None = None) -> Assembly:
    """Every disc, end support and ligament in place (neutral gap by default), standing on the
    proximal end support: the multi-material, pre-assembled print."""
    s = design.spine
    gap = s.neutral_gap if gap is None else gap
    rigid, ligaments, _ = spine_bodies(design, gap)
    lift = cq.Vector(0, 0, s.end_support)
    pitch = s.segment_height + gap
    a = Assembly("spine-assembly", "spine-assembly")
    names = (["end-support-proximal"] + [f"disc-{k + 1:02d}" for k in range(s.segment_count)]
             + ["end-support-distal"])
    templates = ["end-support-proximal"] + ["disc"] * s.segment_count + ["end-support-distal"]
    offsets = [0.0] + [k * pitch for k in range(s.segment_count)] + [0.0]
    for name, body, template, dz in zip(names, rigid, templates, offsets, strict=True):
        a.bodies.append(Part(name, "spine-assembly", "rigid", body.translate(lift),
                             template=template, offset=(0.0, 0.0, dz + s.end_support)))
    per_gap = s.ligaments_per_gap
    for k, body in enumerate(ligaments):
        gap_index, angle = divmod(k, per_gap)
        a.bodies.append(Part(f"ligament-{k + 1:02d}", "spine-assembly", "flexible",
                             body.translate(lift), template=f"beam-pair-{angle}",
                             offset=(0.0, 0.0, gap_index * pitch + s.end_support)))
    return a


def assembly_meshes(assembly: Assembly) -> dict[str, Mesh]:
    """A mesh of every body, by name: each template is tessellated once and its copies moved."""
    base: dict[str, Mesh] = {}
    out: dict[str, Mesh] = {}
    for body in assembly.bodies:
        key = body.template or body.name
        if key not in base:
            base[key] = mesh_of(body.solid).moved(-np.asarray(body.offset))
        out[body.name] = base[key].moved(body.offset)
    return out


def termination(design: LinkDesign, derived: Derived, end: str) -> Part:
    """A termination standing on its flange: flange with the bolt circle, collar, outer-membrane
    seat, layer and inner-membrane seat, the spine's end support with its ligament seats, the
    central bore and, on the vacuum end, the tube socket and the channel into the sealed annulus."""
    t, s = design.terminations, design.spine
    lay = derived.termination
    body = cq.Solid.makeCylinder(lay.flange_radius, lay.flange_top)
    steps = [(lay.collar_radius, lay.flange_top, lay.collar_top),
             (lay.outer_seat_radius, lay.collar_top, lay.outer_seat_top),
             (lay.inner_seat_radius, lay.outer_seat_top, lay.inner_seat_top),
             (lay.support_radius, lay.inner_seat_top, lay.support_top)]
    for radius, z0, z1 in steps:
        body = body.fuse(cq.Solid.makeCylinder(radius, z1 - z0, cq.Vector(0, 0, z0)))
    body = body.cut(cq.Solid.makeCylinder(lay.bore / 2, lay.support_top))
    if lay.pocket_radius > lay.bore / 2:  # hollow the body inside the bolt circle
        body = body.cut(cq.Solid.makeCylinder(lay.pocket_radius, lay.pocket_top))
    # ligament seats in the end support: the first gap's beam pairs, placed on its face
    _, ligaments, _ = spine_bodies(design, s.neutral_gap)
    per_gap = s.ligaments_per_gap
    for pair in ligaments[:per_gap]:
        body = body.cut(pair.translate(cq.Vector(0, 0, lay.support_top)))
    bolt_angles = [math.pi / t.bolt_count * (2 * k + 1) for k in range(t.bolt_count)]
    for a in bolt_angles:
        r = t.bolt_circle_diameter / 2
        body = body.cut(cq.Solid.makeCylinder(t.bolt_diameter / 2, lay.bolt_depth,
                                              cq.Vector(r * math.cos(a), r * math.sin(a), 0)))
    if end == t.vacuum_end:
        c = cq.Vector(lay.channel_radius, 0, 0)
        body = body.cut(cq.Solid.makeCylinder(t.port_outer_diameter / 2, lay.socket_depth, c))
        body = body.cut(cq.Solid.makeCylinder(lay.channel_diameter / 2, lay.outer_seat_top, c))
    body = body.clean()
    port = "with the vacuum port" if end == t.vacuum_end else "without port"
    return Part(f"termination-{end}", f"termination-{end}", "rigid", body, 1,
                f"standing on its flange ({port})")


def printable_parts(design: LinkDesign, derived: Derived) -> list[Part]:
    return [spine_disc(design), spine_ligament(design),
            termination(design, derived, "proximal"), termination(design, derived, "distal")]


def measured_central_gap(design: LinkDesign) -> float:
    """The central gap measured on the modelled ligaments at full compression: the smallest radius
    of a beam's tip face centre (mm)."""
    layout = spine_layout(design, design.spine.compressed_gap)
    radii = []
    for beam in layout.beams[: 2 * design.spine.ligaments_per_gap]:
        solid = beam_solid(design, beam)
        dr, dz = beam.end_r - beam.start_r, beam.end_z - beam.start_z
        d = cq.Vector(dr * math.cos(beam.angle), dr * math.sin(beam.angle), dz).normalized()
        tip = max(solid.Faces(), key=lambda f: f.Center().dot(d))
        radii.append(_radial(tip.Center(), beam))
    return min(radii)


def _radial(c: cq.Vector, beam: Beam) -> float:
    """Radius of a point in its ligament's radial-axial plane (the beam's tangential offset
    removed)."""
    ux, uy = math.cos(beam.angle), math.sin(beam.angle)
    return c.x * ux + c.y * uy


@dataclass(frozen=True)
class Bounds:
    xmin: float
    ymin: float
    zmin: float
    xmax: float
    ymax: float
    zmax: float

    @property
    def size(self) -> tuple[float, float, float]:
        return (self.xmax - self.xmin, self.ymax - self.ymin, self.zmax - self.zmin)


def bounds(shape: cq.Shape) -> Bounds:
    """The tight axis-aligned box of a shape (OCCT's optimal box, no tolerance padding)."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape.wrapped, box, False, False)
    return Bounds(*box.Get())
