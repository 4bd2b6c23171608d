"""Closed forms of the link model behind the reconfigurable workspace.

The link is a planar curve that leaves the base joint along the base axis and bends one way only,
with curvature 0 <= kappa <= 1 / r_min, length L in [L_min, L_max] and total bend
theta_f = int kappa ds <= a (docs/reconfiguration.md). In its bending plane, coordinates are
(u, v): u along the bending direction, v along the base axis from where the link leaves the base
joint; the tangent at arc length s is T(theta) = (sin theta, cos theta), theta the angle turned.

Every tip of such a link is ``A(theta_f) + M k`` with ``A(theta_f) = r (1 - cos theta_f, sin
theta_f)`` (the end of an arc of radius r through theta_f), ``M = L - r theta_f >= 0`` the length
not spent on turning and ``k`` a point of the convex hull K(theta_f) of the tangent arc
{T(theta), 0 <= theta <= theta_f}: spread the "extra" length M over the angles the link passes
through. :func:`margin` turns that into an exact membership test.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def involute(t: ArrayLike, r: float, length: float, offset: float = 0.0) -> FloatArray:
    """Tip of the link that bends first (radius r through t) and then runs straight.

    t : (...,) rad, the bend; r, length, offset : mm. ``offset`` extends the straight end by that
    much (the distal joint or the end effector). Returns (..., 2) mm in the bending plane (u, v).
    With ``length = r a`` and no offset this is the chapter's involute with balanced brackets
    (ERRATA 6), see :func:`chapter_involute`.
    """
    t = np.asarray(t, dtype=float)
    straight = length - r * t + offset
    return np.stack([r * (1 - np.cos(t)) + straight * np.sin(t), r * np.sin(t) + straight * np.cos(t)], -1)


def cycloid(t: ArrayLike, r: float, length: float, offset: float = 0.0) -> FloatArray:
    """Tip of the link that runs straight first and bends last (radius r through -t), t in [-a, 0].

    Returns (..., 2) mm in the bending plane; with no offset this is the chapter's cycloid
    x = r (1 - cos t), y = r (t - sin t) + L (ERRATA 5: it bounds nothing for t > 0).
    """
    t = np.asarray(t, dtype=float)
    tau = -t
    return np.stack(
        [
            r * (1 - np.cos(tau)) + offset * np.sin(tau),
            length - r * tau + r * np.sin(tau) + offset * np.cos(tau),
        ],
        -1,
    )


def chapter_involute(t: ArrayLike, r: float, a: float) -> FloatArray:
    """The chapter's involute, brackets balanced: x = r (1 - (cos t + (t - a) sin t)),
    y = r (sin t - (t - a) cos t); (..., 2) mm."""
    t = np.asarray(t, dtype=float)
    return np.stack([r * (1 - (np.cos(t) + (t - a) * np.sin(t))), r * (np.sin(t) - (t - a) * np.cos(t))], -1)


def chapter_cycloid(t: ArrayLike, r: float, length_min: float) -> FloatArray:
    """The chapter's cycloid x = r (1 - cos t), y = r (t - sin t) + L_min, t in [-a, 0]; (..., 2) mm."""
    t = np.asarray(t, dtype=float)
    return np.stack([r * (1 - np.cos(t)), r * (t - np.sin(t)) + length_min], -1)


def margin(
    u: ArrayLike,
    v: ArrayLike,
    theta_f: ArrayLike,
    r: float,
    length_min: float,
    length_max: float,
    offset: float,
) -> FloatArray:
    """How far inside (mm, >= 0 inside) the point (u, v) is of the tips with total bend theta_f.

    The point must be ``A(theta_f) + offset T(theta_f) + M k`` with M in [M1, M2] =
    [max(0, L_min - r theta_f), L_max - r theta_f] and k in K(theta_f), the unit disc cut by the
    chord through T(0) and T(theta_f): |k| <= 1 and <k, b> >= h with b = T(theta_f / 2) and
    h = cos(theta_f / 2). With w the point less A and the offset, that holds for some M exactly when
    ``min(M2 - max(M1, |w|), <w, b> - h M*) >= 0``, M* the feasible M that is best for the second
    term (the smallest when h >= 0, M2 when h < 0). The value is 2-Lipschitz in (u, v).
    Broadcasts u, v, theta_f; returns their broadcast shape.
    """
    th = np.asarray(theta_f, dtype=float)
    s, c = np.sin(th), np.cos(th)
    wu = u - r * (1 - c) - offset * s
    wv = v - r * s - offset * c
    m1 = np.maximum(0.0, length_min - r * th)
    m2 = length_max - r * th
    norm = np.hypot(wu, wv)
    half_s, h = np.sin(0.5 * th), np.cos(0.5 * th)
    wb = wu * half_s + wv * h
    m_lo = np.maximum(m1, norm)
    m_best = np.where(h >= 0, m_lo, m2)
    return np.minimum(m2 - m_lo, wb - h * m_best)


def lipschitz_in_theta(rho: ArrayLike, r: float, length_max: float, offset: float) -> FloatArray:
    """An upper bound (mm / rad) of |d margin / d theta_f| for points at distance ``rho`` (mm) from
    the link's start: |dw| <= r + offset, |d<w, b>| <= r + offset + |w| / 2, |d(h M)| <= M / 2 + r,
    |w| <= rho + 2 r + offset."""
    w_max = np.asarray(rho, dtype=float) + 2 * r + offset
    return 2 * (r + offset) + r + 0.5 * w_max + 0.5 * length_max
