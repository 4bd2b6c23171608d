"""The assembled link (named solids) to STEP and GLB bytes.

STEP: an AP214 assembly whose components carry the solids' names (OCCT's XCAF writer), repeated
bodies written once and placed as instances. GLB: one node per named solid (pygltflib; metres, as
glTF requires; +Y up is not applied: the link axis stays +Z, said in the scene's extras), each body
tessellated on its own so that touching bodies do not weld.
"""

from __future__ import annotations

from typing import Any

import numpy as np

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
    """Named solids -> a GLB (pygltflib), one node and one mesh per solid under its name, in
    metres, each solid's mesh (the print's, when the part carries it: ``Part.mesh``; else the solid
    tessellated on its own: touching bodies do not weld) coloured by its
    material (:data:`COLOURS`; translucent ones blended). The link's axis stays +Z: glTF's +Y up
    is not applied (the scene's ``extras`` say so)."""
    import pygltflib as gl

    from fabkit.generators.mesh import LINEAR_TOLERANCE_MM, triangles_of, unique_rows

    blob = bytearray()

    def view(data: bytes, target: int) -> int:
        blob.extend(b"\0" * (-len(blob) % 4))  # every view starts on a 4-byte boundary
        gltf.bufferViews.append(
            gl.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data), target=target)
        )
        blob.extend(data)
        return len(gltf.bufferViews) - 1

    def accessor(values: np.ndarray, target: int, component: int, kind: str, lo: list, hi: list) -> int:
        """``values`` as a buffer view and its accessor (its index), with the bounds glTF asks."""
        gltf.accessors.append(
            gl.Accessor(
                bufferView=view(values.tobytes(), target),
                componentType=component,
                count=len(values),
                type=kind,
                min=lo,
                max=hi,
            )
        )
        return len(gltf.accessors) - 1

    gltf = gl.GLTF2(
        asset=gl.Asset(generator="fabkit"),
        scene=0,
        scenes=[gl.Scene(nodes=list(range(len(parts))), extras={"units": "m", "up": "+Z, the link's axis"})],
    )
    materials: dict[str, int] = {}
    for p in parts:
        if p.mesh is not None:  # the print's mesh, placed
            vertices = (p.mesh.vertices * MM).astype(np.float32)
            faces = p.mesh.faces.astype(np.uint32).reshape(-1)
        else:
            corners, _ = triangles_of(p.solid, LINEAR_TOLERANCE_MM * 5)
            # corners that OCCT made from one node are equal to the last bit: one vertex each
            first, index = unique_rows(corners)
            vertices = (corners[first] * MM).astype(np.float32)
            faces = index.astype(np.uint32)
        kind = p.material if p.material in COLOURS else "other"
        if kind not in materials:
            rgba = [c / 255 for c in COLOURS.get(kind, (128,) * 4)]
            blend = "BLEND" if rgba[3] < 1 else "OPAQUE"
            pbr = gl.PbrMetallicRoughness(baseColorFactor=rgba, metallicFactor=0.0, roughnessFactor=0.8)
            gltf.materials.append(gl.Material(name=kind, pbrMetallicRoughness=pbr, alphaMode=blend))
            materials[kind] = len(gltf.materials) - 1
        lo, hi = [int(faces.min())], [int(faces.max())]
        indices = accessor(faces, gl.ELEMENT_ARRAY_BUFFER, gl.UNSIGNED_INT, gl.SCALAR, lo, hi)
        lo, hi = vertices.min(axis=0).tolist(), vertices.max(axis=0).tolist()
        positions = accessor(vertices, gl.ARRAY_BUFFER, gl.FLOAT, gl.VEC3, lo, hi)
        primitive = gl.Primitive(
            attributes=gl.Attributes(POSITION=positions), indices=indices, material=materials[kind]
        )
        gltf.meshes.append(gl.Mesh(name=p.name, primitives=[primitive]))
        gltf.nodes.append(gl.Node(name=p.name, mesh=len(gltf.meshes) - 1))
    gltf.buffers.append(gl.Buffer(byteLength=len(blob)))
    gltf.set_binary_blob(bytes(blob))
    return b"".join(gltf.save_to_bytes())
