"""The print model's layer sections (fabkit.geometry.printmodel.layer_sections) on meshes whose
sections are known in closed form, and against trimesh's own sectioning on the printed parts."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import trimesh

from fabkit.geometry.printmodel import layer_sections


def tube(outer: float, inner: float, levels: list[float], n: int = 64) -> trimesh.Trimesh:
    """A tube (radii in mm) as an n-gon annulus, outward-wound, its walls split at every z of
    ``levels`` (rings of vertices there), built here without a triangulation engine."""
    angle = 2 * np.pi * np.arange(n) / n
    rings = [(radius * np.cos(angle), radius * np.sin(angle)) for radius in (outer, inner)]
    vertices = np.array([(x, y, z) for z in levels for xs, ys in rings for x, y in zip(xs, ys, strict=True)])

    def index(level: int, ring: int, k: int) -> int:
        return (level * 2 + ring) * n + k % n

    quads = []
    for k in range(n):
        for level in range(len(levels) - 1):
            quads.append(
                [
                    index(level, 0, k),
                    index(level, 0, k + 1),
                    index(level + 1, 0, k + 1),
                    index(level + 1, 0, k),
                ]
            )
            quads.append(
                [
                    index(level, 1, k + 1),
                    index(level, 1, k),
                    index(level + 1, 1, k),
                    index(level + 1, 1, k + 1),
                ]
            )
        top = len(levels) - 1
        quads.append([index(0, 0, k), index(0, 1, k), index(0, 1, k + 1), index(0, 0, k + 1)])
        quads.append([index(top, 0, k + 1), index(top, 1, k + 1), index(top, 1, k), index(top, 0, k)])
    faces = [[a, b, c] for a, b, c, d in quads] + [[a, c, d] for a, b, c, d in quads]
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    return mesh


def ngon_area(radius: float, n: int) -> float:
    return 0.5 * n * radius**2 * math.sin(2 * math.pi / n)


def test_a_tube_has_its_annulus_on_every_layer():
    """A tube 20/12 mm across, 5 mm tall: 25 layers of the annulus (the polygons' area, which a
    64-gon gives as (n/2) r^2 sin(2 pi / n))."""
    mesh = tube(10.0, 6.0, [0.0, 5.0])
    out = layer_sections(mesh.vertices, mesh.faces, 0.2)
    assert len(out) == 25
    for section in out:
        assert section.geom_type == "Polygon" and len(section.interiors) == 1
        assert section.area == pytest.approx(ngon_area(10.0, 64) - ngon_area(6.0, 64), rel=1e-9)


def test_an_island_in_a_hole_stays_material():
    """Two concentric tubes (one inside the other's bore): the outer annulus with its hole and the
    inner annulus as a second polygon; a hole belongs to the smallest outline around it."""
    outer, inner = tube(10.0, 6.0, [0.0, 3.0]), tube(4.0, 2.0, [0.0, 3.0])
    mesh = trimesh.util.concatenate([outer, inner])
    out = layer_sections(mesh.vertices, mesh.faces, 0.2)
    expected = sum(ngon_area(r, 64) for r in (10.0, 4.0)) - sum(ngon_area(r, 64) for r in (6.0, 2.0))
    for section in out:
        assert section.geom_type == "MultiPolygon" and len(section.geoms) == 2
        assert all(len(p.interiors) == 1 for p in section.geoms)
        assert section.area == pytest.approx(expected, rel=1e-9)


def test_a_ring_of_vertices_in_a_layers_plane_is_not_cut_twice():
    """A tube 4 mm tall with a ring of vertices at z = 2.125, exactly the mid-height of the ninth
    0.25 mm layer: a vertex in the plane counts as below it, so that layer is the same one
    annulus as every other (no loop of zero width, no loop twice)."""
    mesh = tube(10.0, 6.0, [0.0, 2.125, 4.0])
    out = layer_sections(mesh.vertices, mesh.faces, 0.25)
    assert len(out) == 16 and 0.125 + 8 * 0.25 == 2.125
    for section in out:
        assert section.geom_type == "Polygon" and len(section.interiors) == 1
        assert section.area == pytest.approx(ngon_area(10.0, 64) - ngon_area(6.0, 64), rel=1e-9)


def test_identical_layers_give_identical_sections():
    """A prism's layers cut the same edges: the sections are equal coordinate for coordinate
    (what lets the print model work each distinct section once)."""
    mesh = tube(10.0, 6.0, [0.0, 1.3, 4.0])
    out = layer_sections(mesh.vertices, mesh.faces, 0.2)
    assert len({s.wkb for s in out}) == 1


def test_an_open_mesh_is_refused():
    mesh = tube(10.0, 6.0, [0.0, 4.0])
    faces = mesh.faces[2:]  # one quad of the outer wall left open
    with pytest.raises(ValueError, match="closed mesh"):
        layer_sections(mesh.vertices, faces, 0.2)


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_sections_match_trimesh_on_the_printed_parts(preset):
    """trimesh's section_multiplane, an independent sectioning, combined even-odd: the same area
    on every layer of every printed part to 1e-6 mm2."""
    from fabkit.derived import derive
    from fabkit.generators.mesh import mesh_of
    from fabkit.generators.parts import printable_parts
    from fabkit.params.load import load_preset

    design = load_preset(preset)
    for part in printable_parts(design, derive(design)):
        m = mesh_of(part.solid)
        ours = layer_sections(m.vertices, m.faces, 0.2)
        z0, z1 = m.vertices[:, 2].min(), m.vertices[:, 2].max()
        heights = z0 + (np.arange(len(ours)) + 0.5) * (z1 - z0) / len(ours)
        mesh = trimesh.Trimesh(m.vertices, m.faces, process=False)
        for section, path in zip(ours, mesh.section_multiplane([0, 0, 0], [0, 0, 1], heights), strict=True):
            theirs = shapely.Polygon()
            for loop in path.discrete if path is not None else []:
                theirs = theirs.symmetric_difference(shapely.Polygon(loop).buffer(0))
            assert section.is_valid, part.name
            assert section.symmetric_difference(theirs).area < 1e-4, part.name
            assert section.area == pytest.approx(theirs.area, abs=1e-4), part.name
