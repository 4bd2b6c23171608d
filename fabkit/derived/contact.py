"""How the layer loops lie on each other, and the honest friction area (docs/assembly.md).

Every formula broadcasts over numpy arrays of designs (a scalar design is the 0-d case).

Loops are nested cones of half-angle alpha, one slot-hole distance d apart along the axis; at a
fixed station the cone of the next loop stands ``d sin(alpha)`` further in along the cone's normal
(the radial step). One loop, h + 2L long along its generator, spans ``(h + 2L) sin(alpha)``
radially (its spread). A flap is a trapezoid: width W at its root, ``W - 2 L tan(taper/2)`` at its
tip, length L; its area ``L (W + W_tip) / 2`` is the friction area of F = mu n P A (Kim et al.
2012, with the chapter's W L replaced by the flap's real area).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

CONTACT_STEP_FACTOR = 2.0
"""The radial step between two loops may be at most this many sheet thicknesses: the gap between
two neighbouring sheets at rest is then at most one sheet, which the vacuum closes by pressing the
loops together (a larger gap leaves the loops standing apart and the membranes carry the load)."""

SPREAD_FACTOR = 2.0
"""A loop's radial spread may be at most this many times the annulus the membranes are sized to
(n t, the jammed stack): the latex takes up the rest at rest, the vacuum presses it back to n t."""


def radial_step(slot_hole_distance: ArrayLike, alpha_rad: ArrayLike) -> Any:
    """Radial step (mm) between two consecutive loops: d sin(alpha)."""
    return np.asarray(slot_hole_distance) * np.sin(alpha_rad)


def loop_spread(strip_height: ArrayLike, flap_length: ArrayLike, alpha_rad: ArrayLike) -> Any:
    """Radial extent (mm) of one loop: (h + 2L) sin(alpha)."""
    return (np.asarray(strip_height) + 2.0 * np.asarray(flap_length)) * np.sin(alpha_rad)


def flap_area(flap_length: ArrayLike, flap_width: ArrayLike, taper_deg: ArrayLike) -> Any:
    """Area (mm2) of one tapered flap: L (W + W - 2 L tan(taper/2)) / 2."""
    length, width = np.asarray(flap_length, float), np.asarray(flap_width, float)
    tip = width - 2.0 * length * np.tan(np.radians(taper_deg) / 2.0)
    return length * (width + tip) / 2.0


def friction_force(mu: ArrayLike, layers: ArrayLike, pressure_kpa: ArrayLike, area_mm2: ArrayLike) -> Any:
    """F = mu n P A (N), with P in kPa and the flap area A in mm2."""
    return np.asarray(mu) * np.asarray(layers) * np.asarray(pressure_kpa) * 1e3 * np.asarray(area_mm2) * 1e-6
