"""Topology synthesis for a target pose (chapter, "The configured workspace and the choice of end
effector solutions"): the user gives the end effector's position P5 and a point P6 on the distal
link; the distal link is rigid, so its joint axis P3 P4 is known up to a turn about P5 -> P6 (the
dihedral angle psi). Each sampled psi places P3 and P4 by trilateration; a candidate is valid when a
link shape puts the distal joint there with its end tangent perpendicular to the joint axis.

Dihedral convention (docs/reconfiguration.md, pinned by tests): with u = (P6 - P5) / |P6 - P5|,
e1 the unit part of +z perpendicular to u (+x when the distal link is vertical) and e2 = u x e1,
the distal axis direction is a2(psi) = cos(psi) e1 + sin(psi) e2: psi = 0 points P3 -> P4 as
much upwards as it can, and increasing psi turns it about u by the right-hand rule. In the
kinematics' terms psi = phi_{5, r, 6, l} (:func:`fabkit.kinematics.distance.dihedral_angle`) with
r = P5 - e_z and l = P5 + a2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fabkit.errors import InputError
from fabkit.kinematics.distance import oriented_volume, place_by_dihedral
from fabkit.kinematics.robot import MalleableRobot, RobotGeometryError
from fabkit.reconfig.workspace import LinkShape, ReconfigurableWorkspace

if TYPE_CHECKING:
    import trimesh

FloatArray = NDArray[np.float64]

JACOBIAN_STEP_RAD = 1e-5
"""Central-difference step for the joint Jacobian of the score (truncation error ~1e-10 relative)."""


class SynthesisError(InputError, ValueError):
    """A target or robot the synthesis cannot work with (names the field and the limit)."""


@dataclass(frozen=True)
class DistalGeometry:
    """The rigid distal link as distances: the foot F of P5 on the distal axis, ``reach`` = |P5 F|
    (mm), and the signed positions ``f3``, ``f4`` (mm) of P3 and P4 along the axis from F."""

    reach: float
    f3: float
    f4: float

    @classmethod
    def of(cls, robot: MalleableRobot) -> DistalGeometry:
        p3, p4, p5 = robot.points[3], robot.points[4], robot.points[5]
        e = (p4 - p3) / np.linalg.norm(p4 - p3)
        foot = p3 + ((p5 - p3) @ e) * e
        return cls(float(np.linalg.norm(p5 - foot)), float((p3 - foot) @ e), float((p4 - foot) @ e))


@dataclass(frozen=True)
class Candidate:
    """One reconfiguration for the target: the robot's points with the end effector at P5.

    points : (6, 3) mm, P0..P5 of the reconfigured robot at the target. d13, d14, d23, d24 : mm,
    the topology distances. chirality : +1 or -1, the sign of the oriented volume V(P1, P3, P2, P4),
    which the four distances cannot carry; ``mirror`` = chirality < 0 (the flag of
    :meth:`MalleableRobot.from_distances`). phi1, phi2 : rad, the joint angles at the target.
    score : the ranking score (:func:`joint_balance`), higher is better. valid : a link shape
    reaches the distal joint (``link_shape`` is it). workspace : the robot's workspace surface
    (a trimesh, mm) with its area (m^2) and enclosed (signed) volume (m^3).
    """

    index: int
    dihedral: float
    points: FloatArray
    d13: float
    d14: float
    d23: float
    d24: float
    chirality: int
    phi1: float
    phi2: float
    score: float
    valid: bool
    link_shape: LinkShape | None
    workspace_vertices: FloatArray = field(repr=False)
    workspace_faces: NDArray[np.int64] = field(repr=False)
    workspace_area_m2: float = 0.0
    workspace_volume_m3: float = 0.0

    @property
    def mirror(self) -> bool:
        """True when the oriented volume V(P1, P3, P2, P4) is negative."""
        return self.chirality < 0

    @property
    def workspace(self) -> trimesh.Trimesh:
        """The workspace surface as a trimesh (mm), built on first use."""
        import trimesh

        cache = self.__dict__.setdefault("_mesh", [])
        if not cache:
            cache.append(trimesh.Trimesh(self.workspace_vertices, self.workspace_faces, process=False))
        return cache[0]

    def robot(self) -> MalleableRobot:
        """The reconfigured robot at the target."""
        return MalleableRobot.from_points(self.points)

    def distal_pose(self) -> FloatArray:
        """(4, 4) the distal link's pose for AR (:func:`distal_link_pose`), mm."""
        return distal_link_pose(self.points)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready summary (mm, rad and deg, m^2, m^3)."""
        return {
            "candidate": self.index,
            "dihedral_rad": self.dihedral,
            "dihedral_deg": math.degrees(self.dihedral),
            "valid": self.valid,
            "score": self.score,
            "distances_mm": {"d13": self.d13, "d14": self.d14, "d23": self.d23, "d24": self.d24},
            "chirality": self.chirality,
            "mirror": self.mirror,
            "phi1_rad": self.phi1,
            "phi2_rad": self.phi2,
            "phi1_deg": math.degrees(self.phi1),
            "phi2_deg": math.degrees(self.phi2),
            "points_mm": {f"P{i}": [float(x) for x in p] for i, p in enumerate(self.points)},
            "distal_pose_mm": distal_link_pose(self.points).tolist(),
            "workspace_area_m2": self.workspace_area_m2,
            "workspace_volume_m3": self.workspace_volume_m3,
            "link_shape": None if self.link_shape is None else self.link_shape.as_dict(),
        }


def distal_link_pose(points: ArrayLike) -> FloatArray:
    """The chapter's transform for the distal link's mesh: P3 the origin, z towards P4, the roll
    fixed by P5 (x along the part of P3 -> P5 perpendicular to z, y = z x x).

    points : (6, 3) mm (P0..P5) or any (n >= 6, 3). Returns (4, 4): base frame from link frame, mm.
    """
    p = np.asarray(points, dtype=float)
    z = p[4] - p[3]
    z = z / np.linalg.norm(z)
    x = p[5] - p[3]
    x = x - (x @ z) * z
    x = x / np.linalg.norm(x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, np.cross(z, x), z, p[3]
    return m


def dihedral_frame(p5: ArrayLike, p6: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(u, e1, e2): the unit direction P5 -> P6 and the frame the dihedral angle is measured in."""
    p5, p6 = np.asarray(p5, dtype=float), np.asarray(p6, dtype=float)
    u = (p6 - p5) / np.linalg.norm(p6 - p5)
    up = np.array([0.0, 0.0, 1.0])
    if np.linalg.norm(np.cross(u, up)) < 1e-9:
        up = np.array([1.0, 0.0, 0.0])
    e1 = up - (up @ u) * u
    e1 /= np.linalg.norm(e1)
    return u, e1, np.cross(u, e1)


def joint_balance(robot: MalleableRobot, phi1: float, phi2: float) -> float:
    """The ranking score: sigma_min / sigma_max of the joint Jacobian d P5 / d (phi1, phi2) at the
    target, in [0, 1]. 1: both joints move the end effector equally fast and at right angles
    (the workspace is locally isotropic, small corrections are easy); 0: a singular pose."""
    h = JACOBIAN_STEP_RAD
    j1 = (robot.fk(phi1 + h, phi2) - robot.fk(phi1 - h, phi2)) / (2 * h)
    j2 = (robot.fk(phi1, phi2 + h) - robot.fk(phi1, phi2 - h)) / (2 * h)
    s = np.linalg.svd(np.stack([j1, j2], 1), compute_uv=False)
    return float(s[1] / s[0]) if s[0] > 0 else 0.0


def _surface_measures(v: FloatArray, f: NDArray[np.int64]) -> tuple[float, float]:
    tri = v[f]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = 0.5 * float(np.linalg.norm(cross, axis=1).sum())
    volume = float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()) / 6.0
    return area * 1e-6, abs(volume) * 1e-9


def _check_base(robot: MalleableRobot) -> None:
    p = robot.points
    scale = max(1.0, float(np.abs(p).max()))
    if np.abs(p[1]).max() > 1e-9 * scale or np.abs(p[2][:2]).max() > 1e-9 * scale or p[2][2] <= 0:
        raise SynthesisError("robot: P1 must be the origin and P2 on +z (the base frame of robot files)")
    if abs(p[0][1]) > 1e-9 * scale or abs(p[0][2]) > 1e-9 * scale or p[0][0] <= 0:
        raise SynthesisError("robot: P0 must lie on +x (the base frame of MalleableRobot.from_distances)")


def synthesize_topologies(
    robot: MalleableRobot,
    p5: ArrayLike,
    p6: ArrayLike,
    *,
    workspace: ReconfigurableWorkspace | None = None,
    n_dihedral: int = 72,
    keep_invalid: bool = False,
    grid: int = 48,
) -> list[Candidate]:
    """Reconfigurations of ``robot`` that put its end effector at ``p5`` with the distal link
    towards ``p6``, best first.

    Parameters
    ----------
    robot : MalleableRobot
        Gives the constant distances (d01, d12, d34, d35, d45) and the distal link's geometry; its
        base must be in the robot files' frame (P1 the origin, P2 on +z, P0 on +x).
    p5, p6 : (3,) mm
        The end effector's target position and a point on the distal link (its direction).
    workspace : ReconfigurableWorkspace, optional
        Decides which candidates the link can reach; None: every candidate is taken as reachable.
    n_dihedral : int
        Samples of the dihedral angle psi = 2 pi k / n_dihedral, k = 0..n_dihedral-1.
    keep_invalid : bool
        Also return the candidates the link cannot reach (after the valid ones).
    grid : int
        Samples per joint of each candidate's workspace surface.

    Returns
    -------
    list of Candidate, valid ones first, each group by decreasing score.
    """
    _check_base(robot)
    p5 = np.asarray(p5, dtype=float)
    p6 = np.asarray(p6, dtype=float)
    for name, value in (("p5", p5), ("p6", p6)):
        if value.shape != (3,) or not np.all(np.isfinite(value)):
            raise SynthesisError(f"{name}: must be three finite coordinates in mm")
    d56 = float(np.linalg.norm(p6 - p5))
    if d56 < 1e-6:
        raise SynthesisError(f"p6: must differ from p5 (they are {d56:.3g} mm apart; at least 1e-6 mm)")
    if not 1 <= int(n_dihedral) <= 36000:
        raise SynthesisError(f"n_dihedral: {n_dihedral} must be between 1 and 36000")
    distal = DistalGeometry.of(robot)
    u, e1, e2 = dihedral_frame(p5, p6)
    p6n = p5 + d56 * u
    foot = p5 + distal.reach * u
    # the reference half-plane of psi = 0 lies opposite e1 (the same as P5 - e_z's when the distal
    # link is not vertical, and never on the line P5 P6)
    ref = p5 - e1
    psi = 2 * np.pi * np.arange(int(n_dihedral)) / int(n_dihedral)
    placed = []
    for f in (distal.f3, distal.f4):
        if abs(f) < 1e-9:
            placed.append(np.broadcast_to(foot, (len(psi), 3)).copy())
            continue
        # the chapter's trilateration: P at |P5 P| and |P6 P| with the dihedral angle about P5 P6
        s_5 = distal.reach**2 + f**2
        s_6 = (d56 - distal.reach) ** 2 + f**2
        angle = psi if f > 0 else psi + np.pi
        placed.append(place_by_dihedral(p5, ref, p6n, s_5, s_6, angle))
    p3s, p4s = placed
    base = robot.points[:3]
    out: list[Candidate] = []
    for k in range(len(psi)):
        pts = np.vstack([base, p3s[k], p4s[k], p5])
        try:
            cand_robot = MalleableRobot.from_points(pts)
        except RobotGeometryError:
            continue
        a2 = (p4s[k] - p3s[k]) / np.linalg.norm(p4s[k] - p3s[k])
        shape = workspace.link_shape(foot, a2, "joint") if workspace is not None else None
        valid = workspace is None or shape is not None
        if not valid and not keep_invalid:
            continue
        phi1, phi2 = cand_robot.joint_angles()
        v, faces = cand_robot.workspace_grid(grid, grid)
        area, volume = _surface_measures(v, faces)
        out.append(
            Candidate(
                index=k,
                dihedral=float(psi[k]),
                points=pts,
                d13=float(np.linalg.norm(pts[3] - pts[1])),
                d14=float(np.linalg.norm(pts[4] - pts[1])),
                d23=float(np.linalg.norm(pts[3] - pts[2])),
                d24=float(np.linalg.norm(pts[4] - pts[2])),
                chirality=1 if oriented_volume(pts[1], pts[3], pts[2], pts[4]) >= 0 else -1,
                phi1=phi1,
                phi2=phi2,
                score=joint_balance(cand_robot, phi1, phi2),
                valid=valid,
                link_shape=shape,
                workspace_vertices=v,
                workspace_faces=faces,
                workspace_area_m2=area,
                workspace_volume_m3=volume,
            )
        )
    out.sort(key=lambda c: (not c.valid, -c.score))
    return out


def rebuild(candidate: Candidate, robot: MalleableRobot) -> MalleableRobot:
    """The candidate's robot rebuilt from its four distances and chirality alone
    (:meth:`MalleableRobot.from_distances` with ``robot``'s constant distances), at its angles."""
    s = robot.sq
    return MalleableRobot.from_distances(
        candidate.d13,
        candidate.d14,
        candidate.d23,
        candidate.d24,
        d12=math.sqrt(s[1, 2]),
        d34=math.sqrt(s[3, 4]),
        d35=math.sqrt(s[3, 5]),
        d45=math.sqrt(s[4, 5]),
        d01=math.sqrt(s[0, 1]),
        phi1=candidate.phi1,
        phi2=candidate.phi2,
        mirror=candidate.mirror,
    )


def why_no_candidate(
    workspace: ReconfigurableWorkspace, p5: ArrayLike, p6: ArrayLike, n_dihedral: int = 72
) -> str:
    """Why :func:`synthesize_topologies` found no valid candidate for ``p5`` and ``p6`` (mm): the
    end effector beyond the reconfigurable workspace, the distal joint (``reach`` along P6 -> P5)
    beyond the link's reach, or no sampled turn of the distal axis (``n_dihedral`` samples) with a
    link shape whose end tangent is perpendicular to it."""
    p5, p6 = np.asarray(p5, dtype=float), np.asarray(p6, dtype=float)
    ws = workspace
    joint = p5 + ws.reach * (p6 - p5) / np.linalg.norm(p6 - p5)
    if not ws.contains(p5, "p5_free"):
        return (
            f"P5 {np.round(p5, 3).tolist()} mm is beyond reach: outside the reconfigurable workspace "
            f"of the end effector ({ws.volume_m3('p5_free'):.3f} m^3, any link shape and joint angle)"
        )
    if not ws.contains(joint, "joint"):
        return (
            f"P5 is within reach, but the distal joint would be at {np.round(joint, 3).tolist()} mm "
            "(reach along P6 -> P5), beyond the link's reach: choose another P6"
        )
    return (
        f"P5 is within reach and the distal joint at {np.round(joint, 3).tolist()} mm too, but no "
        f"sampled turn of the distal axis ({n_dihedral} samples) has a link shape with its "
        "end tangent perpendicular to that axis: sample more (--n-dihedral) or choose another P6"
    )
