"""Triangle meshes to STL, PLY and GLB bytes (trimesh)."""

from __future__ import annotations

import numpy as np

FORMATS = ("stl", "ply", "glb")


def mesh_bytes(vertices: np.ndarray, faces: np.ndarray, fmt: str) -> bytes:
    """vertices (n, 3) mm, faces (m, 3) indices -> file bytes in ``fmt`` (stl, ply or glb)."""
    import trimesh

    if fmt not in FORMATS:
        raise ValueError(f"unknown mesh format {fmt!r}; use one of {', '.join(FORMATS)}")
    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
    data = mesh.export(file_type=fmt)
    return data if isinstance(data, bytes) else str(data).encode()
