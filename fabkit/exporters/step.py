"""Solids to STEP bytes (AP214, OCCT's XCAF writer, as cadquery's exporters): one named solid, or
an assembly whose components carry the solids' names, repeated bodies written once and placed as
instances (:class:`~fabkit.generators.solids.SolidModel`). The header is reproducible
(:func:`step_timestamp`)."""

from __future__ import annotations

import os
import tempfile
from typing import Any

from fabkit.generators.solids import Component, SolidModel


def step_bytes(model: SolidModel) -> bytes:
    """A :class:`~fabkit.generators.solids.SolidModel` as one AP214 STEP file: its one solid as a
    product named after it, or the assembly of its components (:func:`step_assembly_bytes`)."""
    if model.assembly:
        return step_assembly_bytes(model.name, list(model.components))
    return solid_step_bytes(model.name, model.components[0].shape)


def solid_step_bytes(name: str, shape: Any) -> bytes:
    """One solid as a STEP file (AP214) whose one product is named ``name``."""
    import cadquery as cq
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name

    # one product named after the part, through the XCAF writer (OCCT's plain writer names it
    # after its translator and a count of the shapes this process wrote before)
    doc, tool = _xcaf_document()
    label = tool.AddShape(cq.Shape.cast(shape.wrapped).wrapped, False)
    TDataStd_Name.Set_s(label, TCollection_ExtendedString(name))
    return _step_of(doc, name, colours=False)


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


def step_assembly_bytes(name: str, components: list[Component]) -> bytes:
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

    def placed(component: Component) -> tuple[TDF_Label, Any]:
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

    def add(parent: TDF_Label, component: Component) -> None:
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
