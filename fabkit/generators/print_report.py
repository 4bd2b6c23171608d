"""The print report: volumes, masses, counts and fits of the printed parts, measured on the CAD
models (print/print-report.json, and the masses the bill of materials and the guide use)."""

from __future__ import annotations

from fabkit.derived import Derived
from fabkit.generators.parts import Assembly, Part, bounds, measured_central_gap
from fabkit.params.model import LinkDesign


def material_names(design: LinkDesign) -> dict[str, str]:
    m = design.materials
    return {"rigid": m.rigid.name, "flexible": m.flexible.name}


def print_report(design: LinkDesign, derived: Derived, parts: list[Part], assembly: Assembly) -> dict:
    """Volumes, masses, counts and fits of the printed parts, measured on the CAD models."""
    pr = design.printer
    names = material_names(design)
    density = {"rigid": design.materials.rigid.density, "flexible": design.materials.flexible.density}
    rows: list[dict] = []
    for part in parts:
        bb = bounds(part.solid)
        size, bed = sorted(bb.size[:2]), sorted((pr.build_x, pr.build_y))
        volume = part.solid.Volume()
        rows.append(
            {
                "name": part.name,
                "role": part.role,
                "material": names[part.material],
                "count": part.count,
                "orientation": part.orientation,
                "volume_mm3": volume,
                "mass_g": volume * 1e-3 * density[part.material],
                "bounding_box_mm": list(bb.size),
                "fits_build_volume": size[0] <= bed[0] and size[1] <= bed[1] and bb.size[2] <= pr.build_z,
            }
        )
    totals: dict[str, float] = {}
    for p in rows:
        totals[p["material"]] = totals.get(p["material"], 0.0) + p["mass_g"] * p["count"]
    boxes = [bounds(b.solid) for b in assembly.bodies]
    height = max(b.zmax for b in boxes) - min(b.zmin for b in boxes)
    return {
        "schema": "fabkit.print-report",
        "schema_version": 1,
        "parts": rows,
        "filament_mass_g": totals,
        "spine_assembly": {
            "bodies": len(assembly.bodies),
            "rigid_length_mm": sum(bounds(b.solid).size[2] for b in assembly.bodies if b.material == "rigid"),
            "height_mm": height,
            "fits_build_volume": height <= pr.build_z,
        },
        "central_gap_mm": {
            "measured_on_model": measured_central_gap(design),
            "design_rule": derived.spine_central_gap_mm,
        },
    }
