"""Design rules and the report: :func:`check_design` runs every registered rule on a design."""

from fabkit.checks.registry import RULES, Check, Rule, Severity
from fabkit.checks.report import Finding, Report, check_design

__all__ = ["RULES", "Check", "Finding", "Report", "Rule", "Severity", "check_design"]
