"""Solids to STEP, 3MF and STL bytes.

3MF is written with lib3mf (the 3MF Consortium's library), not cadquery's exporter, whose files the
reference reader rejects (a missing content type, object id 0, vertices not shared between faces).
Meshes come from OCCT's tessellation, welded with trimesh so that neighbouring faces share their
vertices, and checked watertight and outward-oriented before they are written.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from typing import Any

import numpy as np

from fabkit.exporters.threemf import lib3mf_wrapper, set_mesh, stable_uuid
from fabkit.generators.mesh import Mesh
from fabkit.generators.style import MATERIAL_RGBA


def step_bytes(shapes: list, names: list[str]) -> bytes:
    """One STEP file (AP214) holding the given solids (an assembly when there are several)."""
    import cadquery as cq

    if len(shapes) > 1:
        return step_assembly_bytes(
            "assembly", [StepComponent(name, shape) for shape, name in zip(shapes, names, strict=True)]
        )
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name

    # one product named after the part, through the XCAF writer (OCCT's plain writer names it
    # after its translator and a count of the shapes this process wrote before)
    doc, tool = _xcaf_document()
    label = tool.AddShape(cq.Shape.cast(shapes[0].wrapped).wrapped, False)
    TDataStd_Name.Set_s(label, TCollection_ExtendedString(names[0]))
    return _step_of(doc, names[0], colours=False)


def _xcaf_document() -> tuple[Any, Any]:
    """An empty XCAF document and its shape tool (names set by fabkit, not made up by OCCT)."""
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFApp import XCAFApp_Application
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    doc = TDocStd_Document(TCollection_ExtendedString("XmlXCAF"))
    XCAFApp_Application.GetApplication_s().InitDocument(doc)
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    tool.SetAutoNaming_s(False)
    return doc, tool


def _step_of(doc: Any, name: str, colours: bool) -> bytes:
    """An XCAF document as AP214 STEP bytes, with cadquery's ``exportStep`` settings (pcurves,
    precision mode 0, millimetres), its labels' names and, with ``colours``, its colour and
    layer attributes (an assembly's, as cadquery's ``Assembly.export`` writes them)."""
    from OCP.Interface import Interface_Static
    from OCP.STEPCAFControl import STEPCAFControl_Writer
    from OCP.STEPControl import STEPControl_StepModelType
    from OCP.XSControl import XSControl_WorkSession

    writer = STEPCAFControl_Writer(XSControl_WorkSession(), False)
    if colours:
        writer.SetColorMode(True)
        writer.SetLayerMode(True)
    writer.SetNameMode(True)
    Interface_Static.SetIVal_s("write.surfacecurve.mode", 1)
    Interface_Static.SetIVal_s("write.precision.mode", 0)
    Interface_Static.SetCVal_s("xstep.cascade.unit", "MM")
    Interface_Static.SetCVal_s("write.step.unit", "MM")
    writer.Transfer(doc, STEPControl_StepModelType.STEPControl_AsIs)
    return _written(writer, writer.ChangeWriter().Model(), name)


def step_timestamp() -> str:
    """The time stamp a STEP header carries: ``SOURCE_DATE_EPOCH`` (the reproducible-builds
    convention) when set, else the epoch itself. A bundle is a function of its parameters and
    fabkit's version (its manifest records no time): the same design gives the same bytes."""
    import datetime

    epoch = int(os.environ.get("SOURCE_DATE_EPOCH", "0") or 0)
    return datetime.datetime.fromtimestamp(epoch, datetime.UTC).strftime("%Y-%m-%dT%H:%M:%S")


def _written(writer: Any, model: Any, name: str) -> bytes:
    """Write a transferred STEP model with a reproducible header (:func:`step_timestamp`, the
    file named after its content) and return the bytes. OCCT numbers the assembly usages
    (NEXT_ASSEMBLY_USAGE_OCCURRENCE ids) on from the ones this process wrote before; they are
    renumbered from 1 in the order they are written (an id only has to be unique in its file)."""
    from OCP.APIHeaderSection import APIHeaderSection_MakeHeader
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.StepRepr import StepRepr_NextAssemblyUsageOccurrence
    from OCP.TCollection import TCollection_HAsciiString

    usages = (model.Value(i) for i in range(1, model.NbEntities() + 1))
    for k, usage in enumerate(u for u in usages if isinstance(u, StepRepr_NextAssemblyUsageOccurrence)):
        usage.SetId(TCollection_HAsciiString(str(k + 1)))
    header = APIHeaderSection_MakeHeader(model)
    header.SetName(TCollection_HAsciiString(name))
    header.SetTimeStamp(TCollection_HAsciiString(step_timestamp()))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "model.step")
        if writer.Write(path) != IFSelect_RetDone:
            raise OSError(f"OCCT could not write the STEP file {name}")
        with open(path, "rb") as fh:
            return fh.read()


@dataclass(frozen=True)
class StepComponent:
    """One named component of a STEP assembly.

    ``shape`` is a cadquery shape in the assembly's frame. Components with the same ``product``
    are one solid translated: each is ``offset`` (mm) from the product's frame, so that the file
    holds the solid once and places it again. Without ``product`` the component is a product of its
    own. With ``bodies`` it is a sub-assembly of them: ``shape`` is the compound of the bodies'
    shapes, located (``Shape.moved``) where the sub-assembly goes."""

    name: str
    shape: Any
    product: str = ""
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    bodies: tuple[StepComponent, ...] = ()


def step_assembly_bytes(name: str, components: list[StepComponent]) -> bytes:
    """An AP214 STEP assembly (OCCT's XCAF writer, as cadquery's ``Assembly.export``) named
    ``name``, one named component (a NEXT_ASSEMBLY_USAGE_OCCURRENCE) each.

    Each product's solid is written once, in its own frame, and every component is an instance of
    it placed by a location, as CAD tools write repeated parts: a reader (OCCT's XCAF reader, which
    FreeCAD uses) finds every component under its name at its place. PrusaSlicer names the volumes
    it imports after their product (``disc``), not the instance (``disc-03``)."""
    from OCP.BRep import BRep_Tool
    from OCP.gp import gp_Trsf, gp_Vec
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name
    from OCP.TDF import TDF_Label
    from OCP.TopAbs import TopAbs_VERTEX
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopLoc import TopLoc_Location
    from OCP.TopoDS import TopoDS, TopoDS_Iterator

    doc, tool = _xcaf_document()
    products: dict[str, tuple[TDF_Label, Any, tuple[float, float, float]]] = {}

    def named(label: TDF_Label, text: str) -> TDF_Label:
        TDataStd_Name.Set_s(label, TCollection_ExtendedString(text))
        return label

    def first_point(shape: Any) -> Any:
        return BRep_Tool.Pnt_s(TopoDS.Vertex_s(TopExp_Explorer(shape, TopAbs_VERTEX).Current()))

    def placed(component: StepComponent) -> tuple[TDF_Label, Any]:
        """The product of a solid and where this component puts it."""
        wrapped = component.shape.wrapped
        key = component.product or component.name
        if key not in products:  # the solid in its own frame, placed by its location
            label = named(tool.NewShape(), key)
            tool.SetShape(label, wrapped.Located(TopLoc_Location()))
            products[key] = (label, wrapped.Location(), component.offset)
        label, first, offset = products[key]
        shift = gp_Trsf()
        shift.SetTranslation(gp_Vec(*(a - b for a, b in zip(component.offset, offset, strict=True))))
        return label, TopLoc_Location(shift).Multiplied(first)

    def add(parent: TDF_Label, component: StepComponent) -> None:
        if component.bodies:
            target = named(tool.NewShape(), component.product or component.name)
            for body in component.bodies:
                add(target, body)
            loc = component.shape.wrapped.Location()
            children = TopoDS_Iterator(component.shape.wrapped, True, True)
            body = component.bodies[0].shape.wrapped
            if not children.More() or (
                first_point(children.Value()).Distance(first_point(body).Transformed(loc.Transformation()))
                > 1e-6
            ):
                raise ValueError(f"{component.name}: its shape is not its bodies' compound, located")
        else:
            target, loc = placed(component)
        named(tool.AddComponent(parent, target, loc), component.name)

    root = named(tool.NewShape(), name)
    for component in components:
        add(root, component)
    tool.UpdateAssemblies()
    return _step_of(doc, name, colours=True)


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

    wrapper = lib3mf_wrapper()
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
    model.SetBuildUUID(stable_uuid(metadata, "build"))
    objects = {}
    for name, kind, mesh in bodies:
        obj = model.AddMeshObject()
        obj.SetName(name)
        obj.SetUUID(stable_uuid(metadata, "object", name))
        set_mesh(obj, mesh.vertices, mesh.faces)
        obj.SetObjectLevelProperty(group.GetUniqueResourceID(), index[kind])
        objects[name] = obj
    for k, (name, x, y) in enumerate(items):
        transform = (
            wrapper.GetIdentityTransform()
            if x == 0 and y == 0
            else wrapper.GetTranslationTransform(float(x), float(y), 0.0)
        )
        model.AddBuildItem(objects[name], transform).SetUUID(stable_uuid(metadata, "item", str(k)))
    return bytes(model.QueryWriter("3mf").WriteToBuffer())
