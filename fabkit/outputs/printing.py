"""Print outputs: STEP, 3MF and STL of the spine disc, ligament and terminations, the spine
assembly (multi-material 3MF and STEP) and print-report.json (volumes, masses, fits)."""

from __future__ import annotations

import json

from fabkit.bundle import BuildContext, Product, output
from fabkit.outputs import shared
from fabkit.outputs.laser import provenance


def material_names(ctx: BuildContext) -> dict[str, str]:
    m = ctx.design.materials
    return {"rigid": m.rigid.name, "flexible": m.flexible.name}


def print_report(ctx: BuildContext) -> dict:
    """Volumes, masses, counts and fits of the printed parts, measured on the CAD models."""
    return ctx.memo("print-report", lambda: _print_report(ctx))


def _print_report(ctx: BuildContext) -> dict:
    from fabkit.generators.parts import bounds, measured_central_gap

    design, pr = ctx.design, ctx.design.printer
    names = material_names(ctx)
    density = {"rigid": design.materials.rigid.density,
               "flexible": design.materials.flexible.density}
    parts = []
    for part in shared.parts(ctx):
        bb = bounds(part.solid)
        size, bed = sorted(bb.size[:2]), sorted((pr.build_x, pr.build_y))
        volume = part.solid.Volume()
        parts.append({
            "name": part.name, "role": part.role, "material": names[part.material],
            "count": part.count, "orientation": part.orientation, "volume_mm3": volume,
            "mass_g": volume * 1e-3 * density[part.material], "bounding_box_mm": list(bb.size),
            "fits_build_volume": size[0] <= bed[0] and size[1] <= bed[1]
            and bb.size[2] <= pr.build_z,
        })
    totals: dict[str, float] = {}
    for p in parts:
        totals[p["material"]] = totals.get(p["material"], 0.0) + p["mass_g"] * p["count"]
    assembly = shared.assembly(ctx)
    boxes = [bounds(b.solid) for b in assembly.bodies]
    height = max(b.zmax for b in boxes) - min(b.zmin for b in boxes)
    return {
        "schema": "fabkit.print-report", "schema_version": 1,
        "parts": parts,
        "filament_mass_g": totals,
        "spine_assembly": {
            "bodies": len(assembly.bodies),
            "rigid_length_mm": sum(bounds(b.solid).size[2] for b in assembly.bodies
                                   if b.material == "rigid"),
            "height_mm": height, "fits_build_volume": height <= pr.build_z,
        },
        "central_gap_mm": {"measured_on_model": measured_central_gap(design),
                           "design_rule": ctx.derived.spine_central_gap_mm},
    }


@output("printed-parts", "print")
def printed_parts(ctx: BuildContext) -> list[Product]:
    from fabkit.exporters.solids import step_bytes, stl_bytes, threemf_bytes

    materials = material_names(ctx)
    products = []
    for part in shared.parts(ctx):
        ctx.progress(f"{part.name}: tessellate, export")
        mesh = shared.mesh(ctx, part.name, part.solid)
        meta = provenance(ctx, title=part.name, material=materials[part.material])
        stem = f"print/{part.name}"
        products += [
            Product(part.role, f"{stem}.step", step_bytes([part.solid], [part.name])),
            Product(part.role, f"{stem}.3mf",
                    threemf_bytes([(part.name, part.material, mesh)], materials, meta)),
            Product(part.role, f"{stem}.stl", stl_bytes(mesh)),
        ]
    ctx.progress("spine assembly: tessellate, export")
    assembly = shared.assembly(ctx)
    bodies = [(b.name, b.material, shared.mesh(ctx, f"asm:{b.name}", b.solid))
              for b in assembly.bodies]
    meta = provenance(ctx, title="spine assembly (neutral length, pre-assembled)")
    products += [
        Product("spine-assembly", "print/spine-assembly.3mf",
                threemf_bytes(bodies, materials, meta)),
        Product("spine-assembly", "print/spine-assembly.step",
                step_bytes([b.solid for b in assembly.bodies], [b.name for b in assembly.bodies])),
        Product("print-report", "print/print-report.json",
                (json.dumps(print_report(ctx), indent=2) + "\n").encode()),
    ]
    return products
