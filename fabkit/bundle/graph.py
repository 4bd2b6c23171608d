"""The build as a graph of named steps.

Each step declares the artefacts it needs and the artefacts it makes; a step of a file group
(``core``, ``laser``, ``print``, ``docs``) may also return files. A build runs the file steps of the
groups asked for and, before them, every step whose artefacts they need: so ``--only docs``
computes the CAD parts its pictures need without writing the print files. The steps themselves are
declared, in pipeline order, in :mod:`fabkit.bundle.steps`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from typing import Any

GROUPS = ("core", "laser", "print", "docs")
INPUTS = ("design", "derived", "report", "source", "provenance", "options")
"""Artefacts every build starts with: the validated design, its derived quantities, the rule
report, where the design came from, the provenance every file carries, and the build's options
(a dict: ``{"slice": True}`` for ``fabkit build --slice``)."""


KINDS = ("link", "continuum", "robot")
"""The kinds of design a build knows (``design.KIND``): each has its steps (:attr:`Step.kind`)."""


LIGHT_COST = 0.05
"""A step's CPU time (s) unless it says otherwise: a scheduling hint (:attr:`Step.cost`)."""


@dataclass(frozen=True)
class Step:
    name: str
    group: str
    needs: tuple[str, ...]
    makes: tuple[str, ...]
    func: Callable[..., Any]
    heavy: bool = False  # worth a process of its own (CAD, tessellation, rendering)
    kind: str = "link"  # the kind of design the step builds: "link", "continuum" or "robot"
    optional: tuple[str, ...] = ()  # taken when the build can make them, else passed as None
    cost: float = LIGHT_COST  # rough CPU seconds (the tutorial): the workers take the longest chains first

    @property
    def writes_files(self) -> bool:
        return not self.makes


STEPS: dict[str, Step] = {}


def kind_step_name(name: str, kind: str) -> str:
    """The name of a step shared by several kinds of design in the build of ``kind``: ``name``
    in the link's, ``<kind>-<name>`` in another kind's (``continuum-drc``), as each kind's own
    steps are named."""
    return name if kind == "link" else f"{kind}-{name}"


def step(
    name: str,
    group: str,
    needs: Iterable[str],
    makes: Iterable[str] = (),
    *,
    heavy: bool = False,
    kind: str | tuple[str, ...] = "link",
    optional: Iterable[str] = (),
    cost: float = LIGHT_COST,
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Declare a step. Its function takes the artefacts of ``needs`` as keyword arguments and
    returns a tuple of the artefacts of ``makes`` (in that order), or, when ``makes`` is empty, the
    list of :class:`~fabkit.bundle.writer.Product` files it writes. ``kind`` is the kind of design
    whose build the step belongs to (``"link"``, ``"continuum"``, ``"robot"``); artefact names are
    unique within a kind. A step that is the same in the builds of several kinds (the rule report's
    ``drc.json``, ``bom.csv``) is declared once with a tuple of kinds: one :class:`Step` per kind,
    named by :func:`kind_step_name` (``bom-file``, ``continuum-bom-file``, ``robot-bom-file``),
    all running the one function. ``optional`` artefacts are taken when the build can make them
    (with the CAD stack, say) and passed as None when it cannot: the step then makes what it can
    without them. ``cost`` is the step's rough CPU time in seconds (the tutorial preset, measured
    with ``benchmarks/bench_steps.py``): the build gives idle workers the steps with the costliest
    chain of work still waiting on them first; a stale figure only reorders the work."""
    if group not in GROUPS:
        raise ValueError(f"unknown step group {group!r}")
    names = {kind: name} if isinstance(kind, str) else {k: kind_step_name(name, k) for k in kind}
    if not names:
        raise ValueError(f"build step {name!r} is declared for no kind of design")
    needed, made, taken = tuple(needs), tuple(makes), tuple(optional)

    def register(func: Callable[..., Any]) -> Callable[..., Any]:
        for k, registered in names.items():
            if registered in STEPS:
                raise ValueError(f"build step {registered!r} is declared twice")
            for other in STEPS.values():
                if other.kind == k and set(other.makes) & set(made):
                    raise ValueError(
                        f"steps {other.name!r} and {registered!r} both make "
                        f"{sorted(set(other.makes) & set(made))}"
                    )
        for k, registered in names.items():
            STEPS[registered] = Step(registered, group, needed, made, func, heavy, k, taken, cost)
        return func

    return register


def producers(kind: str = "link") -> dict[str, Step]:
    return {artefact: s for s in STEPS.values() if s.kind == kind for artefact in s.makes}


CAD_ARTEFACTS = ("spine_parts", "terminations", "parts", "assembly", "link_assembly")
"""Artefacts only the CAD stack (``fabkit-malleable[print]``: cadquery, lib3mf, trimesh) makes; every step
that needs one of them, directly or through another step, needs the CAD stack."""


def plan(groups: Iterable[str], kind: str = "link", unavailable: Iterable[str] = ()) -> list[Step]:
    """The steps a build of ``groups`` of a ``kind`` of design runs, each after the steps it needs
    (declaration order otherwise); file steps that need an ``unavailable`` artefact are left out
    (:func:`left_out`). In the planned steps, the optional artefacts the build makes are needs,
    and ``optional`` holds the ones it cannot make."""
    return _plan(groups, kind, unavailable)[0]


def left_out(groups: Iterable[str], unavailable: Iterable[str], kind: str = "link") -> list[Step]:
    """The file steps of ``groups`` that cannot run without the ``unavailable`` artefacts."""
    return _plan(groups, kind, unavailable)[1]


def _plan(groups: Iterable[str], kind: str, unavailable: Iterable[str]) -> tuple[list[Step], list[Step]]:
    wanted = set(groups) | {"core"}
    blocked = set(unavailable)
    made_by = producers(kind)
    runs: dict[str, bool] = {}

    def can_run(s: Step) -> bool:
        if s.name not in runs:
            ok = not set(s.makes) & blocked
            for artefact in s.needs:
                if artefact in INPUTS:
                    continue
                if artefact not in made_by:
                    raise ValueError(f"step {s.name!r} needs {artefact!r}, which no step makes")
                ok = ok and artefact not in blocked and can_run(made_by[artefact])
            runs[s.name] = ok
        return runs[s.name]

    chosen: dict[str, Step] = {}

    def makeable(artefact: str) -> bool:
        return artefact in made_by and artefact not in blocked and can_run(made_by[artefact])

    def need(s: Step) -> None:
        if s.name in chosen:
            return
        taken = tuple(a for a in s.optional if makeable(a))
        for artefact in s.needs + taken:
            if artefact not in INPUTS:
                need(made_by[artefact])
        missing = tuple(a for a in s.optional if a not in taken)
        chosen[s.name] = replace(s, needs=s.needs + taken, optional=missing)

    files = [s for s in STEPS.values() if s.kind == kind and s.writes_files and s.group in wanted]
    for s in files:
        if can_run(s):
            need(s)
    return list(chosen.values()), [s for s in files if not can_run(s)]


def plan_artefacts(
    artefacts: Iterable[str], kind: str = "link", unavailable: Iterable[str] = ()
) -> list[Step]:
    """The steps that make ``artefacts`` (and what they need), each after the steps it needs, and
    no other: no file step. Used where a build's pictures are wanted without its files (the live
    app's previews). Raises ValueError for an artefact no step of ``kind`` makes, or one that
    needs an ``unavailable`` artefact."""
    made_by = producers(kind)
    blocked = set(unavailable)
    chosen: dict[str, Step] = {}

    def makeable(artefact: str) -> bool:
        if artefact in INPUTS:
            return True
        if artefact in blocked or artefact not in made_by:
            return False
        return all(makeable(a) for a in made_by[artefact].needs)

    def need(artefact: str) -> None:
        if artefact in INPUTS or made_by[artefact].name in chosen:
            return
        s = made_by[artefact]
        taken = tuple(a for a in s.optional if makeable(a))
        for a in s.needs + taken:
            need(a)
        chosen[s.name] = replace(
            s, needs=s.needs + taken, optional=tuple(a for a in s.optional if a not in taken)
        )

    for artefact in artefacts:
        if artefact not in made_by:
            raise ValueError(f"no {kind} step makes {artefact!r}")
        if not makeable(artefact):
            raise ValueError(f"{artefact!r} needs one of {sorted(blocked)}, which this build cannot make")
        need(artefact)
    return list(chosen.values())
