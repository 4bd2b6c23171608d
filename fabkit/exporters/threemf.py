"""Print objects to 3MF bytes that PrusaSlicer loads as they are.

The 3MF core is written with lib3mf (the 3MF Consortium's library) and stays valid for its strict
reader: millimetres, one base-material group, a manifold, oriented mesh per object, one build item
per copy. PrusaSlicer ignores 3MF base materials and treats every build item of a foreign file as
a separate body, so the package also carries the project metadata PrusaSlicer reads:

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
import math
import zipfile
from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

import numpy as np

from fabkit.generators.mesh import Mesh, MeshError, joined
from fabkit.generators.style import MATERIAL_RGBA

SLIC3R_NAMESPACE = "http://schemas.slic3r.org/3mf/2017/06"
PRUSA_MODEL_CONFIG = "Metadata/Slic3r_PE_model.config"
PRUSA_PRINT_CONFIG = "Metadata/Slic3r_PE.config"
FABKIT_NAMESPACE = "http://fabkit.invalid/3mf"
EXTRUDERS = {"rigid": 1, "flexible": 2}
"""Extruder of each material kind (PrusaSlicer numbers extruders from 1)."""


@dataclass(frozen=True)
class Part:
    """One body of a print object: its name, material kind (rigid, flexible) and mesh (mm)."""

    name: str
    kind: str
    mesh: Mesh


@dataclass(frozen=True)
class Placement:
    """Where a copy of an object goes on the bed: a turn about z (deg), then a shift (mm)."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    angle: float = 0.0

    def matrix(self) -> np.ndarray:
        """The 4 x 3 affine matrix of 3MF (rows: x, y, z axes, translation)."""
        c, s = math.cos(math.radians(self.angle)), math.sin(math.radians(self.angle))
        return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0], [self.x, self.y, self.z]])


@dataclass(frozen=True)
class PrintObject:
    """One object the slicer sees: one or more parts, and one placement per copy."""

    name: str
    parts: tuple[Part, ...]
    placements: tuple[Placement, ...] = field(default=(Placement(),))
    settings: tuple[tuple[str, str], ...] = ()
    """PrusaSlicer settings of this object alone (object metadata), e.g. its support."""


def _concatenate(parts: tuple[Part, ...]) -> tuple[np.ndarray, np.ndarray, list[tuple[int, int]]]:
    """Vertices (n, 3), triangles (m, 3) and each part's inclusive triangle range."""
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
    objects: list[tuple[int, PrintObject, list[tuple[int, int]]]], extruders: dict[str, int]
) -> str:
    """The text of Metadata/Slic3r_PE_model.config for (3MF object id, object, triangle ranges)."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<config>"]
    for oid, obj, ranges in objects:
        lines.append(f' <object id="{oid}" instances_count="{len(obj.placements)}">')
        lines.append(f'  <metadata type="object" key="name" value={quoteattr(obj.name)}/>')
        lines.append(f'  <metadata type="object" key="extruder" value="{extruders[obj.parts[0].kind]}"/>')
        for key, value in obj.settings:
            lines.append(f'  <metadata type="object" key={quoteattr(key)} value={quoteattr(value)}/>')
        for part, (first, last) in zip(obj.parts, ranges, strict=True):
            lines.append(f'  <volume firstid="{first}" lastid="{last}">')
            lines.append(f'   <metadata type="volume" key="name" value={quoteattr(part.name)}/>')
            lines.append('   <metadata type="volume" key="volume_type" value="ModelPart"/>')
            lines.append(f'   <metadata type="volume" key="extruder" value="{extruders[part.kind]}"/>')
            lines.append("  </volume>")
        lines.append(" </object>")
    lines.append("</config>")
    return "\n".join(lines) + "\n"


def project_bytes(
    objects: list[PrintObject],
    materials: dict[str, str],
    metadata: dict[str, str],
    extruders: dict[str, int] | None = None,
    print_config: str | None = None,
) -> bytes:
    """A 3MF project (millimetres) that lib3mf reads strictly and PrusaSlicer loads as it is.

    Parameters
    ----------
    objects : the print objects; each becomes one mesh object (its parts' triangles one after
        another) with one build item per placement.
    materials : material kind (rigid, flexible) -> material name, for the base-material group.
    metadata : provenance written as 3MF metadata (fabkit namespace), ``title`` also as Title.
    extruders : material kind -> PrusaSlicer extruder (default rigid 1, flexible 2).
    print_config : optional PrusaSlicer configuration text stored as Metadata/Slic3r_PE.config.
    """
    import lib3mf

    extruders = dict(EXTRUDERS if extruders is None else extruders)
    wrapper = lib3mf_wrapper()
    model = wrapper.CreateModel()
    model.SetUnit(lib3mf.ModelUnit.MilliMeter)
    group = model.AddBaseMaterialGroup()
    index = {}
    kinds = sorted({p.kind for o in objects for p in o.parts})
    for kind in kinds:
        r, g, b, a = MATERIAL_RGBA.get(kind, (128, 128, 128, 255))
        index[kind] = group.AddMaterial(materials[kind], wrapper.RGBAToColor(r, g, b, a))
    meta = model.GetMetaDataGroup()
    meta.AddMetaData("", "Title", metadata.get("title", ""), "string", False)
    meta.AddMetaData("", "Designer", "fabkit", "string", False)
    meta.AddMetaData("", "Application", f"fabkit {metadata.get('fabkit_version', '')}", "string", False)
    meta.AddMetaData(SLIC3R_NAMESPACE, "Version3mf", "1", "string", False)
    for key, value in sorted(metadata.items()):
        meta.AddMetaData(FABKIT_NAMESPACE, key, str(value), "string", False)
    written = []
    resource = group.GetResourceID()
    model.SetBuildUUID(stable_uuid(metadata, "build"))
    for obj in objects:
        vertices, faces, ranges = _concatenate(obj.parts)
        mesh = model.AddMeshObject()
        mesh.SetName(obj.name)
        mesh.SetUUID(stable_uuid(metadata, "object", obj.name))
        if len({p.kind for p in obj.parts}) == 1:
            set_mesh(mesh, vertices, faces)
        else:
            # the packed records (ResourceID, PropertyIDs[3]), one a triangle
            props = np.zeros((len(faces), 4), dtype=np.uint32)
            props[:, 0] = resource
            for part, (first, last) in zip(obj.parts, ranges, strict=True):
                props[first : last + 1, 1:] = index[part.kind]
            set_mesh(mesh, vertices, faces, props)
        mesh.SetObjectLevelProperty(resource, index[obj.parts[0].kind])
        for k, placement in enumerate(obj.placements):
            transform = lib3mf.Transform()
            for i, row in enumerate(placement.matrix()):
                for j, v in enumerate(row):
                    transform.Fields[i][j] = float(v)
            model.AddBuildItem(mesh, transform).SetUUID(stable_uuid(metadata, "item", obj.name, str(k)))
        written.append((mesh.GetModelResourceID(), obj, ranges))
    config = model.AddAttachment(
        f"/{PRUSA_MODEL_CONFIG}", "http://schemas.slic3r.org/3mf/2017/06/model-config"
    )
    config.ReadFromBuffer(bytearray(model_config(written, extruders).encode()))
    if print_config is not None:
        settings = model.AddAttachment(
            f"/{PRUSA_PRINT_CONFIG}", "http://schemas.slic3r.org/3mf/2017/06/print-config"
        )
        settings.ReadFromBuffer(bytearray(print_config.encode()))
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


def assembly_object(assembly, meshes: dict[str, Mesh] | None = None) -> PrintObject:
    """The pre-assembled spine (a :class:`fabkit.generators.parts.Assembly`) as one print object
    made of its bodies, rigid on extruder 1 and flexible on extruder 2.

    ``meshes`` (body name -> mesh) reuses meshes already made; missing ones are tessellated."""
    from fabkit.generators.mesh import mesh_of

    meshes = meshes or {}
    parts = tuple(Part(b.name, b.material, meshes.get(b.name) or mesh_of(b.solid)) for b in assembly.bodies)
    return PrintObject(assembly.name, parts, settings=ASSEMBLY_SUPPORT)


ASSEMBLY_SUPPORT: tuple[tuple[str, str], ...] = (
    ("support_material", "1"),
    ("support_material_auto", "1"),
    ("support_material_threshold", "45"),
    ("support_material_extruder", "0"),
    ("support_material_interface_extruder", "0"),
)
"""The pre-assembled spine stands on its end support and every disc overhangs its gap: the object
turns on PrusaSlicer's support under overhangs steeper than 45 deg, breakaway, printed by the
extruder of the layer (0: PrusaSlicer's wipe tower allows non-soluble support only without a tool
change); a soluble support needs a third extruder."""


def spine_assembly_3mf(
    assembly, materials: dict[str, str], metadata: dict[str, str], meshes: dict[str, Mesh] | None = None
) -> bytes:
    """``print/spine-assembly.3mf``: one object of parts that PrusaSlicer slices at full height
    with two filaments (profile ``assembly.ini``)."""
    return project_bytes([assembly_object(assembly, meshes)], materials, metadata)


PART_SUPPORT: tuple[tuple[str, str], ...] = (
    ("support_material", "1"),
    ("support_material_auto", "1"),
    ("support_material_threshold", "45"),
)
"""The settings of a plate's object that needs support (its print list says so): PrusaSlicer
generates it under overhangs steeper than 45 deg, as fabkit counts it."""


def plate_3mf(
    plate,
    meshes: dict[str, tuple[str, Mesh]],
    materials: dict[str, str],
    metadata: dict[str, str],
    settings: dict[str, tuple[tuple[str, str], ...]] | None = None,
) -> bytes:
    """One print plate (:class:`fabkit.generators.plates.Plate`) as a 3MF: one object per part,
    one build item (PrusaSlicer: one instance) per copy at its place on the bed, all on extruder
    1 (a plate holds one material; load ``rigid.ini`` or ``flexible.ini``).

    ``meshes``: part name -> (material kind, mesh in print orientation); ``settings``: part
    name -> PrusaSlicer settings of its object (e.g. :data:`PART_SUPPORT`)."""
    settings = settings or {}
    placements: dict[str, list[Placement]] = {}
    for item in plate.items:
        placements.setdefault(item.part, []).append(Placement(item.dx, item.dy, 0.0, item.angle))
    objects = [
        PrintObject(
            name, (Part(name, meshes[name][0], meshes[name][1]),), tuple(places), settings.get(name, ())
        )
        for name, places in placements.items()
    ]
    kinds = {meshes[name][0] for name in placements}
    return project_bytes(objects, materials, metadata, extruders={k: 1 for k in kinds})
