"""What the printer can make (PR3xx). The docstring of each rule is its documentation."""

from __future__ import annotations

import numpy as np

from fabkit.checks.registry import Check, Severity, rule
from fabkit.derived import Derived
from fabkit.params.model import LinkDesign

E, W = Severity.ERROR, Severity.WARNING


@rule("PR301", "disc-wall", E, "spine.bore",
      "narrow the bore or widen the segments")
def disc_wall(p: LinkDesign, d: Derived) -> Check:
    """The disc ring is printable: (D_s - bore)/2 >= 2 x minimum wall (a ring carries the ligament
    seats)."""
    wall = d.min_wall_mm
    return Check("disc ring width", (p.spine.segment_diameter - p.spine.bore) / 2, ">=", 2 * wall,
                 "mm")


@rule("PR302", "beam-wall", E, "spine.beam_thickness",
      "thicken the beams or use a finer nozzle")
def beam_wall(p: LinkDesign, d: Derived) -> Check:
    """A ligament beam is at least the minimum wall: lines x nozzle."""
    wall = d.min_wall_mm
    return Check("beam thickness", p.spine.beam_thickness, ">=", wall, "mm")


@rule("PR303", "termination-wall", E, "terminations.wall",
      "thicken the termination walls or use a finer nozzle")
def termination_wall(p: LinkDesign, d: Derived) -> Check:
    """The termination walls are at least the minimum wall: lines x nozzle."""
    wall = d.min_wall_mm
    return Check("termination wall", p.terminations.wall, ">=", wall, "mm")


@rule("PR304", "parts-fit-printer", E, "printer.build_x",
      "use a larger printer or a smaller link diameter")
def parts_fit_printer(p: LinkDesign, d: Derived) -> list[Check]:
    """Each printed part fits the build volume in its print orientation: discs and terminations
    stand on their end face (diameter across x and y, height along z); a ligament lies on its side
    (one continuous zig-zag strip per 120 deg, the spine's neutral length, along the longer bed
    axis)."""
    pr = p.printer
    flange = 2 * d.termination.flange_radius
    return [
        Check("termination diameter", flange, "<=", np.minimum(pr.build_x, pr.build_y), "mm"),
        Check("termination length", p.terminations.length, "<=", pr.build_z, "mm"),
        Check("disc diameter", p.spine.segment_diameter, "<=", np.minimum(pr.build_x, pr.build_y),
              "mm"),
        Check("ligament length", d.spine_length_neutral_mm, "<=", np.maximum(pr.build_x, pr.build_y),
              "mm"),
    ]


@rule("PR305", "spine-assembly-height", W, "printer.build_z",
      "print the spine as separate discs and ligaments, or use a taller printer")
def spine_assembly_height(p: LinkDesign, d: Derived) -> Check:
    """The pre-assembled multi-material spine, printed standing at neutral length, fits under the
    build height; otherwise print it in parts."""
    return Check("spine height at neutral length", d.spine_length_neutral_mm, "<=",
                 p.printer.build_z, "mm")
