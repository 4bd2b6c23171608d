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
    from fabkit.cli import UsageError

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

    from fabkit.cli import _write_text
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
