"""`fabkit size`, `fabkit sweep` and `fabkit build-many`: from requirements to a design, a design
space to a table and plots, many designs to many bundles.

Exit codes as `fabkit`: 0 success; 1 the requirements cannot be met (size) or a design failed
(build-many); 2 invalid input (nothing written); 3 an output cannot be written.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

EXIT_OK, EXIT_RULES, EXIT_INPUT = 0, 1, 2
_SIZING_KEYS = ("diameter",)


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise _usage(f"{what}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise _usage(f"{what}: {text} is not a finite number")
    return value


def _usage(message: str) -> Exception:
    from fabkit.errors import UsageError

    return UsageError(message)


def _diameters(value: Any, what: str) -> tuple[float, ...]:
    """One diameter or a range "40-50" / [40, 50] (every 1 mm in it)."""
    import numpy as np

    if isinstance(value, list):
        lo, hi = (float(v) for v in value)
    elif isinstance(value, int | float):
        lo = hi = float(value)
    else:
        text = str(value).replace(":", "-")
        parts = text.split("-") if "-" in text.lstrip("-") else [text]
        lo, hi = (_number(parts[0], what), _number(parts[-1], what))
    if not (5 < lo <= hi <= 1000):
        raise _usage(f"{what}: {lo:g} to {hi:g} mm is not a diameter range within (5, 1000] mm")
    return tuple(float(x) for x in np.unique(np.round(np.append(np.arange(lo, hi, 1.0), hi), 3)))


def _base_and_requirements(args: argparse.Namespace):
    from fabkit.params import DEFAULT_PRESET, design_from_dict, load_preset
    from fabkit.params.load import preset_text, read_toml

    if args.file and args.preset:
        raise _usage("give a parameter file or --preset, not both")
    if args.file:
        data, source = read_toml(args.file), args.file
    else:
        import tomllib

        name = args.preset or DEFAULT_PRESET
        data, source = tomllib.loads(preset_text(name)), f"preset:{name}"
        load_preset(name)
    extra = {
        k: data.get("requirements", {}).pop(k) for k in _SIZING_KEYS if k in data.get("requirements", {})
    }
    return design_from_dict(data, source), extra, source


def cmd_size(args: argparse.Namespace) -> int:
    import time

    from fabkit.bundle.writer import write_text as _write_text
    from fabkit.sizing.report import sized_file
    from fabkit.sizing.solve import Infeasible, Request, size

    started = time.perf_counter()
    base, extra, source = _base_and_requirements(args)
    r = base.requirements
    if args.diameter is not None:
        diameters = _diameters(args.diameter, "--diameter")
    elif "diameter" in extra:
        diameters = _diameters(extra["diameter"], "requirements.diameter")
    else:
        diameters = (base.flaps.diameter,)
    pins: dict[str, float] = {}
    for item in args.pin or []:
        key, sep, value = item.partition("=")
        if not sep:
            raise _usage(f"--pin {item!r}: expected KEY=VALUE (e.g. spine.segment_count=12)")
        pins[key.strip()] = _number(value.strip(), f"--pin {key.strip()}")
    lmin = r.length_min if args.length_min is None else args.length_min
    lmax = r.length_max if args.length_max is None else args.length_max
    if lmin > lmax:
        raise _usage(f"--length-min ({lmin:g} mm) must not exceed --length-max ({lmax:g} mm)")
    request = Request(
        diameters=diameters,
        bend_angle=r.bend_angle if args.bend_angle is None else args.bend_angle,
        length_min=lmin,
        length_max=lmax,
        holding_force=args.holding_force,
        clear_bore=args.clear_bore,
        pins=pins,
    )
    try:
        solution = size(request, base)
    except Infeasible as exc:
        print("fabkit size: these requirements cannot all be met:", file=sys.stderr)
        for line in exc.conflicts:
            print(f"  - {line}", file=sys.stderr)
        if exc.nearest:
            near = ", ".join(f"{k} = {v:g}" for k, v in exc.nearest.items())
            print(f"  nearest feasible request: {near}", file=sys.stderr)
        print("  nothing written", file=sys.stderr)
        return EXIT_RULES
    import re

    stem = Path(args.output).stem
    if re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,79}", stem):
        d = solution.design
        solution.design = d.model_copy(update={"meta": d.meta.model_copy(update={"name": stem})})
    _write_text(sized_file(solution, source), args.output)
    d = solution.design
    print(
        f"wrote {args.output}: diameter {d.flaps.diameter:g} mm, {d.flaps.turns} loops, "
        f"{d.spine.segment_count} segments ({solution.feasible} of {solution.candidates} "
        f"candidates feasible, {time.perf_counter() - started:.2f} s); check it with: fabkit "
        f"check {args.output}",
        file=sys.stderr,
    )
    return EXIT_OK


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text} is not a finite number")
    return value


def add_sizing_commands(sub: Any) -> None:
    """Register `fabkit size`, `fabkit sweep` and `fabkit build-many`."""
    p = sub.add_parser("size", help="choose a design's free parameters from requirements")
    p.add_argument(
        "file",
        nargs="?",
        help="starting parameter file (TOML), may hold "
        "[requirements] with a diameter; default: the tutorial preset",
    )
    p.add_argument("--preset", help="start from a built-in preset")
    p.add_argument("--diameter", help="tube diameter, mm, or a range MIN-MAX")
    p.add_argument("--bend-angle", type=_finite, help="bending angle to reach, deg")
    p.add_argument("--length-min", type=_finite, help="shortest length to reach, mm")
    p.add_argument("--length-max", type=_finite, help="longest length to reach, mm")
    p.add_argument("--holding-force", type=_finite, help="holding force, N")
    p.add_argument("--clear-bore", type=_finite, help="clear bore through the spine, mm")
    p.add_argument(
        "--pin",
        action="append",
        metavar="KEY=VALUE",
        help="keep a parameter at this value (repeatable), e.g. spine.segment_count=12",
    )
    p.add_argument("-o", "--output", required=True, help="parameter file to write")
    p.set_defaults(func=cmd_size)
    add_sweep_command(sub)
    add_build_many_command(sub)


def _atomic_write(path: Path, data: bytes) -> None:
    import os

    tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OSError(f"{path}: cannot write ({exc.strerror})") from None


def _progress_bar(label: str, quiet: bool):
    def show(done: int, total: int) -> None:
        if quiet:
            return
        width = 30
        filled = int(width * done / max(total, 1))
        end = "\n" if done >= total else ""
        print(
            f"\r{label} [{'#' * filled}{'.' * (width - filled)}] {done}/{total}",
            end=end,
            file=sys.stderr,
            flush=True,
        )

    return show


def cmd_sweep(args: argparse.Namespace) -> int:
    import io
    import time

    import numpy as np
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    from fabkit.params.document import parameter_file
    from fabkit.params.load import read_toml
    from fabkit.sizing import plots
    from fabkit.sizing.sweep import pareto, read_space, run

    started = time.perf_counter()
    space = read_space(read_toml(args.space), args.space)
    out = Path(args.output)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OSError(f"{out}: cannot create the folder ({exc.strerror})") from None
    client = None
    submit = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
        submit = client.submit
    try:
        table = run(space, submit, _progress_bar("fabkit sweep", args.quiet))
    finally:
        if client is not None:
            client.close()
    arrow = pa.table({k: pa.array(v) for k, v in table.items()})
    buf = io.BytesIO()
    pq.write_table(arrow, buf)
    _atomic_write(out / "sweep.parquet", buf.getvalue())
    buf = io.BytesIO()
    pacsv.write_csv(arrow, buf)
    _atomic_write(out / "sweep.csv", buf.getvalue())
    _atomic_write(out / "base.toml", parameter_file(space.base).encode())
    swept = [a.name for a in space.axes]
    plot_table = dict(table)
    plot_table["length_range_mm"] = table["length_max_mm"] - table["length_min_mm"]
    written = ["sweep.csv", "sweep.parquet", "base.toml"]
    if len(swept) >= 2:
        _atomic_write(out / "feasible.png", plots.feasible_region(plot_table, swept[0], swept[1]))
        written.append("feasible.png")
    for x, y, xl, yl, name in plots.TRADEOFFS:
        if x in plot_table and y in plot_table:
            _atomic_write(out / name, plots.tradeoff(plot_table, x, y, xl, yl))
            written.append(name)
    ok = table["ok"].astype(bool)
    # the holding-force / bend-angle Pareto front as parameter files, ready for build-many
    from fabkit.derived.arrays import DesignArrays

    rows = np.flatnonzero(ok)
    front = rows[pareto(table["friction_force_n"][ok], table["bend_angle_max_deg"][ok])]
    batch = DesignArrays({k: table[k] for k in swept}, base=space.base)
    if len(front):
        (out / "pareto").mkdir(exist_ok=True)
        for k, i in enumerate(front[: args.max_front]):
            name = f"pareto-{k + 1:02d}"
            one = batch.design(
                int(i),
                {"meta.name": name, "meta.description": f"Pareto point {k + 1} of {args.space} (row {i})"},
            )
            _atomic_write(out / "pareto" / f"{name}.toml", parameter_file(one).encode())
        written.append(f"pareto/ ({min(len(front), args.max_front)} files)")
    n = len(table["ok"])
    print(
        f"{n} designs, {int(ok.sum())} feasible, {len(front)} on the holding-force/bend Pareto "
        f"front ({time.perf_counter() - started:.2f} s); wrote {', '.join(written)} in {out}"
    )
    return EXIT_OK


def add_sweep_command(sub: Any) -> None:
    p = sub.add_parser("sweep", help="evaluate a design space: a table and plots")
    p.add_argument("space", help="space file (TOML): parameter sections with lists or ranges, [sweep]")
    p.add_argument("-o", "--output", required=True, help="folder for sweep.csv, sweep.parquet, PNGs")
    p.add_argument("--scheduler", help="Dask scheduler address (tcp://...): chunks run there")
    p.add_argument("--max-front", type=int, default=50, help="Pareto points written as files")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_sweep)


def cmd_build_many(args: argparse.Namespace) -> int:
    import time

    from fabkit.batch.many import build_many, summary_table

    started = time.perf_counter()
    bar = _progress_bar("fabkit build-many", args.quiet)

    def progress(done: int, total: int, result: Any) -> None:
        bar(done, total)

    groups = tuple(args.only) if args.only else None
    results = build_many(
        args.files,
        args.output,
        scheduler=args.scheduler,
        groups=groups,
        force=args.force,
        workers=args.workers,
        progress=progress,
    )
    sys.stdout.write(summary_table(results))
    print(f"({time.perf_counter() - started:.1f} s, bundles in {args.output})")
    return EXIT_OK if all(r.ok for r in results) else EXIT_RULES


def add_build_many_command(sub: Any) -> None:
    p = sub.add_parser("build-many", help="build many bundles at once on Dask (DIR/<name>/ each)")
    p.add_argument("files", nargs="+", metavar="FILE", help="parameter files")
    p.add_argument("-o", "--output", required=True, help="folder for the bundles")
    p.add_argument("--scheduler", help="Dask scheduler address (tcp://...); default: a local cluster")
    p.add_argument("--workers", type=int, help="local cluster size (default: this machine's cores)")
    p.add_argument(
        "--only",
        action="append",
        choices=["core", "laser", "print", "docs"],
        help="build only these groups (repeatable), as `fabkit build --only`",
    )
    p.add_argument("--force", action="store_true", help="build despite design-rule errors")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_build_many)
