"""Every registered design rule over a batch of designs at once (numpy).

:func:`evaluate` runs the same rule functions as :func:`fabkit.checks.check_design`, on a
:class:`~fabkit.derived.arrays.DesignArrays`: each comparison's value, limit and verdict become
arrays of the batch's shape. The rule set is data: a rule registered anywhere is evaluated here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fabkit.checks.registry import Check, Rule, Severity, rules_of
from fabkit.checks.rules import RULES  # noqa: F401  (registers every rule)
from fabkit.derived import Derived
from fabkit.derived.arrays import DesignArrays
from fabkit.derived.quantities import derive_arrays
from fabkit.params.model import LinkDesign


@dataclass(frozen=True)
class BatchCheck:
    """One comparison of a rule over a batch: arrays of the batch's shape."""

    code: str
    what: str
    value: np.ndarray
    relation: str
    limit: np.ndarray
    unit: str
    passed: np.ndarray


@dataclass
class Evaluation:
    """The derived quantities and every rule's verdicts for a batch of designs of ``shape``."""

    designs: DesignArrays
    derived: Derived
    checks: list[BatchCheck] = field(default_factory=list)

    @property
    def shape(self) -> tuple[int, ...]:
        return self.designs.shape

    def rule_passed(self, code: str) -> np.ndarray:
        """Whether rule ``code`` passes (all its comparisons), per design."""
        out = np.ones(self.shape, dtype=bool)
        for c in self.checks:
            if c.code == code:
                out &= c.passed
        return out

    def passed(self) -> dict[str, np.ndarray]:
        """Every rule's verdict per design, by code."""
        return {code: self.rule_passed(code) for code in sorted(rules_of("link"))}

    def failed(self, severity: Severity = Severity.ERROR) -> dict[str, np.ndarray]:
        """Where each rule of ``severity`` fails, by code."""
        return {
            code: ~ok for code, ok in self.passed().items() if rules_of("link")[code].severity is severity
        }

    @property
    def ok(self) -> np.ndarray:
        """No rule error, per design (what `fabkit check` exits 0 on)."""
        out = np.ones(self.shape, dtype=bool)
        for c in self.checks:
            if rules_of("link")[c.code].severity is Severity.ERROR:
                out &= c.passed
        return out

    def failing_codes(self, severity: Severity | None = Severity.ERROR) -> np.ndarray:
        """Per design, the failing codes joined by spaces (all severities with ``None``)."""
        parts = [
            (code, ~ok)
            for code, ok in self.passed().items()
            if severity is None or rules_of("link")[code].severity is severity
        ]
        out = np.full(self.shape, "", dtype=object)
        for code, bad in parts:
            out[bad] = out[bad] + (code + " ")
        return np.vectorize(str.strip, otypes=[object])(out) if out.size else out


def _checks(r: Rule, design: Any, derived: Derived) -> list[Check]:
    result = r.func(design, derived)
    return [result] if isinstance(result, Check) else list(result)


def evaluate(designs: DesignArrays | LinkDesign | Sequence[LinkDesign]) -> Evaluation:
    """Derive and check a batch of designs.

    Parameters
    ----------
    designs : DesignArrays, LinkDesign or sequence of LinkDesign
        A batch of shape ``S`` (one LinkDesign is the batch of shape ``()``; a list of ``n``
        designs the batch of shape ``(n,)``).

    Returns
    -------
    Evaluation
        Derived quantities (arrays of shape ``S``) and, for every registered rule in code order,
        each comparison's value, limit and verdict (arrays of shape ``S``).
    """
    if isinstance(designs, LinkDesign):
        batch = DesignArrays.of(designs)
    elif isinstance(designs, DesignArrays):
        batch = designs
    else:
        batch = DesignArrays.from_designs(list(designs))
    derived = derive_arrays(batch)
    out = Evaluation(batch, derived)
    with np.errstate(invalid="ignore", divide="ignore"):
        for code in sorted(rules_of("link")):
            r = rules_of("link")[code]
            for c in _checks(r, batch, derived):
                value = np.broadcast_to(np.asarray(c.value, dtype=float), batch.shape)
                limit = np.broadcast_to(np.asarray(c.limit, dtype=float), batch.shape)
                passed = np.broadcast_to(np.asarray(c.ok, dtype=bool), batch.shape)
                out.checks.append(BatchCheck(code, c.what, value, c.relation, limit, c.unit, passed))
    return out


__all__ = ["BatchCheck", "Evaluation", "evaluate"]
