"""The step graph's plan: optional artefacts are needs when the build makes them, None otherwise."""

from __future__ import annotations

from fabkit.bundle import run  # noqa: F401  (declares the steps)
from fabkit.bundle.graph import CAD_ARTEFACTS, GROUPS, INPUTS, plan


def _by_name(steps):
    return {s.name: s for s in steps}


def test_with_the_cad_stack_the_guide_waits_for_the_pictures_of_the_printed_parts():
    guide = _by_name(plan(GROUPS))["assembly-guide"]
    assert {"link_png", "guide_figures", "print_report", "plates"} <= set(guide.needs)
    assert guide.optional == ()


def test_without_it_the_guide_and_the_bom_run_on_what_the_design_gives():
    steps = _by_name(plan(GROUPS, "link", CAD_ARTEFACTS))
    guide, bom, masses = steps["assembly-guide"], steps["bill-of-materials"], steps["masses"]
    assert set(guide.optional) == {"link_png", "guide_figures", "print_report", "plates", "plate_figures"}
    assert not set(guide.needs) & set(guide.optional)
    assert set(bom.optional) == {"print_report", "plate_figures"} and masses.optional == ("print_estimates",)
    # nothing that needs the CAD parts is planned
    made = {a for s in steps.values() for a in s.makes}
    assert not made & {"parts", "assembly", "link_assembly", "print_report", "print_estimates"}
    for s in steps.values():
        assert set(s.needs) <= made | set(INPUTS), s.name
