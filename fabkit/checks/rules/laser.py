"""What the laser cutter can make (LC4xx). The docstring of each rule is its documentation."""

from __future__ import annotations

import numpy as np

from fabkit.checks.registry import Check, Severity, rule
from fabkit.derived import Derived
from fabkit.params.model import LinkDesign

E, W = Severity.ERROR, Severity.WARNING


@rule("LC401", "piece-fits-bed", E, "flaps.turns_per_piece",
      "fewer turns per piece, or a larger laser bed")
def piece_fits_bed(p: LinkDesign, d: Derived) -> list[Check]:
    """One cut piece (an annular sector of the developed cone spanning its turns) fits the laser
    bed inside its margins and above the label strip, longer side along the longer bed side."""
    bed_w, bed_h = d.laser_usable_width_mm, d.laser_usable_height_mm
    piece_w, piece_h = d.piece_width_mm, d.piece_height_mm
    return [Check("piece width", np.maximum(piece_w, piece_h), "<=", np.maximum(bed_w, bed_h), "mm"),
            Check("piece height", np.minimum(piece_w, piece_h), "<=", np.minimum(bed_w, bed_h),
                  "mm")]


@rule("LC404", "membrane-fits-bed", E, "laser.bed_height",
      "a larger laser bed, or cut the membranes by hand from the printed sizes")
def membrane_fits_bed(p: LinkDesign, d: Derived) -> list[Check]:
    """Each membrane blank (circumference + overlap wide, neutral length + seats long) fits the
    laser bed inside its margins and above the label strip."""
    kerf, width, height = p.laser.kerf, d.laser_usable_width_mm, d.laser_usable_height_mm
    return [Check("outer membrane width", d.outer_membrane_width_mm + kerf, "<=", width, "mm"),
            Check("outer membrane length", d.outer_membrane_height_mm + kerf, "<=", height,
                  "mm")]


@rule("LC402", "hole-cuttable", E, "flaps.guide_hole_diameter",
      "enlarge the guide holes and slots")
def hole_cuttable(p: LinkDesign, d: Derived) -> list[Check]:
    """Holes and slots survive kerf compensation with a width of at least the sheet thickness (the
    smallest feature a laser cuts cleanly): diameter - kerf >= t."""
    f, lz = p.flaps, p.laser
    return [Check("guide hole after kerf", f.guide_hole_diameter - lz.kerf, ">=",
                  f.sheet_thickness, "mm"),
            Check("slot width after kerf", f.slot_width - lz.kerf, ">=", f.sheet_thickness, "mm")]


@rule("LC403", "web-vs-kerf", W, "laser.min_web",
      "a web narrower than two kerfs or two sheet thicknesses tears or burns through")
def web_vs_kerf(p: LinkDesign, d: Derived) -> Check:
    """The minimum web is at least twice the kerf and twice the sheet thickness."""
    need = np.maximum(2 * p.laser.kerf, 2 * p.flaps.sheet_thickness)
    return Check("minimum web", p.laser.min_web, ">=", need, "mm")
