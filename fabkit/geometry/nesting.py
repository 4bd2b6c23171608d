"""Place identical-ish parts on sheets: columns of parts stacked as closely as their real outlines
allow (shapely distances), inside the bed margins, on as many sheets as needed."""

from __future__ import annotations

from dataclasses import dataclass

from shapely.affinity import translate
from shapely.geometry import Polygon


@dataclass(frozen=True)
class Placement:
    part: int  # index into the parts list
    sheet: int
    dx: float
    dy: float


def _lowest_clear_shift(poly: Polygon, below: Polygon, start: float, stop: float,
                        spacing: float) -> float:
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


def nest(parts: list[Polygon], width: float, height: float, margin: float, spacing: float,
         reserve_bottom: float = 0.0) -> list[Placement]:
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
            raise ValueError(f"part {index + 1} ({w:.1f} x {h:.1f} mm) does not fit the usable "
                             f"bed ({x1 - x0:.1f} x {y1 - y0:.1f} mm)")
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
