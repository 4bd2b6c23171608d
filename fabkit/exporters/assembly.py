"""The assembled link (named solids) to STEP and GLB bytes.

STEP: an AP214 assembly whose components carry the solids' names (OCCT's XCAF writer), repeated
bodies written once and placed as instances. GLB: a trimesh Scene with one node per named solid
(metres, as glTF requires; +Y up is not applied: the link axis stays +Z, said in the node extras),
each body tessellated on its own so that touching bodies do not weld.
"""

from __future__ import annotations

from typing import Any

from fabkit.exporters.solids import StepComponent, step_assembly_bytes

MM = 1e-3
COLOURS = {
    "rigid": (30, 110, 200, 255),
    "mixed": (240, 140, 20, 255),
    "sheet": (190, 190, 190, 160),
    "membrane": (220, 190, 120, 110),
}


def _component(part: Any) -> StepComponent:
    return StepComponent(
        part.name, part.solid, part.template, part.offset, tuple(_component(b) for b in part.bodies)
    )


def assembly_step_bytes(parts: list, name: str = "link-assembly") -> bytes:
    """Named solids (``Part``: ``name``, ``solid``, ``template``, ``offset``, ``bodies``) -> one
    STEP assembly; a part with bodies is a sub-assembly of them, and bodies of one template (the
    spine's discs, its beam pairs at each angle) are instances of one product named after it."""
    return step_assembly_bytes(name, [_component(p) for p in parts])


def assembly_glb_bytes(parts: list) -> bytes:
    """Named solids -> a GLB scene, one node (and mesh) per solid, in metres."""
    import trimesh

    from fabkit.generators.mesh import LINEAR_TOLERANCE_MM, triangles_of, unique_rows

    scene = trimesh.Scene()
    for p in parts:
        corners, _ = triangles_of(p.solid, LINEAR_TOLERANCE_MM * 5)
        # corners that OCCT made from one node are equal to the last bit: one vertex each
        first, index = unique_rows(corners)
        mesh = trimesh.Trimesh(corners[first] * MM, index.reshape(-1, 3), process=False)
        mesh.visual = trimesh.visual.ColorVisuals(mesh, face_colors=COLOURS.get(p.material, (128,) * 4))
        scene.add_geometry(mesh, node_name=p.name, geom_name=p.name)
    data = scene.export(file_type="glb")
    return data if isinstance(data, bytes) else bytes(data)
