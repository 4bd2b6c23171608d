"""The printed terminations (TM5xx). The docstring of each rule is its documentation."""

from __future__ import annotations

from fabkit.checks.registry import Check, Severity, rule
from fabkit.derived import Derived
from fabkit.params.model import LinkDesign

E = Severity.ERROR


@rule("TM501", "port-between-membranes", E, "terminations.port_channel_diameter",
      "narrow the vacuum channel, or thicken the layer stack")
def port_between_membranes(p: LinkDesign, d: Derived) -> list[Check]:
    """The vacuum channel opens into the sealed annulus between the membranes: its opening, on the
    shoulder where the layers end, lies outside the inner membrane (radius phi/2 - n t/2) and keeps
    a printable wall to the outer-membrane seat (radius phi/2 + n t/2) (chapter: "the radial
    distance between the inner and outer membrane ... will limit their size and placement")."""
    t = d.termination
    wall = d.min_wall_mm
    return [Check("channel's inner edge radius", t.channel_radius - t.channel_diameter / 2, ">=",
                  d.layer_inner_radius_mm, "mm"),
            Check("wall outside the channel", t.outer_seat_radius - t.channel_radius
                  - t.channel_diameter / 2, ">=", wall, "mm")]


@rule("TM502", "termination-length", E, "terminations.length",
      "lengthen the termination, or shorten its seats or end support")
def termination_length(p: LinkDesign, d: Derived) -> list[Check]:
    """A termination holds, from the flange up, a collar that carries the tube socket, the outer
    membrane seat, the layer and inner membrane seat and the spine's end support:
    length - flange - 2 seats - end support >= the tube's outer diameter (socket depth)."""
    t = d.termination
    return Check("tube socket depth", t.socket_depth, ">=", p.terminations.port_outer_diameter,
                 "mm")


@rule("TM510", "stack-closes", E, "spine.neutral_gap",
      "match the spine's span to the sheath (neutral gap, segments) or lengthen the flaps")
def stack_closes(p: LinkDesign, d: Derived) -> list[Check]:
    """The assembled link closes axially (fabkit.derived.stackup, docs/assembly.md): the layer tube,
    trimmed to span + 2 (seat + end support) so that it covers both layer seats, is no longer than
    the sewn tube, (N - 1) d + (h + 2L) cos(alpha); and the free sheath between the seats, the
    spine's span plus both end supports, lies within the sheath's length range, so that neither the
    spine nor the layers are forced out of their range at rest."""
    return [Check("trimmed layer tube", d.layer_tube_length_mm, "<=", d.layer_tube_untrimmed_mm,
                  "mm"),
            Check("free sheath length at rest", d.free_sheath_length_mm, ">=", d.length_min_mm,
                  "mm"),
            Check("free sheath length at rest", d.free_sheath_length_mm, "<=", d.length_max_mm,
                  "mm")]
