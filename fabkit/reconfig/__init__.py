"""Reconfiguration of the malleable robot (chapter, "Augmented reality for collaborative
reconfiguration"): the reconfigurable workspace, topology synthesis for a target pose, and scenes
for AR viewers. Lengths mm, angles rad (docs/reconfiguration.md).

Imports numpy, scipy and fabkit.kinematics; trimesh where a mesh is made. Never the bundle, the
CLI, the generators or exporters, cadquery or reportlab.
"""

from fabkit.reconfig.synthesis import (
    Candidate,
    SynthesisError,
    dihedral_frame,
    distal_link_pose,
    joint_balance,
    rebuild,
    synthesize_topologies,
)
from fabkit.reconfig.workspace import WHICH, LinkShape, ReconfigurableWorkspace, WorkspaceError

__all__ = [
    "WHICH",
    "Candidate",
    "LinkShape",
    "ReconfigurableWorkspace",
    "SynthesisError",
    "WorkspaceError",
    "dihedral_frame",
    "distal_link_pose",
    "joint_balance",
    "rebuild",
    "synthesize_topologies",
]
