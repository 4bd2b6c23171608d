"""The support estimate's rasteriser (fabkit.geometry.support._hits) against brute force: every
cell centre tested against every triangle by the signs of three cross products, on random
triangles of every shape (long slivers across many cells included), with and without a mask of
wanted cells. No CAD here."""

from __future__ import annotations

import numpy as np
import pytest

from fabkit.geometry.support import _hits


def brute_force(tri, cx, cy, wanted=None):
    px, py = np.meshgrid(cx, cy)  # row iy, column ix: flat index iy * nx + ix
    px, py = px.ravel(), py.ravel()
    out = set()
    for k, t in enumerate(tri):
        (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) = t
        d0 = (x1 - x0) * (py - y0) - (y1 - y0) * (px - x0)
        d1 = (x2 - x1) * (py - y1) - (y2 - y1) * (px - x1)
        d2 = (x0 - x2) * (py - y2) - (y0 - y2) * (px - x2)
        inside = ((d0 >= 0) & (d1 >= 0) & (d2 >= 0)) | ((d0 <= 0) & (d1 <= 0) & (d2 <= 0))
        for c in np.flatnonzero(inside):
            if wanted is None or wanted[c]:
                out.add((k, int(c)))
    return out


@pytest.mark.parametrize("masked", [False, True])
def test_the_rasteriser_finds_exactly_the_cell_centres_inside(masked):
    rng = np.random.default_rng(4)
    cell, n = 0.2, 60
    origin = np.array([0.0, 0.0]) + 1e-4 * np.sqrt(2)
    cx = origin[0] + (np.arange(n) + 0.5) * cell
    cy = origin[1] + (np.arange(n) + 0.5) * cell
    a = rng.uniform(0.3, 11.7, (300, 2))
    b = a + rng.normal(0, 3, (300, 2))
    c = a + rng.normal(0, 0.4, (300, 2))  # many thin triangles reaching across the grid
    xy = np.clip(np.stack([a, b, c], axis=1), 0.25, 11.75)
    tri = np.concatenate([xy, rng.uniform(0, 5, (300, 3, 1))], axis=2)
    wanted = rng.random(n * n) < 0.3 if masked else None
    t, cells, z = _hits(tri, cx, cy, cell, origin, wanted)
    assert set(zip(t.tolist(), cells.tolist(), strict=True)) == brute_force(tri, cx, cy, wanted)
    assert len(t) == len(set(zip(t.tolist(), cells.tolist(), strict=True)))
    # z on the triangle's plane through the cell centre
    p = np.stack([cx[cells % n], cy[cells // n]], axis=1)
    v0, v1, v2 = tri[t, 0], tri[t, 1], tri[t, 2]
    normal = np.cross(v1 - v0, v2 - v0)
    plane_z = (
        v0[:, 2] - (normal[:, 0] * (p[:, 0] - v0[:, 0]) + normal[:, 1] * (p[:, 1] - v0[:, 1])) / normal[:, 2]
    )
    np.testing.assert_allclose(z, plane_z, atol=1e-6)
