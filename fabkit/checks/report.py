"""Findings and the design-rule report: every registered rule of a design's kind run on it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from fabkit.checks.registry import Check, Rule, Severity, rules_of
from fabkit.checks.rules import RULES
from fabkit.derived import DERIVATIONS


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
            "code": self.code,
            "name": self.name,
            "severity": self.severity.value,
            "passed": self.passed,
            "where": self.where,
            "what": self.what,
            "value": self.value,
            "relation": self.relation,
            "limit": self.limit,
            "unit": self.unit,
            "message": self.message,
            "hint": self.hint if not self.passed else "",
        }


def _clean(x: float) -> float | None:
    return float(x) if isinstance(x, int | float) and math.isfinite(x) else None


def run_rule(r: Rule, design: Any, derived: Any) -> list[Finding]:
    result = r.func(design, derived)
    checks = [result] if isinstance(result, Check) else list(result)
    return [
        Finding(
            r.code,
            r.name,
            r.severity,
            c.ok,
            c.where or r.where,
            c.what,
            _clean(c.value),
            c.relation,
            _clean(c.limit),
            c.unit,
            c.sentence(),
            r.hint,
        )
        for c in checks
    ]


@dataclass
class Report:
    design: Any
    """A :class:`~fabkit.params.model.LinkDesign` or a continuum design (``design.KIND``)."""
    derived: Any
    """Its derived quantities (:data:`fabkit.derived.DERIVATIONS` of its kind)."""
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


def check_design(design: Any) -> Report:
    """Run every registered design rule of the kind of ``design`` (a link or a continuum robot:
    ``design.KIND``) on it, with its derived quantities."""
    derived = DERIVATIONS[design.KIND](design)
    report = Report(design, derived)
    mine = rules_of(design.KIND)
    for code in sorted(mine):
        report.findings.extend(run_rule(mine[code], design, derived))
    return report


__all__ = ["RULES", "Finding", "Report", "check_design", "run_rule"]
