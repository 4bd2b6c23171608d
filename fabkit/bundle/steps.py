"""Every step of a build, in pipeline order: what it needs, what it makes, which files it writes.

The link's steps, and the steps that are the same in the builds of several kinds of design,
declared once for all of them (``kind=KINDS``: the rule report, the parameter file, the parts'
meshes, the plates' files and figures, ``bom.csv``); the continuum robot's and the robot's own
steps are in :mod:`fabkit.bundle.continuum_steps` and :mod:`fabkit.bundle.robot_steps`.

Generators make neutral artefacts (drawings, solids, meshes, scenes, documents, tables); file steps
hand one artefact at a time to an exporter and name the file. Heavy libraries are imported inside
the steps, so importing this module costs nothing.
"""

from __future__ import annotations

import json
from typing import Any

from fabkit.bundle.graph import KINDS, step
from fabkit.bundle.writer import Product, Provenance
from fabkit.checks import Report
from fabkit.derived import Derived
from fabkit.params.continuum import ContinuumDesign
from fabkit.params.model import LinkDesign

PRINTED_KINDS = ("link", "continuum")
"""The kinds of design whose parts are printed on plates fabkit packs, slices and counts the same
way (:func:`plate_projects`); the robot's plates are projects of bodies (its ``plate-files``)."""


def sheet_stems(kind: str, count: int) -> list[str]:
    """File stems of a kind of laser sheet: flap sheets always numbered (flap-sheet-01, ...);
    membranes numbered only when there is more than one sheet."""
    if kind == "membranes" and count == 1:
        return ["membranes"]
    return [f"{kind}-{n:02d}" for n in range(1, count + 1)]


# --- core ---------------------------------------------------------------------------------------


@step("drc", "core", needs=("report", "source"), kind=KINDS)
def drc(report: Report, source: str) -> list[Product]:
    from fabkit.checks.formats import report_json

    return [Product("drc", "drc.json", report_json(report, source).encode())]


@step("parameters", "core", needs=("design",), kind=PRINTED_KINDS)
def parameters(design: LinkDesign | ContinuumDesign) -> list[Product]:
    """The resolved parameter file (a robot file is no parameter file: the robot has none)."""
    from fabkit.params.document import parameter_file

    return [Product("parameters", "parameters.toml", parameter_file(design).encode())]


@step("link-geometry", "core", needs=("design", "derived"))
def link_geometry(design: LinkDesign, derived: Derived) -> list[Product]:
    from fabkit.kinematics.link import LinkGeometry

    geometry = LinkGeometry.from_design(design.meta.name, design.flaps.diameter, derived.as_dict())
    return [Product("link-geometry", "link-geometry.json", geometry.to_json().encode())]


# --- laser --------------------------------------------------------------------------------------


@step("place-pieces", "laser", needs=("design", "derived"), makes=("placed_pieces",), cost=0.26)
def place_pieces(design: LinkDesign, derived: Derived) -> tuple[Any]:
    from fabkit.generators.laser import place_pieces as place

    return (place(design, derived),)


@step(
    "flap-sheets", "laser", needs=("design", "derived", "provenance", "placed_pieces"), makes=("flap_sheets",)
)
def flap_sheets(
    design: LinkDesign, derived: Derived, provenance: Provenance, placed_pieces: list
) -> tuple[Any]:
    from fabkit.generators.laser import flap_sheets as make

    drawings = make(design, derived, provenance.fields(), placed_pieces)
    for n, drawing in enumerate(drawings, start=1):
        drawing.metadata["sheet"] = str(n)
    return (drawings,)


@step("membrane-sheets", "laser", needs=("design", "derived", "provenance"), makes=("membrane_sheets",))
def membrane_sheets(design: LinkDesign, derived: Derived, provenance: Provenance) -> tuple[Any]:
    from fabkit.generators.laser import membrane_sheets as make

    return (make(design, derived, provenance.fields()),)


@step("passive-sheets", "laser", needs=("design", "derived", "provenance"), makes=("passive_sheets",))
def passive_sheets(design: LinkDesign, derived: Derived, provenance: Provenance) -> tuple[Any]:
    from fabkit.generators.laser import passive_sheets as make

    return (make(design, derived, provenance.fields()),)


@step("sewing-guide", "laser", needs=("design", "derived", "provenance"), makes=("sewing",))
def sewing_guide(design: LinkDesign, derived: Derived, provenance: Provenance) -> tuple[Any]:
    from fabkit.generators.sewing import sewing_guide as make

    return (make(design, derived, provenance.fields()),)


def _laser_files(role: str, kind: str, drawings: list) -> list[Product]:
    """Each laser sheet as DXF (for the cutter) and SVG (to look at)."""
    from fabkit.exporters import export

    products = []
    for stem, drawing in zip(sheet_stems(kind, len(drawings)), drawings, strict=True):
        products += [
            Product(role, f"laser/{stem}.dxf", export(drawing, "dxf")),
            Product(role, f"laser/{stem}.svg", export(drawing, "svg")),
        ]
    return products


@step("flap-sheet-files", "laser", needs=("flap_sheets",), cost=0.23)
def flap_sheet_files(flap_sheets: list) -> list[Product]:
    return _laser_files("flap-sheet", "flap-sheet", flap_sheets)


@step("membrane-files", "laser", needs=("membrane_sheets",))
def membrane_files(membrane_sheets: list) -> list[Product]:
    return _laser_files("membrane", "membranes", membrane_sheets)


@step("passive-files", "laser", needs=("passive_sheets",))
def passive_files(passive_sheets: list) -> list[Product]:
    return _laser_files("passive-layers", "passive-layers", passive_sheets)


@step("sewing-route-files", "laser", needs=("design", "provenance", "sewing"), cost=0.25)
def sewing_route_files(design: LinkDesign, provenance: Provenance, sewing: Any) -> list[Product]:
    from fabkit.exporters import export

    title = f"fabkit sewing route: {design.meta.name}"
    return [
        Product("sewing-route", "guides/sewing-route.svg", export(sewing.drawing, "svg")),
        Product(
            "sewing-route",
            "guides/sewing-route.pdf",
            export(sewing, "pdf", paper=design.documents.paper, metadata=provenance.fields(), title=title),
        ),
    ]


# --- print --------------------------------------------------------------------------------------


@step("spine-parts", "print", needs=("design", "derived"), makes=("spine_parts",), heavy=True, cost=0.32)
def spine_parts(design: LinkDesign, derived: Derived) -> tuple[Any]:
    from fabkit.generators.parts import spine_parts as make

    return (make(design, derived),)


@step("terminations", "print", needs=("design", "derived"), makes=("terminations",), heavy=True, cost=0.31)
def terminations(design: LinkDesign, derived: Derived) -> tuple[Any]:
    from fabkit.generators.parts import terminations as make

    return (make(design, derived),)


@step("parts", "print", needs=("spine_parts", "terminations"), makes=("parts",), heavy=True)
def parts(spine_parts: list, terminations: list) -> tuple[Any]:
    """The parts printed apart, in one list (:func:`fabkit.generators.parts.printable_parts`'s
    order): the spine's and the terminations are made by two steps, side by side."""
    return ([*spine_parts, *terminations],)


@step("spine-assembly", "print", needs=("design",), makes=("assembly",), heavy=True, cost=0.32)
def spine_assembly(design: LinkDesign) -> tuple[Any]:
    from fabkit.generators.parts import spine_assembly as make

    return (make(design),)


@step("part-meshes", "print", needs=("parts",), makes=("part_meshes",), heavy=True, kind=KINDS)
def part_meshes(parts: list) -> tuple[Any]:
    """Every part's printed mesh: the one made with the part (a link's part: its support's), else
    made now."""
    from fabkit.generators.mesh import mesh_of

    return ({p.name: p.mesh if p.mesh is not None else mesh_of(p.solid) for p in parts},)


def part_estimates(design: LinkDesign | ContinuumDesign, parts: list, meshes: dict) -> tuple[Any]:
    """The print model (:func:`fabkit.generators.plates.print_estimates`) on ``parts`` of a link
    or a continuum robot, each as its mesh in ``meshes`` lies on the bed, at the [printer]
    settings: the step's artefact ``(estimates,)``."""
    from fabkit.generators.plates import print_estimates as make

    return (
        make(
            design,
            {p.name: (p.material, p.count, meshes[p.name]) for p in parts},
            {p.name for p in parts if p.support.needed},  # the plates turn support on for these
        ),
    )


@step(
    "spine-estimates",
    "print",
    needs=("design", "spine_parts", "part_meshes"),
    makes=("spine_estimates",),
    heavy=True,
    cost=0.23,
)
def spine_estimates(design: LinkDesign, spine_parts: list, part_meshes: dict) -> tuple[Any]:
    """The print model on the spine's parts (beside the terminations': two steps)."""
    return part_estimates(design, spine_parts, part_meshes)


@step(
    "termination-estimates",
    "print",
    needs=("design", "terminations", "part_meshes"),
    makes=("termination_estimates",),
    heavy=True,
    cost=0.42,
)
def termination_estimates(design: LinkDesign, terminations: list, part_meshes: dict) -> tuple[Any]:
    """The print model on the terminations."""
    return part_estimates(design, terminations, part_meshes)


@step(
    "print-estimates",
    "print",
    needs=("spine_estimates", "termination_estimates"),
    makes=("print_estimates",),
    heavy=True,
)
def print_estimates(spine_estimates: list, termination_estimates: list) -> tuple[Any]:
    """Filament and time of every part from the print model at the [printer] settings, in the
    parts' order."""
    return ([*spine_estimates, *termination_estimates],)


@step("assembly-meshes", "print", needs=("assembly",), makes=("assembly_meshes",), heavy=True)
def assembly_meshes(assembly: Any) -> tuple[Any]:
    from fabkit.generators.parts import assembly_meshes as make

    return (make(assembly),)


@step(
    "print-report",
    "print",
    needs=("design", "derived", "parts", "assembly", "assembly_meshes", "print_estimates"),
    optional=("plates",),
    makes=("print_report",),
    heavy=True,
    cost=0.2,
)
def print_report(
    design: LinkDesign,
    derived: Derived,
    parts: list,
    assembly: Any,
    assembly_meshes: dict,
    print_estimates: list,
    plates: list | None,
) -> tuple[Any]:
    """The print report: parts, support (the print model's: ``print_estimates``), the standing
    spine and, when there are plates, each plate's support."""
    from fabkit.generators.print_report import print_report as make

    return (make(design, derived, parts, assembly, print_estimates, plates, assembly_meshes),)


@step("part-files", "print", needs=("design", "provenance", "parts", "part_meshes"), heavy=True, cost=0.16)
def part_files(design: LinkDesign, provenance: Provenance, parts: list, part_meshes: dict) -> list[Product]:
    from fabkit.exporters import export
    from fabkit.generators.print_report import material_names
    from fabkit.generators.prints import part_project
    from fabkit.generators.solids import SolidModel

    materials = material_names(design)
    products = []
    for part in parts:
        mesh = part_meshes[part.name]
        meta = provenance.fields(title=part.name, material=materials[part.material])
        stem = f"print/{part.name}"
        project = part_project(part.name, part.material, mesh, materials, meta)
        products += [
            Product(part.role, f"{stem}.step", export(SolidModel.solid(part.name, part.solid), "step")),
            Product(part.role, f"{stem}.3mf", export(project, "3mf")),
            Product(part.role, f"{stem}.stl", export(mesh, "stl")),
        ]
    return products


@step(
    "assembly-3mf",
    "print",
    needs=("design", "derived", "provenance", "assembly", "assembly_meshes"),
    cost=0.12,
)
def assembly_3mf(
    design: LinkDesign, derived: Derived, provenance: Provenance, assembly: Any, assembly_meshes: dict
) -> list[Product]:
    """One object made of parts, rigid on extruder 1 and flexible on extruder 2 (PrusaSlicer's
    project metadata), so that it loads as one object and slices at full height; written only
    when it fits under the printer (PR305), else the spine is printed as its plates."""
    from fabkit.checks.rules.printer import spine_assembly_fits
    from fabkit.exporters import export

    if not spine_assembly_fits(design, derived):
        return []
    from fabkit.generators.print_report import material_names
    from fabkit.generators.prints import spine_assembly_project

    meta = provenance.fields(title="spine assembly (neutral length, pre-assembled)")
    project = spine_assembly_project(assembly, material_names(design), meta, assembly_meshes)
    return [Product("spine-assembly", "print/spine-assembly.3mf", export(project, "3mf"))]


@step("plates", "print", needs=("design", "parts"), makes=("plates",), heavy=True)
def plates(design: LinkDesign, parts: list) -> tuple[Any]:
    from fabkit.generators.plates import link_plates

    return (link_plates(design, parts),)


@step(
    "plate-3mfs",
    "print",
    needs=("design", "provenance", "plates", "parts", "part_meshes"),
    makes=("plate_3mfs",),
    cost=0.09,
)
def plate_3mfs(
    design: LinkDesign, provenance: Provenance, plates: list, parts: list, part_meshes: dict
) -> tuple[Any]:
    """Print-ready plates as 3MF bytes by plate name: every copy of every part on the bed, one
    material per plate, the slicer's support on for the parts that need it (the files, and what
    ``--slice`` hands to PrusaSlicer)."""
    return (plate_projects(design.materials.names(), provenance, plates, parts, part_meshes),)


def part_products(
    parts: list, meshes: dict, materials: dict[str, str], provenance: Provenance
) -> list[Product]:
    """Each printed part of a continuum robot or a robot as ``print/NAME`` STEP (its solid), 3MF
    and STL (its mesh), all three in its print orientation; ``materials``: material name by kind."""
    from fabkit.exporters import export
    from fabkit.generators.prints import part_project
    from fabkit.generators.solids import SolidModel

    products = []
    for part in parts:
        mesh = meshes[part.name]
        meta = provenance.fields(title=part.name, material=materials[part.material], copies=str(part.count))
        stem = f"print/{part.name}"
        project = part_project(part.name, part.material, mesh, materials, meta)
        products += [
            Product("print-part", f"{stem}.step", export(SolidModel.solid(part.name, part.solid), "step")),
            Product("print-part", f"{stem}.3mf", export(project, "3mf")),
            Product("print-part", f"{stem}.stl", export(mesh, "stl")),
        ]
    return products


def plate_projects(
    materials: dict[str, str], provenance: Provenance, plates: list, parts: list, meshes: dict
) -> dict:
    """The plates of a design (a link's, a continuum robot's, a robot's) as 3MF bytes by plate
    name, the slicer's support on for the parts that need it; ``materials``: material name by
    kind; ``meshes``: each part's mesh in print orientation."""
    from fabkit.exporters import export
    from fabkit.generators.prints import PART_SUPPORT, plate_project

    kinds = {p.name: (p.material, meshes[p.name]) for p in parts}
    supported = {p.name: PART_SUPPORT for p in parts if p.support.needed}
    return {
        plate.name: export(
            plate_project(
                plate,
                kinds,
                materials,
                provenance.fields(
                    title=f"{plate.name} ({plate.number} of {plate.of}, {materials[plate.material]})"
                ),
                supported,
            ),
            "3mf",
        )
        for plate in plates
    }


def plate_pictures(plates: list, meshes: dict) -> dict[str, bytes]:
    """Each plate of a continuum robot or a robot as a PNG by plate name: its parts where the
    packer put them, titled with their count and the bed; ``meshes``: each part's mesh in print
    orientation."""
    from fabkit.exporters import export
    from fabkit.generators.continuum import plate_scene

    return {
        plate.name: export(
            plate_scene(
                f"{plate.name}: {len(plate.items)} parts on {plate.bed[0]:g} x {plate.bed[1]:g} mm",
                plate.material,
                plate.bed,
                meshes,
                [(item.part, item.dx, item.dy, item.angle) for item in plate.items],
            ),
            "png",
        )
        for plate in plates
    }


@step("plate-files", "print", needs=("plate_3mfs",), kind=PRINTED_KINDS)
def plate_files(plate_3mfs: dict) -> list[Product]:
    return [Product("print-plate", f"print/{name}.3mf", data) for name, data in plate_3mfs.items()]


@step(
    "slice-plates",
    "print",
    needs=("design", "options", "plates", "plate_3mfs"),
    makes=("sliced",),
    kind=PRINTED_KINDS,
)
def slice_plates(
    design: LinkDesign | ContinuumDesign, options: dict, plates: list, plate_3mfs: dict
) -> tuple[Any]:
    """``fabkit build --slice``: PrusaSlicer's figures of every plate (name -> SliceResult), with
    the shipped profile of its material at the [printer] settings; None without ``--slice``."""
    if not options.get("slice"):
        return (None,)
    from fabkit.slicing import slice_plates as run

    return (run(design, [(p.name, p.material, plate_3mfs[p.name]) for p in plates]),)


@step(
    "plate-figures",
    "print",
    needs=("design", "plates", "print_estimates", "sliced"),
    makes=("plate_figures",),
    kind=PRINTED_KINDS,
)
def plate_figures(
    design: LinkDesign | ContinuumDesign, plates: list, print_estimates: list, sliced: Any
) -> tuple[Any]:
    """Filament and time of every plate: the print model's, and PrusaSlicer's with ``--slice``."""
    from fabkit.generators.plates import plate_figures as make

    return (make(design, plates, print_estimates, sliced),)


@step("slicer-profiles", "print", needs=("design",))
def slicer_profiles(design: LinkDesign) -> list[Product]:
    """The PrusaSlicer profiles the plates and the assembly are meant for, with the design's
    [printer] parameters and its materials' filaments (what ``--slice`` and the print model use)."""
    from fabkit.slicing import PROFILES, design_profile_text

    return [
        Product("slicer-profile", f"print/prusaslicer/{name}.ini", design_profile_text(design, name).encode())
        for name in PROFILES
    ]


@step("assembly-step", "print", needs=("assembly",), heavy=True)
def assembly_step(assembly: Any) -> list[Product]:
    """The pre-assembled spine as a STEP assembly: each disc and beam pair written once, every
    body an instance of it under its own name."""
    from fabkit.exporters import export
    from fabkit.generators.solids import SolidModel

    model = SolidModel.of_parts(assembly.name, assembly.bodies)
    return [Product("spine-assembly", "print/spine-assembly.step", export(model, "step"))]


@step(
    "link-assembly",
    "print",
    needs=("design", "derived", "parts", "assembly", "assembly_meshes"),
    makes=("link_assembly",),
    heavy=True,
)
def link_assembly(
    design: LinkDesign, derived: Derived, parts: list, assembly: Any, assembly_meshes: dict
) -> tuple[Any]:
    """The assembled link as six named solids, positioned as built (docs/assembly.md), from the
    printed terminations and the pre-assembled spine's bodies, with their meshes."""
    from fabkit.generators.assembly import link_assembly as make

    return (make(design, derived, parts, assembly, assembly_meshes),)


@step("link-assembly-glb", "print", needs=("link_assembly",), makes=("link_glb",), heavy=True, cost=0.05)
def link_assembly_glb(link_assembly: list) -> tuple[Any]:
    """The assembled link's meshes as a GLB (glTF's +Y up: docs/conventions.md)."""
    from fabkit.exporters import export
    from fabkit.generators.assembly import link_mesh_scene

    return (export(link_mesh_scene(link_assembly), "glb"),)


@step("link-assembly-files", "print", needs=("link_assembly", "link_glb"), heavy=True, cost=0.1)
def link_assembly_files(link_assembly: list, link_glb: bytes) -> list[Product]:
    """The assembled link as a STEP assembly and its GLB."""
    from fabkit.exporters import export
    from fabkit.generators.solids import SolidModel

    model = SolidModel.of_parts("link-assembly", link_assembly)
    return [
        Product("link-assembly", "print/link-assembly.step", export(model, "step")),
        Product("link-assembly", "print/link-assembly.glb", link_glb),
    ]


@step("print-report-file", "print", needs=("print_report", "plate_figures"))
def print_report_file(print_report: dict, plate_figures: list) -> list[Product]:
    """The print report, each plate with its support and its filament and time (each figure
    says its source)."""
    figures = {f["file"]: f for f in plate_figures}
    report = {**print_report, "plates": [{**p, **figures.get(p["file"], {})} for p in print_report["plates"]]}
    return [
        Product("print-report", "print/print-report.json", (json.dumps(report, indent=2) + "\n").encode())
    ]


# --- docs ---------------------------------------------------------------------------------------


@step(
    "sheet-previews",
    "docs",
    needs=("flap_sheets", "membrane_sheets", "passive_sheets", "sewing"),
    makes=("sheet_previews",),
    cost=0.37,
)
def sheet_previews(flap_sheets: list, membrane_sheets: list, passive_sheets: list, sewing: Any) -> tuple[Any]:
    from fabkit.exporters import export

    pictures: dict[str, bytes] = {}
    for kind, sheets in (
        ("flap-sheet", flap_sheets),
        ("membranes", membrane_sheets),
        ("passive-layers", passive_sheets),
    ):
        for stem, sheet in zip(sheet_stems(kind, len(sheets)), sheets, strict=True):
            pictures[stem] = export(sheet, "png")
    pictures["sewing-route"] = export(sewing.drawing, "png", dpi=60)  # every piece: 0.7 m square
    return (pictures,)


@step("sheet-preview-files", "docs", needs=("sheet_previews",))
def sheet_preview_files(sheet_previews: dict) -> list[Product]:
    return [Product("preview", f"previews/{stem}.png", png) for stem, png in sheet_previews.items()]


@step(
    "part-previews",
    "docs",
    needs=("parts", "part_meshes", "assembly", "assembly_meshes"),
    heavy=True,
    cost=0.32,
)
def part_previews(parts: list, part_meshes: dict, assembly: Any, assembly_meshes: dict) -> list[Product]:
    from fabkit.exporters import export
    from fabkit.generators.figures import assembly_scene, part_scene

    out = [
        Product("preview", f"previews/{p.name}.png", export(part_scene(p, part_meshes[p.name]), "png"))
        for p in parts
    ]
    out.append(
        Product(
            "preview", "previews/spine-assembly.png", export(assembly_scene(assembly, assembly_meshes), "png")
        )
    )
    return out


@step(
    "link-picture",
    "docs",
    needs=("design", "derived", "part_meshes", "assembly", "assembly_meshes"),
    makes=("link_png",),
    heavy=True,
    cost=0.08,
)
def link_picture(
    design: LinkDesign, derived: Derived, part_meshes: dict, assembly: Any, assembly_meshes: dict
) -> tuple[Any]:
    from fabkit.exporters import export
    from fabkit.generators.figures import link_scene

    return (export(link_scene(design, derived, part_meshes, assembly, assembly_meshes), "png"),)


@step("link-preview-file", "docs", needs=("link_png",))
def link_preview_file(link_png: bytes) -> list[Product]:
    return [Product("preview", "previews/link.png", link_png)]


@step("step-figures", "docs", needs=("design", "derived"), makes=("step_figures",), cost=0.02)
def step_figures(design: LinkDesign, derived: Derived) -> tuple[Any]:
    """The guide's 2D step figures, drawn from the design (no CAD)."""
    from fabkit.generators.guide_figures import guide_figures as make

    return (make(design, derived),)


@step(
    "guide-figures",
    "docs",
    needs=("design", "derived", "part_meshes", "assembly", "assembly_meshes"),
    makes=("guide_figures",),
    heavy=True,
    cost=0.08,
)
def guide_figures(
    design: LinkDesign, derived: Derived, part_meshes: dict, assembly: Any, assembly_meshes: dict
) -> tuple[Any]:
    """The guide's pictures of the printed parts: the spine in detail, the termination exploded."""
    from fabkit.exporters import export
    from fabkit.generators import figures

    return (
        {
            "spine": export(figures.spine_detail_scene(design, assembly, assembly_meshes), "png"),
            "exploded": export(figures.exploded_termination_scene(design, derived, part_meshes), "png"),
        },
    )


@step("masses", "docs", needs=("design", "derived"), optional=("print_estimates",), makes=("masses",))
def masses(design: LinkDesign, derived: Derived, print_estimates: list | None) -> tuple[Any]:
    """The link's masses; the printed parts' only with the CAD stack (the print model)."""
    from shapely.geometry import Polygon

    from fabkit.generators.guide import Masses
    from fabkit.generators.laser import membrane_blanks
    from fabkit.generators.plates import filament_by_material
    from fabkit.geometry.contour import polyline_points
    from fabkit.geometry.flap_pattern import pattern_pieces

    mylar_mm2 = sum(Polygon(polyline_points(p.outline())).area for p in pattern_pieces(design, derived))
    latex_mm2 = sum(b.width * b.height for b in membrane_blanks(design, derived))
    return (
        Masses(
            printed_g=None if print_estimates is None else filament_by_material(design, print_estimates),
            layers_g=mylar_mm2 * design.flaps.sheet_thickness * 1e-3 * design.materials.sheet.density,
            membranes_g=latex_mm2 * design.membranes.thickness * 1e-3 * design.materials.membrane.density,
        ),
    )


@step(
    "bill-of-materials",
    "docs",
    needs=("design", "derived", "flap_sheets", "membrane_sheets", "passive_sheets", "sewing"),
    optional=("print_report", "plate_figures"),
    makes=("bom_rows",),
)
def bill_of_materials(
    design: LinkDesign,
    derived: Derived,
    flap_sheets: list,
    membrane_sheets: list,
    passive_sheets: list,
    sewing: Any,
    print_report: dict | None,
    plate_figures: list | None,
) -> tuple[Any]:
    """The bill of materials; the filament is the plates' (parts, support and skirt): PrusaSlicer's
    when every plate was sliced (``--slice``), the print model's otherwise."""
    from fabkit.generators.bom import bill_of_materials as make
    from fabkit.generators.bom import layout_size
    from fabkit.generators.laser import membrane_blanks

    margin = design.laser.margin
    return (
        make(
            design,
            derived,
            sheet_layouts=[layout_size(sheet, margin) for sheet in [*flap_sheets, *passive_sheets]],
            latex_area_mm2=sum(b.width * b.height for b in membrane_blanks(design, derived)),
            latex_layouts=[layout_size(sheet, margin) for sheet in membrane_sheets],
            filament_g=None if plate_figures is None else model_filament(plate_figures),
            line_mm=sewing.route.line_mm,
            part_counts=(
                None if print_report is None else {p["name"]: p["count"] for p in print_report["parts"]}
            ),
            support_g=None if print_report is None else print_report["support_mass_g"],
            sliced_g=sliced_filament(plate_figures),
        ),
    )


def model_filament(plate_figures: list) -> dict[str, float]:
    """The print model's filament (g) per material name over the plates."""
    from fabkit.generators.plates import plate_filament

    return plate_filament([{**p, **p["print_model"]} for p in plate_figures])


def sliced_filament(plate_figures: list | None) -> dict[str, float] | None:
    """PrusaSlicer's filament (g) per material name over the plates, when all were sliced."""
    if not plate_figures or any(p["prusaslicer"] is None for p in plate_figures):
        return None
    from fabkit.generators.plates import plate_filament

    return plate_filament(plate_figures)


@step("bom-file", "docs", needs=("bom_rows",), kind=KINDS)
def bom_file(bom_rows: list) -> list[Product]:
    from fabkit.exporters import export

    return [Product("bom", "bom.csv", export(bom_rows, "csv"))]


def _plate_rows(design: LinkDesign, plates: list, print_report: dict) -> list[list[str]]:
    from fabkit.generators.plates import plate_rows
    from fabkit.generators.print_report import material_names  # the CAD parts' module

    return plate_rows(plates, material_names(design), print_report["plates"])


@step(
    "assembly-guide",
    "docs",
    needs=(
        "design",
        "derived",
        "report",
        "provenance",
        "bom_rows",
        "sheet_previews",
        "step_figures",
        "placed_pieces",
        "membrane_sheets",
        "passive_sheets",
        "masses",
        "sewing",
    ),
    optional=("link_png", "guide_figures", "print_report", "plates", "plate_figures"),
    heavy=True,
    cost=0.12,
)
def assembly_guide(
    design: LinkDesign,
    derived: Derived,
    report: Report,
    provenance: Provenance,
    bom_rows: list,
    sheet_previews: dict,
    step_figures: dict,
    placed_pieces: list,
    membrane_sheets: list,
    passive_sheets: list,
    masses: Any,
    sewing: Any,
    link_png: bytes | None,
    guide_figures: dict | None,
    print_report: dict | None,
    plates: list | None,
    plate_figures: list | None,
) -> list[Product]:
    """The assembly guide; without the CAD stack it has no pictures of the printed parts, no
    print list and no plates, and says what to install for them."""
    from fabkit.exporters import export
    from fabkit.generators.guide import CutFile
    from fabkit.generators.guide import assembly_guide as make

    cut = [
        CutFile(
            f"laser/{stem}.dxf",
            design.sheet_stock,
            "pieces " + ", ".join(f"P{p.number}" for p in pieces),
        )
        for stem, pieces in zip(sheet_stems("flap-sheet", len(placed_pieces)), placed_pieces, strict=True)
    ]
    stems = sheet_stems("membranes", len(membrane_sheets))
    cut += [
        CutFile(
            f"laser/{stem}.dxf",
            design.membrane_stock,
            "inner and outer membrane blanks" if len(stems) == 1 else "a membrane blank",
        )
        for stem in stems
    ]
    passive = sheet_stems("passive-layers", len(passive_sheets))
    cut += [
        CutFile(
            f"laser/{stem}.dxf",
            design.materials.sheet.name,
            f"passive layers ({round(derived.passive_layers)} for each end)",
        )
        for stem in passive
    ]
    figures = {
        "sheet": sheet_previews["flap-sheet-01"],
        **({"passive": sheet_previews[passive[0]]} if passive else {}),
        "sewing": sheet_previews["sewing-route"],
        "membranes": sheet_previews[stems[0]],
        **step_figures,
        **(guide_figures or {}),
        **({"link": link_png} if link_png is not None else {}),
    }
    doc = make(
        design,
        derived,
        report,
        bom_rows,
        figures,
        cut,
        None if print_report is None else print_report["parts"],
        masses,
        line_m=sewing.route.line_mm / 1000,
        sheets=len(placed_pieces),
        metadata=provenance.fields(),
        plate_rows=None
        if plates is None or print_report is None
        else _plate_rows(design, plates, print_report),
        plate_figures=plate_figures,
        spine_support=None if print_report is None else print_report["spine_assembly"]["support"],
    )
    return [Product("assembly-guide", "assembly-guide.pdf", export(doc, "pdf"))]
