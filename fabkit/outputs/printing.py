"""Print outputs: STEP, 3MF and STL of the spine disc, ligament and terminations, the spine
assembly (multi-material 3MF and STEP) and print-report.json (volumes, masses, fits)."""

from __future__ import annotations

import json

from fabkit.bundle import BuildContext, Product, output
from fabkit.outputs.laser import provenance


@output("printed-parts", "print")
def printed_parts(ctx: BuildContext) -> list[Product]:
    from fabkit.exporters.solids import mesh_of, step_bytes, stl_bytes, threemf_bytes
    from fabkit.generators.parts import (
        bounds,
        measured_central_gap,
        printable_parts,
        spine_assembly,
    )

    design = ctx.design
    materials = {"rigid": design.materials.rigid.name, "flexible": design.materials.flexible.name}
    density = {"rigid": design.materials.rigid.density, "flexible": design.materials.flexible.density}
    pr = design.printer
    products, report_parts = [], []
    for part in printable_parts(design, ctx.derived):
        ctx.progress(f"{part.name}: model, tessellate, export")
        mesh = mesh_of(part.solid)
        meta = provenance(ctx, title=part.name, material=materials[part.material])
        stem = f"print/{part.name}"
        products += [
            Product(part.role, f"{stem}.step", step_bytes([part.solid], [part.name])),
            Product(part.role, f"{stem}.3mf",
                    threemf_bytes([(part.name, part.material, mesh)], materials, meta)),
            Product(part.role, f"{stem}.stl", stl_bytes(mesh)),
        ]
        bb = bounds(part.solid)
        size = sorted(bb.size[:2])
        bed = sorted((pr.build_x, pr.build_y))
        volume = part.solid.Volume()
        report_parts.append({
            "name": part.name, "role": part.role, "material": materials[part.material],
            "count": part.count, "orientation": part.orientation,
            "volume_mm3": volume, "mass_g": volume * 1e-3 * density[part.material],
            "bounding_box_mm": list(bb.size),
            "fits_build_volume": size[0] <= bed[0] and size[1] <= bed[1]
            and bb.size[2] <= pr.build_z,
        })
    ctx.progress("spine assembly: model, tessellate, export")
    assembly = spine_assembly(design)
    bodies = [(b.name, b.material, mesh_of(b.solid)) for b in assembly.bodies]
    meta = provenance(ctx, title="spine assembly (neutral length, pre-assembled)")
    products += [
        Product("spine-assembly", "print/spine-assembly.3mf",
                threemf_bytes(bodies, materials, meta)),
        Product("spine-assembly", "print/spine-assembly.step",
                step_bytes([b.solid for b in assembly.bodies], [b.name for b in assembly.bodies])),
    ]
    totals: dict[str, float] = {}
    for p in report_parts:
        totals[p["material"]] = totals.get(p["material"], 0.0) + p["mass_g"] * p["count"]
    rigid = [b for b in assembly.bodies if b.material == "rigid"]
    abb = [bounds(b.solid) for b in assembly.bodies]
    report = {
        "schema": "fabkit.print-report", "schema_version": 1,
        "parts": report_parts,
        "filament_mass_g": totals,
        "spine_assembly": {
            "bodies": len(assembly.bodies),
            "rigid_length_mm": sum(bounds(b.solid).size[2] for b in rigid),
            "height_mm": max(b.zmax for b in abb) - min(b.zmin for b in abb),
            "fits_build_volume": (max(b.zmax for b in abb) - min(b.zmin for b in abb))
            <= pr.build_z,
        },
        "central_gap_mm": {"measured_on_model": measured_central_gap(design),
                           "design_rule": ctx.derived.spine_central_gap_mm},
    }
    products.append(Product("print-report", "print/print-report.json",
                            (json.dumps(report, indent=2) + "\n").encode()))
    return products
