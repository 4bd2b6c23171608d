"""The commented parameter file `fabkit size` writes: a header that says what was asked, what was
chosen and why, and the margin on each requirement, above the complete parameter file."""

from __future__ import annotations

from fabkit.params.document import parameter_file
from fabkit.sizing.solve import REQUIREMENTS, Solution


def _g(x: float) -> str:
    return f"{x:.4g}"


def _get(design, dotted: str):
    value = design
    for part in dotted.split("."):
        value = getattr(value, part)
    return value


def sized_file(solution: Solution, source: str) -> str:
    """The parameter file of ``solution`` with its header (TOML comments)."""
    req, d = solution.request, solution.design
    asked = req.requirement_values(d)
    diam = (
        f"{_g(req.diameters[0])} mm"
        if len(req.diameters) == 1
        else f"{_g(min(req.diameters))} to {_g(max(req.diameters))} mm"
    )
    lines = [
        "# Sized by `fabkit size` from " + source + ".",
        "#",
        "# Asked:",
        f"#   diameter {diam}, bend angle {_g(asked['bend_angle'])} deg, length "
        f"{_g(asked['length_min'])} to {_g(asked['length_max'])} mm,",
        f"#   holding force {_g(asked['holding_force'])} N, clear bore {_g(asked['clear_bore'])} mm;",
        f"#   laser bed {_g(d.laser.bed_width)} x {_g(d.laser.bed_height)} mm, printer "
        f"{_g(d.printer.build_x)} x {_g(d.printer.build_y)} x {_g(d.printer.build_z)} mm.",
    ]
    if req.pins:
        lines.append("#   Pinned: " + ", ".join(f"{k} = {_g(float(v))}" for k, v in req.pins.items()))
    lines += [
        "#",
        "# Chosen (objective: the fewest layer loops, then the fewest spine segments, then no",
        "# warnings, then the largest smallest relative margin on the requirements):",
    ]
    chosen = [f"{k} = {_g(float(_get(d, k)))}" for k in ("flaps.diameter", *solution.free)]
    for i in range(0, len(chosen), 3):
        lines.append("#   " + ", ".join(chosen[i : i + 3]))
    lines += [
        f"#   {solution.feasible} of {solution.candidates} candidates met every requirement and "
        "passed every error rule;",
        "#   every other value is the starting design's.",
        "#",
        "# Margins (what the design reaches against what was asked):",
    ]
    for key, (_, rel, unit, label) in REQUIREMENTS.items():
        got = solution.achieved[key]
        lines.append(
            f"#   {label:<15} {_g(got):>8} {unit:<3} {rel} {_g(asked[key]):>6} {unit:<3} "
            f"({solution.margins[key] * 100:+.1f} %)"
        )
    lines += ["#", "# Check it with: fabkit check FILE", ""]
    return "\n".join(lines) + parameter_file(d)
