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
from dataclasses import dataclass

import numpy as np

LINEAR_TOLERANCE_MM = 0.01
ANGULAR_TOLERANCE_RAD = 0.1
MATERIAL_COLOURS = {"rigid": (30, 110, 200, 255), "flexible": (240, 140, 20, 255)}


class MeshError(RuntimeError):
    """A tessellation that is not a closed, outward-oriented surface."""


@dataclass(frozen=True)
class Mesh:
    vertices: np.ndarray  # (n, 3) mm
    faces: np.ndarray  # (m, 3) int

    @property
    def volume(self) -> float:
        v = self.vertices[self.faces]
        return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


def mesh_of(shape) -> Mesh:
    """A welded, watertight, outward-oriented triangle mesh of a cadquery solid."""
    import trimesh

    vertices, triangles = shape.tessellate(LINEAR_TOLERANCE_MM, ANGULAR_TOLERANCE_RAD)
    tm = trimesh.Trimesh(np.array([v.toTuple() for v in vertices]), np.array(triangles),
                         process=True, validate=True)
    trimesh.repair.fix_normals(tm)
    if not (tm.is_watertight and tm.is_winding_consistent and tm.volume > 0):
        raise MeshError("tessellation is not a closed, consistently oriented surface")
    return Mesh(np.asarray(tm.vertices, float), np.asarray(tm.faces, np.int64))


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
    import trimesh

    return trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(file_type="stl")


def threemf_bytes(bodies: list[tuple[str, str, Mesh]], materials: dict[str, str],
                  metadata: dict[str, str]) -> bytes:
    """A 3MF (millimetres) of named bodies, each assigned a base material by kind.

    bodies: (name, material kind, mesh); materials: kind -> material name (rigid, flexible)."""
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.SetUnit(lib3mf.ModelUnit.MilliMeter)
    group = model.AddBaseMaterialGroup()
    index = {}
    for kind in sorted({b[1] for b in bodies}):
        r, g, b_, a = MATERIAL_COLOURS.get(kind, (128, 128, 128, 255))
        index[kind] = group.AddMaterial(materials[kind], wrapper.RGBAToColor(r, g, b_, a))
    meta = model.GetMetaDataGroup()
    for key in ("Title", "Designer", "Application"):
        value = {"Title": metadata.get("title", ""), "Designer": "fabkit",
                 "Application": f"fabkit {metadata.get('fabkit_version', '')}"}[key]
        meta.AddMetaData("", key, value, "string", False)
    for key, value in sorted(metadata.items()):
        meta.AddMetaData("http://fabkit.invalid/3mf", key, str(value), "string", False)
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
        model.AddBuildItem(obj, wrapper.GetIdentityTransform())
    writer = model.QueryWriter("3mf")
    return bytes(writer.WriteToBuffer())
