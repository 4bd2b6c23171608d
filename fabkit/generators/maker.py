"""What a maker needs besides the files, computed from the design: the tool list, the adhesives
with amounts and cure times, the orderable hardware and consumables (bolt length and nuts, pump
and fittings), and the laser settings per layer and material. Plain rows (lists of strings or
:class:`fabkit.generators.bom.BomRow`) that the guide and the bill of materials print.

Amounts are estimates with their formula in the docstring; cure times are typical values of the
named adhesive types at 20 C (check the data sheet of the product you buy).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fabkit.derived import Derived
from fabkit.generators.bom import BomRow
from fabkit.params.model import LinkDesign

ISO_4762_M3_LENGTHS_MM = (6, 8, 10, 12, 16, 20, 25, 30, 35, 40)
"""Stock lengths of M3 socket-head cap screws (ISO 4762)."""
M3_NUT_HEIGHT_MM = 2.4  # ISO 4032
M3_WASHER_MM = 0.5  # ISO 7089
MOUNTING_PLATE_MM = 5.0
"""Thickness assumed for the robot's mating flange (the design does not know it)."""
CA_G_PER_JOINT = 0.05
"""Cyanoacrylate gel per small joint (a drop), g."""
GLUE_FILM_MM = 0.2
"""Epoxy film in a seat, mm; the amount is doubled for mixing loss."""
LATEX_FILM_MM = 0.1
"""Latex adhesive film per coat, mm; two coats (contact adhesive)."""


def bolt_length(design: LinkDesign) -> int:
    """Shortest stock M3 bolt through the flange, a mating plate, a washer and a nut, with at
    least one thread (0.5 mm) showing: flange + plate + washer + nut + 0.5 mm, rounded up."""
    need = design.terminations.flange_thickness + MOUNTING_PLATE_MM + M3_WASHER_MM + M3_NUT_HEIGHT_MM + 0.5
    return next((n for n in ISO_4762_M3_LENGTHS_MM if n >= need), math.ceil(need))


@dataclass(frozen=True)
class Adhesive:
    name: str
    joints: str
    amount: float
    unit: str  # "g" or "ml"
    handling: str
    full_cure: str


def adhesives(design: LinkDesign, derived: Derived) -> list[Adhesive]:
    """The adhesives, where each goes, how much and how long it needs.

    - cyanoacrylate: one drop (0.05 g) per joint: hose in its socket, every ligament end in its
      seat, the spine's end supports in both terminations;
    - epoxy: a film in each of the six seats (three per termination), circumference x seat
      length x 0.2 mm, doubled for mixing loss;
    - latex adhesive: two coats of 0.1 mm on both membrane seams (overlap x blank length)."""
    s, t, m = design.spine, design.terminations, design.membranes
    lay = derived.termination
    joints = 1 + 2 * derived.ligament_count + 2 * s.ligaments_per_gap
    seats = (lay.inner_seat_radius, lay.inner_seat_radius + derived.layer_stack_mm, lay.outer_seat_radius)
    epoxy_mm3 = 2 * sum(2 * math.pi * r * t.seat_length * GLUE_FILM_MM for r in seats) * 2
    seam_mm2 = m.glue_overlap * (derived.inner_membrane_height_mm + derived.outer_membrane_height_mm)
    latex_mm3 = 2 * seam_mm2 * LATEX_FILM_MM * 2  # two coats, both faces
    return [
        Adhesive(
            "Cyanoacrylate gel (superglue)",
            f"{joints} joints: hose, ligaments, spine ends",
            round(joints * CA_G_PER_JOINT, 1),
            "g",
            "30-60 s",
            "24 h",
        ),
        Adhesive(
            "Epoxy, slow (30 min)",
            "6 seats: inner membrane, layers, outer membrane x 2",
            round(epoxy_mm3 / 1000, 1),
            "ml",
            "3-5 h",
            "24 h",
        ),
        Adhesive(
            "Latex contact adhesive (Copydex)",
            "2 membrane seams",
            round(latex_mm3 / 1000, 1),
            "ml",
            "10-15 min touch-dry, then join",
            "24 h",
        ),
    ]


def adhesive_rows(design: LinkDesign, derived: Derived) -> list[list[str]]:
    """The adhesives as a guide table."""
    rows = [["adhesive", "where", "amount", "handling", "full cure"]]
    for a in adhesives(design, derived):
        rows.append([a.name, a.joints, f"{a.amount:g} {a.unit}", a.handling, a.full_cure])
    return rows


def tool_list(design: LinkDesign) -> list[list[str]]:
    """Tools for the handwork, with what each is for."""
    f, t = design.flaps, design.terminations
    return [
        ["tool", "for"],
        [
            f"Sewing needle, eye under {f.guide_hole_diameter:g} mm",
            f"the line through the {f.guide_hole_diameter:g} mm guide holes and the slots",
        ],
        ["Small spring clamps or binder clips (6)", "hold a piece's loops and the seams while they set"],
        ["Steel ruler, 300 mm", "check the 100 mm reference line of every laser sheet"],
        ["Scalpel and cutting mat", "trim the layer tube at the termination shoulder"],
        ["Hex key 2.5 mm and 5.5 mm spanner", f"the M3 x {bolt_length(design)} mounting bolts"],
        ["Hose clamp or cable tie", f"the {t.port_outer_diameter:g} mm PVC hose on the port"],
        ["Vacuum pump and gauge", f"jam the link (-{design.jamming.pressure:g} kPa), check for leaks"],
        ["Mixing cups and sticks, gloves", "epoxy"],
    ]


def hardware_rows(design: LinkDesign) -> list[BomRow]:
    """Orderable hardware: bolts with their length, nuts, washers, pump and fittings."""
    t = design.terminations
    n = 2 * t.bolt_count
    length = bolt_length(design)
    return [
        BomRow(
            "hardware",
            f"Socket head cap screw M3 x {length} (ISO 4762)",
            n,
            "pcs",
            f"flange {t.flange_thickness:g} mm + mating plate {MOUNTING_PLATE_MM:g} mm + washer + nut",
        ),
        BomRow("hardware", "Hex nut M3 (ISO 4032)", n, "pcs", "one per bolt"),
        BomRow("hardware", "Washer M3 (ISO 7089)", n, "pcs", "under the nut"),
        BomRow(
            "hardware",
            f"Vacuum pump, diaphragm, to -{design.jamming.pressure:g} kPa",
            1,
            "pcs",
            "with a gauge; any pump that holds the jamming pressure",
        ),
        BomRow(
            "hardware",
            f"Barbed hose connector {t.port_inner_diameter:g} mm",
            1,
            "pcs",
            "PVC hose to the pump",
        ),
    ]


@dataclass(frozen=True)
class LaserLayer:
    material: str
    layer: str
    purpose: str
    power: float  # %
    speed: float  # %
    ppi: int


def laser_settings(design: LinkDesign) -> list[LaserLayer]:
    """What each layer of each laser file is for, with its power and speed ([laser] parameters;
    defaults for a 50 W CO2 laser such as the ULS VLS 3.50). REFERENCE is marked like ENGRAVE
    and never cut: measure it after cutting."""
    lz, m = design.laser, design.materials
    ppi = lz.pulses_per_inch
    return [
        LaserLayer(
            m.sheet.name,
            "ENGRAVE",
            "labels, arrows: mark, do not cut",
            lz.sheet_engrave_power,
            lz.sheet_engrave_speed,
            ppi,
        ),
        LaserLayer(
            m.sheet.name,
            "REFERENCE",
            "100 mm line: mark, then measure",
            lz.sheet_engrave_power,
            lz.sheet_engrave_speed,
            ppi,
        ),
        LaserLayer(
            m.sheet.name,
            "CUT_INNER",
            "holes and slots: cut first",
            lz.sheet_cut_power,
            lz.sheet_cut_speed,
            ppi,
        ),
        LaserLayer(
            m.sheet.name, "CUT_OUTER", "outer contours: cut last", lz.sheet_cut_power, lz.sheet_cut_speed, ppi
        ),
        LaserLayer(
            m.membrane.name,
            "SCORE",
            "glue line: faint mark or pen, never through",
            lz.membrane_score_power,
            lz.membrane_score_speed,
            ppi,
        ),
        LaserLayer(
            m.membrane.name,
            "ENGRAVE",
            "labels: faint mark",
            lz.membrane_score_power,
            lz.membrane_score_speed,
            ppi,
        ),
        LaserLayer(
            m.membrane.name,
            "REFERENCE",
            "100 mm line: faint mark",
            lz.membrane_score_power,
            lz.membrane_score_speed,
            ppi,
        ),
        LaserLayer(
            m.membrane.name,
            "CUT_OUTER",
            "blank outline: cut",
            lz.membrane_cut_power,
            lz.membrane_cut_speed,
            ppi,
        ),
    ]


def laser_settings_rows(design: LinkDesign) -> list[list[str]]:
    """The laser settings as a guide table (in the order the laser runs them)."""
    rows = [["material", "layer", "what it is for", "power %", "speed %", "PPI"]]
    for s in laser_settings(design):
        rows.append([s.material, s.layer, s.purpose, f"{s.power:g}", f"{s.speed:g}", str(s.ppi)])
    return rows
