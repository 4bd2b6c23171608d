"""Design rules of the continuum robot. Codes CR5xx, stable once released; a rule's docstring is its
documentation. A rule never raises: it returns checks, and the report lists what passed too.

The findings have the same fields as the link's (:mod:`fabkit.checks.report`) so that one formatter
can print both; the registry is separate because these rules take a :class:`ContinuumDesign`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Literal

from fabkit.control.params import ContinuumDesign, Derived, derive

Severity = Literal["error", "warning", "info"]
_RELATIONS: dict[str, Callable[[float, float], bool]] = {
    ">=": lambda v, lim: v >= lim,
    "<=": lambda v, lim: v <= lim,
    ">": lambda v, lim: v > lim,
    "<": lambda v, lim: v < lim,
}


@dataclass(frozen=True)
class Check:
    """One comparison: ``value relation limit`` in ``unit`` (a NaN never passes)."""

    what: str
    value: float
    relation: str
    limit: float
    unit: str = ""

    @property
    def ok(self) -> bool:
        return (
            math.isfinite(self.value)
            and math.isfinite(self.limit)
            and _RELATIONS[self.relation](self.value, self.limit)
        )


@dataclass(frozen=True)
class Finding:
    code: str
    name: str
    severity: Severity
    passed: bool
    where: str
    what: str
    value: float
    relation: str
    limit: float
    unit: str
    message: str
    hint: str


@dataclass(frozen=True)
class Rule:
    code: str
    name: str
    severity: Severity
    where: str
    hint: str
    func: Callable[[ContinuumDesign, Derived], Check | Iterable[Check]]

    @property
    def doc(self) -> str:
        return " ".join((self.func.__doc__ or "").split())


RULES: dict[str, Rule] = {}


def rule(code: str, name: str, severity: Severity, where: str, hint: str):
    def register(func: Callable[[ContinuumDesign, Derived], Check | Iterable[Check]]):
        if code in RULES:
            raise ValueError(f"rule code {code} registered twice")
        RULES[code] = Rule(code, name, severity, where, hint, func)
        return func

    return register


def _web(design: ContinuumDesign) -> float:
    return design.printing.min_web


@rule(
    "CR501",
    "tendon-hole-web",
    "error",
    "tendons.radius",
    "move the tendon holes inwards or use a larger disc",
)
def tendon_hole_web(p: ContinuumDesign, d: Derived) -> list[Check]:
    """Each tendon hole lies inside the disc with a web to the rim and to the central bore:
    D/2 - (r_t + h/2) >= web and r_t - h/2 - bore/2 >= web."""
    h = p.discs.tendon_hole_diameter / 2
    return [
        Check("web outside a tendon hole", p.discs.diameter / 2 - p.tendons.radius - h, ">=", _web(p), "mm"),
        Check(
            "web between a tendon hole and the bore",
            p.tendons.radius - h - p.discs.bore / 2,
            ">=",
            _web(p),
            "mm",
        ),
    ]


@rule("CR502", "spine-socket-web", "error", "spines.radius", "move the spine sockets or shrink the bore")
def spine_socket_web(p: ContinuumDesign, d: Derived) -> list[Check]:
    """Each spine socket lies inside the disc with a web to the rim and to the bore."""
    h = p.discs.socket_diameter / 2
    return [
        Check("web outside a spine socket", p.discs.diameter / 2 - p.spines.radius - h, ">=", _web(p), "mm"),
        Check(
            "web between a spine socket and the bore",
            p.spines.radius - h - p.discs.bore / 2,
            ">=",
            _web(p),
            "mm",
        ),
    ]


def _holes(p: ContinuumDesign) -> list[tuple[float, float, float]]:
    """(x, y, radius) of every tendon hole and spine socket, mm."""
    out = []
    for k in range(p.tendons.count):
        a = 2 * math.pi * k / p.tendons.count
        out.append(
            (p.tendons.radius * math.cos(a), p.tendons.radius * math.sin(a), p.discs.tendon_hole_diameter / 2)
        )
    for k in range(p.spines.count):
        a = math.radians(p.spines.angle_offset) + 2 * math.pi * k / p.spines.count
        out.append(
            (p.spines.radius * math.cos(a), p.spines.radius * math.sin(a), p.discs.socket_diameter / 2)
        )
    return out


def narrowest_web_between_holes(p: ContinuumDesign) -> float:
    """Smallest wall between any two holes of a disc (tendon holes and spine sockets), mm."""
    holes = _holes(p)
    best = math.inf
    for i, (x1, y1, r1) in enumerate(holes):
        for x2, y2, r2 in holes[i + 1 :]:
            best = min(best, math.hypot(x1 - x2, y1 - y2) - r1 - r2)
    return best


@rule(
    "CR503",
    "hole-spacing",
    "error",
    "spines.angle_offset",
    "turn the spines away from the tendons or change the radii",
)
def hole_spacing(p: ContinuumDesign, d: Derived) -> Check:
    """Tendon holes and spine sockets keep a printable web between each other."""
    return Check("narrowest web between two holes", narrowest_web_between_holes(p), ">=", _web(p), "mm")


@rule(
    "CR504",
    "socket-holds-spine",
    "error",
    "discs.socket_diameter",
    "make the socket a push fit: 0.1-0.6 mm larger than the spine",
)
def socket_holds_spine(p: ContinuumDesign, d: Derived) -> list[Check]:
    """A spine socket is a push fit: larger than the spine, by at most 0.6 mm."""
    gap = p.discs.socket_diameter - p.spines.section_diameter
    return [Check("socket clearance", gap, ">", 0.0, "mm"), Check("socket clearance", gap, "<=", 0.6, "mm")]


@rule(
    "CR505",
    "printable-walls",
    "error",
    "discs.thickness",
    "thicken the discs or the spines, or use a finer nozzle",
)
def printable_walls(p: ContinuumDesign, d: Derived) -> list[Check]:
    """Discs, base and spines are at least the thinnest printable wall; a spine is at least three
    nozzle widths across."""
    w = p.printing.min_wall
    return [
        Check("disc thickness", p.discs.thickness, ">=", w, "mm"),
        Check("base thickness", p.base.thickness, ">=", w, "mm"),
        Check("spine diameter", p.spines.section_diameter, ">=", 3 * p.printing.nozzle_diameter, "mm"),
    ]


@rule(
    "CR506",
    "compression-within-gap",
    "error",
    "spines.compressibility",
    "the discs would touch before the compression limit: lower c_spine's limit or widen the gap",
)
def compression_within_gap(p: ContinuumDesign, d: Derived) -> Check:
    """A section shortens by c_spine min(F, F_max) (chapter, Eq. X6); at the limit the gap between
    two discs must still be open: c_spine F_max < spacing."""
    return Check("largest section shortening", d.max_section_compression_mm, "<", p.discs.spacing, "mm")


@rule(
    "CR507",
    "tension-within-compression-limit",
    "warning",
    "tendons.max_tension",
    "beyond the compression limit the linear spine law is extrapolated",
)
def tension_within_limit(p: ContinuumDesign, d: Derived) -> Check:
    """One tendon at its largest tension stays within the compression limit the spine law was
    measured to (chapter: 20 N). Several taut tendons add up; the model caps the shortening there."""
    return Check(
        "largest tendon tension",
        p.tendons.max_tension,
        "<=",
        p.spines.compression_limit * p.tendons.count / 2,
        "N",
    )


@rule(
    "CR508",
    "tendon-holes-clear-wire",
    "error",
    "discs.tendon_hole_diameter",
    "the tendon hole must be larger than the wire",
)
def tendon_hole_clears_wire(p: ContinuumDesign, d: Derived) -> Check:
    """The wire runs freely in its hole (the model has no friction)."""
    return Check("tendon hole clearance", p.discs.tendon_hole_diameter - p.tendons.diameter, ">=", 0.2, "mm")


@rule(
    "CR509",
    "tubes-fit-base",
    "error",
    "tendons.tube_outer_diameter",
    "the Teflon tube sockets of the base must fit between the tendon circle and the rim",
)
def tubes_fit_base(p: ContinuumDesign, d: Derived) -> Check:
    """The base plate holds each Teflon tube in a socket at the tendon radius, with a web outside."""
    return Check(
        "web outside a tube socket",
        p.base.diameter / 2 - p.tendons.radius - p.tendons.tube_outer_diameter / 2,
        ">=",
        p.printing.min_wall,
        "mm",
    )


@rule(
    "CR510",
    "connector-holds-tensioner",
    "error",
    "connector.width",
    "the connector must be wider than the lead-screw nut flange with a wall on each side",
)
def connector_fits(p: ContinuumDesign, d: Derived) -> list[Check]:
    """The connector block takes the lead-screw nut flange and the tensioner's travel."""
    c = p.connector
    return [
        Check(
            "connector wall beside the nut flange",
            (c.width - c.nut_flange_diameter) / 2,
            ">=",
            p.printing.min_wall,
            "mm",
        ),
        Check(
            "connector length left beside the tensioner travel",
            c.length - c.tensioner_travel - c.nut_flange_diameter / 2,
            ">=",
            2 * p.printing.min_wall,
            "mm",
        ),
    ]


@dataclass(frozen=True)
class Report:
    findings: list[Finding]

    @property
    def ok(self) -> bool:
        return not any(f.severity == "error" and not f.passed for f in self.findings)

    def failed(self) -> list[Finding]:
        return [f for f in self.findings if not f.passed]


def check_continuum(design: ContinuumDesign) -> Report:
    """Every CR rule on ``design``: a finding per check, passed or not."""
    derived = derive(design)
    findings = []
    for r in RULES.values():
        result = r.func(design, derived)
        checks = [result] if isinstance(result, Check) else list(result)
        for c in checks:
            unit = f" {c.unit}" if c.unit else ""
            msg = f"{r.where}: {c.what} {c.value:.4g}{unit} {c.relation} {c.limit:.4g}{unit}"
            if not c.ok:
                msg = (
                    f"{r.where}: {c.what} is {c.value:.4g}{unit}; it must be {c.relation} {c.limit:.4g}{unit}"
                )
            findings.append(
                Finding(
                    r.code,
                    r.name,
                    r.severity,
                    c.ok,
                    r.where,
                    c.what,
                    c.value,
                    c.relation,
                    c.limit,
                    c.unit,
                    msg,
                    r.hint,
                )
            )
    return Report(findings)


def report_dict(report: Report, source: str) -> dict:
    """The report as plain JSON data (``fabkit control check`` and the bundle's drc.json)."""
    return {
        "robot": source,
        "ok": report.ok,
        "findings": [
            {
                "code": f.code,
                "name": f.name,
                "severity": f.severity,
                "passed": f.passed,
                "where": f.where,
                "value": f.value,
                "relation": f.relation,
                "limit": f.limit,
                "unit": f.unit,
                "message": f.message,
                "hint": f.hint,
            }
            for f in report.findings
        ],
    }
