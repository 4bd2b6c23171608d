"""The flexible spine (SP2xx). The docstring of each rule is its documentation."""

from __future__ import annotations

from fabkit.checks.registry import Check, Severity, rule
from fabkit.derived import Derived
from fabkit.derived.quantities import SHEATH_SUPPORT_CLEARANCE_MAX_MM
from fabkit.params.model import LinkDesign

E, W = Severity.ERROR, Severity.WARNING


@rule(
    "SP201",
    "spine-compression",
    E,
    "spine.compressed_gap",
    "shorten the segments or the compressed gap, or use fewer segments",
)
def spine_compression(p: LinkDesign, d: Derived) -> Check:
    """The spine compresses at least as far as the sheath: rigid total + (segments + 1) G_c <= l_min
    (chapter: the spine needs an equal or lower rigid:flexible ratio than the layers)."""
    return Check("spine length at full compression", d.spine_length_min_mm, "<=", d.length_min_mm, "mm")


@rule(
    "SP202",
    "spine-extension",
    E,
    "spine.extended_gap",
    "lengthen the extended gap (and the beams) or add segments",
)
def spine_extension(p: LinkDesign, d: Derived) -> Check:
    """The spine extends at least as far as the sheath: rigid total + (segments + 1) G_e >= l_max."""
    return Check("spine length at full extension", d.spine_length_max_mm, ">=", d.length_max_mm, "mm")


@rule("SP203", "beam-reach", E, "spine.beam_length", "lengthen the ligament beams or reduce the extended gap")
def beam_reach(p: LinkDesign, d: Derived) -> Check:
    """A beam spans G + w/2 vertically, so the extended gap is at most B - w/2."""
    return Check("extended gap", p.spine.extended_gap, "<=", d.beam_max_gap_mm, "mm")


@rule("SP204", "gap-order", E, "spine.neutral_gap", "the gaps must satisfy compressed <= neutral <= extended")
def gap_order(p: LinkDesign, d: Derived) -> list[Check]:
    """Compressed, neutral and extended gaps are ordered: G_c <= G_n <= G_e."""
    s = p.spine
    return [
        Check("compressed gap", s.compressed_gap, "<=", s.neutral_gap, "mm"),
        Check("neutral gap", s.neutral_gap, "<=", s.extended_gap, "mm"),
    ]


@rule("SP205", "neutral-angle", W, "spine.neutral_angle", "set the neutral gap to B sin(neutral angle) - w/2")
def neutral_angle(p: LinkDesign, d: Derived) -> Check:
    """The neutral gap agrees with the beam's neutral angle, B sin(Theta) - w/2, within 0.5 mm."""
    return Check(
        "|G_n - (B sin(Theta) - w/2)|", abs(p.spine.neutral_gap - d.beam_neutral_gap_mm), "<=", 0.5, "mm"
    )


@rule(
    "SP206",
    "neutral-length",
    W,
    "spine.neutral_gap",
    "match the spine's neutral length to the sheath's, (N-1) d + h",
)
def neutral_length(p: LinkDesign, d: Derived) -> Check:
    """The spine's neutral length is within 5 % of the sheath's neutral length (N-1) d + h, so that
    neither pulls the other at rest."""
    mismatch = abs(d.spine_length_neutral_mm - d.length_neutral_mm) / d.length_neutral_mm
    return Check("relative neutral-length mismatch", mismatch, "<=", 0.05)


@rule(
    "SP207",
    "ligament-free-reach",
    E,
    "spine.beam_length",
    "lengthen the beams or lower their neutral angle, so that more of each beam lies free in the gap",
)
def ligament_free_reach(p: LinkDesign, d: Derived) -> Check:
    """The printed ligament reaches the extended gap by bending, not by stretching: the free part
    of a beam, L_f = G_n / sin(Theta) from its body's face to the opposite face (the rest, (w/2) /
    sin(Theta), is buried in its seat), is at least the extended gap G_e (fabkit.derived.stiffness)."""
    return Check("free beam length", d.ligament_free_length_mm, ">=", p.spine.extended_gap, "mm")


@rule(
    "SP208",
    "ligament-tips-free",
    E,
    "spine.bore",
    "widen the disc bore (or shorten the beams) so that the beam tips land in it",
)
def ligament_tips_free(p: LinkDesign, d: Derived) -> Check:
    """A ligament is a soft chevron only while its beam tips stay free: each tip lands in the
    neighbouring body's bore and stays clear of it down to full compression, where the face comes
    (G_n - G_c)/2 nearer: tip radius + t/2 sin(Theta) + ((G_n - G_c)/2) / tan(Theta), plus the fit
    clearance, <= bore / 2. A tip seated in the body turns the ligament into a stiff truss."""
    return Check(
        "outermost radius a beam tip sweeps",
        d.ligament_tip_reach_mm + p.printer.fit_clearance,
        "<=",
        p.spine.bore / 2,
        "mm",
    )


@rule(
    "SP210",
    "central-gap-real",
    E,
    "spine.beam_length",
    "the beam must be longer than G_c + w/2 to reach across the compressed gap",
)
def central_gap_real(p: LinkDesign, d: Derived) -> Check:
    """The central-gap formula g = D_s/2 - sqrt(B^2 - (G_c + w/2)^2) (chapter, ERRATA 2.2) is real
    only when B > G_c + w/2."""
    return Check(
        "beam length", p.spine.beam_length, ">", p.spine.compressed_gap + p.spine.segment_height / 2, "mm"
    )


@rule(
    "SP211",
    "central-gap-positive",
    E,
    "spine.beam_length",
    "shorten the beams or widen the segments: the compressed ligaments cross the axis",
)
def central_gap_positive(p: LinkDesign, d: Derived) -> Check:
    """At full compression the ligaments leave a central gap: g = D_s/2 - sqrt(B^2 - (G_c + w/2)^2)
    > 0."""
    return Check("central gap", d.spine_central_gap_mm, ">", 0.0, "mm")


@rule(
    "SP212",
    "central-gap-bore",
    E,
    "spine.beam_length",
    "shorten the beams, widen the segments or relax requirements.clear_bore",
)
def central_gap_bore(p: LinkDesign, d: Derived) -> Check:
    """The fully compressed ligaments keep the required bore clear: 2 g >= clear bore (g is a
    radius: the distance from the axis to the innermost point of a ligament)."""
    return Check(
        "clear diameter between compressed ligaments",
        2 * d.spine_central_gap_mm,
        ">=",
        p.requirements.clear_bore,
        "mm",
    )


@rule("SP213", "disc-bore", E, "spine.bore", "widen the disc bore or relax requirements.clear_bore")
def disc_bore(p: LinkDesign, d: Derived) -> Check:
    """The discs' bore is at least the required clear bore."""
    return Check("disc bore", p.spine.bore, ">=", p.requirements.clear_bore, "mm")


@rule(
    "SP214",
    "spine-fits-sheath",
    E,
    "spine.segment_diameter",
    "reduce the segment diameter or enlarge the tube",
)
def spine_fits_sheath(p: LinkDesign, d: Derived) -> Check:
    """The discs fit inside the inner membrane: D_s <= phi - n t - 2 t_m (layer stack of n sheets
    of thickness t centred on phi, inner membrane t_m)."""
    return Check("segment diameter", p.spine.segment_diameter, "<=", d.sheath_inner_diameter_mm, "mm")


@rule(
    "SP215",
    "spine-supports-sheath",
    E,
    "spine.rim_diameter",
    "widen the discs' rim to the inner membrane less the clearance (or leave spine.rim_diameter unset)",
)
def spine_supports_sheath(p: LinkDesign, d: Derived) -> list[Check]:
    """The discs carry the sheath, so that the layers cannot buckle inwards at extreme bends
    (chapter: the spine "maintained the diameter along the link"): the radial gap between a disc's
    rim and the inner membrane, (D_sheath - D_rim) / 2 with D_sheath = phi - n t - 2 t_m, lies
    between 0 (the rim fits) and 1 mm. Under vacuum the inner membrane lies on the layers at every
    length; a soft, stretched membrane contracts onto the rims."""
    gap = d.sheath_support_clearance_mm
    return [
        Check("rim to inner membrane", gap, ">=", 0.0, "mm"),
        Check("rim to inner membrane", gap, "<=", SHEATH_SUPPORT_CLEARANCE_MAX_MM, "mm"),
    ]


@rule(
    "SP220",
    "reshape-by-hand",
    E,
    "materials.flexible.modulus",
    "thin or narrow the ligament beams, free their tips, lengthen them, or use a softer flexible material",
)
def reshape_by_hand(p: LinkDesign, d: Derived) -> list[Check]:
    """A person reshapes the soft link by hand: the spine's spring force to reach the shortest and
    the longest length, k_spine |l - l_spine,n|, stays below requirements.hand_force, and the
    moment to reach the maximum bend, K_bend theta_max, below that force on a lever of half the
    neutral length (the elastic model of the printed ligament in fabkit.derived.stiffness: free
    length, seat depth and fused crossing from the printed geometry, docs/spine.md)."""
    hand = p.requirements.hand_force
    return [
        Check("spine force to reach the length range", d.reshape_force_n, "<=", hand, "N"),
        Check(
            "spine moment to reach the maximum bend",
            d.spine_bend_moment_nm,
            "<=",
            hand * d.length_neutral_mm / 2 * 1e-3,
            "N m",
        ),
    ]


@rule(
    "SP221",
    "locked-holds-spring-back",
    E,
    "jamming.pressure",
    "raise the vacuum, enlarge the flaps, or soften the spine",
)
def locked_holds_spring_back(p: LinkDesign, d: Derived) -> list[Check]:
    """A locked link stays where it was put: the jammed layers hold more than the spine springs
    back with, at every shape. Axially, F = mu n P A at full extension against k_spine (l_max -
    l_spine,n), and at neutral n (a lower bound for the compressed link, where more loops overlap)
    against k_spine (l_spine,n - l_min); in bending, 2 F R / pi with the smaller F against
    K_bend theta_max (fabkit.derived.stiffness)."""
    return [
        Check(
            "holding force at full extension - spine pull",
            d.friction_force_extended_n - d.spine_force_to_max_n,
            ">=",
            0.0,
            "N",
        ),
        Check(
            "holding force at full compression - spine push",
            d.friction_force_n - d.spine_force_to_min_n,
            ">=",
            0.0,
            "N",
        ),
        Check(
            "holding moment - spine moment at the maximum bend",
            d.holding_moment_nm - d.spine_bend_moment_nm,
            ">=",
            0.0,
            "N m",
        ),
    ]


@rule(
    "SP222",
    "locked-holds-loads-together",
    E,
    "requirements.holding_force",
    "raise the vacuum, enlarge the flaps, soften the spine or thin the membranes",
)
def locked_holds_loads_together(p: LinkDesign, d: Derived) -> list[Check]:
    """The same friction holds everything at once: at full extension F = mu n P A (n at full
    extension) holds |k_spine (l_spine,n - l_max) - F_m(l_max)| + requirements.holding_force, and
    at full compression F (n at neutral, a lower bound) holds |k_spine (l_spine,n - l_min) -
    F_m(l_min)| + the required load, where F_m = E_m pi d_m t_m (l - l_n) / L_0 is the pull of the
    two latex membranes stretched beyond the neutral length (none when shortened); at the maximum
    bend 2 F R / pi (the smaller F) holds the spine's moment, the membranes' (E_m t_m r_m^3 kappa
    pi / 2 each) and the required load's, 2 F_req R / pi (fabkit.derived.stiffness)."""
    return [
        Check(
            "holding force at full extension - spine, membranes and load",
            d.friction_force_extended_n - d.load_at_max_n,
            ">=",
            0.0,
            "N",
        ),
        Check(
            "holding force at full compression - spine, membranes and load",
            d.friction_force_n - d.load_at_min_n,
            ">=",
            0.0,
            "N",
        ),
        Check(
            "holding moment - spine, membranes and load at the maximum bend",
            d.holding_moment_nm - d.load_bend_nm,
            ">=",
            0.0,
            "N m",
        ),
    ]
