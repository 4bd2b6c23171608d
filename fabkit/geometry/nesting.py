"""Place parts on sheets, inside the bed margins, on as many sheets as needed: ``nest`` stacks
upright parts in columns as closely as their real outlines allow (shapely distances);
``nest_turning`` also turns them (rotation-aware bottom-left placement on the real outlines), so
that a curved piece's concave side takes its neighbour's convex side."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from shapely.affinity import translate
from shapely.geometry import Polygon


@dataclass(frozen=True)
class Placement:
    part: int  # index into the parts list
    sheet: int
    dx: float
    dy: float


def _lowest_clear_shift(poly: Polygon, below: Polygon, start: float, stop: float, spacing: float) -> float:
    """Smallest dy in [start, stop] with poly moved by dy at least ``spacing`` from ``below``.

    ``start`` puts poly on top of ``below`` (overlapping) and ``stop`` wholly above it."""
    lo, hi = start, stop
    for _ in range(40):
        mid = (lo + hi) / 2
        if translate(poly, 0, mid).distance(below) >= spacing:
            hi = mid
        else:
            lo = mid
    return hi


def nest(
    parts: list[Polygon],
    width: float,
    height: float,
    margin: float,
    spacing: float,
    reserve_bottom: float = 0.0,
) -> list[Placement]:
    """Placements of ``parts`` (each with its bounding box at the origin) on width x height sheets.

    Raises ValueError when a part cannot fit an empty sheet.
    """
    x0, y0 = margin, margin + reserve_bottom
    x1, y1 = width - margin, height - margin
    placements: list[Placement] = []
    sheet, col_x, col_w = 0, x0, 0.0
    prev: Polygon | None = None
    for index, part in enumerate(parts):
        minx, miny, maxx, maxy = part.bounds
        w, h = maxx - minx, maxy - miny
        if w > x1 - x0 or h > y1 - y0:
            raise ValueError(
                f"part {index + 1} ({w:.1f} x {h:.1f} mm) does not fit the usable "
                f"bed ({x1 - x0:.1f} x {y1 - y0:.1f} mm)"
            )
        while True:
            if prev is not None:
                stacked = translate(part, col_x, 0)
                bottom, top = prev.bounds[1], prev.bounds[3]
                dy = _lowest_clear_shift(stacked, prev, bottom, top + spacing, spacing)
                if dy + h <= y1 + 1e-9:
                    break
                col_x, prev = col_x + col_w + spacing, None  # next column
                col_w = 0.0
            if prev is None:
                if col_x + w <= x1 + 1e-9:
                    dy = y0
                    break
                sheet, col_x, col_w = sheet + 1, x0, 0.0  # next sheet
        placements.append(Placement(index, sheet, col_x, dy))
        prev = translate(part, col_x, dy)
        col_w = max(col_w, w)
    return placements


@dataclass(frozen=True)
class TurnedPlacement:
    """A part turned by ``angle`` (deg, counter-clockwise about the origin of its own frame),
    then shifted by (dx, dy), on sheet ``sheet``."""

    part: int
    sheet: int
    angle: float
    dx: float
    dy: float


def utilisation(parts: list[Polygon], sheets: int, width: float, height: float) -> float:
    """Share of the sheets' area covered by the parts (0..1)."""
    return sum(p.area for p in parts) / (sheets * width * height) if sheets else 0.0


def _translated(shape: Polygon, xs: np.ndarray, y: float) -> np.ndarray:
    """Copies of ``shape`` moved by (x, y) for every x of ``xs``, as one array (shapely's
    vectorised functions test them in one call)."""
    import shapely

    count = shapely.get_num_coordinates(shape)
    offsets = np.repeat(np.column_stack([xs, np.full(len(xs), y)]), count, axis=0)
    return shapely.transform(np.full(len(xs), shape, dtype=object), lambda c: c + offsets)


def nest_turning(
    parts: list[Polygon],
    width: float,
    height: float,
    margin: float,
    spacing: float,
    reserve_bottom: float = 0.0,
    angle_step: float = 15.0,
    grid: float = 4.0,
    tolerance: float = 0.3,
) -> list[TurnedPlacement]:
    """Place ``parts`` on as few width x height sheets as a greedy, rotation-aware bottom-left
    search finds: each part goes on the first open sheet where some turn (0, 180 deg first,
    then every ``angle_step``) and some position on a ``grid`` mm lattice, scanned from the
    bottom, keeps it ``spacing`` clear of every part already there; else on a new sheet. The
    real outlines are used (a curved piece's concave side takes a neighbour's convex side and
    its flaps), simplified by ``tolerance`` mm and grown by that much for the clearance test.

    Raises ValueError when a part fits no empty sheet in any turn."""
    import shapely
    from shapely.affinity import rotate
    from shapely.ops import unary_union

    x0, y0, x1, y1 = margin, margin + reserve_bottom, width - margin, height - margin
    angles = [0.0, 180.0] + [a for a in np.arange(angle_step, 360.0, angle_step) if a not in (0.0, 180.0)]
    sheets: list[list[Polygon]] = []
    guards: list = []
    full: list[float] = []  # per sheet: area of the smallest part that found no room there
    searched: dict[tuple, tuple[float, float, float, float] | None] = {}
    out: list[TurnedPlacement] = []
    for index, part in enumerate(parts):
        simple = part.simplify(tolerance)
        turned = [(a, rotate(simple, a, origin=(0, 0))) for a in angles]
        turned = [
            (a, t)
            for a, t in turned
            if t.bounds[2] - t.bounds[0] <= x1 - x0 + 1e-9 and t.bounds[3] - t.bounds[1] <= y1 - y0 + 1e-9
        ]
        if not turned:
            bx = part.bounds
            raise ValueError(
                f"part {index + 1} ({bx[2] - bx[0]:.1f} x {bx[3] - bx[1]:.1f} mm) "
                f"fits the usable bed ({x1 - x0:.1f} x {y1 - y0:.1f} mm) in no turn"
            )
        placed = None
        for s, guard in enumerate(guards):
            if part.area >= full[s] - 1e-6:  # a part as large failed here already
                continue
            # the search depends only on the part's outline and what the sheet holds: a sheet
            # laid out like an earlier one (identical pieces, identical places) finds the same
            key = (simple.wkb, tuple(p.wkb for p in sheets[s]))
            if key not in searched:
                searched[key] = _lowest_place(turned, guard, (x0, y0, x1, y1), grid)
            best = searched[key]
            if best is not None:
                placed = (s, best[1], best[2], best[3])
                break
            full[s] = min(full[s], part.area)
        if placed is None:
            a, t = turned[0]
            minx, miny = t.bounds[0], t.bounds[1]
            sheets.append([])
            guards.append(None)
            full.append(math.inf)
            placed = (len(sheets) - 1, a, x0 - minx, y0 - miny)
        s, a, dx, dy = placed
        sheets[s].append(translate(rotate(simple, a, origin=(0, 0)), dx, dy))
        # simplification moves each outline by at most ``tolerance``: keep 2 x that extra
        guards[s] = unary_union(sheets[s]).buffer(spacing + 2 * tolerance)
        shapely.prepare(guards[s])
        out.append(TurnedPlacement(index, s, float(a), float(dx), float(dy)))
    return out


def _lowest_place(
    turned: list[tuple[float, Polygon]], guard: Any, box: tuple[float, float, float, float], grid: float
) -> tuple[float, float, float, float] | None:
    """The place of a part on a sheet whose parts, grown by the clearance, are ``guard``: of its
    turns (angle, outline), the one whose top is lowest when put in the lowest row of a ``grid``
    mm lattice inside ``box`` (x0, y0, x1, y1) where it touches nothing, at the row's first such
    x: (top, angle, dx, dy), or None when no turn fits."""
    import shapely

    x0, y0, x1, y1 = box
    best = None
    for a, t in turned:
        minx, miny, maxx, maxy = t.bounds
        for y in np.arange(y0 - miny, y1 - maxy + 1e-9, grid):
            if best is not None and y + maxy >= best[0]:
                break
            xs = np.arange(x0 - minx, x1 - maxx + 1e-9, grid)
            free = ~shapely.intersects(guard, _translated(t, xs, y))
            if free.any():
                best = (y + maxy, a, float(xs[np.argmax(free)]), y)
                break
    return best
