"""The build as a graph of named steps.

Each step declares the artefacts it needs and the artefacts it makes; a step of a file group
(``core``, ``laser``, ``print``, ``docs``) may also return files. A build runs the file steps of the
groups asked for and, before them, every step whose artefacts they need: so ``--only docs``
computes the CAD parts its pictures need without writing the print files. The steps themselves are
declared, in pipeline order, in :mod:`fabkit.bundle.steps`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

GROUPS = ("core", "laser", "print", "docs")
INPUTS = ("design", "derived", "report", "source", "provenance")
"""Artefacts every build starts with: the validated design, its derived quantities, the rule
report, where the design came from, and the provenance every file carries."""


@dataclass(frozen=True)
class Step:
    name: str
    group: str
    needs: tuple[str, ...]
    makes: tuple[str, ...]
    func: Callable[..., Any]
    heavy: bool = False  # worth a process of its own (CAD, tessellation, rendering)

    @property
    def writes_files(self) -> bool:
        return not self.makes


STEPS: dict[str, Step] = {}


def step(name: str, group: str, needs: Iterable[str], makes: Iterable[str] = (), *,
         heavy: bool = False) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Declare a step. Its function takes the artefacts of ``needs`` as keyword arguments and
    returns a tuple of the artefacts of ``makes`` (in that order), or, when ``makes`` is empty, the
    list of :class:`~fabkit.bundle.writer.Product` files it writes."""
    if group not in GROUPS:
        raise ValueError(f"unknown step group {group!r}")

    def register(func: Callable[..., Any]) -> Callable[..., Any]:
        if name in STEPS:
            raise ValueError(f"build step {name!r} is declared twice")
        made = tuple(makes)
        for other in STEPS.values():
            if set(other.makes) & set(made):
                raise ValueError(f"steps {other.name!r} and {name!r} both make "
                                 f"{sorted(set(other.makes) & set(made))}")
        STEPS[name] = Step(name, group, tuple(needs), made, func, heavy)
        return func

    return register


def producers() -> dict[str, Step]:
    return {artefact: s for s in STEPS.values() for artefact in s.makes}


def plan(groups: Iterable[str]) -> list[Step]:
    """The steps a build of ``groups`` runs, each after the steps it needs (declaration order
    otherwise)."""
    wanted = set(groups) | {"core"}
    made_by = producers()
    chosen: dict[str, Step] = {}

    def need(s: Step) -> None:
        if s.name in chosen:
            return
        for artefact in s.needs:
            if artefact in INPUTS:
                continue
            if artefact not in made_by:
                raise ValueError(f"step {s.name!r} needs {artefact!r}, which no step makes")
            need(made_by[artefact])
        chosen[s.name] = s

    for s in STEPS.values():
        if s.writes_files and s.group in wanted:
            need(s)
    return list(chosen.values())
