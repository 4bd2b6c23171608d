"""The steps of a continuum robot's build (kind ``"continuum"``): the resolved parameter file and
the CR rules' report (core), the printed parts and the print plates (print), the bill of
materials, the previews and the assembly guide (docs).

The design is a :class:`fabkit.params.continuum.ContinuumDesign`; ``derived`` its
:class:`fabkit.derived.continuum.ContinuumDerived`; ``report`` its
:class:`fabkit.checks.Report` (the CR rules). The plates come from the link's packer
(:func:`fabkit.generators.plates.plan_plates`) and carry its names (``plate-rigid-1``). Heavy
libraries are imported inside the steps.

The steps that are the same as the link's are declared once, with the link's, in
:mod:`fabkit.bundle.steps` (``continuum-drc``, ``continuum-parameters``,
``continuum-part-meshes``, ``continuum-plate-files``, ``continuum-slice-plates``,
``continuum-plate-figures``, ``continuum-bom-file``).
"""

from __future__ import annotations

from typing import Any

from fabkit.bundle.graph import step
from fabkit.bundle.steps import (
    model_filament,
    part_estimates,
    part_products,
    plate_pictures,
    plate_projects,
    sliced_filament,
)
from fabkit.bundle.steps import slicer_profiles as link_slicer_profiles
from fabkit.bundle.writer import Product, Provenance
from fabkit.derived.continuum import ContinuumDerived as Derived
from fabkit.params.continuum import ContinuumDesign

KIND = "continuum"

PLATE_SPACING_MM = 5.0
"""Gap between neighbouring parts on the continuum robot's plates (its discs, base and connectors
are round or boxy and small, closer than the link's :data:`~fabkit.generators.plates.PLATE_SPACING_MM`)."""


# --- print --------------------------------------------------------------------------------------


@step("continuum-parts", "print", needs=("design",), makes=("parts",), heavy=True, kind=KIND)
def parts(design: ContinuumDesign) -> tuple[Any]:
    from fabkit.generators.continuum_parts import printed_parts

    return (printed_parts(design),)


@step(
    "continuum-part-files",
    "print",
    needs=("design", "provenance", "parts", "part_meshes"),
    heavy=True,
    kind=KIND,
)
def part_files(
    design: ContinuumDesign, provenance: Provenance, parts: list, part_meshes: dict
) -> list[Product]:
    return part_products(parts, part_meshes, design.materials.names(), provenance)


@step(
    "continuum-plates",
    "print",
    needs=("design", "parts", "part_meshes"),
    makes=("plates", "print_meshes"),
    kind=KIND,
)
def plates(design: ContinuumDesign, parts: list, part_meshes: dict) -> tuple[Any, Any]:
    """The plates on the [printer]'s bed; ``print_meshes``: each part as it lies on the bed (a
    spine piece turned onto the side of its ring)."""
    from fabkit.generators.plates import laid_flat, mesh_footprints, plan_plates

    flat = {p.name: laid_flat(part_meshes[p.name], lay_down=p.material == "flexible") for p in parts}
    bed = (design.printer.build_x, design.printer.build_y)
    return plan_plates(mesh_footprints(parts, flat), bed, spacing=PLATE_SPACING_MM), flat


@step(
    "continuum-print-estimates",
    "print",
    needs=("design", "parts", "print_meshes"),
    makes=("print_estimates",),
    heavy=True,
    kind=KIND,
)
def print_estimates(design: ContinuumDesign, parts: list, print_meshes: dict) -> tuple[Any]:
    """The print model on every part as it lies on its plate, at the [printer] settings and the
    shipped profiles' (the link's: :func:`fabkit.bundle.steps.part_estimates`)."""
    return part_estimates(design, parts, print_meshes)


@step(
    "continuum-plate-3mfs",
    "print",
    needs=("design", "provenance", "plates", "parts", "print_meshes"),
    makes=("plate_3mfs",),
    kind=KIND,
)
def plate_3mfs(
    design: ContinuumDesign, provenance: Provenance, plates: list, parts: list, print_meshes: dict
) -> tuple[Any]:
    """The plates as PrusaSlicer projects, as the link's (:func:`fabkit.bundle.steps.plate_3mfs`)."""
    return (plate_projects(design.materials.names(), provenance, plates, parts, print_meshes),)


@step("continuum-slicer-profiles", "print", needs=("design",), kind=KIND)
def slicer_profiles(design: ContinuumDesign) -> list[Product]:
    """The PrusaSlicer profiles of the plates, as the link's (the design's [printer], its
    materials' filaments)."""
    return [p for p in link_slicer_profiles(design) if not p.path.endswith("assembly.ini")]


# --- docs ---------------------------------------------------------------------------------------


@step("continuum-model-lengths", "docs", needs=("design",), makes=("model_lengths",), kind=KIND)
def model_lengths(design: ContinuumDesign) -> tuple[Any]:
    """The robot's length by its model (base disc's centre to tip disc's centre, which is the
    printed stack's base plate top face to tip disc top face): standing under its own weight with
    no tendon pulling, and with every tendon at ``tendons.pretension``. None where a solve does
    not converge."""
    import numpy as np

    from fabkit.control.robot import TendonRobot

    robot = TendonRobot(design)
    out: dict[str, float | None] = {}
    for name, tension in (("free", 0.0), ("pretensioned", design.tendons.pretension)):
        sol = robot.solve_tensions(np.full(robot.tendons, tension))
        out[name] = float(np.linalg.norm(sol.tip_mm)) if sol.converged else None
    return (out,)


@step(
    "continuum-bom",
    "docs",
    needs=("design",),
    optional=("plate_figures",),
    makes=("bom_rows",),
    kind=KIND,
)
def bom(design: ContinuumDesign, plate_figures: list | None) -> tuple[Any]:
    """The parts list; the filament is the plates' (the print model's, PrusaSlicer's when every
    plate was sliced), so only with the CAD stack."""
    from fabkit.derived.continuum import printed_counts
    from fabkit.generators.continuum import bill_of_materials

    filament = None
    if plate_figures is not None:
        filament = sliced_filament(plate_figures) or model_filament(plate_figures)
    return (bill_of_materials(design, filament_g=filament, part_counts=printed_counts(design)),)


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
    from fabkit.exporters import export
    from fabkit.generators import continuum as fab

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
    names = design.materials.names()
    for p in parts:
        pictures[p.name] = scene_png(
            fab.part_scene(p.name, names[p.material], p.material, part_meshes[p.name], p.count)
        )
    pictures["connector-step"] = pictures["connector"]
    pictures.update(plate_pictures(plates, print_meshes))
    return (pictures,)


@step("continuum-preview-files", "docs", needs=("figures",), kind=KIND)
def preview_files(figures: dict) -> list[Product]:
    skip = {"connector-step", "stack", "tendons"}
    return [
        Product("preview", f"previews/{name}.png", png) for name, png in figures.items() if name not in skip
    ]


@step(
    "continuum-guide",
    "docs",
    needs=("design", "derived", "report", "provenance", "bom_rows", "model_lengths"),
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
    model_lengths: dict,
    parts: list | None,
    plates: list | None,
    figures: dict | None,
) -> list[Product]:
    """The assembly guide; without the CAD stack it has no print list, plates or pictures of the
    parts, and says what to install for them."""
    from fabkit.exporters import export
    from fabkit.generators import continuum as fab

    names = design.materials.names()
    prints = [[f"print/{p.name}.3mf", names[p.material], str(p.count), p.role] for p in parts or []]
    per_kind: dict[str, int] = {}
    for plate in plates or []:
        per_kind[plate.material] = per_kind.get(plate.material, 0) + 1
        prints.append(
            [
                f"print/{plate.name}.3mf",
                names[plate.material],
                "1",  # a plate prints once; its parts are the copies of the rows above
                f"plate of {len(plate.items)} parts: "
                + ", ".join(f"{n} x {c}" for c, n in sorted(plate.counts().items())),
            ]
        )
    figures = {**figures, "connector": figures["connector-step"]} if figures else {}
    doc = fab.assembly_guide(
        design,
        derived,
        report,
        bom_rows,
        prints,
        figures,
        plates=per_kind,
        model_lengths=model_lengths,
        metadata=provenance.fields(),
    )
    return [Product("assembly-guide", "assembly-guide.pdf", export(doc, "pdf"))]
