"""What the laser cutter can make (LC4xx). The docstring of each rule is its documentation."""

from __future__ import annotations

import numpy as np

from fabkit.checks.registry import Check, Severity, rule
from fabkit.derived import Derived
from fabkit.params.model import LinkDesign

E, W = Severity.ERROR, Severity.WARNING


@rule("LC401", "piece-fits-bed", E, "flaps.turns_per_piece", "fewer turns per piece, or a larger laser bed")
def piece_fits_bed(p: LinkDesign, d: Derived) -> list[Check]:
    """One cut piece (an annular sector of the developed cone spanning its turns) fits the laser
    bed inside its margins and above the label strip, longer side along the longer bed side."""
    bed_w, bed_h = d.laser_usable_width_mm, d.laser_usable_height_mm
    piece_w, piece_h = d.piece_width_mm, d.piece_height_mm
    return [
        Check("piece width", np.maximum(piece_w, piece_h), "<=", np.maximum(bed_w, bed_h), "mm"),
        Check("piece height", np.minimum(piece_w, piece_h), "<=", np.minimum(bed_w, bed_h), "mm"),
    ]


@rule(
    "LC404",
    "membrane-fits-bed",
    E,
    "spine.segment_count",
    "a larger laser bed, a shorter spine or a smaller diameter, or cut the membranes by hand from "
    "the printed sizes",
)
def membrane_fits_bed(p: LinkDesign, d: Derived) -> list[Check]:
    """Each membrane blank (circumference + overlap wide, neutral length + seats long) fits the
    laser bed inside its margins and above the label strip, turned as the flap pieces are: its
    longer side along the longer side of the usable bed. The finding names the parameter that
    sets the blank's side: the tube diameter for its width, the spine (the stack-up) for its length."""
    kerf = p.laser.kerf
    short_bed = np.minimum(d.laser_usable_width_mm, d.laser_usable_height_mm)
    long_bed = np.maximum(d.laser_usable_width_mm, d.laser_usable_height_mm)
    out = []
    for name, width, length in (
        ("inner", d.inner_membrane_width_mm, d.inner_membrane_height_mm),
        ("outer", d.outer_membrane_width_mm, d.outer_membrane_height_mm),
    ):
        # the parameter behind each side: the diameter sets the width, the spine (the stack-up)
        # the length; a batch names them as for its usual case, the width the shorter side
        wide = not bool(np.all(width <= length))
        short_where, long_where = (
            ("spine.segment_count", "flaps.diameter") if wide else ("flaps.diameter", "spine.segment_count")
        )
        out.append(
            Check(
                f"{name} membrane's shorter side (along the shorter bed side)",
                np.minimum(width, length) + kerf,
                "<=",
                short_bed,
                "mm",
                where=short_where,
            )
        )
        out.append(
            Check(
                f"{name} membrane's longer side (along the longer bed side)",
                np.maximum(width, length) + kerf,
                "<=",
                long_bed,
                "mm",
                where=long_where,
            )
        )
    return out


@rule("LC402", "hole-cuttable", E, "flaps.guide_hole_diameter", "enlarge the guide holes and slots")
def hole_cuttable(p: LinkDesign, d: Derived) -> list[Check]:
    """Holes and slots survive kerf compensation with a width of at least the sheet thickness (the
    smallest feature a laser cuts cleanly): diameter - kerf >= t."""
    f, lz = p.flaps, p.laser
    return [
        Check(
            "guide hole after kerf",
            f.guide_hole_diameter - lz.kerf,
            ">=",
            f.sheet_thickness,
            "mm",
            where="flaps.guide_hole_diameter",
        ),
        Check(
            "slot width after kerf",
            f.slot_width - lz.kerf,
            ">=",
            f.sheet_thickness,
            "mm",
            where="flaps.slot_width",
        ),
    ]


@rule(
    "LC403",
    "web-vs-kerf",
    W,
    "laser.min_web",
    "a web narrower than two kerfs or two sheet thicknesses tears or burns through",
)
def web_vs_kerf(p: LinkDesign, d: Derived) -> Check:
    """The minimum web is at least twice the kerf and twice the sheet thickness."""
    need = np.maximum(2 * p.laser.kerf, 2 * p.flaps.sheet_thickness)
    return Check("minimum web", p.laser.min_web, ">=", need, "mm")
