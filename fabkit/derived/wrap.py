"""The inextensible wrap of the flap strip onto the tube (docs/flap-pattern.md, "Inextensible wrap").

Mylar does not stretch: the strip's centre line (radius s about the development's apex) keeps its
arc length when it is wound on the helix of radius R = phi/2 and pitch d (c = d / 2 pi), whose arc
length per turn is 2 pi L' with L' = sqrt(R^2 + c^2). A point v across the strip goes along the
unit vector n of the cone surface perpendicular to the helix tangent; with the cone's generator
g = (0, sin a, cos a) and the tangent T = (R, 0, c) / L' in (tangential, radial, axial) components,

    n = (-c R cos a / L'^2, sin a, R^2 cos a / L'^2) / N,   N = sqrt(1 - c^2 cos^2 a / L'^2).

So one turn of the pattern spans psi_turn = 2 pi L' / s of the development (a factor L'/R more than
the cone's 2 pi sin a), and the slot that the next loop's hole lands on sits d N / cos a further
out across the strip and d c / (L' s) further along it (rad) than the hole. Broadcasts over numpy
arrays.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def helix_length(radius: ArrayLike, pitch: ArrayLike) -> Any:
    """L' = sqrt(R^2 + (d / 2 pi)^2) (mm): the helix's arc length per radian of turn."""
    return np.sqrt(np.asarray(radius, float) ** 2 + (np.asarray(pitch, float) / (2 * np.pi)) ** 2)


def turn_angle(radius: ArrayLike, pitch: ArrayLike, development_radius: ArrayLike) -> Any:
    """Development angle (rad) of one turn of the strip: 2 pi L' / s."""
    return 2 * np.pi * helix_length(radius, pitch) / np.asarray(development_radius)


def across_norm(radius: ArrayLike, pitch: ArrayLike, alpha_rad: ArrayLike) -> Any:
    """N = sqrt(1 - c^2 cos^2(alpha) / L'^2)."""
    c = np.asarray(pitch, float) / (2 * np.pi)
    return np.sqrt(1.0 - (c * np.cos(alpha_rad) / helix_length(radius, pitch)) ** 2)


def hole_slot_offset(radius: ArrayLike, pitch: ArrayLike, alpha_rad: ArrayLike) -> Any:
    """Distance (mm) across the strip from a guide hole to the slot it lands on: d N / cos(alpha)."""
    return np.asarray(pitch) * across_norm(radius, pitch, alpha_rad) / np.cos(alpha_rad)


def slot_shift(radius: ArrayLike, pitch: ArrayLike, development_radius: ArrayLike) -> Any:
    """Development angle (rad) by which a slot leads its hole: d c / (L' s)."""
    c = np.asarray(pitch, float) / (2 * np.pi)
    return np.asarray(pitch) * c / (helix_length(radius, pitch) * np.asarray(development_radius))
