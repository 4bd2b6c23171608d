"""The Reconfigure page's state, without a browser: the robot of a robot file, its reconfigurable
workspace, the target the user drags (P5 and P6, mm), the verdict on it (reachable or not, and
why, in words), the candidates of a synthesis and the one chosen, and the files "Save" writes
(the chosen configuration as a robot file and its GLB scene).

The chapter's lectern workflow ("definition" and "reconfiguration") on the library's pieces:
:class:`fabkit.reconfig.ReconfigurableWorkspace` decides membership and gives a link shape as its
certificate, :func:`fabkit.reconfig.synthesize_topologies` the candidates, and
:mod:`fabkit.reconfig.scene` the scene nodes. Lengths mm, angles rad unless named ``_deg``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fabkit.api import load_robot
from fabkit.kinematics.link import LinkGeometry
from fabkit.kinematics.robot import MalleableRobot
from fabkit.params.robot import RobotFile
from fabkit.reconfig import Candidate, LinkShape, ReconfigurableWorkspace, synthesize_topologies
from fabkit.reconfig.synthesis import SynthesisError, why_no_candidate

FloatArray = NDArray[np.float64]

P6_DISTANCE_MM = 100.0
"""How far P6 is put from P5 towards the distal joint when a page opens (any distance gives the
same direction)."""
P6_MIN_MM = 1.0
"""P6 closer than this to P5 gives the distal link no direction (the command line's limit)."""
N_DIHEDRAL = 72
"""Samples of the distal link's turn about P5 -> P6 (the command line's default)."""
WORKSPACE_GRID = 24
"""Samples per joint of each candidate's workspace surface in the page (the command line's 48
makes 4x the triangles to send for a surface that looks the same)."""

GREEN = (46, 158, 68)
RED = (200, 40, 40)


@dataclass(frozen=True)
class Verdict:
    """Whether the link can put the robot's end effector at a target, and why not in words."""

    reachable: bool
    reason: str
    shape: LinkShape | None = None
    """The certificate: a link shape that puts the distal joint where the target needs it."""

    @property
    def colour(self) -> tuple[int, int, int]:
        return GREEN if self.reachable else RED

    @property
    def word(self) -> str:
        return "green" if self.reachable else "red"


def link_shape_of(spec: RobotFile) -> LinkShape:
    """The robot file's link as a :class:`LinkShape` (its arc or segments, bent towards +x)."""
    pieces = spec.link.pieces()
    bend = sum(b for _, b in pieces)
    return LinkShape(
        segments=tuple((s, abs(b) / s) for s, b in pieces),
        direction=(math.copysign(1.0, bend) if bend else 1.0, 0.0, 0.0),
        start=(0.0, 0.0, spec.base.height),
        joint_offset=spec.distal.joint_offset,
    )


def workspace_of(spec: RobotFile, geometry: LinkGeometry) -> ReconfigurableWorkspace:
    """The reconfigurable workspace of a robot file's link and distal link."""
    return ReconfigurableWorkspace.from_link(
        geometry,
        base_height=spec.base.height,
        joint_offset=spec.distal.joint_offset,
        reach=spec.distal.reach,
    )


def twist_of(shape: LinkShape, p3: ArrayLike, p4: ArrayLike) -> float:
    """The turn (rad) of the distal axis P3 -> P4 about the link's end tangent, 0 in the bending
    plane: the robot file's ``link.twist`` (:func:`fabkit.kinematics.robot_points`'s convention:
    a2 = cos(twist) n + sin(twist) (z x e), n the end normal, e the bending direction)."""
    e = np.array(shape.direction, dtype=float)
    z = np.array([0.0, 0.0, 1.0])
    theta = shape.total_bend
    normal = math.cos(theta) * e - math.sin(theta) * z
    binormal = np.cross(z, e)
    a2 = np.asarray(p4, dtype=float) - np.asarray(p3, dtype=float)
    a2 = a2 / np.linalg.norm(a2)
    return math.atan2(float(a2 @ binormal), float(a2 @ normal))


def robot_file_text(spec: RobotFile, candidate: Candidate, base: Path | None) -> str:
    """The robot file (TOML, read by `fabkit robot`) of ``candidate``: the same link, base and
    distal link as ``spec``, the link set to the candidate's shape (its pieces and twist). A
    link-geometry path is written absolute (``base``: the folder it was relative to)."""
    import tomlkit

    if candidate.link_shape is None:
        raise SynthesisError("candidate: it has no link shape to save (the link cannot reach it)")
    shape = candidate.link_shape
    geometry = spec.link.geometry
    if not geometry.startswith(("builtin:", "preset:")) and not Path(geometry).is_absolute():
        geometry = str(((base or Path.cwd()) / geometry).resolve())
    doc = tomlkit.document()
    doc.add(tomlkit.comment(f"fabkit robot file: candidate {candidate.index} of `fabkit app`'s synthesis"))
    doc.add(
        tomlkit.comment(
            f"at the target: fabkit robot fk FILE --phi1 {math.degrees(candidate.phi1):.6f} "
            f"--phi2 {math.degrees(candidate.phi2):.6f}"
        )
    )
    link = tomlkit.table()
    link.add("geometry", geometry)
    link.add("segments", [[round(s, 9), round(math.degrees(s * k), 9)] for s, k in shape.segments])
    link.add("twist", round(math.degrees(twist_of(shape, candidate.points[3], candidate.points[4])), 9))
    doc.add("link", link)
    for name in ("base", "distal"):
        table = tomlkit.table()
        for key, value in getattr(spec, name).model_dump().items():
            table.add(key, value)
        doc.add(name, table)
    return tomlkit.dumps(doc)


@dataclass
class ReconfigureState:
    """One browser tab's Reconfigure page (every tab has its own)."""

    robot: MalleableRobot
    spec: RobotFile
    geometry: LinkGeometry
    workspace: ReconfigurableWorkspace
    robot_path: str | None = None
    p5: FloatArray = field(default_factory=lambda: np.zeros(3))
    p6: FloatArray = field(default_factory=lambda: np.zeros(3))
    candidates: list[Candidate] = field(default_factory=list)
    chosen: int = 0
    synthesized_for: tuple[FloatArray, FloatArray] | None = None
    """The target (P5, P6) the candidates were synthesized for."""

    @classmethod
    def open(
        cls, robot_path: str | None, workspace: ReconfigurableWorkspace | None = None
    ) -> ReconfigureState:
        """The page for a robot file (None: the chapter's robot), the target at its end effector."""
        robot, spec, geometry = load_robot(robot_path)
        ws = workspace if workspace is not None else workspace_of(spec, geometry)
        p = robot.points
        joint = 0.5 * (p[3] + p[4])
        p6 = p[5] + P6_DISTANCE_MM * (joint - p[5]) / np.linalg.norm(joint - p[5])
        return cls(robot, spec, geometry, ws, robot_path, p[5].copy(), p6)

    @property
    def current_shape(self) -> LinkShape:
        return link_shape_of(self.spec)

    def joint_for(self, p5: ArrayLike, p6: ArrayLike) -> FloatArray:
        """Where the distal joint must be for the target: ``reach`` from P5 towards P6."""
        p5, p6 = np.asarray(p5, dtype=float), np.asarray(p6, dtype=float)
        return p5 + self.workspace.reach * (p6 - p5) / np.linalg.norm(p6 - p5)

    def verdict(self, p5: ArrayLike | None = None, p6: ArrayLike | None = None) -> Verdict:
        """Green or red for the target (the state's own unless given), and why in words."""
        ws = self.workspace
        p5 = self.p5 if p5 is None else np.asarray(p5, dtype=float)
        p6 = self.p6 if p6 is None else np.asarray(p6, dtype=float)
        gap = float(np.linalg.norm(p6 - p5))
        if not np.all(np.isfinite(p5)) or not np.all(np.isfinite(p6)):
            return Verdict(False, "P5 and P6 must be finite coordinates in mm")
        if gap < P6_MIN_MM:
            return Verdict(False, f"P6 must be at least {P6_MIN_MM:g} mm from P5 (it is {gap:.3g} mm)")
        joint = self.joint_for(p5, p6)
        start = np.array([0.0, 0.0, ws.base_height])
        longest = ws.length_max + ws.joint_offset
        distance = float(np.linalg.norm(joint - start))
        if not bool(ws.contains(p5, "p5_free")):
            return Verdict(
                False,
                f"beyond reach: P5 {_shown(p5)} mm is outside the end effector's reconfigurable "
                f"workspace (any link shape, any joint angle)",
            )
        if bool(ws.contains(joint, "joint")):
            shape = ws.link_shape(joint, None, "joint")
            if shape is not None:
                return Verdict(
                    True,
                    f"reachable: the distal joint at {_shown(joint)} mm by a link of "
                    f"{shape.length:.0f} mm bent {math.degrees(shape.total_bend):.0f} deg",
                    shape,
                )
        if distance > longest:
            return Verdict(
                False,
                f"beyond reach: the distal joint would be {distance:.0f} mm from the link's start; "
                f"the longest link reaches {longest:.0f} mm",
            )
        return Verdict(
            False,
            f"outside the bend limit: the distal joint at {_shown(joint)} mm needs the link bent "
            f"tighter than its {ws.r_min:.0f} mm minimum radius or more than its "
            f"{math.degrees(ws.bend_max):.0f} deg",
        )

    def synthesize(self) -> list[Candidate]:
        """The valid candidates for the target, best first; a SynthesisError says why there is
        none."""
        self.candidates, self.chosen, self.synthesized_for = [], 0, None  # a failure leaves none
        verdict = self.verdict()
        if verdict.reason.startswith("P"):
            raise SynthesisError(verdict.reason)
        found = synthesize_topologies(
            self.robot, self.p5, self.p6, workspace=self.workspace, n_dihedral=N_DIHEDRAL, grid=WORKSPACE_GRID
        )
        if not found:
            raise SynthesisError(
                f"no candidate: {why_no_candidate(self.workspace, self.p5, self.p6, N_DIHEDRAL)}"
            )
        self.candidates, self.chosen = found, 0
        self.synthesized_for = (self.p5.copy(), self.p6.copy())
        return found

    @property
    def moved(self) -> bool:
        """True when there are candidates and the target is no longer the one they are for."""
        if not self.candidates or self.synthesized_for is None:
            return False
        p5, p6 = self.synthesized_for
        return not (np.array_equal(p5, self.p5) and np.array_equal(p6, self.p6))

    def forget(self) -> None:
        """Drop the candidates (the target moved)."""
        self.candidates, self.chosen, self.synthesized_for = [], 0, None

    def step(self, by: int) -> Candidate:
        """Choose the candidate ``by`` places on (wrapping round); the chosen one."""
        if not self.candidates:
            raise SynthesisError("no candidates yet: synthesize first")
        self.chosen = (self.chosen + by) % len(self.candidates)
        return self.candidates[self.chosen]

    @property
    def candidate(self) -> Candidate | None:
        return self.candidates[self.chosen] if self.candidates else None

    def guidance(self, n: int = 8) -> tuple[FloatArray, FloatArray]:
        """The chapter's guidance: arrows (n,) from points of the current link's centre line to
        the same fractions of the chosen candidate's; (starts (n, 3), ends (n, 3)) mm."""
        cand = self.candidate
        if cand is None or cand.link_shape is None:
            raise SynthesisError("no candidate chosen")
        now = self.current_shape.centre_line(n + 1)[1:]
        then = cand.link_shape.centre_line(n + 1)[1:]
        return now, then

    def save_files(self) -> dict[str, bytes]:
        """What "Save" writes: the chosen candidate as ``robot.toml`` and its scene ``scene.glb``."""
        from fabkit.exporters import export
        from fabkit.reconfig.scene import synthesis_scene

        cand = self.candidate
        if cand is None:
            raise SynthesisError("nothing to save: synthesize and choose a candidate first")
        if self.moved:
            p5 = self.synthesized_for[0] if self.synthesized_for is not None else self.p5
            raise SynthesisError(
                f"nothing saved: the candidates are for P5 {_shown(p5)} mm and the target is now at "
                f"{_shown(self.p5)} mm; synthesize again"
            )
        base = Path(self.robot_path).parent if self.robot_path else None
        text = robot_file_text(self.spec, cand, base)
        scene = synthesis_scene(self.workspace, self.robot, [cand], self.p5, self.p6)
        return {"robot.toml": text.encode(), "scene.glb": export(scene, "glb")}

    def describe(self, cand: Candidate) -> dict[str, Any]:
        """The row the page shows for a candidate (mm, deg)."""
        return {
            "rank": self.candidates.index(cand) + 1,
            "of": len(self.candidates),
            "candidate": cand.index,
            "score": cand.score,
            "d13": cand.d13,
            "d14": cand.d14,
            "d23": cand.d23,
            "d24": cand.d24,
            "chirality": cand.chirality,
            "phi1_deg": math.degrees(cand.phi1),
            "phi2_deg": math.degrees(cand.phi2),
        }


def _shown(p: ArrayLike) -> str:
    return "(" + ", ".join(f"{x:.0f}" for x in np.asarray(p, dtype=float)) + ")"


__all__ = ["ReconfigureState", "Verdict", "robot_file_text", "twist_of", "workspace_of"]
