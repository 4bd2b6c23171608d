"""A linear-elastic finite-element model of one printed ligament, read from a STEP file fabkit
wrote: the tests' independent check of the spine's spring (fabkit.derived.stiffness).

gmsh meshes the written solid into tetrahedra; scikit-fem assembles quadratic (P2) elements of an
isotropic solid. Where the ligament touches a rigid body of the same file (its seats in the discs
and end supports, within ``TOUCH_MM``) it is bonded to that body: the lower body holds still, the
upper one is moved rigidly, and the reaction on the upper body is summed.
"""

from __future__ import annotations

import numpy as np

TOUCH_MM = 1e-3
"""A node of the ligament closer than this to a rigid body is bonded to it."""


def tet_mesh(shape, size: float):
    """Nodes (3, n) and tetrahedra (4, m) of an OCCT solid, meshed by gmsh at ``size`` (mm)."""
    import os
    import tempfile

    import gmsh
    from OCP.BRepTools import BRepTools

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "ligament.brep")
        BRepTools.Write_s(shape, path)
        gmsh.initialize(["-noenv"])
        try:
            gmsh.option.setNumber("General.Terminal", 0)
            gmsh.option.setNumber("General.NumThreads", 1)
            gmsh.model.occ.importShapes(path)
            gmsh.model.occ.synchronize()
            gmsh.option.setNumber("Mesh.MeshSizeMax", size)
            gmsh.option.setNumber("Mesh.MeshSizeMin", size / 4)
            gmsh.model.mesh.generate(3)
            tags, coords, _ = gmsh.model.mesh.getNodes()
            types, _, nodes = gmsh.model.mesh.getElements(3)
            tets = np.asarray(nodes[list(types).index(4)], dtype=np.int64).reshape(-1, 4)
        finally:
            gmsh.finalize()
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    return coords.reshape(-1, 3).T.copy(), index[tets].T.copy()


def distance(points: np.ndarray, shape) -> np.ndarray:
    """Distance (mm) of each point (n, 3) to an OCCT shape."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeVertex
    from OCP.BRepExtrema import BRepExtrema_DistShapeShape
    from OCP.gp import gp_Pnt

    out = np.empty(len(points))
    for i, p in enumerate(points):
        v = BRepBuilderAPI_MakeVertex(gp_Pnt(*map(float, p))).Vertex()
        dist = BRepExtrema_DistShapeShape(v, shape)
        out[i] = dist.Value()
    return out


def near(points: np.ndarray, shape, tol: float = TOUCH_MM) -> np.ndarray:
    """Which points lie within ``tol`` of ``shape`` (bounding-box prefilter, then OCCT's distance)."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    b = Bnd_Box()
    BRepBndLib.Add_s(shape, b)
    lo, hi = np.array(b.Get()[:3]) - 2 * tol, np.array(b.Get()[3:]) + 2 * tol
    inside = np.all((points >= lo) & (points <= hi), axis=1)
    out = np.zeros(len(points), dtype=bool)
    idx = np.flatnonzero(inside)
    if len(idx):
        out[idx] = distance(points[idx], shape) <= tol
    return out


class LigamentFE:
    """Quadratic tetrahedra of a ligament bonded to a lower and an upper rigid body."""

    def __init__(self, ligament, lower, upper, modulus: float, poisson: float, size: float) -> None:
        from skfem import Basis, ElementTetP2, ElementVector, MeshTet, asm
        from skfem.models.elasticity import lame_parameters, linear_elasticity

        p, t = tet_mesh(ligament, size)
        self.mesh = MeshTet(p, t)
        self.basis = Basis(self.mesh, ElementVector(ElementTetP2()))
        self.k = asm(linear_elasticity(*lame_parameters(modulus, poisson)), self.basis).tocsr()
        # dof locations: three per point (x, y, z interleaved by skfem's nodal ordering)
        self.locs = self.basis.doflocs.T
        surface = np.zeros(self.basis.N, dtype=bool)  # a bond is on the surface
        surface[self.basis.get_dofs(self.mesh.boundary_facets()).flatten()] = True
        bonded_low, bonded_up = surface.copy(), surface.copy()
        bonded_low[surface] = near(self.locs[surface], lower)
        bonded_up[surface] = near(self.locs[surface], upper)
        self.low = np.flatnonzero(bonded_low & ~bonded_up)
        self.up = np.flatnonzero(bonded_up & ~bonded_low)
        n = self.basis.N
        self.component = np.zeros(n, dtype=np.int64)
        for c in range(3):  # P2: dofs at the vertices and the edges, one row per component
            self.component[self.basis.nodal_dofs[c]] = c
            self.component[self.basis.edge_dofs[c]] = c

    def solve(self, upper_motion, lower_motion):
        """Displace the bonded dofs by ``motion(points) -> (n, 3)`` and return the displacement
        and the reaction force (N, per dof)."""
        from skfem import condense, solve

        u = np.zeros(self.basis.N)
        for dofs, motion in ((self.low, lower_motion), (self.up, upper_motion)):
            disp = motion(self.locs[dofs])
            u[dofs] = disp[np.arange(len(dofs)), self.component[dofs]]
        fixed = np.concatenate([self.low, self.up])
        u = solve(*condense(self.k, np.zeros(self.basis.N), x=u, D=fixed))
        return u, self.k @ u
