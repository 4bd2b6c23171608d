"""The steps of a malleable robot's build (kind ``"robot"``, a robot file): the RB rules' report
(core), the robot's printed parts, their plates, the link's two terminations and the assembled
robot (print), the bill of materials, the previews and the assembly guide (docs).

The design is a :class:`fabkit.params.robot.RobotFile`; ``derived`` its
:class:`fabkit.derived.robot.RobotDerived`; the robot's points P0..P5 (mm, as the robot file's
kinematics put them: :func:`fabkit.api.load_robot`) come in the build's ``options`` as
``robot_points``. Heavy libraries are imported inside the steps.

The steps that are the same as the link's are declared once, with the link's, in
:mod:`fabkit.bundle.steps` (``robot-drc``, ``robot-part-meshes``, ``robot-bom-file``).
"""

from __future__ import annotations

from typing import Any

from fabkit.bundle.graph import step
from fabkit.bundle.steps import part_estimates, part_products, plate_pictures, plate_projects
from fabkit.bundle.writer import Product, Provenance
from fabkit.derived.robot import RobotDerived as Derived
from fabkit.params.robot import RobotFile

KIND = "robot"

PLATE_SPACING_MM = 6.0
"""Gap between neighbouring parts on the robot's plates."""


def _materials(design: RobotFile) -> dict[str, str]:
    from fabkit.derived.robot import robot_link_design

    return {"rigid": robot_link_design(design).materials.rigid.name}


# --- print --------------------------------------------------------------------------------------


@step("robot-parts", "print", needs=("design",), makes=("parts",), heavy=True, kind=KIND)
def parts(design: RobotFile) -> tuple[Any]:
    from fabkit.generators.robot_parts import robot_parts

    return (robot_parts(design),)


@step("robot-terminations", "print", needs=("derived",), makes=("terminations",), heavy=True, kind=KIND)
def terminations(derived: Derived) -> tuple[Any]:
    """The link's two terminations, which the joints bolt to (the assembly's)."""
    from fabkit.generators.parts import terminations as make

    return (make(derived.link_design, derived.link),)


@step(
    "robot-part-files", "print", needs=("design", "provenance", "parts", "part_meshes"), heavy=True, kind=KIND
)
def part_files(design: RobotFile, provenance: Provenance, parts: list, part_meshes: dict) -> list[Product]:
    return part_products(parts, part_meshes, _materials(design), provenance)


@step(
    "robot-plates",
    "print",
    needs=("derived", "parts", "part_meshes"),
    makes=("plates", "print_meshes"),
    kind=KIND,
)
def plates(derived: Derived, parts: list, part_meshes: dict) -> tuple[Any, Any]:
    from fabkit.generators.plates import laid_flat, mesh_footprints, plan_plates

    flat = {p.name: laid_flat(part_meshes[p.name]) for p in parts}
    pr = derived.link_design.printer
    return plan_plates(mesh_footprints(parts, flat), (pr.build_x, pr.build_y), spacing=PLATE_SPACING_MM), flat


@step(
    "robot-plate-files", "print", needs=("design", "provenance", "parts", "plates", "print_meshes"), kind=KIND
)
def plate_files(
    design: RobotFile, provenance: Provenance, parts: list, plates: list, print_meshes: dict
) -> list[Product]:
    """The plates as PrusaSlicer projects, as the link's (:func:`fabkit.bundle.steps.plate_projects`:
    the slicer's support on for the parts that need it)."""
    projects = plate_projects(_materials(design), provenance, plates, parts, print_meshes)
    return [Product("print-plate", f"print/{name}.3mf", data) for name, data in projects.items()]


@step(
    "robot-assembly",
    "print",
    needs=("design", "parts", "terminations", "options"),
    makes=("assembly",),
    heavy=True,
    kind=KIND,
)
def assembly(design: RobotFile, parts: list, terminations: list, options: dict) -> tuple[Any]:
    """Every solid of the robot where the robot file's points put it."""
    import numpy as np

    from fabkit.generators.robot_parts import robot_assembly

    points = np.asarray(options["robot_points"], dtype=float)
    return (robot_assembly(design, parts, terminations, points),)


@step(
    "robot-assembly-meshes", "print", needs=("assembly",), makes=("assembly_meshes",), heavy=True, kind=KIND
)
def assembly_meshes(assembly: list) -> tuple[Any]:
    from fabkit.generators.mesh import mesh_of

    return ({p.name: mesh_of(p.solid) for p in assembly},)


@step("robot-assembly-files", "print", needs=("design", "assembly", "assembly_meshes"), heavy=True, kind=KIND)
def assembly_files(design: RobotFile, assembly: list, assembly_meshes: dict) -> list[Product]:
    """The assembled robot as a STEP assembly of its named solids and a GLB (glTF's +Y up)."""
    import dataclasses

    from fabkit.exporters import export
    from fabkit.generators.assembly import link_mesh_scene
    from fabkit.generators.robot_docs import GLB_COLOURS
    from fabkit.generators.solids import SolidModel

    model = SolidModel.of_parts("robot-assembly", assembly)
    meshed = [dataclasses.replace(p, mesh=assembly_meshes[p.name]) for p in assembly]
    scene = link_mesh_scene(
        meshed,
        root="robot-assembly",
        extras={"base_axis": "+Z in fabkit's frame (P1 the origin, the table top): +Y in glTF's"},
        colours=GLB_COLOURS,
    )
    return [
        Product("robot-assembly", "print/robot-assembly.step", export(model, "step")),
        Product("robot-assembly", "print/robot-assembly.glb", export(scene, "glb")),
    ]


def link_centre_line(spec: RobotFile) -> Any:
    """(241, 3) mm: the link's centre line as the robot file sets it, from the base joint to the
    link's end: its arc, or its segments, bent in the plane of the base axis, as
    :func:`fabkit.kinematics.robot_points` puts it."""
    import math

    from fabkit.reconfig.workspace import LinkShape

    pieces = spec.link.pieces()
    bend = sum(b for _, b in pieces)
    shape = LinkShape(
        segments=tuple((s, abs(b) / s) for s, b in pieces),
        direction=(math.copysign(1.0, bend), 0.0, 0.0),
        start=(0.0, 0.0, spec.base.height),
        joint_offset=spec.distal.joint_offset,
    )
    return shape.centre_line(241)


def configured_description(name: str, spec: RobotFile, points: Any, link_diameter: float) -> Any:
    """The robot description (:func:`fabkit.generators.robot_description.robot_description`) of
    the robot file ``spec`` whose points P0..P5 (6, 3) mm its kinematics give, at its configured
    joint angles; the materials, membranes and terminations of its link design
    (:func:`fabkit.derived.robot.robot_link_design`)."""
    import numpy as np

    from fabkit.derived import derive
    from fabkit.derived.robot import robot_link_design
    from fabkit.generators.robot_description import robot_description
    from fabkit.kinematics.robot import MalleableRobot

    design = robot_link_design(spec)
    return robot_description(
        name,
        MalleableRobot.from_points(np.asarray(points, dtype=float)),
        link_centre_line(spec),
        link_diameter=link_diameter,
        design=design,
        derived=derive(design),
        base_height=spec.base.height,
    )


DESCRIPTION_FORMATS = {"urdf": ".urdf", "mjcf": ".xml"}
"""The robot-description formats and the suffix of each one's file."""


def description_files(description: Any, formats: Any) -> dict[str, bytes]:
    """The files of a robot description: ``<name>.urdf`` and/or ``<name>.xml`` (MJCF) and the
    meshes they reference (``meshes/*.stl``), name -> bytes."""
    from fabkit.exporters import export

    files = {f"{description.name}{DESCRIPTION_FORMATS[f]}": export(description, f) for f in formats}
    for name, mesh in description.mesh_files().items():
        files[name] = export(mesh, "stl")
    return files


BODY_PARTS = {
    "base_link": ("base-plate", "base-housing", "base-servo", "base-bearing"),
    "malleable_link": (
        "base-flange",
        "proximal-termination",
        "distal-termination",
        "distal-housing",
        "distal-cover",
        "distal-servo",
        "distal-bearing",
    ),
    "distal_link": ("distal-end", "distal-tube", "distal-tip"),
}
"""The built robot's solids by the description's body they move with: joint 1's fixed half with
the base; its output flange, the link's terminations and all of joint 2 but its output with the
link; joint 2's output, the tube and the tip with the distal link."""
STAND_INS = {
    "base_link": {"base"},
    "malleable_link": {"proximal_termination", "distal_termination", "distal_joint_mount", "terminations"},
    "distal_link": {"distal_tube"},
}
"""The mass model's stand-ins the built solids replace (solids and visuals by name)."""
STEEL_G_CM3 = 7.85
"""The bearings' density (bearing steel; a 51106 drawn as a solid ring d x D x H weighs 89 g, the
SKF catalogue gives 79 g)."""


def _sheath(design: RobotFile, derived: Derived) -> tuple[Any, float]:
    """The link's centre line between its terminations and its radius, for the robot's
    picture."""
    import numpy as np

    line = link_centre_line(design)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    term = derived.link_design.terminations.length
    inside = (s >= term) & (s <= s[-1] - term)
    return line[inside], derived.link_design.flaps.diameter / 2


# --- docs ---------------------------------------------------------------------------------------


@step(
    "robot-bom",
    "docs",
    needs=("design", "derived"),
    optional=("parts", "print_meshes", "plates"),
    makes=("bom_rows",),
    heavy=True,
    kind=KIND,
)
def bom(
    design: RobotFile, derived: Derived, parts: list | None, print_meshes: dict | None, plates: list | None
) -> tuple[Any]:
    """The parts list; the filament is the print model's over the plates (parts, support and skirt,
    as the link's BOM takes it) on the parts' print meshes, so only with the CAD stack."""
    from fabkit.generators.plates import plate_figures, plate_filament
    from fabkit.generators.robot_docs import bill_of_materials

    filament = None
    if parts is not None and print_meshes is not None and plates is not None:
        link = derived.link_design
        (estimates,) = part_estimates(link, parts, print_meshes)
        filament = sum(plate_filament(plate_figures(link, plates, estimates, None)).values())
    return (bill_of_materials(design, derived, filament),)


@step(
    "robot-figures",
    "docs",
    needs=("design", "derived", "parts", "print_meshes", "plates", "assembly", "assembly_meshes"),
    makes=("figures",),
    heavy=True,
    kind=KIND,
)
def figures(
    design: RobotFile,
    derived: Derived,
    parts: list,
    print_meshes: dict,
    plates: list,
    assembly: list,
    assembly_meshes: dict,
) -> tuple[Any]:
    from fabkit.exporters import export
    from fabkit.generators import robot_docs

    pictures = {
        "robot": export(
            robot_docs.robot_scene(
                assembly, assembly_meshes, f"{design.meta.name}: assembled", _sheath(design, derived)
            ),
            "png",
        ),
        "joint-1": export(
            robot_docs.joint_scene(assembly, assembly_meshes, "base", "joint 1, exploded", 25.0), "png"
        ),
        "joint-2": export(
            robot_docs.joint_scene(assembly, assembly_meshes, "distal", "joint 2, exploded", 25.0), "png"
        ),
    }
    for p in parts:
        pictures[p.name] = export(robot_docs.part_scene(p.name, print_meshes[p.name]), "png")
    pictures.update(plate_pictures(plates, print_meshes))
    pictures["plates"] = pictures[plates[0].name]
    return (pictures,)


@step("robot-preview-files", "docs", needs=("figures",), kind=KIND)
def preview_files(figures: dict) -> list[Product]:
    return [
        Product("preview", f"previews/{name}.png", png) for name, png in figures.items() if name != "plates"
    ]


@step(
    "robot-guide",
    "docs",
    needs=("design", "derived", "report", "provenance", "bom_rows"),
    optional=("parts", "plates", "figures"),
    heavy=True,
    kind=KIND,
)
def guide(
    design: RobotFile,
    derived: Derived,
    report: Any,
    provenance: Provenance,
    bom_rows: list,
    parts: list | None,
    plates: list | None,
    figures: dict | None,
) -> list[Product]:
    """The assembly guide; without the CAD stack it has no print list or pictures."""
    from fabkit.exporters import export
    from fabkit.generators import robot_docs

    prints = [[f"print/{p.name}.3mf", str(p.count), f"{p.role}; {p.orientation}"] for p in parts or []]
    prints += [
        [
            f"print/{plate.name}.3mf",
            str(len(plate.items)),
            "plate: " + ", ".join(f"{n} x {c}" for c, n in sorted(plate.counts().items())),
        ]
        for plate in plates or []
    ]
    doc = robot_docs.assembly_guide(
        design, derived, report, bom_rows, prints, figures or {}, provenance.fields()
    )
    return [Product("assembly-guide", "assembly-guide.pdf", export(doc, "pdf"))]


@step(
    "robot-description",
    "print",
    needs=("design", "derived", "assembly", "assembly_meshes", "options"),
    heavy=True,
    kind=KIND,
)
def description(
    design: RobotFile, derived: Derived, assembly: list, assembly_meshes: dict, options: dict
) -> list[Product]:
    """The configured robot as URDF and MJCF with the built robot's meshes and masses: the
    printed parts at the link design's rigid density, the servos at their mass, the bearings in
    steel, the tube at its density (docs/robot-build.md)."""
    from fabkit.generators.robot_description import PlacedSolid, with_parts

    rigid = derived.link_design.materials.rigid
    pa = design.parts
    kinds = {p.name: p.material for p in assembly}
    solids = {p.name: p.solid for p in assembly}

    def placed(name: str) -> PlacedSolid:
        kind, mesh = kinds[name], assembly_meshes[name]
        if kind == "servo":
            return PlacedSolid(name, pa.servo, pa.servo_mass / (solids[name].Volume() * 1e-3), mesh, "servo")
        if kind == "bearing":
            return PlacedSolid(name, pa.bearing, STEEL_G_CM3, mesh, "bearing")
        if kind == "tube":
            return PlacedSolid(name, pa.tube_material, pa.tube_density, mesh, "distal_tube")
        return PlacedSolid(name, rigid.name, rigid.density, mesh, "printed")

    base = configured_description(
        design.meta.name.replace(".", "_"), design, options["robot_points"], options["link_diameter"]
    )
    built = with_parts(base, {b: [placed(n) for n in names] for b, names in BODY_PARTS.items()}, STAND_INS)
    return [
        Product("robot-description", f"description/{name}", data)
        for name, data in description_files(built, ("urdf", "mjcf")).items()
    ]
