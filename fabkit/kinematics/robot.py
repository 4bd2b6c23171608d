"""The 2-DOF malleable robot as a bar-and-joint framework of points P0..P5 (chapter, "Workspace
Definition"): P1, P2 on the base joint axis, P3, P4 on the distal joint axis, P5 the end effector,
P0 a fixed offset point that gives joint 1 its zero.

Joint angles are the dihedral angles phi1 = phi_{1,0,2,3} and phi2 = phi_{3,2,4,5} (radians, in
[0, 2 pi)) of :func:`fabkit.kinematics.distance.dihedral_angle`: increasing phi1 turns P3, P4, P5
about the axis P1 -> P2 by the right-hand rule; increasing phi2 turns P5 about P3 -> P4 likewise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from fabkit.errors import InputError
from fabkit.kinematics import tolerances as tol
from fabkit.kinematics._quartic import quartic_coefficients
from fabkit.kinematics.distance import (
    TAU,
    cayley_menger,
    cm_tetrahedron,
    dihedral_angle,
    edm_from_points,
    oriented_volume,
    place_by_dihedral,
    trilaterate,
)

CLASSES = ("spherical", "puma", "scara", "general")


class RobotGeometryError(InputError, ValueError):
    """Points that do not form a 2-DOF robot (coincident points or axes, degenerate triangles)."""


@dataclass(frozen=True)
class AxesGeometry:
    """How the two joint axes lie: angle between them (rad), common-normal length (mm), and the
    foot of the common normal on each axis (mm, (3,))."""

    angle: float
    distance: float
    foot_on_base_axis: np.ndarray
    foot_on_distal_axis: np.ndarray


@dataclass(frozen=True)
class _IKConstants:
    """What the inverse kinematics needs of a topology, computed once."""

    p1: np.ndarray
    e: np.ndarray
    c0: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    pick: int
    norm: float
    base: float
    h_off: float
    s_off: float
    slack: float
    e_t: tuple
    c0_t: tuple
    c1_t: tuple
    c2_t: tuple


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


class MalleableRobot:
    """A fixed topology of the malleable robot, with its current joint angles.

    points : (6, 3) float, mm: P0..P5 in the base frame.
    """

    def __init__(self, points: np.ndarray) -> None:
        p = np.array(points, dtype=float)
        if p.shape != (6, 3):
            raise RobotGeometryError(f"points must have shape (6, 3), got {p.shape}")
        if not np.all(np.isfinite(p)):
            raise RobotGeometryError("points must be finite numbers (mm)")
        self.points = p
        self.points.setflags(write=False)
        self.sq = edm_from_points(p)
        for name, (i, j, k) in {
            "P0 P1 P2": (0, 1, 2),
            "P1 P2 P3": (1, 2, 3),
            "P2 P3 P4": (2, 3, 4),
            "P3 P4 P5": (3, 4, 5),
            "P1 P3 P2": (1, 3, 2),
        }.items():
            twice_area = np.linalg.norm(np.cross(p[j] - p[i], p[k] - p[i]))
            if twice_area < tol.DEGENERATE_AREA_MM2 * max(1.0, float(self.sq.max())):
                raise RobotGeometryError(
                    f"triangle {name} is degenerate (its points are collinear): choose the two "
                    "points on each joint axis away from the other axis (ERRATA 3)"
                )
        axes = self.axes_geometry()
        if axes.angle < tol.AXIS_PARALLEL_RAD and axes.distance < tol.AXES_MEET_MM:
            raise RobotGeometryError("the two joint axes coincide: the robot has one degree of freedom")
        self._six_v_1324 = 6.0 * float(oriented_volume(p[1], p[3], p[2], p[4]))
        self._phi_ref = self.joint_angles()
        self._bilinear = self._bilinear_form()
        self._circle = self._p5_circle()
        self._bilinear_rows = tuple(tuple(float(x) for x in row) for row in self._bilinear.reshape(9, 3))

    # construction -----------------------------------------------------------------------------

    @classmethod
    def from_points(cls, points: np.ndarray) -> MalleableRobot:
        """A robot from its six points P0..P5, (6, 3) mm."""
        return cls(points)

    @classmethod
    def from_distances(
        cls,
        d13: float,
        d14: float,
        d23: float,
        d24: float,
        *,
        d12: float,
        d34: float,
        d35: float,
        d45: float,
        d01: float = 100.0,
        phi1: float = 0.0,
        phi2: float = 0.0,
        mirror: bool = False,
    ) -> MalleableRobot:
        """A robot from its topology distances (d13, d14, d23, d24) and constant dimensions (mm).

        P1 is the origin, P2 = (0, 0, d12), P0 = (d01, 0, 0). The topology distances fix P4 up to a
        mirror image in the plane of P1, P2, P3 (``mirror`` picks the other one); joint angles
        start at (phi1, phi2), rad.
        """
        s12, s13, s23 = d12**2, d13**2, d23**2
        p1, p2, p0 = np.zeros(3), np.array([0.0, 0.0, d12]), np.array([d01, 0.0, 0.0])
        z3 = (s13 - s23 + s12) / (2 * d12)
        rho3_sq = s13 - z3**2
        if not rho3_sq > 0:
            raise RobotGeometryError(
                f"d13 = {d13:g} and d23 = {d23:g} mm put P3 on the base axis or admit no triangle with d12"
            )
        p3 = np.array([np.sqrt(rho3_sq), 0.0, z3])
        base = np.array([p0, p1, p2, p3])
        sign = -1.0 if mirror else 1.0
        ref = _six_volume(base[1], base[3], base[2], d14**2, d34**2, d24**2)
        if not np.isfinite(ref):
            raise RobotGeometryError("d14, d24 and d34 admit no position of P4")
        p4 = trilaterate(p1, p3, p2, d14**2, d34**2, d24**2, sign * ref)
        p5 = place_by_dihedral(p3, p2, p4, d35**2, d45**2, 0.0)
        robot = cls(np.array([p0, p1, p2, p3, p4, p5]))
        return robot.moved(phi1, phi2)

    def moved(self, phi1: float, phi2: float) -> MalleableRobot:
        """The same topology with the joints at (phi1, phi2), rad."""
        return MalleableRobot(self.fk_points(phi1, phi2))

    # joints -----------------------------------------------------------------------------------

    def joint_angles(self) -> tuple[float, float]:
        """(phi1, phi2), rad in [0, 2 pi): phi_{1,0,2,3} and phi_{3,2,4,5}."""
        p = self.points
        return (float(dihedral_angle(p[1], p[0], p[2], p[3])), float(dihedral_angle(p[3], p[2], p[4], p[5])))

    def fk_points(self, phi1, phi2) -> np.ndarray:
        """All six points for joint angles (phi1, phi2), rad; (...,) -> (..., 6, 3) mm."""
        phi1, phi2 = np.broadcast_arrays(np.asarray(phi1, float), np.asarray(phi2, float))
        p3, p4, p5 = self._chain(phi1, phi2)
        fixed = np.broadcast_to(self.points[:3], phi1.shape + (3, 3))
        return np.concatenate([fixed, p3[..., None, :], p4[..., None, :], p5[..., None, :]], axis=-2)

    def fk(self, phi1, phi2) -> np.ndarray:
        """End-effector position P5 (mm) for joint angles (rad); (...,) -> (..., 3).

        The chapter's chain (:meth:`fk_points`): P3 = P1 + W_{1,0,2,3} q_{1,0,2} from phi1,
        P4 = P1 + W_{1,3,2,4} q_{1,3,2}, P5 = P3 + W_{3,2,4,5} q_{3,2,4} from phi2. Every W step is
        affine in the cosine and sine of its angle, so P5 is exactly bilinear in (1, cos phi1,
        sin phi1) and (1, cos phi2, sin phi2); its 3 x 3 coefficient vectors are computed once from
        the chain and evaluated here (the same numbers, a few multiply-adds per point).
        """
        if isinstance(phi1, float | int) and isinstance(phi2, float | int):
            return self._fk_scalar(float(phi1), float(phi2))
        phi1, phi2 = np.broadcast_arrays(np.asarray(phi1, float), np.asarray(phi2, float))
        f = np.stack([np.ones_like(phi1), np.cos(phi1), np.sin(phi1)], axis=-1)
        g = np.stack([np.ones_like(phi2), np.cos(phi2), np.sin(phi2)], axis=-1)
        partial = (f @ self._bilinear.reshape(3, 9)).reshape(phi1.shape + (3, 3))
        return np.einsum("...j,...jk->...k", g, partial)

    def _fk_scalar(self, phi1: float, phi2: float) -> np.ndarray:
        c1, s1, c2, s2 = math.cos(phi1), math.sin(phi1), math.cos(phi2), math.sin(phi2)
        weights = (1.0, c2, s2, c1, c1 * c2, c1 * s2, s1, s1 * c2, s1 * s2)
        rows = self._bilinear_rows
        return np.array([sum(w * r[k] for w, r in zip(weights, rows, strict=True)) for k in range(3)])

    def _bilinear_form(self) -> np.ndarray:
        """M (3, 3, 3): P5 = sum_ij f_i(phi1) g_j(phi2) M[i, j] with f = g = (1, cos, sin)."""
        grid = np.array([0.0, np.pi / 2, np.pi])
        a1, a2 = np.meshgrid(grid, grid, indexing="ij")
        values = self._chain(a1, a2)[2]  # (3, 3, 3): the chain at the nine grid angles
        basis = np.array([[1.0, 1.0, 0.0], [1.0, 0.0, 1.0], [1.0, -1.0, 0.0]])  # f at the grid
        inverse = np.linalg.inv(basis)
        return np.einsum("ia,jb,abk->ijk", inverse, inverse, values)

    def _chain(self, phi1: np.ndarray, phi2: np.ndarray):
        p, s = self.points, self.sq
        p3 = place_by_dihedral(p[1], p[0], p[2], s[1, 3], s[2, 3], phi1)
        p4 = trilaterate(p[1], p3, p[2], s[1, 4], s[3, 4], s[2, 4], self._six_v_1324)
        return p3, p4, place_by_dihedral(p3, p[2], p4, s[3, 5], s[4, 5], phi2)

    def ik(self, targets, tolerance: float = tol.IK_VERIFY_MM) -> np.ndarray:
        """Every joint solution reaching ``targets`` (..., 3) mm: (..., 2, 2) rad, branch x
        (phi1, phi2), NaN where a branch does not exist.

        At the current phi1, P5(phi2) = C0 + C1 cos(phi2) + C2 sin(phi2) (the chapter's W step is
        affine in cos and sin). Joint 1 keeps both the height of P5 along the base axis and its
        squared distance s15 to P1; each gives one equation A cos + B sin = R in phi2. The better
        conditioned one yields two candidates (elbow up and down, the chapter's phi and 360 - phi);
        phi1 then turns P5 about the base axis onto the target. Each candidate is kept only if
        forward kinematics reaches the target within ``tolerance`` (ERRATA 3): a general topology
        usually keeps one, spherical, PUMA-like and SCARA topologies two.
        """
        t = np.asarray(targets, dtype=float)
        k = self._ik_constants
        if t.shape == (3,):
            return self._ik_scalar(t, tolerance)
        p1, e, c0, c1, c2 = k.p1, k.e, k.c0, k.c1, k.c2
        h_t = (t - p1) @ e
        s15_t = np.einsum("...k,...k->...", t - p1, t - p1)
        rhs = h_t - k.h_off if k.pick == 0 else s15_t - k.s_off
        ratio = rhs / k.norm
        ratio = np.where(np.abs(ratio) <= 1.0 + k.slack, np.clip(ratio, -1.0, 1.0), np.nan)
        spread = np.arccos(ratio)
        phi2 = np.stack([k.base + spread, k.base - spread], axis=-1)
        p5 = c0 + c1 * np.cos(phi2)[..., None] + c2 * np.sin(phi2)[..., None]
        u = p5 - p1 - ((p5 - p1) @ e)[..., None] * e
        v = (t - p1 - h_t[..., None] * e)[..., None, :]
        turn = np.arctan2(np.einsum("...k,...k->...", np.cross(u, v), e), np.einsum("...k,...k->...", u, v))
        phi1 = np.mod(self._phi_ref[0] + turn, TAU)
        phi2 = np.mod(phi2, TAU)
        sol = np.stack([phi1, phi2], axis=-1)
        reached = self.fk(sol[..., 0], sol[..., 1])
        error = np.linalg.norm(reached - t[..., None, :], axis=-1)
        polish = (error > tolerance) & (error < tol.IK_POLISH_MM)
        if polish.any():  # near a fold the acos has lost half the digits: refine the branch
            aim = np.broadcast_to(t[..., None, :], sol.shape[:-1] + (3,))
            sol[polish] = self._polish(sol[polish], aim[polish])
            phi2 = sol[..., 1]
            reached = self.fk(sol[..., 0], sol[..., 1])
            error = np.linalg.norm(reached - t[..., None, :], axis=-1)
        bad = ~(error <= tolerance)
        same = np.abs(np.angle(np.exp(1j * (phi2[..., 0] - phi2[..., 1])))) < 1e-9
        bad[..., 1] |= same & ~bad[..., 0]  # a tangent target has one solution, not two equal
        sol[bad] = np.nan
        return sol

    def _ik_scalar(self, t: np.ndarray, tolerance: float) -> np.ndarray:
        """:meth:`ik` for one target with Python floats (no array overhead), same steps."""
        k = self._ik_constants
        x = [float(t[i] - k.p1[i]) for i in range(3)]
        e = k.e_t
        h_t = x[0] * e[0] + x[1] * e[1] + x[2] * e[2]
        rhs = h_t - k.h_off if k.pick == 0 else (x[0] ** 2 + x[1] ** 2 + x[2] ** 2) - k.s_off
        ratio = rhs / k.norm
        sol = np.full((2, 2), np.nan)
        if not abs(ratio) <= 1.0 + k.slack:
            return sol
        spread = math.acos(min(1.0, max(-1.0, ratio)))
        v = [x[i] - h_t * e[i] for i in range(3)]
        for branch, phi2 in enumerate((k.base + spread, k.base - spread)):
            if branch == 1 and spread < 1e-12:
                break  # a tangent target has one solution, not two equal ones
            cs, sn = math.cos(phi2), math.sin(phi2)
            p5 = [k.c0_t[i] + k.c1_t[i] * cs + k.c2_t[i] * sn - k.p1[i] for i in range(3)]
            h5 = p5[0] * e[0] + p5[1] * e[1] + p5[2] * e[2]
            u = [p5[i] - h5 * e[i] for i in range(3)]
            cross = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            turn = math.atan2(sum(cross[i] * e[i] for i in range(3)), sum(u[i] * v[i] for i in range(3)))
            phi1 = (self._phi_ref[0] + turn) % TAU
            phi2 %= TAU
            reached = self._fk_scalar(phi1, phi2)
            error = math.dist(reached, t)
            if tolerance < error < tol.IK_POLISH_MM:  # a fold: refine the branch
                phi1, phi2 = (float(x) for x in self._polish(np.array([[phi1, phi2]]), t[None])[0])
                error = math.dist(self._fk_scalar(phi1, phi2), t)
            if error <= tolerance:
                if (
                    branch == 1
                    and np.isfinite(sol[0, 0])
                    and abs(math.remainder(sol[0, 1] - phi2, TAU)) < 1e-9
                    and abs(math.remainder(sol[0, 0] - phi1, TAU)) < 1e-9
                ):
                    break  # both candidates refined onto the same solution
                sol[branch] = (phi1, phi2)
        return sol

    def _polish(self, sol: np.ndarray, targets: np.ndarray, steps: int = 4) -> np.ndarray:
        """Gauss-Newton on P5(phi1, phi2) = target from (n, 2) starting angles (rad); (n, 2).

        The Jacobian comes from the bilinear form (f'(phi) = (0, -sin, cos)); a tiny damping keeps
        the 2 x 2 normal equations solvable at a singular pose."""
        m = self._bilinear
        phi = np.array(sol, dtype=float)
        for _ in range(steps):
            c1, s1, c2, s2 = np.cos(phi[:, 0]), np.sin(phi[:, 0]), np.cos(phi[:, 1]), np.sin(phi[:, 1])
            f = np.stack([np.ones_like(c1), c1, s1], -1)
            g = np.stack([np.ones_like(c2), c2, s2], -1)
            df = np.stack([np.zeros_like(c1), -s1, c1], -1)
            dg = np.stack([np.zeros_like(c2), -s2, c2], -1)
            p5 = np.einsum("ni,nj,ijk->nk", f, g, m)
            jac = np.stack([np.einsum("ni,nj,ijk->nk", df, g, m), np.einsum("ni,nj,ijk->nk", f, dg, m)], -1)
            r = p5 - targets
            jtj = np.einsum("nki,nkj->nij", jac, jac)
            jtj += 1e-15 * np.trace(jtj, axis1=1, axis2=2)[:, None, None] * np.eye(2)
            step = np.linalg.solve(jtj, np.einsum("nki,nk->ni", jac, r)[..., None])[..., 0]
            phi -= step
        return np.mod(phi, TAU)

    @cached_property
    def _ik_constants(self) -> _IKConstants:
        p1, e = self.points[1], _unit(self.points[2] - self.points[1])
        c0, c1, c2 = self._circle
        off = c0 - p1
        # equation 0: height along the base axis; equation 1: squared distance to P1
        rows = np.array([[c1 @ e, c2 @ e], [2 * off @ c1, 2 * off @ c2]])
        scale = np.array([1.0, 2.0 * max(float(np.linalg.norm(off)), 1.0)])
        pick = int(np.argmax(np.linalg.norm(rows, axis=1) / scale))
        a, b = rows[pick]
        return _IKConstants(
            p1=p1,
            e=e,
            c0=c0,
            c1=c1,
            c2=c2,
            pick=pick,
            norm=float(np.hypot(a, b)),
            base=float(np.arctan2(b, a)),
            h_off=float(off @ e),
            s_off=float(off @ off + c1 @ c1),
            slack=tol.ON_SURFACE_MM / max(float(np.linalg.norm(c1)), 1.0),
            e_t=tuple(map(float, e)),
            c0_t=tuple(map(float, c0)),
            c1_t=tuple(map(float, c1)),
            c2_t=tuple(map(float, c2)),
        )

    def _p5_circle(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        p, s = self.points, self.sq
        at = [place_by_dihedral(p[3], p[2], p[4], s[3, 5], s[4, 5], a) for a in (0.0, np.pi / 2, np.pi)]
        c0 = 0.5 * (at[0] + at[2])
        return c0, at[0] - c0, at[1] - c0

    # workspace --------------------------------------------------------------------------------

    def axes_geometry(self) -> AxesGeometry:
        """Angle and common normal of the base axis P1P2 and the distal axis P3P4."""
        p = self.points
        u, w = _unit(p[2] - p[1]), _unit(p[4] - p[3])
        cross = np.cross(u, w)
        angle = float(np.arctan2(np.linalg.norm(cross), abs(u @ w)))
        r = p[3] - p[1]
        if np.linalg.norm(cross) < 1e-12:
            foot1 = p[1] + (r @ u) * u
            return AxesGeometry(angle, float(np.linalg.norm(p[3] - foot1)), foot1, p[3])
        # closest points of two lines
        b = u @ w
        denom = 1.0 - b * b
        t1 = (r @ u - b * (r @ w)) / denom
        t2 = (b * (r @ u) - r @ w) / denom
        f1, f2 = p[1] + t1 * u, p[3] + t2 * w
        return AxesGeometry(angle, float(np.linalg.norm(f1 - f2)), f1, f2)

    def topology_class(self) -> str:
        """``"scara"`` (parallel axes), ``"spherical"`` (axes meet at P1), ``"puma"`` (axes meet
        elsewhere) or ``"general"``, with the tolerances of :mod:`fabkit.kinematics.tolerances`."""
        g = self.axes_geometry()
        if g.angle < tol.AXIS_PARALLEL_RAD:
            return "scara"
        if g.distance < tol.AXES_MEET_MM:
            at_base = np.linalg.norm(g.foot_on_base_axis - self.points[1]) < tol.AT_BASE_MM
            return "spherical" if at_base else "puma"
        return "general"

    def quartic(self) -> tuple[float, ...]:
        """(q0, ..., q5) of Gamma for this topology (scripts/derive_workspace_quartic.py)."""
        s = self.sq
        return quartic_coefficients(s[1, 2], s[1, 3], s[1, 4], s[2, 3], s[2, 4], s[3, 4], s[3, 5], s[4, 5])

    def gamma(self, points) -> np.ndarray:
        """Gamma(x, y, z) = D(1,2,3,4,5) at ``points`` (..., 3) mm, in mm^8 (zero on the surface)."""
        r, z = self._radial(points)
        q0, q1, q2, q3, q4, q5 = self.quartic()
        d12 = np.sqrt(self.sq[1, 2])
        big_r = r * r + z * z
        return q0 * big_r**2 + q1 * d12 * z * big_r + q2 * r * r + q3 * z * z + q4 * d12 * z + q5

    def _radial(self, points) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(points, float) - self.points[1]
        e = _unit(self.points[2] - self.points[1])
        z = x @ e
        r = np.sqrt(np.maximum(np.einsum("...k,...k->...", x, x) - z * z, 0.0))
        return r, z

    def workspace_residual(self, points) -> np.ndarray:
        """A distance-like residual (mm) of ``points`` (..., 3) to the workspace surface.

        General topologies: D(1,2,3,4,5) / |grad Gamma|, the first-order distance to Gamma = 0
        (ERRATA 3:
        Gamma itself is ~1e-20 on the surface and ~1e-8 a centimetre off for a half-metre robot).
        The special classes use their own surfaces (chapter): the sphere of radius d35 about P1
        (spherical), the sphere of radius d45 about the axes' meeting point (PUMA-like), the plane
        of P5 normal to the axes (SCARA); their Gamma has a double root there.
        """
        cls = self.topology_class()
        x = np.asarray(points, float)
        if cls in ("spherical", "puma"):
            centre = self.axes_geometry().foot_on_base_axis
            radius = np.linalg.norm(self.points[5] - centre)
            return np.linalg.norm(x - centre, axis=-1) - radius
        if cls == "scara":
            e = _unit(self.points[2] - self.points[1])
            return (x - self.points[5]) @ e
        r, z = self._radial(x)
        q0, q1, q2, q3, q4, q5 = self.quartic()
        d12 = np.sqrt(self.sq[1, 2])
        big_r = r * r + z * z
        # Gamma's value from the pivoted determinant: the expanded quartic cancels ~1e24-sized
        # terms and loses about four more digits on the surface; the gradient is not near zero
        sq = np.empty(x.shape[:-1] + (5, 5))
        sq[..., :, :] = self.sq[1:, 1:]
        for k in (0, 1):
            d = x - self.points[1 + k]
            sq[..., k, 4] = sq[..., 4, k] = np.einsum("...k,...k->...", d, d)
        g = cayley_menger(sq)
        g_r = 4 * q0 * big_r * r + 2 * q1 * d12 * z * r + 2 * q2 * r
        g_z = 4 * q0 * big_r * z + q1 * d12 * (big_r + 2 * z * z) + 2 * q3 * z + q4 * d12
        return g / np.hypot(g_r, g_z)

    def workspace_grid(self, n1: int = 96, n2: int = 96) -> tuple[np.ndarray, np.ndarray]:
        """The workspace surface as a mesh over the joint torus: vertices (n1*n2, 3) mm and
        triangles (2*n1*n2, 3) indices, periodic in both angles (a closed torus of genus 1)."""
        a1 = np.linspace(0.0, TAU, n1, endpoint=False)
        a2 = np.linspace(0.0, TAU, n2, endpoint=False)
        g1, g2 = np.meshgrid(a1, a2, indexing="ij")
        vertices = self.fk(g1, g2).reshape(-1, 3)
        i, j = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
        a = i * n2 + j
        b = ((i + 1) % n1) * n2 + j
        c = ((i + 1) % n1) * n2 + (j + 1) % n2
        d = i * n2 + (j + 1) % n2
        faces = np.concatenate(
            [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
        )
        return vertices, faces


def _six_volume(p_i, p_j, p_k, s_il, s_jl, s_kl) -> float:
    """6 |V_ijkl| = sqrt(D(i,j,k,l)): base (i, j, k), squared distances s_il, s_jl, s_kl."""
    s = edm_from_points(np.array([p_i, p_j, p_k]))
    d = cm_tetrahedron(s[0, 1], s[0, 2], s_il, s[1, 2], s_jl, s_kl)
    return float(np.sqrt(d)) if d >= 0 else float("nan")
