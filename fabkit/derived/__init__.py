"""Derived quantities of a link design, computed once, here: the rules, the generators and the
guides read them and never compute them again."""

from fabkit.derived.quantities import VACUUM_LIMIT_KPA, Derived, beam_tip_radius, derive, sector_bbox
from fabkit.derived.termination import TerminationLayout, termination_layout

__all__ = [
    "VACUUM_LIMIT_KPA",
    "Derived",
    "TerminationLayout",
    "beam_tip_radius",
    "derive",
    "sector_bbox",
    "termination_layout",
]
