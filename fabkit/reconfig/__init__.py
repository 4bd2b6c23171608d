"""Reconfiguration of the malleable robot (chapter, "Augmented reality for collaborative
reconfiguration"): the reconfigurable workspace, topology synthesis for a target pose, and scenes
for AR viewers. Lengths mm, angles rad (docs/reconfiguration.md).

Imports numpy, scipy, fabkit.kinematics and the neutral fabkit.meshes (its scenes are
:class:`fabkit.meshes.MeshScene` s, which the command line hands to the exporters); trimesh for
the scenes' primitives (box, cylinders, spheres). Never the bundle, the CLI, the generators or
exporters, cadquery or reportlab.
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
