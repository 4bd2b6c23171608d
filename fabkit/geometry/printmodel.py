"""A print model for filament and time: what an FDM slicer extrudes for a part at stated
settings (perimeters, top and bottom layers, sparse infill), computed on the part's mesh.

The part is cut into layers of height h at their mid-heights. In each layer's cross-section A:

- perimeters fill the band A - A.buffer(-n s), n loops of spacing s = w - h (1 - pi/4) (a
  PrusaSlicer extrusion of width w is a rectangle with round ends: it lays s h mm3 per mm);
- the inside I = A.buffer(-(n s - o w)) (infill reaches o = infill_overlap widths into the
  innermost perimeter) is solid where a top or bottom surface is less than ``top`` or
  ``bottom`` layers away: sparse where I lies inside the cross-sections of the ``top`` layers
  above and the ``bottom`` layers below (outside the part counts as empty), solid elsewhere, and
  the solid reaches ``solid_margin`` further into the sparse region (PrusaSlicer 2.5 grows top
  and bottom surfaces by a fixed 3 mm into the infill before it propagates them; clipped by the
  parts' walls, its effect on the discs and terminations of both presets is that of 1.5 mm,
  the value used here, fitted on the tutorial preset and checked on the chapter preset);
  a sparse island smaller than ``solid_below_area`` becomes solid (PrusaSlicer's
  solid_infill_below_area);
- sparse infill at density rho lays rho h mm3 per mm2, solid infill h mm3 per mm2.

The filament volume is the sum over layers; its length and mass follow from the filament
diameter and density. The time is each feature's extruded length at its speed, capped by the
filament's volumetric limit, plus one travel per island per layer; it ignores acceleration, so it
is a lower bound: PrusaSlicer's estimate is about twice as long on these small parts (its
acceleration limits dominate). The filament is within 5 % of PrusaSlicer 2.5 on every printed part
of both presets (tests/geometry/test_printmodel.py); PrusaSlicer's infill anchors are off in the
shipped profiles (infill_anchor = 0), the model has none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PrintSettings:
    """The slicer settings the model needs (mm, mm/s, fractions)."""

    layer_height: float = 0.2
    extrusion_width: float = 0.45
    perimeters: int = 2
    top_layers: int = 5
    bottom_layers: int = 4
    infill: float = 0.15  # fraction of the area
    solid_below_area: float = 70.0  # mm2
    solid_margin: float = (
        1.5  # mm, effective reach of solid past a top or bottom surface (fitted, see module doc)
    )
    infill_overlap: float = 0.25  # fraction of the extrusion width the infill reaches into the perimeters
    filament_diameter: float = 1.75
    perimeter_speed: float = 45.0
    infill_speed: float = 80.0
    solid_speed: float = 80.0
    travel_speed: float = 180.0
    max_volumetric_speed: float = 8.0  # mm3/s

    @property
    def spacing(self) -> float:
        """Centre distance of neighbouring extrusions, mm."""
        return self.extrusion_width - self.layer_height * (1 - math.pi / 4)


@dataclass(frozen=True)
class PrintEstimate:
    """Filament and time for one copy of a part."""

    volume_mm3: float
    perimeter_mm3: float
    solid_mm3: float
    sparse_mm3: float
    layers: int
    time_s: float

    def length_mm(self, filament_diameter: float) -> float:
        return self.volume_mm3 / (math.pi * filament_diameter**2 / 4)

    def mass_g(self, density_g_cm3: float) -> float:
        return self.volume_mm3 * 1e-3 * density_g_cm3


def layer_sections(vertices: np.ndarray, faces: np.ndarray, layer_height: float):
    """Cross-sections (shapely geometries, mm) of a mesh at the mid-height of each layer.

    vertices : (n, 3) float, mm, the part in print orientation (on the bed at z = zmin);
    faces : (m, 3) int."""
    import trimesh
    from shapely.geometry import MultiPolygon, Polygon
    from shapely.ops import unary_union

    mesh = trimesh.Trimesh(vertices, faces, process=False)
    z0, z1 = float(vertices[:, 2].min()), float(vertices[:, 2].max())
    count = max(1, round((z1 - z0) / layer_height))
    heights = z0 + (np.arange(count) + 0.5) * (z1 - z0) / count
    paths = mesh.section_multiplane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], heights)
    out = []
    for path in paths:
        if path is None:
            out.append(Polygon())
            continue
        # closed loops combined even-odd: a loop inside another is a hole, inside that an island
        geom = Polygon()
        for loop in path.discrete:
            if len(loop) >= 3:
                ring = Polygon(loop).buffer(0)
                if ring.area > 0:
                    geom = geom.symmetric_difference(ring)
        if not isinstance(geom, Polygon | MultiPolygon):
            geom = unary_union([g for g in getattr(geom, "geoms", []) if g.area > 0])
        out.append(geom)
    return out


def estimate(vertices: np.ndarray, faces: np.ndarray, settings: PrintSettings) -> PrintEstimate:
    """Filament volume (mm3) and time (s) of one copy of a mesh at ``settings``."""
    from shapely.geometry import MultiPolygon, Polygon

    st = settings
    h, s = st.layer_height, st.spacing
    sections = layer_sections(vertices, faces, h)
    n = len(sections)
    inner = [a.buffer(-st.perimeters * s, join_style="mitre") for a in sections]
    # infill reaches ``infill_overlap`` widths into the innermost perimeter
    reach = st.perimeters * s - st.infill_overlap * st.extrusion_width
    filled = [a.buffer(-reach, join_style="mitre") for a in sections]
    perimeter = solid = sparse = 0.0
    time = 0.0
    for i, a in enumerate(sections):
        if a.is_empty:
            continue
        band = a.area - inner[i].area
        covered = filled[i]
        for j in range(i - st.bottom_layers, i + st.top_layers + 1):
            if j == i:
                continue
            other = sections[j] if 0 <= j < n else Polygon()
            covered = covered.intersection(other)
            if covered.is_empty:
                break
        # covered lies inside filled: equal areas mean no solid here (and spare shapely the
        # slowest overlay there is, two identical polygons)
        if filled[i].area - covered.area > 1e-6 and st.solid_margin > 0:
            solid_region = filled[i].difference(covered)
            covered = covered.difference(solid_region.buffer(st.solid_margin))
        islands = list(covered.geoms) if isinstance(covered, MultiPolygon) else [covered]
        sparse_area = sum(p.area for p in islands if p.area >= st.solid_below_area)
        solid_area = filled[i].area - sparse_area
        perimeter += band * h
        solid += solid_area * h
        sparse += sparse_area * h * st.infill
        for vol, speed in (
            (band * h, st.perimeter_speed),
            (solid_area * h, st.solid_speed),
            (sparse_area * h * st.infill, st.infill_speed),
        ):
            rate = min(speed * s * h, st.max_volumetric_speed)
            time += vol / rate if rate > 0 else 0.0
        parts = len(a.geoms) if isinstance(a, MultiPolygon) else 1
        time += parts * math.sqrt(a.area) / st.travel_speed
    return PrintEstimate(perimeter + solid + sparse, perimeter, solid, sparse, n, time)
