"""The files of sizing: the commented parameter file `fabkit size` writes (a header that says what
was asked, what was chosen and why, and the margin on each requirement, above the complete
parameter file), and the files of a `fabkit sweep` (:func:`sweep_files`)."""

from __future__ import annotations

from typing import Any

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
        "# Chosen (objective: a pre-assembled spine that fits the printer, then the fewest layer",
        "# loops, then the fewest spine segments, then no warnings, then the largest smallest",
        "# relative margin on the requirements):",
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
    width = max(len(label) for _, _, _, label in REQUIREMENTS.values())
    for key, (_, rel, unit, label) in REQUIREMENTS.items():
        got = solution.achieved[key]
        lines.append(
            f"#   {label:<{width}} {_g(got):>8} {unit:<3} {rel} {_g(asked[key]):>6} {unit:<3} "
            f"({solution.margins[key] * 100:+.1f} %)"
        )
    lines += ["#", "# Check it with: fabkit check FILE", ""]
    return "\n".join(lines) + parameter_file(d)


def sweep_files(space: Any, table: dict[str, Any], name: str, max_front: int) -> tuple[dict[str, bytes], int]:
    """The files of a sweep of ``space`` (a :class:`fabkit.sizing.sweep.Space`; ``name``: the space
    file, for the descriptions) and the size of its Pareto front: sweep.csv and sweep.parquet
    (``table``), base.toml, the feasible region of the first two axes and the trade-off plots
    (PNG), and the holding-force / bend-angle Pareto front as parameter files
    ``pareto/pareto-NN.toml`` (at most ``max_front``), ready for `fabkit build-many`."""
    import io

    import numpy as np
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    from fabkit.derived.arrays import DesignArrays
    from fabkit.sizing import plots
    from fabkit.sizing.sweep import pareto

    files: dict[str, bytes] = {}
    arrow = pa.table({k: pa.array(v) for k, v in table.items()})
    buf = io.BytesIO()
    pacsv.write_csv(arrow, buf)
    files["sweep.csv"] = buf.getvalue()
    buf = io.BytesIO()
    pq.write_table(arrow, buf)
    files["sweep.parquet"] = buf.getvalue()
    files["base.toml"] = parameter_file(space.base).encode()
    swept = [a.name for a in space.axes]
    plot_table = dict(table)
    plot_table["length_range_mm"] = table["length_max_mm"] - table["length_min_mm"]
    if len(swept) >= 2:
        files["feasible.png"] = plots.feasible_region(plot_table, swept[0], swept[1])
    for x, y, xl, yl, png in plots.TRADEOFFS:
        if x in plot_table and y in plot_table:
            files[png] = plots.tradeoff(plot_table, x, y, xl, yl)
    ok = table["ok"].astype(bool)
    rows = np.flatnonzero(ok)
    front = rows[pareto(table["friction_force_n"][ok], table["bend_angle_max_deg"][ok])]
    batch = DesignArrays({k: table[k] for k in swept}, base=space.base)
    # the base's notes, but not for the swept values: a parameter file carries its notes as data
    kept = {k: v for k, v in space.base.meta.provenance.items() if k not in swept}
    for k, i in enumerate(front[:max_front]):
        design = f"pareto-{k + 1:02d}"
        notes = kept | {axis: f"swept by fabkit sweep {name} (row {i})" for axis in swept}
        one = batch.design(
            int(i),
            {
                "meta.name": design,
                "meta.description": f"Pareto point {k + 1} of {name} (row {i})",
                "meta.provenance": notes,
            },
        )
        files[f"pareto/{design}.toml"] = parameter_file(one).encode()
    return files, len(front)
