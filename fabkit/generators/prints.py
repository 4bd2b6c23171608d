"""PrintProject: what one 3MF file holds (the 3MF exporter's artefact), made from the printed
parts, the print plates and the pre-assembled spine.

A project is a list of print objects (each one or more :class:`Volume` s: a named mesh of one
material kind) and its build items: one per copy, the object and where it goes on the bed
(:class:`Placement`). With ``slicer`` the file is a PrusaSlicer project (the slicer's object
metadata, extruders and support settings: :mod:`fabkit.exporters.threemf`); without, a plain 3MF
core file. Meshes only (numpy): no CAD library is imported here but where a body is tessellated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fabkit.meshes import Mesh

EXTRUDERS = {"rigid": 1, "flexible": 2}
"""Extruder of each material kind (PrusaSlicer numbers extruders from 1)."""


@dataclass(frozen=True)
class Volume:
    """One body of a print object: its name, material kind (rigid, flexible) and mesh (mm). A
    volume is a mesh, not a CAD part (:class:`fabkit.generators.parts.Part` has a solid, a role,
    a count and its support): PrusaSlicer's word for the bodies of one object."""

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
    """One object the slicer sees: one or more volumes, and its own PrusaSlicer settings
    (object metadata, e.g. its support)."""

    name: str
    volumes: tuple[Volume, ...]
    settings: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class PrintProject:
    """What one 3MF file holds (millimetres).

    objects : the print objects; each becomes one mesh object (its volumes' triangles one after
        another).
    items : the build items in file order, (object name, placement) each: one per copy.
    materials : material kind (rigid, flexible) -> material name, for the base-material group.
    metadata : provenance written as 3MF metadata (fabkit namespace), ``title`` also as Title.
    slicer : a PrusaSlicer project (its object metadata and extruders) or a plain 3MF core file.
    extruders : material kind -> PrusaSlicer extruder (default :data:`EXTRUDERS`).
    print_config : optional PrusaSlicer configuration text stored as Metadata/Slic3r_PE.config.
    """

    objects: tuple[PrintObject, ...]
    items: tuple[tuple[str, Placement], ...]
    materials: dict[str, str]
    metadata: dict[str, str]
    slicer: bool = True
    extruders: dict[str, int] | None = None
    print_config: str | None = None

    @classmethod
    def of(
        cls,
        objects: list[PrintObject],
        materials: dict[str, str],
        metadata: dict[str, str],
        placements: dict[str, list[Placement]] | None = None,
        **options,
    ) -> PrintProject:
        """A PrusaSlicer project of ``objects``, each at its ``placements`` (by object name;
        default: one copy at the origin), the items grouped by object."""
        placements = placements or {}
        items = tuple((o.name, p) for o in objects for p in placements.get(o.name, [Placement()]))
        return cls(tuple(objects), items, materials, metadata, **options)


def part_project(
    name: str, kind: str, mesh: Mesh, materials: dict[str, str], metadata: dict[str, str]
) -> PrintProject:
    """One printed part alone, once in place: a plain 3MF (each part's ``print/<name>.3mf``)."""
    return bodies_project([(name, kind, mesh)], [(name, 0.0, 0.0)], materials, metadata)


def bodies_project(
    bodies: list[tuple[str, str, Mesh]],
    items: list[tuple[str, float, float]],
    materials: dict[str, str],
    metadata: dict[str, str],
) -> PrintProject:
    """A plain 3MF print plate: each body once as a mesh object and one build item per copy,
    translated to its place on the bed. bodies: (name, material kind, mesh in print orientation);
    items: (body name, x mm, y mm)."""
    return PrintProject(
        tuple(PrintObject(name, (Volume(name, kind, mesh),)) for name, kind, mesh in bodies),
        tuple((name, Placement(x, y)) for name, x, y in items),
        materials,
        metadata,
        slicer=False,
    )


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


PART_SUPPORT: tuple[tuple[str, str], ...] = (
    ("support_material", "1"),
    ("support_material_auto", "1"),
    ("support_material_threshold", "45"),
)
"""The settings of a plate's object that needs support (its print list says so): PrusaSlicer
generates it under overhangs steeper than 45 deg, as fabkit counts it."""


def assembly_object(assembly, meshes: dict[str, Mesh] | None = None) -> PrintObject:
    """The pre-assembled spine (a :class:`fabkit.generators.parts.Assembly`) as one print object
    made of its bodies, rigid on extruder 1 and flexible on extruder 2.

    ``meshes`` (body name -> mesh) reuses meshes already made; missing ones are tessellated."""
    from fabkit.generators.mesh import mesh_of

    meshes = meshes or {}
    volumes = tuple(
        Volume(b.name, b.material, meshes.get(b.name) or mesh_of(b.solid)) for b in assembly.bodies
    )
    return PrintObject(assembly.name, volumes, settings=ASSEMBLY_SUPPORT)


def spine_assembly_project(
    assembly, materials: dict[str, str], metadata: dict[str, str], meshes: dict[str, Mesh] | None = None
) -> PrintProject:
    """``print/spine-assembly.3mf``: one object of volumes that PrusaSlicer slices at full height
    with two filaments (profile ``assembly.ini``)."""
    return PrintProject.of([assembly_object(assembly, meshes)], materials, metadata)


def plate_project(
    plate,
    meshes: dict[str, tuple[str, Mesh]],
    materials: dict[str, str],
    metadata: dict[str, str],
    settings: dict[str, tuple[tuple[str, str], ...]] | None = None,
) -> PrintProject:
    """One print plate (:class:`fabkit.generators.plates.Plate`) as a PrusaSlicer project: one
    object per part, one build item (PrusaSlicer: one instance) per copy at its place on the bed,
    all on extruder 1 (a plate holds one material; load ``rigid.ini`` or ``flexible.ini``).

    ``meshes``: part name -> (material kind, mesh in print orientation); ``settings``: part
    name -> PrusaSlicer settings of its object (e.g. :data:`PART_SUPPORT`)."""
    settings = settings or {}
    placements: dict[str, list[Placement]] = {}
    for item in plate.items:
        placements.setdefault(item.part, []).append(Placement(item.dx, item.dy, 0.0, item.angle))
    objects = [
        PrintObject(name, (Volume(name, meshes[name][0], meshes[name][1]),), settings.get(name, ()))
        for name in placements
    ]
    kinds = {meshes[name][0] for name in placements}
    return PrintProject.of(objects, materials, metadata, placements, extruders={k: 1 for k in kinds})
