"""Welding a triangle soup (fabkit.generators.mesh): the distinct rows are numpy's, a cube's 36
corners weld to its 8 vertices, and a soup that is not a closed, consistently oriented surface is
refused. No CAD here."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from fabkit.generators.mesh import MeshError, unique_rows, weld


@pytest.mark.parametrize("kind", ["int", "float"])
def test_unique_rows_is_numpys(kind):
    rng = np.random.default_rng(9)
    rows = rng.integers(-3, 3, (5000, 3))
    if kind == "float":
        rows = rows * 0.25
        rows[rows == 0] = -0.0  # equal to 0.0, as numpy has it
    _, first, inverse = np.unique(rows, axis=0, return_index=True, return_inverse=True)
    mine_first, mine_inverse = unique_rows(rows)
    np.testing.assert_array_equal(mine_first, first)
    np.testing.assert_array_equal(mine_inverse, inverse.reshape(-1))


def cube_soup(size: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """A cube's 12 outward triangles, each with its own three corners (as OCCT's STL gives them)."""
    corners = np.array(list(itertools.product((0.0, size), repeat=3)))
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    soup = corners[np.array(tris).reshape(-1)]
    return soup, np.arange(len(soup)).reshape(-1, 3)


def test_a_cube_welds_to_eight_vertices_and_its_volume():
    soup, faces = cube_soup(2.0)
    mesh = weld(soup + 1e-8, faces)  # below WELD_MM: still one vertex each
    assert len(mesh.vertices) == 8 and len(mesh.faces) == 12
    assert mesh.volume == pytest.approx(8.0)
    inside_out = weld(soup, faces[:, ::-1])
    assert inside_out.volume == pytest.approx(8.0)  # turned outward


def test_an_open_or_inconsistent_soup_is_refused():
    soup, faces = cube_soup()
    with pytest.raises(MeshError):
        weld(soup, faces[1:])  # a hole
    flipped = faces.copy()
    flipped[0] = flipped[0][::-1]
    with pytest.raises(MeshError):
        weld(soup, flipped)
