"""Pure geometry of a link: the flap pattern, its contours, the sewing route, the spine layout and
the nesting of pieces on a sheet. Functions of (design, derived) returning numpy or shapely
objects; no file I/O. Lengths mm, angles rad.

Names are imported on first use, so importing this package costs nothing until one is needed.
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "FlapPattern": "flap_pattern",
    "Hole": "flap_pattern",
    "Slot": "flap_pattern",
    "pattern_pieces": "flap_pattern",
    "Placement": "nesting",
    "nest": "nesting",
    "SewingRoute": "sewing",
    "Stitch": "sewing",
    "sewing_route": "sewing",
    "Beam": "spine",
    "SpineLayout": "spine",
    "beam_pair": "spine",
    "spine_layout": "spine",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"fabkit.geometry.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'fabkit.geometry' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
