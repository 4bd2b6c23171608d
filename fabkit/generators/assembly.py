"""The assembled link as named solids, positioned as built (docs/assembly.md).

Assembly frame (mm): z along the link axis from the proximal termination's mounting face (z = 0)
to the distal one's (z = derived.link_length_mm); the stack-up is fabkit.derived.stackup. The
solids, by name:

- ``termination-proximal``: the printed part as it stands on its flange;
- ``spine``: the end supports, discs and ligaments at neutral gap; each end support stands on the
  floor of its termination's socket (with the fit clearance around it);
- ``layers``: the layer tube, a ring of the jammed stack n t centred on phi/2, trimmed to cover both
  layer seats;
- ``membrane-inner``: under the layers, on the layer seats;
- ``membrane-outer``: over the layers and down onto the outer-membrane seats;
- ``termination-distal``: the distal part turned end for end (a half turn about x).

Parts touch where they are glued and never overlap; the tests read the written STEP back and
measure it.
"""

from __future__ import annotations

import cadquery as cq

from fabkit.derived import Derived
from fabkit.generators.parts import Part, spine_bodies, termination
from fabkit.params.model import LinkDesign

ASSEMBLY_NAMES = (
    "termination-proximal",
    "termination-distal",
    "spine",
    "layers",
    "membrane-inner",
    "membrane-outer",
)


def _ring(outer: float, inner: float, z0: float, z1: float) -> cq.Shape:
    solid = cq.Solid.makeCylinder(outer, z1 - z0, cq.Vector(0, 0, z0))
    return solid.cut(cq.Solid.makeCylinder(inner, z1 - z0, cq.Vector(0, 0, z0))).clean()


def link_assembly(design: LinkDesign, derived: Derived) -> list[Part]:
    """The six named solids of the assembled link at neutral length, in the assembly frame."""
    t, s, d = design.terminations, design.spine, derived
    lay = d.termination
    total = d.link_length_mm
    proximal = termination(design, derived, "proximal").solid
    distal = (
        termination(design, derived, "distal")
        .solid.rotate(cq.Vector(), cq.Vector(1, 0, 0), 180)
        .translate(cq.Vector(0, 0, total))
    )
    rigid, ligaments, _ = spine_bodies(design, s.neutral_gap)
    spine = cq.Compound.makeCompound(rigid + ligaments).translate(cq.Vector(0, 0, t.length))
    seat_start, collar_top = lay.outer_seat_top, lay.collar_top
    tm = design.membranes.thickness
    layers = _ring(d.layer_outer_radius_mm, d.layer_inner_radius_mm, seat_start, total - seat_start)
    inner = _ring(d.layer_inner_radius_mm, d.layer_inner_radius_mm - tm, seat_start, total - seat_start)
    outer = _ring(d.layer_outer_radius_mm + tm, d.layer_outer_radius_mm, collar_top, total - collar_top)
    return [
        Part("termination-proximal", "link-assembly", "rigid", proximal),
        Part("termination-distal", "link-assembly", "rigid", distal),
        Part("spine", "link-assembly", "mixed", spine),
        Part("layers", "link-assembly", "sheet", layers),
        Part("membrane-inner", "link-assembly", "membrane", inner),
        Part("membrane-outer", "link-assembly", "membrane", outer),
    ]
