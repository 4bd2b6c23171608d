"""Closed contours of lines and arcs, built from primitives so that they can be offset exactly.

A contour is a cyclic list of primitives (:class:`Ray` lines and :class:`Arc` circle pieces),
traversed counter-clockwise around the region it bounds. Its vertices are the intersections of
consecutive primitives; offsetting moves every line along its outward normal and changes every
arc's radius, then the corners are intersected again (a miter join), so kerf compensation keeps
true arcs and exact corners. Output: ``(x, y, bulge)`` vertices, the DXF LWPOLYLINE convention
(bulge = tan(included angle / 4) of the arc from this vertex to the next, positive counter-clockwise).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ray:
    """The line through ``point`` along ``direction`` (traversal direction), mm."""

    point: tuple[float, float]
    direction: tuple[float, float]

    def offset(self, o: float) -> Ray:
        dx, dy = self.direction
        n = math.hypot(dx, dy)
        # outward = right of the traversal direction for a counter-clockwise contour
        return Ray((self.point[0] + o * dy / n, self.point[1] - o * dx / n), self.direction)


@dataclass(frozen=True)
class Arc:
    """A piece of the circle about ``centre`` of ``radius``; ``ccw`` is the traversal sense.

    A counter-clockwise arc bounds the region inside its circle (offset outward grows the radius);
    a clockwise arc bounds the region outside it (offset outward shrinks the radius)."""

    centre: tuple[float, float]
    radius: float
    ccw: bool

    def offset(self, o: float) -> Arc:
        return Arc(self.centre, self.radius + (o if self.ccw else -o), self.ccw)


Primitive = Ray | Arc


def _line_line(a: Ray, b: Ray) -> np.ndarray:
    p, r = np.array(a.point), np.array(a.direction, float)
    q, s = np.array(b.point), np.array(b.direction, float)
    cross = r[0] * s[1] - r[1] * s[0]
    if abs(cross) < 1e-14 * np.linalg.norm(r) * np.linalg.norm(s):
        raise ValueError("consecutive contour lines are parallel")
    t = ((q - p)[0] * s[1] - (q - p)[1] * s[0]) / cross
    return p + t * r


def _line_circle(a: Ray, c: Arc, near: np.ndarray) -> np.ndarray:
    p, d = np.array(a.point), np.array(a.direction, float)
    d = d / np.linalg.norm(d)
    f = p - np.array(c.centre)
    b = f @ d
    disc = b * b - (f @ f - c.radius**2)
    if disc < 0:
        raise ValueError("a contour line misses its neighbouring arc")
    roots = [p + (-b + sgn * math.sqrt(disc)) * d for sgn in (1.0, -1.0)]
    return min(roots, key=lambda x: np.linalg.norm(x - near))


def corner(a: Primitive, b: Primitive, near: np.ndarray) -> np.ndarray:
    """The intersection of two consecutive primitives closest to ``near``."""
    if isinstance(a, Ray) and isinstance(b, Ray):
        return _line_line(a, b)
    if isinstance(a, Ray):
        assert isinstance(b, Arc)
        return _line_circle(a, b, near)
    if isinstance(b, Ray):
        assert isinstance(a, Arc)
        return _line_circle(b, a, near)
    raise ValueError("two consecutive arcs must be separated by a line")


def vertices(
    primitives: list[Primitive], nominal: list[np.ndarray], offset: float = 0.0
) -> list[tuple[float, float, float]]:
    """LWPOLYLINE vertices ``(x, y, bulge)`` of the contour, offset outward by ``offset`` mm.

    ``nominal[i]`` is the corner between primitive i and i+1 of the un-offset contour; it picks the
    right root where a line crosses a circle twice.
    """
    prims = [p.offset(offset) for p in primitives] if offset else list(primitives)
    n = len(prims)
    pts = [corner(prims[i], prims[(i + 1) % n], nominal[i]) for i in range(n)]
    out = []
    for i in range(n):
        nxt = prims[(i + 1) % n]  # the primitive from pts[i] to pts[i+1]
        bulge = 0.0
        if isinstance(nxt, Arc):
            c = np.array(nxt.centre)
            a0 = math.atan2(*(pts[i] - c)[::-1])
            a1 = math.atan2(*(pts[(i + 1) % n] - c)[::-1])
            sweep = (a1 - a0) % (2 * math.pi) if nxt.ccw else -((a0 - a1) % (2 * math.pi))
            bulge = math.tan(sweep / 4.0)
        out.append((float(pts[i][0]), float(pts[i][1]), bulge))
    return out


def nominal_corners(primitives: list[Primitive], guesses: list[np.ndarray]) -> list[np.ndarray]:
    """Exact corners of the un-offset contour, each the root nearest its guess."""
    n = len(primitives)
    return [corner(primitives[i], primitives[(i + 1) % n], guesses[i]) for i in range(n)]


def polyline_points(verts: list[tuple[float, float, float]], max_step_deg: float = 2.0) -> np.ndarray:
    """The contour as a dense point list (arcs sampled), for area, overlap and packing checks."""
    pts = []
    n = len(verts)
    for i in range(n):
        x0, y0, bulge = verts[i]
        x1, y1, _ = verts[(i + 1) % n]
        pts.append((x0, y0))
        if bulge:
            sweep = 4 * math.atan(bulge)
            chord = math.hypot(x1 - x0, y1 - y0)
            radius = chord / (2 * math.sin(abs(sweep) / 2))
            mx, my = (x0 + x1) / 2, (y0 + y1) / 2
            # centre lies left of the chord for a counter-clockwise (positive) bulge
            h = radius * math.cos(sweep / 2) * (1 if sweep > 0 else -1)
            ux, uy = (x1 - x0) / chord, (y1 - y0) / chord
            cx, cy = mx - uy * h, my + ux * h
            a0 = math.atan2(y0 - cy, x0 - cx)
            steps = max(2, int(math.ceil(abs(math.degrees(sweep)) / max_step_deg)))
            for k in range(1, steps):
                a = a0 + sweep * k / steps
                pts.append((cx + radius * math.cos(a), cy + radius * math.sin(a)))
    return np.array(pts)
