"""The coupled length and bend envelope of the sheath (docs/assembly.md).

A link bent by theta at centre-line length l has N - 1 loop pitches p = (l - h) / (N - 1) on its
centre line; each loop tilts by beta = theta / (N - 1), which lengthens the pitch on the outer side
by (phi/2) sin(beta) and shortens it on the inner side by as much. Every pitch stays within the
slot's travel, d - D/2 <= p -+ (phi/2) sin(beta) <= d + D/2, so

    theta_max(l) = (N - 1) asin(2 min(d + D/2 - p, p - d + D/2) / phi),

which is the chapter's (N - 1) asin(D / phi) at neutral length and zero at both ends of the length
range. Broadcasts over numpy arrays.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

ENVELOPE_SAMPLES = 41
"""Pairs handed to the kinematics: the envelope is piecewise smooth with its peak at the neutral
length, so 41 evenly spaced lengths (both ends and the neutral length included for an odd count
and a symmetric range) keep linear interpolation within 0.5 deg for the presets."""


def max_bend_rad(
    length_mm: ArrayLike,
    loops: ArrayLike,
    strip_height: ArrayLike,
    slot_hole_distance: ArrayLike,
    slot_length: ArrayLike,
    diameter: ArrayLike,
) -> Any:
    """Largest bend (rad) at centre-line length ``length_mm``; 0 outside the length range.
    ``loops``: the junctions that slide (fabkit.derived.ends), ``strip_height``: the length the
    others hold (the strips and the pitches of held junctions)."""
    n = np.asarray(loops, float)
    pitch = (np.asarray(length_mm, float) - np.asarray(strip_height)) / np.where(n > 0, n, np.nan)
    d, half = np.asarray(slot_hole_distance), np.asarray(slot_length) / 2.0
    room = np.minimum(d + half - pitch, pitch - d + half)
    return n * np.arcsin(np.clip(2.0 * room / np.asarray(diameter), 0.0, 1.0))


def envelope_pairs(
    length_min: float,
    length_max: float,
    loops: int,
    strip_height: float,
    slot_hole_distance: float,
    slot_length: float,
    diameter: float,
) -> tuple[tuple[float, float], ...]:
    """(length mm, bend limit deg) pairs from the shortest to the longest length."""
    lengths = np.linspace(length_min, length_max, ENVELOPE_SAMPLES)
    bends = np.degrees(max_bend_rad(lengths, loops, strip_height, slot_hole_distance, slot_length, diameter))
    return tuple((float(a), float(b)) for a, b in zip(lengths, bends, strict=True))
