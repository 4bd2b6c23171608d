"""SolidModel: named CAD solids as one file holds them (the STEP exporter's artefact): one named
solid, or a named assembly of components (cadquery shapes, mm). Imports no CAD library itself: the
shapes come from :mod:`fabkit.generators.parts`."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Component:
    """One named component of an assembly.

    ``shape`` is a cadquery shape in the assembly's frame. Components with the same ``product``
    are one solid translated: each is ``offset`` (mm) from the product's frame, so that the file
    holds the solid once and places it again. Without ``product`` the component is a product of its
    own. With ``bodies`` it is a sub-assembly of them: ``shape`` is the compound of the bodies'
    shapes, located (``Shape.moved``) where the sub-assembly goes."""

    name: str
    shape: Any
    product: str = ""
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    bodies: tuple[Component, ...] = ()


@dataclass(frozen=True)
class SolidModel:
    """What one STEP file holds: one named solid (``assembly`` False: its only component) or an
    assembly named ``name`` of its ``components``."""

    name: str
    components: tuple[Component, ...]
    assembly: bool = True

    @classmethod
    def solid(cls, name: str, shape: Any) -> SolidModel:
        """One solid, one product named ``name``."""
        return cls(name, (Component(name, shape),), assembly=False)

    @classmethod
    def of_parts(cls, name: str, parts: Iterable[Any]) -> SolidModel:
        """An assembly of named parts (:class:`fabkit.generators.parts.Part`: ``name``,
        ``solid``, ``template``, ``offset``, ``bodies``): a part with bodies is a sub-assembly of
        them, and bodies of one template (the spine's discs, its beam pairs at each angle) are
        instances of one product named after it."""
        return cls(name, tuple(_component(p) for p in parts))


def _component(part: Any) -> Component:
    return Component(
        part.name, part.solid, part.template, part.offset, tuple(_component(b) for b in part.bodies)
    )
