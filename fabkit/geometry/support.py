"""Support material of a part in its print orientation, estimated on its triangle mesh (pure numpy).

An FDM printer needs support under a surface that faces down more steeply than
:data:`OVERHANG_DEG` from the vertical (the usual 45 deg rule of thumb) and does not lie on the bed.
:func:`support_estimate` samples the part on a square grid of ``cell`` mm in the bed plane. Through
the centre of every cell it follows the vertical line: wherever that line leaves the part downwards
through such a steep facet, a column of support goes from the facet down to the next surface of the
part below it, or to the bed. The volume is the sum of those columns (a slicer's support is a
sparse pattern of about this envelope, plus an interface gap); the area is the projected area of
the steep facets that need it.

The facets of an outward-oriented, closed mesh alternate along a vertical line: a downward-facing
facet is where the line enters the part from below, an upward-facing one where it leaves upwards.
So the surface under a downward-facing facet is the previous facet along the line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

OVERHANG_DEG = 45.0
"""A facet whose outward normal is within 90 - OVERHANG_DEG of straight down (it overhangs more than
OVERHANG_DEG from the vertical) needs support."""
SUPPORT_CELL_MM = 0.2
"""Grid step of the estimate: half a 0.4 mm nozzle's line (finer changes the tutorial's figures by
less than 2 %)."""
BED_TOLERANCE_MM = 1e-3
"""A facet this close to the part's lowest point lies on the bed."""
TOUCH_MM = 1e-5
"""Faces of two bodies closer than this along a vertical line touch (the bodies of a
multi-material print are modelled touching)."""
_SHIFT = (math.sqrt(2) - 1.0) * 1e-3
"""Grid offset (mm, irrational) so that no cell centre falls exactly on a facet edge of the usual
round-numbered CAD models."""


@dataclass(frozen=True)
class SupportEstimate:
    """The support a part needs as it stands (mm3, mm2)."""

    volume_mm3: float
    """Columns under the steep facets down to the part or the bed."""
    area_mm2: float
    """Projected (bed-plane) area of the facets that need support."""
    bed_area_mm2: float
    """Area of the part's faces lying on the bed (what holds it down)."""

    @property
    def needed(self) -> bool:
        return self.area_mm2 > 0.0


def steep_down(vertices: np.ndarray, faces: np.ndarray, overhang_deg: float = OVERHANG_DEG) -> np.ndarray:
    """Mask of the facets that overhang more than ``overhang_deg`` from the vertical and are not on
    the bed (their centroid above the lowest vertex).

    vertices : (n, 3) float, mm, z up; faces : (m, 3) int, outward-oriented."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    norm = np.linalg.norm(cross, axis=1)
    nz = np.divide(cross[:, 2], norm, out=np.zeros_like(norm), where=norm > 0)
    height = (a[:, 2] + b[:, 2] + c[:, 2]) / 3.0 - vertices[:, 2].min()
    return (nz < -math.cos(math.radians(90.0 - overhang_deg))) & (height > BED_TOLERANCE_MM)


def _hits(
    tri: np.ndarray,
    centres_x: np.ndarray,
    centres_y: np.ndarray,
    cell: float,
    origin: np.ndarray,
    wanted: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where vertical lines through grid cell centres cross triangles ``tri`` (k, 3, 3):
    (triangle index, flat cell index, z) of every crossing; only in the cells ``wanted`` (a mask
    over the flat cell indices) when given."""
    nx = len(centres_x)
    lo = np.floor((tri[:, :, :2].min(axis=1) - origin) / cell).astype(np.int64)
    hi = np.floor((tri[:, :, :2].max(axis=1) - origin) / cell).astype(np.int64)
    lo, hi = np.maximum(lo, 0), np.minimum(hi, [nx - 1, len(centres_y) - 1])
    span = np.maximum(hi - lo + 1, 0)
    counts = span[:, 0] * span[:, 1]
    if wanted is not None:  # no cell of a triangle's box wanted: drop the triangle (a box sum)
        table = np.zeros((len(centres_y) + 1, nx + 1), np.int64)
        table[1:, 1:] = wanted.reshape(len(centres_y), nx).cumsum(axis=0).cumsum(axis=1)
        x0, y0 = np.minimum(lo[:, 0], nx), np.minimum(lo[:, 1], len(centres_y))
        x1, y1 = x0 + span[:, 0], y0 + span[:, 1]
        boxed = table[y1, x1] - table[y0, x1] - table[y1, x0] + table[y0, x0]
        counts = np.where((counts > 0) & (boxed > 0), counts, 0)
    out_t, out_c, out_z = [], [], []
    chunk = 2_000_000
    todo = np.flatnonzero(counts)
    cumulative = np.cumsum(counts[todo])
    start = 0
    while start < len(todo):  # bounded memory: about ``chunk`` candidate cells at a time
        done = cumulative[start - 1] if start else 0
        stop = max(int(np.searchsorted(cumulative, done + chunk, side="right")), start + 1)
        sel = todo[start:stop]
        # each row of cells a triangle's box spans, and the triangle's x extent on the row's
        # centre line, a cell wider on each side: the cells whose centres may lie inside it
        rows = span[sel, 1]
        owner = np.repeat(sel, rows)
        iy_row = lo[owner, 1] + np.arange(len(owner)) - np.repeat(np.cumsum(rows) - rows, rows)
        py_row = centres_y[iy_row][:, None]
        ax, ay = tri[owner, :, 0], tri[owner, :, 1]
        bx, by = np.roll(ax, -1, axis=1), np.roll(ay, -1, axis=1)
        slanted = ay != by
        crosses = slanted & (np.minimum(ay, by) <= py_row) & (np.maximum(ay, by) >= py_row)
        x = ax + (py_row - ay) * (bx - ax) / np.where(slanted, by - ay, 1.0)
        xmin = np.where(crosses, x, np.inf).min(axis=1)
        xmax = np.where(crosses, x, -np.inf).max(axis=1)
        found = crosses.any(axis=1)
        first_ix = np.where(found, np.floor((xmin - origin[0]) / cell - 0.5) - 1, 0).astype(np.int64)
        last_ix = np.where(found, np.ceil((xmax - origin[0]) / cell - 0.5) + 1, -1).astype(np.int64)
        first_ix = np.maximum(first_ix, lo[owner, 0])
        last_ix = np.minimum(last_ix, hi[owner, 0])
        cells = np.maximum(last_ix - first_ix + 1, 0)
        row = np.repeat(np.arange(len(owner)), cells)
        rep = owner[row]
        ix = first_ix[row] + np.arange(len(row)) - np.repeat(np.cumsum(cells) - cells, cells)
        iy = iy_row[row]
        flat = iy * nx + ix
        if wanted is not None:  # skip the cells nobody asks about before the arithmetic
            asked = wanted[flat]
            rep, ix, iy, flat = rep[asked], ix[asked], iy[asked], flat[asked]
        px, py = centres_x[ix], centres_y[iy]
        t = tri[rep]
        x0, y0 = t[:, 0, 0], t[:, 0, 1]
        e1x, e1y = t[:, 1, 0] - x0, t[:, 1, 1] - y0
        e2x, e2y = t[:, 2, 0] - x0, t[:, 2, 1] - y0
        det = e1x * e2y - e2x * e1y
        ok = np.abs(det) > 1e-12
        det = np.where(ok, det, 1.0)
        u = ((px - x0) * e2y - e2x * (py - y0)) / det
        v = (e1x * (py - y0) - (px - x0) * e1y) / det
        inside = ok & (u >= 0) & (v >= 0) & (u + v <= 1)
        z = t[:, 0, 2] + u * (t[:, 1, 2] - t[:, 0, 2]) + v * (t[:, 2, 2] - t[:, 0, 2])
        out_t.append(rep[inside])
        out_c.append(flat[inside])
        out_z.append(z[inside])
        start = stop
    if not out_t:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(out_t), np.concatenate(out_c), np.concatenate(out_z)


def support_estimate(
    vertices: np.ndarray,
    faces: np.ndarray,
    overhang_deg: float = OVERHANG_DEG,
    cell: float = SUPPORT_CELL_MM,
) -> SupportEstimate:
    """The support a closed mesh needs as it stands on the bed (z up, bed at its lowest point).

    Parameters
    ----------
    vertices : (n, 3) float, mm
    faces : (m, 3) int, outward-oriented triangles (a closed surface, or several touching ones)
    overhang_deg : deg, the steepest overhang from the vertical that prints without support
    cell : mm, grid step in the bed plane
    """
    v = np.asarray(vertices, float)
    f = np.asarray(faces, np.int64)
    if len(f) == 0:
        return SupportEstimate(0.0, 0.0, 0.0)
    tri = v[f]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(cross, axis=1)
    nz = np.divide(cross[:, 2], norm, out=np.zeros_like(norm), where=norm > 0)
    zmin = v[:, 2].min()
    on_bed = (nz < -1 + 1e-9) & (np.abs(tri[:, :, 2] - zmin).max(axis=1) < BED_TOLERANCE_MM)
    bed_area = float(norm[on_bed].sum() / 2.0)
    steep = steep_down(v, f, overhang_deg)
    if not steep.any():
        return SupportEstimate(0.0, 0.0, bed_area)
    origin = v[:, :2].min(axis=0) - cell + _SHIFT
    n = np.ceil((v[:, :2].max(axis=0) - origin) / cell).astype(int) + 2
    cx = origin[0] + (np.arange(n[0]) + 0.5) * cell
    cy = origin[1] + (np.arange(n[1]) + 0.5) * cell
    # only the cells under a steep facet matter: find them first, then every facet over them
    _, steep_cells, _ = _hits(tri[steep], cx, cy, cell, origin)
    wanted = np.zeros(n[0] * n[1], bool)
    wanted[steep_cells] = True
    facing = np.abs(nz) > 1e-9  # vertical facets never cross a vertical line (but at their edge)
    lo, hi = tri[steep, :, :2].min(axis=(0, 1)), tri[steep, :, :2].max(axis=(0, 1))
    facing &= (tri[:, :, :2].max(axis=1) >= lo).all(axis=1) & (tri[:, :, :2].min(axis=1) <= hi).all(axis=1)
    index = np.flatnonzero(facing)
    t_hit, c_hit, z_hit = _hits(tri[facing], cx, cy, cell, origin, wanted)
    t_hit = index[t_hit]
    up = nz[t_hit] > 0
    # by cell, then z (rounded: touching bodies' faces coincide), an upward face first
    order = np.lexsort((~up, np.round(z_hit / TOUCH_MM), c_hit))
    t_hit, c_hit, z_hit, up = t_hit[order], c_hit[order], z_hit[order], up[order]
    # a line through a shared edge crosses both facets: count that crossing once
    dup = np.zeros(len(z_hit), bool)
    dup[1:] = (c_hit[1:] == c_hit[:-1]) & (up[1:] == up[:-1]) & (np.abs(np.diff(z_hit)) < TOUCH_MM)
    t_hit, c_hit, z_hit, up = t_hit[~dup], c_hit[~dup], z_hit[~dup], up[~dup]
    is_steep = steep[t_hit]
    # the highest upward face below (or touching) each crossing, in the same cell: the part's
    # surface a column stands on; none: the bed
    last_up = np.maximum.accumulate(np.where(up, np.arange(len(z_hit)), -1))
    found = (last_up >= 0) & (c_hit[np.maximum(last_up, 0)] == c_hit)
    below = np.where(found, z_hit[np.maximum(last_up, 0)], zmin)
    height = np.maximum(z_hit - below, 0.0)
    touch_next = np.zeros(len(z_hit), bool)  # a touching upward face that sorted just after
    touch_next[:-1] = (c_hit[1:] == c_hit[:-1]) & up[1:] & (np.abs(np.diff(z_hit)) < TOUCH_MM)
    height[touch_next] = 0.0
    volume = float(height[is_steep].sum() * cell * cell)
    proj = np.abs(cross[steep, 2]).sum() / 2.0
    return SupportEstimate(volume, float(proj), bed_area)
