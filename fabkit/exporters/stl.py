"""Triangle meshes to binary STL (numpy alone: the light install writes it too)."""

from __future__ import annotations

import numpy as np

from fabkit.meshes import Mesh


def stl_bytes(mesh: Mesh) -> bytes:
    """Binary STL (mm) of a mesh: an 80-byte header, the triangle count, and per triangle its unit
    normal, three vertices (float32) and a zero attribute."""
    tris = mesh.vertices[mesh.faces]
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    record = np.zeros(len(tris), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    record["n"], record["v"] = normals, tris
    header = b"fabkit binary STL, millimetres".ljust(80, b" ")
    return header + np.uint32(len(tris)).tobytes() + record.tobytes()
