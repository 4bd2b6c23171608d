"""Autonomous reconfiguration: the tendon-driven flexible spine (chapter, "Autonomous
Reconfiguration").

The robot's design, rules, parts and documents live on the stages every design shares: its model in
:mod:`fabkit.params.continuum`, its derived figures in :mod:`fabkit.derived.continuum`, its rules
(CR5xx) in :mod:`fabkit.checks.rules.continuum`, its parts, BOM and guide in
:mod:`fabkit.generators.continuum_parts` and :mod:`fabkit.generators.continuum`, its build in
:mod:`fabkit.bundle.continuum_steps`. Here: a static Cosserat rod with tendons and a compressible
spine (:mod:`fabkit.control.rod`, :class:`TendonRobot`), motor babbling
(:mod:`fabkit.control.babble`), learned control (:mod:`fabkit.control.learn`) and the sim-to-real
benchmark (:mod:`fabkit.control.benchmark`).
"""

from __future__ import annotations

from typing import Any

__all__ = ["SolveResult", "TendonRobot"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from fabkit.control import robot

        return getattr(robot, name)
    raise AttributeError(name)
