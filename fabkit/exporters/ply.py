"""Triangle meshes to PLY bytes (mm; trimesh's writer: binary little-endian, vertices shared)."""

from __future__ import annotations

from fabkit.meshes import Mesh


def ply_bytes(mesh: Mesh) -> bytes:
    """A binary PLY (mm) of a mesh, its vertices shared between faces."""
    import trimesh

    data = trimesh.Trimesh(vertices=mesh.vertices, faces=mesh.faces, process=False).export(file_type="ply")
    return data if isinstance(data, bytes) else str(data).encode()
