"""Findings, the rule registry and the design-rule report."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from enum import StrEnum

from fabkit.derived import Derived, derive
from fabkit.params.model import LinkDesign


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


_RELATIONS: dict[str, Callable[[float, float], bool]] = {
    ">=": lambda v, lim: v >= lim,
    "<=": lambda v, lim: v <= lim,
    ">": lambda v, lim: v > lim,
    "<": lambda v, lim: v < lim,
}


@dataclass(frozen=True)
class Check:
    """One comparison a rule makes: ``value relation limit`` (a NaN value never passes)."""

    what: str
    value: float
    relation: str
    limit: float
    unit: str = ""

    @property
    def ok(self) -> bool:
        if not (math.isfinite(self.value) and math.isfinite(self.limit)):
            return False
        return _RELATIONS[self.relation](self.value, self.limit)

    def sentence(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        if not math.isfinite(self.value):
            return f"{self.what} is not defined for this design"
        return f"{self.what} {_fmt(self.value)}{unit} {self.relation} {_fmt(self.limit)}{unit}"


def _fmt(x: float) -> str:
    return f"{x:.4g}" if isinstance(x, float) else str(x)


@dataclass(frozen=True)
class Rule:
    code: str
    name: str
    severity: Severity
    where: str
    hint: str
    doc: str
    func: Callable[[LinkDesign, Derived], Check | Iterable[Check]]


@dataclass(frozen=True)
class Finding:
    code: str
    name: str
    severity: Severity
    passed: bool
    where: str
    what: str
    value: float | None
    relation: str
    limit: float | None
    unit: str
    message: str
    hint: str

    def as_dict(self) -> dict:
        return {
            "code": self.code, "name": self.name, "severity": self.severity.value,
            "passed": self.passed, "where": self.where, "what": self.what, "value": self.value,
            "relation": self.relation, "limit": self.limit, "unit": self.unit,
            "message": self.message, "hint": self.hint if not self.passed else "",
        }


RULES: dict[str, Rule] = {}


def rule(code: str, name: str, severity: Severity, where: str, hint: str):
    """Register a design rule under a stable code; its docstring is its documentation."""

    def register(func):
        if code in RULES or any(r.name == name for r in RULES.values()):
            raise ValueError(f"design rule {code} ({name}) is registered twice")
        RULES[code] = Rule(code, name, severity, where, hint, (func.__doc__ or "").strip(), func)
        return func

    return register


def _clean(x: float) -> float | None:
    return float(x) if isinstance(x, int | float) and math.isfinite(x) else None


def run_rule(r: Rule, design: LinkDesign, derived: Derived) -> list[Finding]:
    result = r.func(design, derived)
    checks = [result] if isinstance(result, Check) else list(result)
    return [
        Finding(r.code, r.name, r.severity, c.ok, r.where, c.what, _clean(c.value), c.relation,
                _clean(c.limit), c.unit, c.sentence(), r.hint)
        for c in checks
    ]


@dataclass
class Report:
    design: LinkDesign
    derived: Derived
    findings: list[Finding] = field(default_factory=list)

    def failed(self, severity: Severity) -> list[Finding]:
        return [f for f in self.findings if not f.passed and f.severity is severity]

    @property
    def errors(self) -> list[Finding]:
        return self.failed(Severity.ERROR)

    @property
    def ok(self) -> bool:
        return not self.errors

    def counts(self) -> dict[str, int]:
        return {
            "passed": sum(f.passed for f in self.findings),
            "errors": len(self.errors),
            "warnings": len(self.failed(Severity.WARNING)),
            "info": len(self.failed(Severity.INFO)),
        }


def check_design(design: LinkDesign) -> Report:
    """Run every registered design rule on ``design``."""
    from fabkit.checks import rules as _  # noqa: F401  (registers the rules)

    derived = derive(design)
    report = Report(design, derived)
    for code in sorted(RULES):
        report.findings.extend(run_rule(RULES[code], design, derived))
    return report
