"""Scenes and meshes to GLB bytes (binary glTF 2.0, pygltflib): the one GLB writer, for the link
assembly, the reconfiguration scenes and every mesh.

The convention (docs/conventions.md) is glTF's own: metres, +Y up. The scene's nodes stay in
fabkit's frame (+Z up, mm scaled to m) under a root node whose matrix is
:data:`fabkit.meshes.Z_UP_TO_Y_UP`, so a viewer shows the link's axis (and the robot base's) up,
and a reader that wants fabkit's frame back undoes the root's matrix alone.
"""

from __future__ import annotations

import numpy as np

from fabkit.meshes import Z_UP_TO_Y_UP, Material, Mesh, MeshScene

MM = 1e-3
"""glTF's unit is the metre; fabkit's the millimetre."""
GREY = Material("default", (0.5, 0.5, 0.5, 1.0))


def _column_major(matrix_mm: np.ndarray) -> list[float]:
    m = np.array(matrix_mm, dtype=float)
    m[:3, 3] *= MM
    return [float(v) for v in m.T.reshape(-1)]


def glb_bytes(scene: MeshScene) -> bytes:
    """A :class:`~fabkit.meshes.MeshScene` as a GLB: node 0 the root (``scene.root``, matrix
    :data:`~fabkit.meshes.Z_UP_TO_Y_UP`), then one node per scene node under its name, in order,
    each mesh one glTF mesh of that name (float32 positions in metres, uint32 indices, one
    material per name: metallic 0, roughness 0.8, translucent ones blended and double-sided)."""
    import pygltflib as gl

    blob = bytearray()
    gltf = gl.GLTF2(
        asset=gl.Asset(generator="fabkit"),
        scene=0,
        scenes=[gl.Scene(nodes=[0], extras={"units": "m", "up": "+Y", **scene.extras})],
    )

    def accessor(values: np.ndarray, target: int, component: int, kind: str, lo: list, hi: list) -> int:
        """``values`` as a buffer view (on a 4-byte boundary) and its accessor, with its bounds."""
        blob.extend(b"\0" * (-len(blob) % 4))
        data = values.tobytes()
        gltf.bufferViews.append(
            gl.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data), target=target)
        )
        blob.extend(data)
        gltf.accessors.append(
            gl.Accessor(
                bufferView=len(gltf.bufferViews) - 1,
                componentType=component,
                count=len(values),
                type=kind,
                min=lo,
                max=hi,
            )
        )
        return len(gltf.accessors) - 1

    materials: dict[str, int] = {}

    def material(m: Material) -> int:
        if m.name not in materials:
            pbr = gl.PbrMetallicRoughness(
                baseColorFactor=[float(c) for c in m.rgba], metallicFactor=0.0, roughnessFactor=0.8
            )
            gltf.materials.append(
                gl.Material(
                    name=m.name,
                    pbrMetallicRoughness=pbr,
                    alphaMode="BLEND" if m.translucent else "OPAQUE",
                    doubleSided=m.translucent,
                )
            )
            materials[m.name] = len(gltf.materials) - 1
        return materials[m.name]

    gltf.nodes.append(gl.Node(name=scene.root, matrix=_column_major(Z_UP_TO_Y_UP)))
    index = {scene.root: 0}
    for node in scene.nodes:
        out = gl.Node(name=node.name)
        if node.matrix is not None and not np.array_equal(node.matrix, np.eye(4)):
            out.matrix = _column_major(node.matrix)
        if node.mesh is not None:
            if len(node.mesh.faces) == 0:
                raise ValueError(f"scene node {node.name!r}: its mesh has no triangle")
            vertices = (np.asarray(node.mesh.vertices, float) * MM).astype(np.float32)
            faces = np.asarray(node.mesh.faces).astype(np.uint32).reshape(-1)
            indices = accessor(
                faces,
                gl.ELEMENT_ARRAY_BUFFER,
                gl.UNSIGNED_INT,
                gl.SCALAR,
                [int(faces.min())],
                [int(faces.max())],
            )
            lo, hi = vertices.min(axis=0).tolist(), vertices.max(axis=0).tolist()
            positions = accessor(vertices, gl.ARRAY_BUFFER, gl.FLOAT, gl.VEC3, lo, hi)
            primitive = gl.Primitive(
                attributes=gl.Attributes(POSITION=positions),
                indices=indices,
                material=material(node.material or GREY),
            )
            gltf.meshes.append(gl.Mesh(name=node.name, primitives=[primitive]))
            out.mesh = len(gltf.meshes) - 1
        index[node.name] = len(gltf.nodes)
        gltf.nodes.append(out)
        parent = gltf.nodes[index[node.parent or scene.root]]
        parent.children = [*(parent.children or []), index[node.name]]
    gltf.buffers.append(gl.Buffer(byteLength=len(blob)))
    gltf.set_binary_blob(bytes(blob))
    return b"".join(gltf.save_to_bytes())


def mesh_glb(mesh: Mesh, name: str = "mesh") -> bytes:
    """One mesh as a GLB: a node ``name`` under the root ``fabkit`` (:func:`glb_bytes`)."""
    scene = MeshScene("fabkit")
    scene.add(name, mesh)
    return glb_bytes(scene)
