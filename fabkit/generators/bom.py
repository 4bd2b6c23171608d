"""The bill of materials, computed from the design: one list feeds bom.csv and the assembly guide.

Quantities and how they are computed (docs/walkthrough.md):

- Mylar: the laser sheets the nested flap pieces need, at the bed size;
- latex: the area of the two membrane blanks;
- filament: the print model (perimeters, top/bottom layers, infill at the [printer] settings) of
  each printed part x its density x the count the link needs;
- PVC tube: ``terminations.vacuum_tube_length``;
- line: the sewing route measured on the 3D wrap, with slack and tie-offs;
- bolts (with their length), and nuts or heat-set inserts by ``terminations.mounting``: the bolt
  circle of both terminations;
- adhesives: by joint (chapter, tutorial "Final Assembly").
"""

from __future__ import annotations

from dataclasses import dataclass

from fabkit.params.model import LinkDesign


@dataclass(frozen=True)
class BomRow:
    category: str
    item: str
    quantity: float
    unit: str
    notes: str

    def quantity_text(self) -> str:
        q = self.quantity
        return f"{q:.0f}" if float(q).is_integer() else f"{q:.1f}" if q >= 10 else f"{q:.2f}"


def bill_of_materials(
    design: LinkDesign,
    *,
    sheets: int,
    latex_area_mm2: float,
    latex_sheet_mm: tuple[float, float],
    filament_g: dict[str, float],
    line_mm: float,
    part_counts: dict[str, int],
    support_g: dict[str, float] | None = None,
) -> list[BomRow]:
    m, t, lz = design.materials, design.terminations, design.laser
    rows = [
        BomRow(
            "material",
            m.sheet.name,
            sheets,
            "sheets",
            f"{lz.bed_width:g} x {lz.bed_height:g} mm, one per laser file",
        ),
        BomRow(
            "material",
            m.membrane.name,
            round(latex_area_mm2 / 100, 1),
            "cm2",
            f"two blanks, from a sheet of at least {latex_sheet_mm[0]:.0f} x {latex_sheet_mm[1]:.0f} mm",
        ),
    ]
    for kind, name in (("rigid", m.rigid.name), ("flexible", m.flexible.name)):
        support = (support_g or {}).get(name, 0.0)
        rows.append(
            BomRow(
                "material",
                f"{name} filament",
                round(filament_g.get(name, 0.0) + support, 1),
                "g",
                f"{kind} printed parts (print model at "
                f"{design.printer.layer_height:g} mm layers, "
                f"{getattr(design.printer, kind + '_infill'):g} % infill)"
                + (f", {support:.1f} g of it support (print report)" if support > 0 else ""),
            )
        )
    rows += [
        BomRow(
            "material",
            f"PVC hose {t.port_inner_diameter:g} mm ID x {t.port_outer_diameter:g} mm OD",
            t.vacuum_tube_length,
            "mm",
            "from the vacuum port to the pump",
        ),
        BomRow(
            "material",
            "Braided line 0.6 mm",
            round(line_mm / 1000, 2),
            "m",
            "sewing route + 10 % slack + 2 x 150 mm tie-off",
        ),
        *mounting_rows(design),
        BomRow("printed", "Spine disc", part_counts["spine-disc"], "pcs", m.rigid.name),
        BomRow(
            "printed",
            "Spine end support",
            part_counts.get("spine-end-support", 2),
            "pcs",
            f"{m.rigid.name}; glued into the terminations' sockets",
        ),
        BomRow(
            "printed",
            "Spine ligament (beam pair)",
            part_counts["spine-ligament"],
            "pcs",
            f"{m.flexible.name}; or print the spine pre-assembled (spine-assembly.3mf)",
        ),
        BomRow(
            "printed",
            "Termination, proximal",
            1,
            "pcs",
            m.rigid.name + (", vacuum port" if t.vacuum_end == "proximal" else ""),
        ),
        BomRow(
            "printed",
            "Termination, distal",
            1,
            "pcs",
            m.rigid.name + (", vacuum port" if t.vacuum_end == "distal" else ""),
        ),
        BomRow(
            "adhesive",
            "Cyanoacrylate (superglue gel)",
            1 + 2 * part_counts["spine-ligament"] + 2 * design.spine.ligaments_per_gap,
            "joints",
            "PVC hose in its socket; ligaments in their seats; spine to both terminations",
        ),
        BomRow(
            "adhesive",
            "Epoxy (slow)",
            6,
            "joints",
            "inner membrane, layers and outer membrane on each termination",
        ),
        BomRow(
            "adhesive",
            "Latex adhesive (Copydex)",
            2,
            "seams",
            f"close each membrane with a {design.membranes.glue_overlap:g} mm overlap",
        ),
    ]
    return rows


def mounting_rows(design: LinkDesign) -> list[BomRow]:
    """Bolts with their length, and the nuts or heat-set inserts the mounting needs (both ends)."""
    t = design.terminations
    n = 2 * t.bolt_count
    thread = f"M{t.bolt_thread:g}"
    where = {
        "through": "through the flanges into the joints' threads, heads on the flange",
        "nut-trap": "from the joint side through each flange into a trapped nut",
        "insert": "from the joint side into the heat-set inserts",
    }[t.mounting]
    rows = [
        BomRow("hardware", f"Socket head bolt {thread} x {t.bolt_length:g} mm (ISO 4762)", n, "pcs", where)
    ]
    if t.mounting == "nut-trap":
        rows.append(
            BomRow(
                "hardware",
                f"Hex nut {thread} (ISO 4032), {t.nut_width:g} mm across flats",
                n,
                "pcs",
                "pressed into the flanges' nut traps",
            )
        )
    if t.mounting == "insert":
        rows.append(
            BomRow(
                "hardware",
                f"Heat-set insert {thread} x {t.insert_length:g} mm",
                n,
                "pcs",
                f"{t.insert_diameter:g} mm bores in the mounting faces",
            )
        )
    return rows
