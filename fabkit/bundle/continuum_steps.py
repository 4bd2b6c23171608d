"""The steps of a continuum robot's build (kind ``"continuum"``): the resolved parameter file and
the CR rules' report (core), the printed parts and the print plates (print), the bill of
materials, the previews and the assembly guide (docs).

The design is a :class:`fabkit.control.params.ContinuumDesign`; ``derived`` its
:class:`fabkit.control.params.Derived`; ``report`` its :class:`fabkit.control.rules.Report`. Heavy
libraries are imported inside the steps.
"""

from __future__ import annotations

import json
import re
from typing import Any

from fabkit.bundle.graph import step
from fabkit.bundle.writer import Product, Provenance
from fabkit.control.params import ContinuumDesign, Derived

KIND = "continuum"


def plate_stem(material: str, number: int) -> str:
    """``plate-petg-1``: the file stem of a print plate by material name and number."""
    return f"plate-{re.sub(r'[^a-z0-9]+', '-', material.lower()).strip('-')}-{number}"


# --- core ---------------------------------------------------------------------------------------


@step("continuum-drc", "core", needs=("report", "source"), kind=KIND)
def drc(report: Any, source: str) -> list[Product]:
    from fabkit.control.rules import report_dict

    return [Product("drc", "drc.json", (json.dumps(report_dict(report, source), indent=2) + "\n").encode())]


@step("continuum-parameters", "core", needs=("design",), kind=KIND)
def parameters(design: ContinuumDesign) -> list[Product]:
    from fabkit.control.params import parameter_file

    return [Product("parameters", "parameters.toml", parameter_file(design).encode())]


# --- print --------------------------------------------------------------------------------------


@step("continuum-parts", "print", needs=("design",), makes=("parts",), heavy=True, kind=KIND)
def parts(design: ContinuumDesign) -> tuple[Any]:
    from fabkit.control.parts import printed_parts

    return (printed_parts(design),)


@step("continuum-part-meshes", "print", needs=("parts",), makes=("part_meshes",), heavy=True, kind=KIND)
def part_meshes(parts: list) -> tuple[Any]:
    from fabkit.generators.mesh import mesh_of

    return ({p.name: mesh_of(p.solid) for p in parts},)


@step("continuum-part-files", "print", needs=("provenance", "parts", "part_meshes"), heavy=True, kind=KIND)
def part_files(provenance: Provenance, parts: list, part_meshes: dict) -> list[Product]:
    from fabkit.control.fabrication import MATERIALS
    from fabkit.exporters import export
    from fabkit.generators.prints import part_project
    from fabkit.generators.solids import SolidModel

    products = []
    for part in parts:
        mesh = part_meshes[part.name]
        meta = provenance.fields(title=part.name, material=MATERIALS[part.kind], copies=str(part.count))
        stem = f"print/{part.name}"
        project = part_project(part.name, part.kind, mesh, MATERIALS, meta)
        products += [
            Product("print-part", f"{stem}.step", export(SolidModel.solid(part.name, part.solid), "step")),
            Product("print-part", f"{stem}.3mf", export(project, "3mf")),
            Product("print-part", f"{stem}.stl", export(mesh, "stl")),
        ]
    return products


@step(
    "continuum-plates",
    "print",
    needs=("design", "parts", "part_meshes"),
    makes=("plates", "print_meshes"),
    kind=KIND,
)
def plates(design: ContinuumDesign, parts: list, part_meshes: dict) -> tuple[Any, Any]:
    from fabkit.generators.shelf_plates import PlatePart, laid_flat, pack_plates

    flat = {p.name: laid_flat(part_meshes[p.name], lay_down=p.kind == "flexible") for p in parts}
    packed = pack_plates(
        [PlatePart(p.name, p.kind, flat[p.name], p.count) for p in parts], design.printing.bed_size
    )
    return packed, flat


@step("continuum-plate-files", "print", needs=("provenance", "parts", "plates", "print_meshes"), kind=KIND)
def plate_files(provenance: Provenance, parts: list, plates: list, print_meshes: dict) -> list[Product]:
    from fabkit.control.fabrication import MATERIALS
    from fabkit.exporters import export
    from fabkit.generators.prints import bodies_project

    kinds = {p.name: p.kind for p in parts}
    products = []
    for plate in plates:
        names = sorted({pl.part for pl in plate.placements})
        stem = plate_stem(MATERIALS[plate.kind], plate.number)
        meta = provenance.fields(
            title=f"{stem} ({MATERIALS[plate.kind]})",
            material=MATERIALS[plate.kind],
            bed_mm=f"{plate.bed_mm:g}",
        )
        products.append(
            Product(
                "print-plate",
                f"print/{stem}.3mf",
                export(
                    bodies_project(
                        [(n, kinds[n], print_meshes[n]) for n in names],
                        [(pl.part, pl.x_mm, pl.y_mm) for pl in plate.placements],
                        MATERIALS,
                        meta,
                    ),
                    "3mf",
                ),
            )
        )
    return products


# --- docs ---------------------------------------------------------------------------------------


@step("continuum-rest-lengths", "docs", needs=("design",), makes=("rest_lengths",), kind=KIND)
def rest_lengths(design: ContinuumDesign) -> tuple[Any]:
    from fabkit.control.robot import TendonRobot

    return (TendonRobot(design).rest_lengths_mm,)


@step(
    "continuum-bom",
    "docs",
    needs=("design", "rest_lengths"),
    optional=("parts",),
    makes=("bom_rows",),
    heavy=True,
    kind=KIND,
)
def bom(design: ContinuumDesign, rest_lengths: Any, parts: list | None) -> tuple[Any]:
    """The parts list; the filament is measured on the CAD solids, so only with the CAD stack."""
    from fabkit.control.fabrication import bill_of_materials, densities
    from fabkit.control.params import printed_counts

    filament: dict[str, float] | None = None
    if parts is not None:
        rho = densities(design)
        filament = {}
        for p in parts:  # g = mm3 x g/cm3 / 1000
            filament[p.kind] = filament.get(p.kind, 0.0) + p.solid.Volume() * p.count * rho[p.kind] / 1e3
    return (
        bill_of_materials(
            design,
            rest_lengths_mm=rest_lengths,
            filament_g=filament,
            part_counts=printed_counts(design),
        ),
    )


@step("continuum-bom-file", "docs", needs=("bom_rows",), kind=KIND)
def bom_file(bom_rows: list) -> list[Product]:
    from fabkit.exporters import export

    return [Product("bom", "bom.csv", export(bom_rows, "csv"))]


@step(
    "continuum-figures",
    "docs",
    needs=("design", "derived", "parts", "part_meshes", "plates", "print_meshes"),
    makes=("figures",),
    heavy=True,
    kind=KIND,
)
def figures(
    design: ContinuumDesign,
    derived: Derived,
    parts: list,
    part_meshes: dict,
    plates: list,
    print_meshes: dict,
) -> tuple[Any]:
    from fabkit.control import fabrication as fab
    from fabkit.exporters import export

    def scene_png(scene: Any) -> bytes:
        return export(scene, "png")

    pictures = {
        "robot": scene_png(
            fab.stack_scene(
                design, derived, part_meshes, tendons=True, title=f"{design.meta.name}: assembled"
            )
        ),
        "stack": scene_png(
            fab.stack_scene(design, derived, part_meshes, tendons=False, title="discs on the spines")
        ),
        "tendons": scene_png(
            fab.stack_scene(design, derived, part_meshes, tendons=True, title="tendons threaded (T1 at +x)")
        ),
    }
    for p in parts:
        pictures[p.name] = scene_png(fab.part_scene(p.name, p.kind, part_meshes[p.name], p.count))
    pictures["connector-step"] = pictures["connector"]
    for plate in plates:
        stem = plate_stem(fab.MATERIALS[plate.kind], plate.number)
        pictures[stem] = scene_png(
            fab.plate_scene(
                f"{stem}: {len(plate.placements)} parts on {plate.bed_mm:g} mm",
                plate.kind,
                plate.bed_mm,
                print_meshes,
                [(pl.part, pl.x_mm, pl.y_mm) for pl in plate.placements],
            )
        )
    pictures["plates"] = pictures[plate_stem(fab.MATERIALS[plates[0].kind], plates[0].number)]
    return (pictures,)


@step("continuum-preview-files", "docs", needs=("figures",), kind=KIND)
def preview_files(figures: dict) -> list[Product]:
    skip = {"plates", "connector-step", "stack", "tendons"}
    return [
        Product("preview", f"previews/{name}.png", png) for name, png in figures.items() if name not in skip
    ]


@step(
    "continuum-guide",
    "docs",
    needs=("design", "derived", "report", "provenance", "bom_rows", "rest_lengths"),
    optional=("parts", "plates", "figures"),
    heavy=True,
    kind=KIND,
)
def guide(
    design: ContinuumDesign,
    derived: Derived,
    report: Any,
    provenance: Provenance,
    bom_rows: list,
    rest_lengths: Any,
    parts: list | None,
    plates: list | None,
    figures: dict | None,
) -> list[Product]:
    """The assembly guide; without the CAD stack it has no print list, plates or pictures of the
    parts, and says what to install for them."""
    from fabkit.control import fabrication as fab
    from fabkit.exporters import export

    prints = [[f"print/{p.name}.3mf", fab.MATERIALS[p.kind], str(p.count), p.role] for p in parts or []]
    per_kind: dict[str, int] = {}
    for plate in plates or []:
        per_kind[plate.kind] = per_kind.get(plate.kind, 0) + 1
        counts: dict[str, int] = {}
        for pl in plate.placements:
            counts[pl.part] = counts.get(pl.part, 0) + 1
        prints.append(
            [
                f"print/{plate_stem(fab.MATERIALS[plate.kind], plate.number)}.3mf",
                fab.MATERIALS[plate.kind],
                str(len(plate.placements)),
                "plate: " + ", ".join(f"{n} x {c}" for c, n in sorted(counts.items())),
            ]
        )
    wire = float(fab.wire_lengths_mm(design, rest_lengths).mean())
    figures = {**figures, "connector": figures["connector-step"]} if figures else {}
    doc = fab.assembly_guide(
        design,
        derived,
        report,
        bom_rows,
        prints,
        figures,
        plates=per_kind,
        wire_mm=wire,
        metadata=provenance.fields(),
    )
    return [Product("assembly-guide", "assembly-guide.pdf", export(doc, "pdf"))]
