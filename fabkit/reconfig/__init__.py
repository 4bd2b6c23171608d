"""Reconfiguration of the malleable robot (chapter, "Augmented reality for collaborative
reconfiguration"): the reconfigurable workspace, topology synthesis for a target pose, and scenes
for AR viewers. Lengths mm, angles rad (docs/reconfiguration.md)."""

from fabkit.reconfig.workspace import LinkShape, ReconfigurableWorkspace, WorkspaceError

__all__ = ["LinkShape", "ReconfigurableWorkspace", "WorkspaceError"]
