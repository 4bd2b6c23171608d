"""A printed mesh's faces as a slicer meets them, measured from its facets (trimesh), independently
of fabkit.geometry.support: what rests on the bed and what overhangs it."""

from __future__ import annotations

import math

import trimesh


def bed_area(mesh: trimesh.Trimesh) -> float:
    """mm2 of the facets at the mesh's lowest height that face the bed (its first layer)."""
    low = mesh.vertices[:, 2].min()
    on_bed = (mesh.triangles[:, :, 2].max(axis=1) < low + 0.01) & (mesh.face_normals[:, 2] < -0.99)
    return float(mesh.area_faces[on_bed].sum())


def overhangs(mesh: trimesh.Trimesh, layer: float) -> tuple[float, float]:
    """(projected area mm2, columns-to-the-bed volume mm3) of the facets overhanging more than
    45 deg from the vertical whose centroid is more than ``layer`` above the bed (no shadowing: the
    columns are an upper bound of the support)."""
    normals, areas = mesh.face_normals, mesh.area_faces
    zmin = mesh.vertices[:, 2].min()
    height = mesh.triangles_center[:, 2] - zmin
    steep = (normals[:, 2] < -math.sqrt(0.5)) & (height > layer)
    projected = areas[steep] * -normals[steep, 2]
    return float(projected.sum()), float((projected * height[steep]).sum())
