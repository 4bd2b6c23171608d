"""Neutral 3D artefacts, shared by the link's generators and the reconfiguration: a triangle
:class:`Mesh` and a :class:`MeshScene` of named nodes (numpy only; no fabkit import).

Both are in fabkit's frame: millimetres, +Z up (the link's axis, the robot base's axis). The
exporters turn them into files (:mod:`fabkit.exporters`: STL and PLY in mm, GLB in glTF's metres
and +Y up, docs/conventions.md); this module sits below every package that makes one, so that
:mod:`fabkit.reconfig` (which builds on kinematics alone) and :mod:`fabkit.generators` hand the
exporters the same types.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

Z_UP_TO_Y_UP = np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0], [0, -1.0, 0, 0], [0, 0, 0, 1.0]])
"""(x, y, z) -> (x, z, -y): fabkit's +Z up to glTF's +Y up (a rotation, right-handed); the matrix
of every GLB's root node (docs/conventions.md)."""


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh: ``vertices`` (n, 3) float, mm; ``faces`` (m, 3) int, counter-clockwise
    seen from outside."""

    vertices: np.ndarray  # (n, 3) mm
    faces: np.ndarray  # (m, 3) int

    @property
    def volume(self) -> float:
        """Enclosed volume, mm^3 (positive for an outward-oriented closed surface)."""
        v = self.vertices[self.faces]
        return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)

    def moved(self, offset: tuple[float, float, float] | np.ndarray) -> Mesh:
        return Mesh(self.vertices + np.asarray(offset, float), self.faces)


@dataclass(frozen=True)
class Material:
    """A node's look: base colour and alpha (linear RGBA in [0, 1]); translucent (alpha < 1)
    materials blend and show both faces."""

    name: str
    rgba: tuple[float, float, float, float]

    @property
    def translucent(self) -> bool:
        return self.rgba[3] < 1.0


@dataclass(frozen=True)
class SceneNode:
    """One named node: a mesh with its material, or a group (no mesh), placed by ``matrix``
    (4 x 4, translation in mm) in its parent's frame; ``parent`` None: the scene's root."""

    name: str
    parent: str | None = None
    matrix: np.ndarray | None = None
    mesh: Mesh | None = None
    material: Material | None = None


@dataclass
class MeshScene:
    """Named nodes in fabkit's frame (mm, +Z up) under one root node named ``root``; a GLB
    turns the root into glTF's frame (metres, +Y up). ``extras``: plain data the file carries."""

    root: str
    nodes: list[SceneNode] = field(default_factory=list)
    extras: dict[str, str] = field(default_factory=dict)

    def add(
        self,
        name: str,
        mesh: Mesh | None = None,
        material: Material | None = None,
        parent: str | None = None,
        matrix: np.ndarray | None = None,
    ) -> None:
        """Add a node (a group when ``mesh`` is None); names are unique and parents come first."""
        names = {n.name for n in self.nodes}
        if name in names or name == self.root:
            raise ValueError(f"scene node {name!r}: the name is taken")
        if parent is not None and parent not in names:
            raise ValueError(f"scene node {name!r}: its parent {parent!r} is not in the scene")
        self.nodes.append(SceneNode(name, parent, matrix, mesh, material))


__all__ = ["Z_UP_TO_Y_UP", "Material", "Mesh", "MeshScene", "SceneNode"]
