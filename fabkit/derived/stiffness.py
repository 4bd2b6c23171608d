"""Elastic model of the spine and the holding capacity of the jammed layers (docs/assembly.md).

Every formula broadcasts over numpy arrays of designs.

Spine (geometry in docs/spine.md): each gap is bridged by ``ligaments_per_gap`` ligaments, each a
pair of straight TPU beams of length B, cross-section b x t (b tangential, t in the ligament's
radial-axial plane), inclined at Theta to the disc plane, sin(Theta) = (G_n + w/2) / B. Both ends of
a beam are embedded in a rigid body (clamped). A relative axial displacement delta of the two bodies
splits into delta sin(Theta) along the beam (stiffness E A / B) and delta cos(Theta) across it
(guided-clamped beam, 12 E I / B^3; I = b t^3 / 12), so one beam's axial stiffness is

    k_beam = (E A / B) sin^2(Theta) + (12 E I / B^3) cos^2(Theta)

(linear, small displacements; the crossing of the two beams of a pair, where they fuse, is ignored:
it makes the real spine stiffer). A gap holds 2 n_l beams in parallel; the G + 1 gaps are in series:
k_spine = 2 n_l k_beam / (G + 1). Bending a gap by phi displaces a ligament at azimuth beta and
radius r_l by r_l phi cos(beta): K_gap = k_lig r_l^2 sum cos^2(beta) = k_lig r_l^2 n_l / 2 (n_l >= 3
evenly spaced), r_l the mid radius of the beams; K_spine = K_gap / (G + 1).

Jammed layers: F = mu n P A holds an axial pull; in bending the layers slip in opposite senses on
the two sides of the neutral plane, a shear flow F / (2 pi R) of constant magnitude around the
tube of radius R, whose moment is M = (F / (2 pi R)) 4 R^2 = 2 F R / pi.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def beam_axial_stiffness(
    modulus_mpa: ArrayLike, length: ArrayLike, width: ArrayLike, thickness: ArrayLike, angle_rad: ArrayLike
) -> Any:
    """Axial stiffness (N/mm) of one inclined clamped-clamped beam: E A/B sin^2 + 12 E I/B^3 cos^2.

    ``modulus_mpa`` in MPa (N/mm2), lengths in mm, ``angle_rad`` the beam's angle to the disc plane.
    """
    e, b, w, t = (np.asarray(x, float) for x in (modulus_mpa, length, width, thickness))
    area, inertia = w * t, w * t**3 / 12.0
    return e * area / b * np.sin(angle_rad) ** 2 + 12.0 * e * inertia / b**3 * np.cos(angle_rad) ** 2


def spine_axial_stiffness(k_beam: ArrayLike, ligaments: ArrayLike, gaps: ArrayLike) -> Any:
    """Axial stiffness (N/mm) of the spine: 2 n_l k_beam per gap, (G + 1) gaps in series."""
    return 2.0 * np.asarray(ligaments) * np.asarray(k_beam) / np.asarray(gaps)


def spine_bend_stiffness(k_beam: ArrayLike, ligaments: ArrayLike, radius: ArrayLike, gaps: ArrayLike) -> Any:
    """Bending stiffness (N mm/rad) of the spine: 2 k_beam r_l^2 n_l / 2 per gap, gaps in series."""
    return 2.0 * np.asarray(k_beam) * np.asarray(radius) ** 2 * np.asarray(ligaments) / 2.0 / np.asarray(gaps)


def holding_moment(force_n: ArrayLike, tube_radius_mm: ArrayLike) -> Any:
    """Bending moment (N m) the jammed layers hold: 2 F R / pi."""
    return 2.0 * np.asarray(force_n) * np.asarray(tube_radius_mm) * 1e-3 / np.pi
