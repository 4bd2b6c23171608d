"""Print plates: copies of printed parts arranged on the printer's bed without overlap.

Each part is laid in its print orientation, its footprint taken as the convex hull of its mesh's
projection on the bed (shapely; it contains the true footprint, so hulls that do not overlap are
parts that do not overlap), and the copies of one material are packed in shelves (rows filled left
to right, the tallest first), as many plates as the bed needs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fabkit.generators.mesh import Mesh


@dataclass(frozen=True)
class PlatePart:
    """A part to print: its mesh in print orientation, footprint's lower-left corner at the origin
    and bottom at z = 0 (mm), its material kind and how many copies."""

    name: str
    kind: str
    mesh: Mesh
    count: int

    @property
    def size_mm(self) -> tuple[float, float]:
        hi = self.mesh.vertices[:, :2].max(axis=0)
        return float(hi[0]), float(hi[1])


@dataclass(frozen=True)
class Placement:
    part: str
    copy: int  # 1, 2, ... over every plate
    x_mm: float
    y_mm: float


@dataclass
class Plate:
    """One bed of one material: the placements of the copies on it (translations, mm)."""

    kind: str
    number: int  # 1, 2, ... per material
    bed_mm: float
    placements: list[Placement] = field(default_factory=list)


def laid_flat(mesh: Mesh, lay_down: bool = False) -> Mesh:
    """``mesh`` in print orientation, moved so that its bounding box starts at the origin;
    ``lay_down``: a part modelled standing along z (a spine) is turned to lie along the bed's x."""
    v = mesh.vertices
    if lay_down:  # rotate about y: z -> x (a proper rotation keeps the faces outward)
        v = np.column_stack([v[:, 2], v[:, 1], -v[:, 0]])
    return Mesh(v - v.min(axis=0), mesh.faces)


def footprint(mesh: Mesh, x_mm: float = 0.0, y_mm: float = 0.0):
    """The convex hull of the projection of ``mesh`` moved by (x, y) on the bed (a shapely
    polygon, mm)."""
    from shapely.geometry import MultiPoint

    return MultiPoint(mesh.vertices[:, :2] + [x_mm, y_mm]).convex_hull


def pack_plates(
    parts: list[PlatePart], bed_mm: float, margin_mm: float = 5.0, gap_mm: float = 5.0
) -> list[Plate]:
    """Shelf packing of every copy of ``parts`` on square beds of side ``bed_mm``, one set of
    plates per material kind; copies keep ``gap_mm`` between their bounding boxes and
    ``margin_mm`` from the bed's edges.

    Raises
    ------
    ValueError
        A part larger than the usable bed.
    """
    usable = bed_mm - 2 * margin_mm
    plates: list[Plate] = []
    for kind in sorted({p.kind for p in parts}):
        mine = sorted((p for p in parts if p.kind == kind), key=lambda p: -p.size_mm[1])
        numbers: dict[str, int] = {}
        plate = Plate(kind, 1, bed_mm)
        x = y = shelf = 0.0
        for p in mine:
            w, h = p.size_mm
            if w > usable or h > usable:
                raise ValueError(
                    f"{p.name}: {w:.1f} x {h:.1f} mm does not fit the usable bed "
                    f"({usable:g} x {usable:g} mm: bed {bed_mm:g} mm less "
                    f"{margin_mm:g} mm margins)"
                )
            for _ in range(p.count):
                if x + w > usable:  # next shelf
                    x, y, shelf = 0.0, y + shelf + gap_mm, 0.0
                if y + h > usable:  # next plate
                    plates.append(plate)
                    plate = Plate(kind, plate.number + 1, bed_mm)
                    x = y = shelf = 0.0
                numbers[p.name] = numbers.get(p.name, 0) + 1
                plate.placements.append(Placement(p.name, numbers[p.name], margin_mm + x, margin_mm + y))
                x += w + gap_mm
                shelf = max(shelf, h)
        plates.append(plate)
    return plates
