"""Tessellation of the CAD parts into :class:`~fabkit.meshes.Mesh` (the neutral triangle mesh, mm,
shared with the reconfiguration: :mod:`fabkit.meshes`), and Scene: the 3D pictures drawn from them."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fabkit.errors import BuildError
from fabkit.meshes import Mesh

LINEAR_TOLERANCE_MM = 0.01
ANGULAR_TOLERANCE_RAD = 0.1


class MeshError(BuildError, RuntimeError):
    """A tessellation that is not a closed, outward-oriented surface."""


def joined(meshes: list[Mesh]) -> Mesh:
    """One mesh of several, their triangles one after another (vertices not merged: touching
    bodies stay apart)."""
    starts = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
    return Mesh(
        np.vstack([m.vertices for m in meshes]),
        np.vstack([m.faces + k for m, k in zip(meshes, starts, strict=True)]),
    )


WELD_MM = 1e-6
"""Vertices of neighbouring faces closer than this are one vertex (OCCT discretises a shared edge
once, so their coordinates agree to rounding)."""


def unique_rows(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows of an (n, k) array: the index of each one's first occurrence, in
    lexicographic order of the rows, and for every row the index of its distinct row; what
    ``np.unique(rows, axis=0, return_index=True, return_inverse=True)`` returns, from one lexsort
    (five times faster: that one sorts the rows as structured records)."""
    order = np.lexsort(rows.T[::-1])
    ordered = rows[order]
    new = np.empty(len(rows), bool)
    new[:1] = True
    np.any(ordered[1:] != ordered[:-1], axis=1, out=new[1:])
    inverse = np.empty(len(rows), np.int64)
    inverse[order] = np.cumsum(new) - 1
    return order[new], inverse


def weld(vertices: np.ndarray, faces: np.ndarray) -> Mesh:
    """Merge coincident vertices, drop faces that collapse, and check the result is a closed,
    consistently and outward-oriented surface (every edge used once in each direction)."""
    keys = np.round(vertices / WELD_MM).astype(np.int64)
    first, inverse = unique_rows(keys)
    faces = inverse[faces]
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 2] != faces[:, 0])]
    mesh = Mesh(vertices[first], faces.astype(np.int64))
    # each directed edge (a, b) as one integer: once, and its reverse (b, a) among them
    n = len(first)
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    directed = np.sort(edges[:, 0] * n + edges[:, 1])
    reverse = np.sort(edges[:, 1] * n + edges[:, 0])
    if np.any(directed[1:] == directed[:-1]) or not np.array_equal(directed, reverse):
        raise MeshError("tessellation is not a closed, consistently oriented surface")
    if mesh.volume < 0:
        mesh = Mesh(mesh.vertices, mesh.faces[:, ::-1].copy())
    return Mesh(mesh.vertices, canonical_faces(mesh.faces))


def canonical_faces(faces: np.ndarray) -> np.ndarray:
    """The faces in one order whatever order they came in: each turned to start at its least
    vertex (its orientation kept), then sorted. With the vertices in lexicographic order
    (:func:`weld`), a mesh's arrays depend only on its triangles, not on the order OCCT meshed
    the faces in (which differs between a solid and its copy unpickled in another worker)."""
    if len(faces) == 0:
        return faces
    start = np.argmin(faces, axis=1)
    turned = np.take_along_axis(faces, (start[:, None] + np.arange(3)) % 3, axis=1)
    return turned[np.lexsort(turned.T[::-1])]


STL_RECORD = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])


def triangles_of(shape, tolerance: float = LINEAR_TOLERANCE_MM) -> tuple[np.ndarray, np.ndarray]:
    """The triangles of a cadquery shape as arrays: corners (3 m, 3) mm and faces (m, 3), each
    triangle with its own three corners (not welded).

    The shape is meshed as cadquery's ``tessellate`` meshes it (OCCT's BRepMesh, ``tolerance``
    relative to each edge's size, ``ANGULAR_TOLERANCE_RAD``; on one thread) and its triangles are read through
    OCCT's binary STL writer: one C++ pass instead of a Python object per node, so the float32
    corners are exact copies of the nodes OCCT made (a shared node has one value)."""
    import os
    import tempfile

    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.BRepTools import BRepTools
    from OCP.StlAPI import StlAPI_Writer

    # always meshed afresh at these tolerances: a finer mesh left by an earlier use (say the
    # support estimate's) would do, but a build's files must not depend on which steps ran in
    # the same process (in a worker the shape arrives without its mesh: pickles drop it)
    BRepTools.Clean_s(shape.wrapped)
    # on one thread: a build keeps every core busy with its workers, and OCCT's parallel meshing
    # costs 40 % more CPU for the same triangles (measured on the tutorial's parts)
    BRepMesh_IncrementalMesh(shape.wrapped, tolerance, True, ANGULAR_TOLERANCE_RAD, False)
    writer = StlAPI_Writer()
    writer.ASCIIMode = False
    fd, path = tempfile.mkstemp(suffix=".stl")
    os.close(fd)
    try:
        if not writer.Write(shape.wrapped, path):
            raise MeshError("OCCT could not write the shape's triangles")
        with open(path, "rb") as f:
            data = f.read()
    finally:
        os.unlink(path)
    count = int(np.frombuffer(data, "<u4", 1, 80)[0])
    records = np.frombuffer(data, STL_RECORD, count, 84)
    corners = records["corners"].reshape(-1, 3).astype(float)
    return corners, np.arange(len(corners), dtype=np.int64).reshape(-1, 3)


def mesh_of(shape) -> Mesh:
    """A welded, watertight, outward-oriented triangle mesh of a cadquery solid."""
    return weld(*triangles_of(shape))


@dataclass(frozen=True)
class SceneItem:
    vertices: np.ndarray
    faces: np.ndarray
    colour: str


@dataclass
class Scene:
    """Meshes to draw in one picture, with the view and labels (mm, degrees)."""

    title: str
    items: list[SceneItem] = field(default_factory=list)
    elevation: float = 20.0
    azimuth: float = -60.0
    labels: list[tuple[tuple[float, float, float], str]] = field(default_factory=list)
    max_faces: int = 60000
    tight: bool = True

    def add(self, vertices: np.ndarray, faces: np.ndarray, colour: str) -> None:
        self.items.append(SceneItem(vertices, faces, colour))


@dataclass
class Lines3D:
    """Polylines in 3D to draw in one picture (mm)."""

    title: str
    lines: list[tuple[np.ndarray, str]] = field(default_factory=list)
