"""The design rules. Each has a stable code that never changes meaning once released.

LJ1xx: the layer-jamming sheath and its flap pattern; SP2xx: the flexible spine; PR3xx: what the
printer can make; LC4xx: what the laser cutter can make. The docstring of each rule is its
documentation (docs/design-rules.md is generated from it).
"""

from __future__ import annotations

import math

from fabkit.checks.report import Check, Severity, rule
from fabkit.derived import VACUUM_LIMIT_KPA, Derived
from fabkit.params.model import LinkDesign

E, W, NOTE = Severity.ERROR, Severity.WARNING, Severity.INFO


@rule("LJ101", "bend-angle", E, "flaps.slot_length",
      "lengthen the guide slots, add layer loops or reduce the tube diameter")
def bend_angle(p: LinkDesign, d: Derived) -> Check:
    """The sheath reaches the required bending angle: theta = (N-1) asin(D/phi) (chapter, with the
    sinh misprint corrected: ERRATA 2.1), N layer loops, D slot length, phi tube diameter."""
    return Check("maximum bending angle", d.bend_angle_max_deg, ">=", p.requirements.bend_angle,
                 "deg")


@rule("LJ102", "slot-within-diameter", E, "flaps.slot_length",
      "a loop cannot tilt by more than asin(1): the slot must be shorter than the tube diameter")
def slot_within_diameter(p: LinkDesign, d: Derived) -> Check:
    """The bending model needs D < phi: each loop tilts by asin(D/phi) when one side extends by
    D/2 and the opposite side compresses by D/2 (ERRATA 2.1)."""
    return Check("slot length", p.flaps.slot_length, "<", p.flaps.diameter, "mm")


@rule("LJ103", "length-range", E, "flaps.turns",
      "add layer loops, or lengthen the slots or the slot-hole distance")
def length_range(p: LinkDesign, d: Derived) -> list[Check]:
    """The link's length range covers the required one: l_min, l_max = (N-1)(d -+ D/2) + h
    (chapter)."""
    return [
        Check("shortest link length", d.length_min_mm, "<=", p.requirements.length_min, "mm"),
        Check("longest link length", d.length_max_mm, ">=", p.requirements.length_max, "mm"),
    ]


@rule("LJ104", "bend-length-consistency", NOTE, "flaps.slot_length",
      "theta * phi and l_max - l_min agree only for small per-loop angles")
def bend_length_consistency(p: LinkDesign, d: Derived) -> Check:
    """Self-consistency of the two sheath models: l_max - l_min = (N-1) D, and theta * phi tends to
    it for small angles (ERRATA 2.3). Reported as the ratio theta*phi / (l_max - l_min), which
    stays within 5 % of 1 while asin(D/phi) ~ D/phi."""
    ratio = math.radians(d.bend_angle_max_deg) * p.flaps.diameter / (
        d.length_max_mm - d.length_min_mm)
    return Check("theta*phi / (l_max - l_min)", ratio, "<=", 1.05)


@rule("LJ110", "overlap-layers", E, "flaps.flap_length",
      "lengthen the flaps or the central strip, or shorten the slot-hole distance")
def overlap_layers(p: LinkDesign, d: Derived) -> Check:
    """Enough layers overlap at every station of the link at neutral length:
    n = floor((h + 2L) cos(alpha) / d), the loops that cover an axial station when each loop spans
    h + 2L along its cone (half-angle alpha) and the loops are d apart. This n is the one used in
    F. The chapter asks for at least 10 layers always in contact."""
    return Check("overlapping layers", d.overlap_layers, ">=",
                 p.requirements.min_layers_in_contact, "layers")


@rule("LJ111", "overlap-extended", NOTE, "flaps.slot_length",
      "at full extension the loops are d + D/2 apart and fewer layers overlap")
def overlap_extended(p: LinkDesign, d: Derived) -> Check:
    """Layers that still overlap at full extension: floor((h + 2L) cos(alpha) / (d + D/2))."""
    return Check("overlapping layers at full extension", d.overlap_layers_extended, ">=",
                 p.requirements.min_layers_in_contact, "layers")


@rule("LJ112", "holding-force", E, "jamming.pressure",
      "raise the vacuum, enlarge the flaps or add overlapping layers")
def holding_force(p: LinkDesign, d: Derived) -> Check:
    """The jammed layers resist the required force: F = mu n P W L (Kim et al. 2012, chapter),
    mu friction coefficient, n overlapping layers, P pressure difference, W L flap area."""
    return Check("layer friction force", d.friction_force_n, ">=", p.requirements.holding_force,
                 "N")


@rule("LJ113", "vacuum-limit", E, "jamming.pressure",
      "a vacuum presses with at most one atmosphere; use 101.325 kPa or less")
def vacuum_limit(p: LinkDesign, d: Derived) -> Check:
    """The pressure difference of a vacuum is at most one standard atmosphere (ERRATA 2.4)."""
    return Check("pressure difference", p.jamming.pressure, "<=", VACUUM_LIMIT_KPA, "kPa")


@rule("LJ120", "cone-apex", E, "flaps.inclination",
      "reduce the inclination (or strip curvature), or shorten the flaps")
def cone_apex(p: LinkDesign, d: Derived) -> Check:
    """The inner flaps end before the apex of the developed cone: s - h/2 - L > 0, with the
    development radius s = (phi/2) / sin(alpha) (docs/flap-pattern.md)."""
    return Check("radius of the inner flap tips", d.inner_flap_tip_radius_mm, ">", 0.0, "mm")


@rule("LJ121", "flap-root-gap", E, "flaps.flap_width",
      "narrow the flaps, use fewer flaps per turn or a larger diameter")
def flap_root_gap(p: LinkDesign, d: Derived) -> Check:
    """Neighbouring flaps stay apart at their roots by at least the laser's minimum web:
    2 (s - h/2) sin(delta/2) - W >= web, with delta = 2 pi sin(alpha) / flaps per turn."""
    return Check("gap between flap roots", d.flap_root_gap_mm, ">=", p.laser.min_web, "mm")


@rule("LJ122", "flap-tip-gap", E, "flaps.flap_taper",
      "increase the flap taper")
def flap_tip_gap(p: LinkDesign, d: Derived) -> Check:
    """The inner flaps, whose centre lines converge towards the cone apex, stay apart at their tips:
    2 (s - h/2 - L) sin(delta/2) - (W - 2 L tan(taper/2)) >= web (the chapter: flaps must only
    overlap the flaps above and below them, not to the side)."""
    return Check("gap between inner flap tips", d.flap_tip_gap_mm, ">=", p.laser.min_web, "mm")


@rule("LJ123", "flap-tip-width", E, "flaps.flap_taper",
      "reduce the flap taper or shorten the flaps")
def flap_tip_width(p: LinkDesign, d: Derived) -> Check:
    """A flap keeps a usable tip: W - 2 L tan(taper/2) >= 2 webs (the chapter: above a certain length
    the flaps are tapered to an insignificant width)."""
    return Check("flap tip width", d.flap_tip_width_mm, ">=", 2 * p.laser.min_web, "mm")


@rule("LJ124", "strip-holds-hole-and-slot", E, "flaps.central_strip_height",
      "raise the central strip, or shorten the slot or the slot-hole distance")
def strip_holds_hole_and_slot(p: LinkDesign, d: Derived) -> Check:
    """The guide hole and the guide slot d above it both fit in the central strip with a web to
    each edge: h >= d + D/2 + slot width/2 + hole diameter/2 + 2 webs (docs/flap-pattern.md)."""
    f = p.flaps
    need = (f.slot_hole_distance + f.slot_length / 2 + f.slot_width / 2
            + f.guide_hole_diameter / 2 + 2 * p.laser.min_web)
    return Check("central strip height", f.central_strip_height, ">=", need, "mm")


@rule("LJ125", "overlap-covers-pitch", E, "flaps.slot_hole_distance",
      "the strips of neighbouring loops must overlap for hole to meet slot")
def overlap_covers_pitch(p: LinkDesign, d: Derived) -> Check:
    """A loop's guide hole lands on the previous loop's slot only if the loop pitch d is smaller
    than the strip height h."""
    return Check("slot-hole distance", p.flaps.slot_hole_distance, "<",
                 p.flaps.central_strip_height, "mm")


@rule("SP201", "spine-compression", E, "spine.compressed_gap",
      "shorten the segments or the compressed gap, or use fewer segments")
def spine_compression(p: LinkDesign, d: Derived) -> Check:
    """The spine compresses at least as far as the sheath: rigid total + (segments + 1) G_c <= l_min
    (chapter: the spine needs an equal or lower rigid:flexible ratio than the layers)."""
    return Check("spine length at full compression", d.spine_length_min_mm, "<=",
                 d.length_min_mm, "mm")


@rule("SP202", "spine-extension", E, "spine.extended_gap",
      "lengthen the extended gap (and the beams) or add segments")
def spine_extension(p: LinkDesign, d: Derived) -> Check:
    """The spine extends at least as far as the sheath: rigid total + (segments + 1) G_e >= l_max."""
    return Check("spine length at full extension", d.spine_length_max_mm, ">=",
                 d.length_max_mm, "mm")


@rule("SP203", "beam-reach", E, "spine.beam_length",
      "lengthen the ligament beams or reduce the extended gap")
def beam_reach(p: LinkDesign, d: Derived) -> Check:
    """A beam spans G + w/2 vertically, so the extended gap is at most B - w/2."""
    return Check("extended gap", p.spine.extended_gap, "<=", d.beam_max_gap_mm, "mm")


@rule("SP204", "gap-order", E, "spine.neutral_gap",
      "the gaps must satisfy compressed <= neutral <= extended")
def gap_order(p: LinkDesign, d: Derived) -> list[Check]:
    """Compressed, neutral and extended gaps are ordered: G_c <= G_n <= G_e."""
    s = p.spine
    return [Check("compressed gap", s.compressed_gap, "<=", s.neutral_gap, "mm"),
            Check("neutral gap", s.neutral_gap, "<=", s.extended_gap, "mm")]


@rule("SP205", "neutral-angle", W, "spine.neutral_angle",
      "set the neutral gap to B sin(neutral angle) - w/2")
def neutral_angle(p: LinkDesign, d: Derived) -> Check:
    """The neutral gap agrees with the beam's neutral angle, B sin(Theta) - w/2, within 0.5 mm."""
    return Check("|G_n - (B sin(Theta) - w/2)|", abs(p.spine.neutral_gap - d.beam_neutral_gap_mm),
                 "<=", 0.5, "mm")


@rule("SP206", "neutral-length", W, "spine.neutral_gap",
      "match the spine's neutral length to the sheath's, (N-1) d + h")
def neutral_length(p: LinkDesign, d: Derived) -> Check:
    """The spine's neutral length is within 5 % of the sheath's neutral length (N-1) d + h, so that
    neither pulls the other at rest."""
    mismatch = abs(d.spine_length_neutral_mm - d.length_neutral_mm) / d.length_neutral_mm
    return Check("relative neutral-length mismatch", mismatch, "<=", 0.05)


@rule("SP210", "central-gap-real", E, "spine.beam_length",
      "the beam must be longer than G_c + w/2 to reach across the compressed gap")
def central_gap_real(p: LinkDesign, d: Derived) -> Check:
    """The central-gap formula g = D_s/2 - sqrt(B^2 - (G_c + w/2)^2) (chapter, ERRATA 2.2) is real
    only when B > G_c + w/2."""
    return Check("beam length", p.spine.beam_length, ">",
                 p.spine.compressed_gap + p.spine.segment_height / 2, "mm")


@rule("SP211", "central-gap-positive", E, "spine.beam_length",
      "shorten the beams or widen the segments: the compressed ligaments cross the axis")
def central_gap_positive(p: LinkDesign, d: Derived) -> Check:
    """At full compression the ligaments leave a central gap: g = D_s/2 - sqrt(B^2 - (G_c + w/2)^2)
    > 0."""
    return Check("central gap", d.spine_central_gap_mm, ">", 0.0, "mm")


@rule("SP212", "central-gap-bore", E, "spine.beam_length",
      "shorten the beams, widen the segments or relax requirements.clear_bore")
def central_gap_bore(p: LinkDesign, d: Derived) -> Check:
    """The fully compressed ligaments keep the required bore clear: 2 g >= clear bore (g is a
    radius: the distance from the axis to the innermost point of a ligament)."""
    return Check("clear diameter between compressed ligaments", 2 * d.spine_central_gap_mm, ">=",
                 p.requirements.clear_bore, "mm")


@rule("SP213", "disc-bore", E, "spine.bore",
      "widen the disc bore or relax requirements.clear_bore")
def disc_bore(p: LinkDesign, d: Derived) -> Check:
    """The discs' bore is at least the required clear bore."""
    return Check("disc bore", p.spine.bore, ">=", p.requirements.clear_bore, "mm")


@rule("SP214", "spine-fits-sheath", E, "spine.segment_diameter",
      "reduce the segment diameter or enlarge the tube")
def spine_fits_sheath(p: LinkDesign, d: Derived) -> Check:
    """The discs fit inside the inner membrane: D_s <= phi - n t - 2 t_m (layer stack of n sheets
    of thickness t centred on phi, inner membrane t_m)."""
    return Check("segment diameter", p.spine.segment_diameter, "<=", d.sheath_inner_diameter_mm,
                 "mm")


@rule("PR301", "disc-wall", E, "spine.bore",
      "narrow the bore or widen the segments")
def disc_wall(p: LinkDesign, d: Derived) -> Check:
    """The disc ring is printable: (D_s - bore)/2 >= 2 x minimum wall (a ring carries the ligament
    seats)."""
    wall = p.printer.min_wall_lines * p.printer.nozzle
    return Check("disc ring width", (p.spine.segment_diameter - p.spine.bore) / 2, ">=", 2 * wall,
                 "mm")


@rule("PR302", "beam-wall", E, "spine.beam_thickness",
      "thicken the beams or use a finer nozzle")
def beam_wall(p: LinkDesign, d: Derived) -> Check:
    """A ligament beam is at least the minimum wall: lines x nozzle."""
    wall = p.printer.min_wall_lines * p.printer.nozzle
    return Check("beam thickness", p.spine.beam_thickness, ">=", wall, "mm")


@rule("PR303", "termination-wall", E, "terminations.wall",
      "thicken the termination walls or use a finer nozzle")
def termination_wall(p: LinkDesign, d: Derived) -> Check:
    """The termination walls are at least the minimum wall: lines x nozzle."""
    wall = p.printer.min_wall_lines * p.printer.nozzle
    return Check("termination wall", p.terminations.wall, ">=", wall, "mm")


@rule("PR304", "parts-fit-printer", E, "printer.build_x",
      "use a larger printer or a smaller link diameter")
def parts_fit_printer(p: LinkDesign, d: Derived) -> list[Check]:
    """Each printed part fits the build volume in its print orientation: discs and terminations
    stand on their end face (diameter across x and y, height along z); a ligament lies on its side
    (one continuous zig-zag strip per 120 deg, the spine's neutral length, along the longer bed
    axis)."""
    from fabkit.geometry.spine import termination_layout

    pr = p.printer
    flange = 2 * termination_layout(p, d.layer_stack_mm).flange_radius
    return [
        Check("termination diameter", flange, "<=", min(pr.build_x, pr.build_y), "mm"),
        Check("termination length", p.terminations.length, "<=", pr.build_z, "mm"),
        Check("disc diameter", p.spine.segment_diameter, "<=", min(pr.build_x, pr.build_y), "mm"),
        Check("ligament length", d.spine_length_neutral_mm, "<=", max(pr.build_x, pr.build_y),
              "mm"),
    ]


@rule("PR305", "spine-assembly-height", W, "printer.build_z",
      "print the spine as separate discs and ligaments, or use a taller printer")
def spine_assembly_height(p: LinkDesign, d: Derived) -> Check:
    """The pre-assembled multi-material spine, printed standing at neutral length, fits under the
    build height; otherwise print it in parts."""
    return Check("spine height at neutral length", d.spine_length_neutral_mm, "<=",
                 p.printer.build_z, "mm")


@rule("LC401", "piece-fits-bed", E, "flaps.turns_per_piece",
      "fewer turns per piece, or a larger laser bed")
def piece_fits_bed(p: LinkDesign, d: Derived) -> list[Check]:
    """One cut piece (an annular sector of the developed cone spanning its turns) fits the laser
    bed inside its margins and above the label strip, longer side along the longer bed side."""
    lz = p.laser
    bed = sorted((lz.bed_width - 2 * lz.margin, lz.bed_height - 2 * lz.margin - lz.label_strip))
    piece = sorted((d.piece_width_mm, d.piece_height_mm))
    return [Check("piece width", piece[1], "<=", bed[1], "mm"),
            Check("piece height", piece[0], "<=", bed[0], "mm")]


@rule("LC404", "membrane-fits-bed", E, "laser.bed_height",
      "a larger laser bed, or cut the membranes by hand from the printed sizes")
def membrane_fits_bed(p: LinkDesign, d: Derived) -> list[Check]:
    """Each membrane blank (circumference + overlap wide, neutral length + seats long) fits the
    laser bed inside its margins and above the label strip."""
    lz = p.laser
    width, height = lz.bed_width - 2 * lz.margin, lz.bed_height - 2 * lz.margin - lz.label_strip
    return [Check("outer membrane width", d.outer_membrane_width_mm + lz.kerf, "<=", width, "mm"),
            Check("outer membrane length", d.outer_membrane_height_mm + lz.kerf, "<=", height,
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
    need = max(2 * p.laser.kerf, 2 * p.flaps.sheet_thickness)
    return Check("minimum web", p.laser.min_web, ">=", need, "mm")


@rule("TM501", "port-between-membranes", E, "terminations.port_channel_diameter",
      "narrow the vacuum channel, or thicken the layer stack")
def port_between_membranes(p: LinkDesign, d: Derived) -> list[Check]:
    """The vacuum channel opens into the sealed annulus between the membranes: its opening, on the
    shoulder where the layers end, lies outside the inner membrane (radius phi/2 - n t/2) and keeps
    a printable wall to the outer-membrane seat (radius phi/2 + n t/2) (chapter: "the radial
    distance between the inner and outer membrane ... will limit their size and placement")."""
    from fabkit.geometry.spine import termination_layout

    t = termination_layout(p, d.layer_stack_mm)
    inner_membrane = p.flaps.diameter / 2 - d.layer_stack_mm / 2
    wall = p.printer.min_wall_lines * p.printer.nozzle
    return [Check("channel's inner edge radius", t.channel_radius - t.channel_diameter / 2, ">=",
                  inner_membrane, "mm"),
            Check("wall outside the channel", t.outer_seat_radius - t.channel_radius
                  - t.channel_diameter / 2, ">=", wall, "mm")]


@rule("TM502", "termination-length", E, "terminations.length",
      "lengthen the termination, or shorten its seats or end support")
def termination_length(p: LinkDesign, d: Derived) -> list[Check]:
    """A termination holds, from the flange up, a collar that carries the tube socket, the outer
    membrane seat, the layer and inner membrane seat and the spine's end support:
    length - flange - 2 seats - end support >= the tube's outer diameter (socket depth)."""
    from fabkit.geometry.spine import termination_layout

    t = termination_layout(p, d.layer_stack_mm)
    return Check("tube socket depth", t.socket_depth, ">=", p.terminations.port_outer_diameter,
                 "mm")
