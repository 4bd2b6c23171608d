"""Print projects (:class:`fabkit.generators.prints.PrintProject`) to 3MF bytes: the one 3MF
writer, for a plain 3MF core file (a part alone, the continuum robot's plates) and for a project
that PrusaSlicer loads as it is (the link's plates, the pre-assembled spine).

The 3MF core is written with lib3mf (the 3MF Consortium's library) and stays valid for its strict
reader: millimetres, one base-material group, a manifold, oriented mesh per object, one build item
per copy. PrusaSlicer ignores 3MF base materials and treats every build item of a foreign file as
a separate body, so a project (``slicer``) also carries the metadata PrusaSlicer reads:

- ``slic3rpe:Version3mf`` in the model's metadata, which makes PrusaSlicer keep several build
  items of one object as instances of that object (without it, it splits them into objects);
- ``Metadata/Slic3r_PE_model.config``: for each object, its name, its extruder and the triangle
  ranges (``<volume firstid lastid>``) of its parts with each part's name, type and extruder.

A multi-part object (the pre-assembled spine) is therefore one mesh object whose triangles are
the parts' triangles one after another; lib3mf sees one closed (multi-shell) mesh with per-triangle
materials, PrusaSlicer sees one object made of parts on extruders 1 and 2.
"""

from __future__ import annotations

import ctypes
import functools
import io
import zipfile
from xml.sax.saxutils import quoteattr

import numpy as np

from fabkit.generators.mesh import MeshError, joined
from fabkit.generators.prints import EXTRUDERS, Placement, PrintObject, PrintProject, Volume
from fabkit.generators.style import MATERIAL_RGBA

SLIC3R_NAMESPACE = "http://schemas.slic3r.org/3mf/2017/06"
PRUSA_MODEL_CONFIG = "Metadata/Slic3r_PE_model.config"
PRUSA_PRINT_CONFIG = "Metadata/Slic3r_PE.config"
FABKIT_NAMESPACE = "http://fabkit.invalid/3mf"


def _concatenate(parts: tuple[Volume, ...]) -> tuple[np.ndarray, np.ndarray, list[tuple[int, int]]]:
    """Vertices (n, 3), triangles (m, 3) and each volume's inclusive triangle range."""
    mesh = joined([p.mesh for p in parts])
    ends = np.cumsum([len(p.mesh.faces) for p in parts])
    ranges = [(int(end) - len(p.mesh.faces), int(end) - 1) for p, end in zip(parts, ends, strict=True)]
    return mesh.vertices, mesh.faces, ranges


@functools.cache
def lib3mf_wrapper():
    """lib3mf's wrapper, loaded once per process (loading its function table costs 4 ms a call)."""
    import lib3mf

    return lib3mf.get_wrapper()


def set_mesh(
    mesh_object, vertices: np.ndarray, faces: np.ndarray, properties: np.ndarray | None = None
) -> None:
    """Give a lib3mf mesh object its vertices (n, 3), triangles (m, 3) and, when given, the
    per-triangle property records (m, 4: resource id and the three corners' property ids); a
    mesh that lib3mf finds not manifold and oriented raises :class:`MeshError` (named by the
    object's name).

    The arrays go to lib3mf's C functions as ctypes buffers filled from numpy in one copy. The
    Python binding's ``SetGeometry`` and ``SetAllTriangleProperties`` rebuild each buffer element
    by element (60 ms for a mesh of 40,000 triangles, where the C call takes 1 ms)."""
    import lib3mf

    def buffer(kind, rows: np.ndarray, dtype):
        out = (kind * len(rows))()
        flat = np.ascontiguousarray(rows, dtype=dtype)
        ctypes.memmove(out, flat.ctypes.data, flat.nbytes)
        return out

    lib, check = mesh_object._wrapper.lib, mesh_object._wrapper.checkError
    verts = buffer(lib3mf.Position, vertices, np.float32)
    tris = buffer(lib3mf.Triangle, faces, np.uint32)
    count = ctypes.c_uint64
    check(
        mesh_object,
        lib.lib3mf_meshobject_setgeometry(
            mesh_object._handle, count(len(verts)), verts, count(len(tris)), tris
        ),
    )
    if properties is not None:
        props = buffer(lib3mf.TriangleProperties, properties, np.uint32)
        check(
            mesh_object,
            lib.lib3mf_meshobject_setalltriangleproperties(mesh_object._handle, count(len(props)), props),
        )
    if not mesh_object.IsManifoldAndOriented():
        raise MeshError(f"{mesh_object.GetName()}: lib3mf finds the mesh not manifold and oriented")


def model_config(
    objects: list[tuple[int, PrintObject, list[tuple[int, int]], int]], extruders: dict[str, int]
) -> str:
    """The text of Metadata/Slic3r_PE_model.config for (3MF object id, object, triangle ranges,
    copies)."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<config>"]
    for oid, obj, ranges, copies in objects:
        lines.append(f' <object id="{oid}" instances_count="{copies}">')
        lines.append(f'  <metadata type="object" key="name" value={quoteattr(obj.name)}/>')
        lines.append(f'  <metadata type="object" key="extruder" value="{extruders[obj.volumes[0].kind]}"/>')
        for key, value in obj.settings:
            lines.append(f'  <metadata type="object" key={quoteattr(key)} value={quoteattr(value)}/>')
        for part, (first, last) in zip(obj.volumes, ranges, strict=True):
            lines.append(f'  <volume firstid="{first}" lastid="{last}">')
            lines.append(f'   <metadata type="volume" key="name" value={quoteattr(part.name)}/>')
            lines.append('   <metadata type="volume" key="volume_type" value="ModelPart"/>')
            lines.append(f'   <metadata type="volume" key="extruder" value="{extruders[part.kind]}"/>')
            lines.append("  </volume>")
        lines.append(" </object>")
    lines.append("</config>")
    return "\n".join(lines) + "\n"


def project_3mf(project: PrintProject) -> bytes:
    """A 3MF (millimetres) of a :class:`~fabkit.generators.prints.PrintProject` that lib3mf reads
    strictly: one base-material group, one mesh object per print object (its volumes' triangles
    one after another, per-triangle materials where they differ), one build item per copy, UUIDs
    from what each thing is (:func:`stable_uuid`). A ``slicer`` project also carries the metadata
    PrusaSlicer reads (module docstring), so that it loads as it is; a plain one is the 3MF core
    alone, each build item a translation."""
    import lib3mf

    metadata = project.metadata
    extruders = dict(EXTRUDERS if project.extruders is None else project.extruders)
    wrapper = lib3mf_wrapper()
    model = wrapper.CreateModel()
    model.SetUnit(lib3mf.ModelUnit.MilliMeter)
    group = model.AddBaseMaterialGroup()
    index = {}
    for kind in sorted({v.kind for o in project.objects for v in o.volumes}):
        r, g, b, a = MATERIAL_RGBA.get(kind, (128, 128, 128, 255))
        index[kind] = group.AddMaterial(project.materials[kind], wrapper.RGBAToColor(r, g, b, a))
    meta = model.GetMetaDataGroup()  # the core 3MF names first, then fabkit's provenance
    meta.AddMetaData("", "Title", metadata.get("title", ""), "string", False)
    meta.AddMetaData("", "Designer", "fabkit", "string", False)
    meta.AddMetaData("", "Application", f"fabkit {metadata.get('fabkit_version', '')}", "string", False)
    if project.slicer:
        meta.AddMetaData(SLIC3R_NAMESPACE, "Version3mf", "1", "string", False)
    for key, value in sorted(metadata.items()):
        meta.AddMetaData(FABKIT_NAMESPACE, key, str(value), "string", False)
    resource = group.GetResourceID()
    model.SetBuildUUID(stable_uuid(metadata, "build"))
    meshes = {}
    ranges_of = {}
    for obj in project.objects:
        vertices, faces, ranges = _concatenate(obj.volumes)
        mesh = model.AddMeshObject()
        mesh.SetName(obj.name)
        mesh.SetUUID(stable_uuid(metadata, "object", obj.name))
        if len({v.kind for v in obj.volumes}) == 1:
            set_mesh(mesh, vertices, faces)
        else:
            # the packed records (ResourceID, PropertyIDs[3]), one a triangle
            props = np.zeros((len(faces), 4), dtype=np.uint32)
            props[:, 0] = resource
            for part, (first, last) in zip(obj.volumes, ranges, strict=True):
                props[first : last + 1, 1:] = index[part.kind]
            set_mesh(mesh, vertices, faces, props)
        mesh.SetObjectLevelProperty(resource, index[obj.volumes[0].kind])
        meshes[obj.name], ranges_of[obj.name] = mesh, ranges
    copies: dict[str, int] = {}
    for k, (name, placement) in enumerate(project.items):
        if project.slicer:  # PrusaSlicer's instances: named by their object and copy
            transform = lib3mf.Transform()
            for i, row in enumerate(placement.matrix()):
                for j, v in enumerate(row):
                    transform.Fields[i][j] = float(v)
            uuid_path: tuple[str, ...] = ("item", name, str(copies.get(name, 0)))
        else:
            transform = (
                wrapper.GetIdentityTransform()
                if placement == Placement()
                else wrapper.GetTranslationTransform(float(placement.x), float(placement.y), 0.0)
            )
            uuid_path = ("item", str(k))
        copies[name] = copies.get(name, 0) + 1
        model.AddBuildItem(meshes[name], transform).SetUUID(stable_uuid(metadata, *uuid_path))
    if not project.slicer:
        return bytes(model.QueryWriter("3mf").WriteToBuffer())
    written = [
        (meshes[o.name].GetModelResourceID(), o, ranges_of[o.name], copies.get(o.name, 0))
        for o in project.objects
    ]
    config = model.AddAttachment(
        f"/{PRUSA_MODEL_CONFIG}", "http://schemas.slic3r.org/3mf/2017/06/model-config"
    )
    config.ReadFromBuffer(bytearray(model_config(written, extruders).encode()))
    if project.print_config is not None:
        settings = model.AddAttachment(
            f"/{PRUSA_PRINT_CONFIG}", "http://schemas.slic3r.org/3mf/2017/06/print-config"
        )
        settings.ReadFromBuffer(bytearray(project.print_config.encode()))
    model.AddCustomContentType("config", "text/plain")
    writer = model.QueryWriter("3mf")
    return _prusa_prefix(bytes(writer.WriteToBuffer()))


def stable_uuid(metadata: dict[str, str], *path: str) -> str:
    """A UUID for a 3MF build, object or item from what it is (the file's provenance and the
    object's name and placement), where lib3mf would draw a random one: the same design gives
    the same file."""
    import uuid

    key = "/".join([metadata.get("params_sha256", ""), metadata.get("title", ""), *path])
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"urn:fabkit:3mf:{key}"))


def _prusa_prefix(data: bytes) -> bytes:
    """Give the Slic3r namespace the prefix PrusaSlicer matches literally (``slic3rpe:``).

    PrusaSlicer's reader compares metadata names as strings, so the namespace prefix that lib3mf
    chooses must read ``slic3rpe``; the XML means the same either way."""
    src = zipfile.ZipFile(io.BytesIO(data))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            body = src.read(info.filename)
            if info.filename.endswith(".model"):
                text = body.decode("utf-8")
                prefix = _prefix_of(text, SLIC3R_NAMESPACE)
                if prefix and prefix != "slic3rpe":
                    text = text.replace(f'xmlns:{prefix}="', 'xmlns:slic3rpe="')
                    text = text.replace(f'"{prefix}:', '"slic3rpe:')
                    text = text.replace(f" {prefix}:", " slic3rpe:")
                body = text.encode("utf-8")
            zi = zipfile.ZipInfo(info.filename, date_time=(1980, 1, 1, 0, 0, 0))
            zi.compress_type = zipfile.ZIP_DEFLATED
            dst.writestr(zi, body)
    return out.getvalue()


def _prefix_of(text: str, namespace: str) -> str | None:
    import re

    m = re.search(r'xmlns:([A-Za-z_][\w.-]*)="' + re.escape(namespace) + '"', text)
    return m.group(1) if m else None
