"""Autonomous reconfiguration: the tendon-driven flexible spine (chapter, "Autonomous
Reconfiguration").

The design (:mod:`fabkit.control.params`), its rules (:mod:`fabkit.control.rules`), a static Cosserat
rod with tendons and a compressible spine (:mod:`fabkit.control.rod`, :class:`TendonRobot`), learned
control (:mod:`fabkit.control.learn`) and the printed parts (:mod:`fabkit.control.parts`).
"""

from __future__ import annotations

from typing import Any

__all__ = ["SolveResult", "TendonRobot"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from fabkit.control import robot

        return getattr(robot, name)
    raise AttributeError(name)
