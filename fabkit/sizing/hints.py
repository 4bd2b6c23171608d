"""Hints with numbers: for a failing rule, the value of the parameter it names (``Rule.where``)
nearest to the design's that makes it pass, found the way `fabkit size` searches: candidate values
on an array, every registered rule evaluated at once."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from fabkit.checks.batch import evaluate
from fabkit.checks.registry import Severity
from fabkit.checks.report import Finding, Report
from fabkit.checks.rules import RULES
from fabkit.derived.arrays import DesignArrays, numeric_fields
from fabkit.params.model import LinkDesign, field_metadata

#: candidate values tried per parameter
SAMPLES = 2000


def _bounds(design: LinkDesign, dotted: str) -> tuple[float, float, bool]:
    section, name = dotted.split(".", 1)
    info = type(getattr(design, section)).model_fields[name]
    lo, hi = -math.inf, math.inf
    for meta in field_metadata(info)[1:]:
        for attr in ("gt", "ge"):
            if getattr(meta, attr, None) is not None:
                lo = max(lo, float(getattr(meta, attr)) + (1e-9 if attr == "gt" else 0.0))
        for attr in ("lt", "le"):
            if getattr(meta, attr, None) is not None:
                hi = min(hi, float(getattr(meta, attr)) - (1e-9 if attr == "lt" else 0.0))
    return lo, hi, info.annotation is int


def _values(current: float, lo: float, hi: float, whole: bool) -> np.ndarray:
    if whole:
        start, stop = max(lo, 0.0), min(hi, max(4 * current + 20, current + 200))
        return np.arange(math.ceil(start), math.floor(stop) + 1, dtype=float)
    top = min(hi, max(4 * current, current + 10.0))
    bottom = max(lo, 0.0)
    raw = np.linspace(bottom, top, SAMPLES)
    step = 10.0 ** (math.floor(math.log10(max(abs(current), 1e-3))) - 2)
    vals = np.unique(np.round(raw / step) * step)
    return vals[(vals >= lo) & (vals <= hi)]


def suggestion(design: LinkDesign, code: str, what: str | None = None) -> str | None:
    """ "``where`` = VALUE passes (what value relation limit)" for the failing comparison ``what``
    of rule ``code`` (all its comparisons with ``None``), or None when no value of that one
    parameter makes it pass. The value nearest the design's that keeps every other error rule
    that passed passing is preferred; failing that, the rules it breaks are named."""
    r = RULES[code]
    dotted = r.where
    if dotted not in numeric_fields(design):
        return None
    section, name = dotted.split(".", 1)
    current = getattr(getattr(design, section), name)
    if current is None:
        return None
    lo, hi, whole = _bounds(design, dotted)
    values = _values(float(current), lo, hi, whole)
    if values.size == 0:
        return None
    ev = evaluate(DesignArrays({dotted: values}, base=design))
    checks = [c for c in ev.checks if c.code == code and (what is None or c.what == what)]
    passes = ev.designs.within_bounds()
    for check in checks:
        passes = passes & check.passed
    if not passes.any():
        return None
    before = evaluate(design)
    kept = np.ones(values.shape, dtype=bool)
    for other, ok in ev.passed().items():
        if RULES[other].severity is Severity.ERROR and bool(before.rule_passed(other)):
            kept &= ok
    pool = passes & kept if (passes & kept).any() else passes
    i = int(np.argmin(np.where(pool, np.abs(values - current), np.inf)))
    value = values[i]
    shown = f"{int(value)}" if whole else f"{value:.4g}"
    said = "; ".join(
        f"{c.what} {c.value[i]:.4g}{' ' + c.unit if c.unit else ''} {c.relation} "
        f"{c.limit[i]:.4g}{' ' + c.unit if c.unit else ''}"
        for c in checks
    )
    tail = ""
    if not (passes & kept).any():
        broken = [
            c
            for c, ok in ev.passed().items()
            if RULES[c].severity is Severity.ERROR and bool(before.rule_passed(c)) and not ok[i]
        ]
        tail = f", but then {', '.join(broken)} {'fails' if len(broken) == 1 else 'fail'}" if broken else ""
    return f"{dotted} = {shown} passes ({said}){tail}"


def with_numbers(report: Report) -> Report:
    """``report`` with each failing finding's hint followed by the value that would pass."""
    findings: list[Finding] = []
    for f in report.findings:
        if not f.passed and f.severity is not Severity.INFO:
            extra: Any = suggestion(report.design, f.code, f.what)
            if extra:
                f = dataclasses.replace(f, hint=f"{f.hint}; {extra}")
        findings.append(f)
    return dataclasses.replace(report, findings=findings)
