"""Solids to STEP, 3MF and STL bytes.

3MF is written with lib3mf (the 3MF Consortium's library), not cadquery's exporter, whose files the
reference reader rejects (a missing content type, object id 0, vertices not shared between faces).
Meshes come from OCCT's tessellation, welded with trimesh so that neighbouring faces share their
vertices, and checked watertight and outward-oriented before they are written.
"""

from __future__ import annotations

import ctypes
import os
import tempfile

import numpy as np

from fabkit.generators.mesh import Mesh, MeshError
from fabkit.generators.style import MATERIAL_RGBA


def step_bytes(shapes: list, names: list[str]) -> bytes:
    """One STEP file (AP214) holding the given solids (an assembly when there are several)."""
    import cadquery as cq

    if len(shapes) == 1:
        obj = shapes[0]
    else:
        obj = cq.Assembly()
        for shape, name in zip(shapes, names, strict=True):
            obj.add(shape, name=name)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "part.step")
        if isinstance(obj, cq.Assembly):
            obj.export(path, exportType="STEP")
        else:
            cq.exporters.export(obj, path, exportType="STEP")
        with open(path, "rb") as fh:
            return fh.read()


def stl_bytes(mesh: Mesh) -> bytes:
    """Binary STL (mm) of a mesh: an 80-byte header, the triangle count, and per triangle its unit
    normal, three vertices (float32) and a zero attribute."""
    tris = mesh.vertices[mesh.faces]
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    record = np.zeros(len(tris), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    record["n"], record["v"] = normals, tris
    header = b"fabkit binary STL, millimetres".ljust(80, b" ")
    return header + np.uint32(len(tris)).tobytes() + record.tobytes()


def threemf_bytes(
    bodies: list[tuple[str, str, Mesh]], materials: dict[str, str], metadata: dict[str, str]
) -> bytes:
    """A 3MF (millimetres) of named bodies, each assigned a base material by kind, each once in
    place. bodies: (name, material kind, mesh); materials: kind -> material name."""
    return plate_threemf_bytes(bodies, [(name, 0.0, 0.0) for name, _, _ in bodies], materials, metadata)


def plate_threemf_bytes(
    bodies: list[tuple[str, str, Mesh]],
    items: list[tuple[str, float, float]],
    materials: dict[str, str],
    metadata: dict[str, str],
) -> bytes:
    """A 3MF print plate (millimetres): each body once as a mesh object, and one build item per
    copy, translated to its place on the bed.

    bodies: (name, material kind, mesh in print orientation); items: (body name, x mm, y mm)."""
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.SetUnit(lib3mf.ModelUnit.MilliMeter)
    group = model.AddBaseMaterialGroup()
    index = {}
    for kind in sorted({b[1] for b in bodies}):
        r, g, b_, a = MATERIAL_RGBA.get(kind, (128, 128, 128, 255))
        index[kind] = group.AddMaterial(materials[kind], wrapper.RGBAToColor(r, g, b_, a))
    meta = model.GetMetaDataGroup()  # the core 3MF names first, then fabkit's provenance
    meta.AddMetaData("", "Title", metadata.get("title", ""), "string", False)
    meta.AddMetaData("", "Designer", "fabkit", "string", False)
    application = f"fabkit {metadata.get('fabkit_version', '')}"
    meta.AddMetaData("", "Application", application, "string", False)
    for key, value in sorted(metadata.items()):
        meta.AddMetaData("http://fabkit.invalid/3mf", key, str(value), "string", False)
    objects = {}
    for name, kind, mesh in bodies:
        obj = model.AddMeshObject()
        obj.SetName(name)
        verts = (lib3mf.Position * len(mesh.vertices))()
        flat = np.ascontiguousarray(mesh.vertices, dtype=np.float32)
        ctypes.memmove(verts, flat.ctypes.data, flat.nbytes)
        tris = (lib3mf.Triangle * len(mesh.faces))()
        idx = np.ascontiguousarray(mesh.faces, dtype=np.uint32)
        ctypes.memmove(tris, idx.ctypes.data, idx.nbytes)
        obj.SetGeometry(verts, tris)
        obj.SetObjectLevelProperty(group.GetUniqueResourceID(), index[kind])
        if not obj.IsManifoldAndOriented():
            raise MeshError(f"{name}: lib3mf finds the mesh not manifold and oriented")
        objects[name] = obj
    for name, x, y in items:
        transform = (
            wrapper.GetIdentityTransform()
            if x == 0 and y == 0
            else wrapper.GetTranslationTransform(float(x), float(y), 0.0)
        )
        model.AddBuildItem(objects[name], transform)
    return bytes(model.QueryWriter("3mf").WriteToBuffer())
