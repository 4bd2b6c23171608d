"""The pictures of the guide and the previews as neutral scenes, built from the design's own
geometry (the CAD parts' meshes, the 3D wrap of the flap pattern), never stock images. The PNG
exporter draws them."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from fabkit.derived import Derived
from fabkit.generators.mesh import Mesh, Scene
from fabkit.generators.style import LAYER_GREY, MATERIAL_HEX, MEMBRANE
from fabkit.params.model import LinkDesign

if TYPE_CHECKING:  # the CAD parts (cadquery): the 2D figures here are drawn without them
    from fabkit.generators.parts import Assembly, Part


def tube(
    r_in: float,
    r_out: float,
    z0: float,
    z1: float,
    start: float = 0.0,
    sweep: float = 2 * math.pi,
    n: int = 72,
) -> tuple[np.ndarray, np.ndarray]:
    """A (partial) thick-walled tube as a triangle mesh, mm."""
    a = start + np.linspace(0, sweep, n + 1)
    rings = [
        np.column_stack([r * np.cos(a), r * np.sin(a), np.full_like(a, z)])
        for r, z in ((r_out, z0), (r_out, z1), (r_in, z1), (r_in, z0))
    ]
    v = np.concatenate(rings)
    m = n + 1
    faces = []
    for ring in range(4):
        nxt = (ring + 1) % 4
        for k in range(n):
            a0, a1 = ring * m + k, ring * m + k + 1
            b0, b1 = nxt * m + k, nxt * m + k + 1
            faces += [(a0, b0, b1), (a0, b1, a1)]
    return v, np.array(faces)


def link_scene(
    design: LinkDesign,
    derived: Derived,
    part_meshes: dict[str, Mesh],
    assembly: Assembly,
    assembly_meshes: dict[str, Mesh],
) -> Scene:
    """The assembled link, cut away: terminations, spine, and half of the layer tube, each where
    the link assembly (print/link-assembly.step) puts it: the same placements
    (:func:`fabkit.generators.assembly.placements`) and layer span."""
    from fabkit.generators.assembly import layer_span, placements

    at = placements(design, derived)
    scene = Scene(
        f"{design.meta.name}: the assembled link (layers cut away)",
        elevation=10,
        azimuth=-30,
        max_faces=120000,
    )
    for name in ("termination-proximal", "termination-distal"):
        m = part_meshes[name]
        scene.add(at[name].points(m.vertices), m.faces, MATERIAL_HEX["rigid"])
    for b in assembly.bodies:
        m = assembly_meshes[b.name]
        scene.add(at["spine"].points(m.vertices), m.faces, MATERIAL_HEX[b.material])
    z0, z1 = layer_span(design, derived)
    v, fc = tube(
        derived.layer_inner_radius_mm,
        derived.layer_outer_radius_mm,
        z0,
        z1,
        start=math.radians(60),
        sweep=math.radians(180),
    )
    scene.add(v, fc, LAYER_GREY)
    return scene


def exploded_termination_scene(design: LinkDesign, derived: Derived, part_meshes: dict[str, Mesh]) -> Scene:
    """The termination stack from the inside out, pulled apart along the axis."""
    t, lay = design.terminations, derived.termination
    term = part_meshes["termination-proximal"]
    tm = design.membranes.thickness * 4  # drawn thicker to be seen
    gap, height = 32.0, 20.0
    stack = [
        ("inner membrane", lay.inner_seat_radius, lay.inner_seat_radius + tm, MEMBRANE, 1),
        ("layers", lay.inner_seat_radius + tm, lay.outer_seat_radius, LAYER_GREY, 2),
        ("outer membrane", lay.outer_seat_radius, lay.outer_seat_radius + tm, MEMBRANE, 3),
    ]
    scene = Scene("final assembly from the inside out (exploded)", elevation=12, azimuth=-40)
    scene.add(term.vertices, term.faces, MATERIAL_HEX["rigid"])
    scene.labels.append(((lay.flange_radius + 5, 0, 5), "termination"))
    for name, r0, r1, colour, k in stack:
        z0 = lay.outer_seat_top - (t.seat_length if name == "outer membrane" else 0) + k * gap
        v, fc = tube(r0, r1, z0, z0 + height, start=math.radians(90), sweep=math.radians(270))
        scene.add(v, fc, colour)
        scene.labels.append(((r1 + 4, 0, z0 + height / 2), f"{k}. {name}"))
    return scene


def spine_detail_scene(design: LinkDesign, assembly: Assembly, assembly_meshes: dict[str, Mesh]) -> Scene:
    """Two gaps of the spine: the proximal end support, two discs and their beam pairs."""
    keep = {"end-support-proximal", "disc-01", "disc-02"} | {
        f"ligament-{k + 1:02d}" for k in range(2 * design.spine.ligaments_per_gap)
    }
    scene = Scene("two gaps: discs, seats and beam pairs", elevation=8, azimuth=-75, max_faces=200000)
    for b in assembly.bodies:
        if b.name in keep:
            m = assembly_meshes[b.name]
            scene.add(m.vertices, m.faces, MATERIAL_HEX[b.material])
    return scene


def part_scene(part: Part, mesh: Mesh) -> Scene:
    scene = Scene(part.name, elevation=25 if part.name.startswith("spine") else -25)
    scene.add(mesh.vertices, mesh.faces, MATERIAL_HEX[part.material])
    return scene


def assembly_scene(assembly: Assembly, assembly_meshes: dict[str, Mesh]) -> Scene:
    scene = Scene("spine assembly", elevation=12)
    for b in assembly.bodies:
        m = assembly_meshes[b.name]
        scene.add(m.vertices, m.faces, MATERIAL_HEX[b.material])
    return scene
