"""Design rules and the report: :func:`check_design` runs every registered rule on a design; the
report as text, JSON (docs/check-json.md) or JUnit XML comes from :data:`FORMATS`."""

from fabkit.checks.formats import FORMATS, report_json, report_junit, report_text
from fabkit.checks.registry import RULES, Check, Rule, Severity, rule
from fabkit.checks.report import Finding, Report, check_design

__all__ = [
    "FORMATS",
    "RULES",
    "Check",
    "Finding",
    "Report",
    "Rule",
    "Severity",
    "check_design",
    "report_json",
    "report_junit",
    "report_text",
    "rule",
]
