"""`fabkit sweep`: a design space evaluated on the vectorised model.

A space file has the sections of a parameter file; a value is fixed as usual, a list of values
(``turns = [16, 20, 24]``) or a range (``slot_length = {min = 3.0, max = 7.0, steps = 5}``), and a
``[sweep]`` table says how to sample: ``sample = "grid"`` (every combination), ``"random"`` or
``"lhs"`` (Latin hypercube) with ``n`` designs and an optional ``seed``; ``preset`` names the design
the fixed values complete (default: the tutorial preset).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from fabkit.checks.batch import evaluate
from fabkit.checks.registry import Severity
from fabkit.derived.arrays import DesignArrays, numeric_fields
from fabkit.errors import ParameterError
from fabkit.params.model import LinkDesign

SAMPLES = ("grid", "random", "lhs")
MAX_DESIGNS = 50_000_000
CHUNK = 250_000


@dataclass
class Axis:
    """One swept parameter: a list of values, or a range sampled between ``low`` and ``high``."""

    name: str
    values: np.ndarray | None  # a list, or the grid of a range
    low: float
    high: float
    whole: bool


@dataclass
class Space:
    base: LinkDesign
    axes: list[Axis]
    sample: str
    n: int
    seed: int


def _is_int_field(base: LinkDesign, dotted: str) -> bool:
    section, name = dotted.split(".", 1)
    return type(getattr(base, section)).model_fields[name].annotation is int


def read_space(data: dict[str, Any], source: str = "") -> Space:
    """The :class:`Space` of a space file's data; ParameterError for anything wrong."""
    from fabkit.params.load import design_from_dict, load_preset

    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    sweep = data.pop("sweep", {})
    unknown = sorted(set(sweep) - {"sample", "n", "seed", "preset"})
    if unknown:
        raise ParameterError(
            [f"sweep.{k}: unknown key (known: sample, n, seed, preset)" for k in unknown], source
        )
    sample = sweep.get("sample", "grid")
    if sample not in SAMPLES:
        raise ParameterError([f"sweep.sample: {sample!r} is not one of {', '.join(SAMPLES)}"], source)
    n = sweep.get("n", 1000)
    if sample != "grid" and (not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= MAX_DESIGNS):
        raise ParameterError([f"sweep.n: {n!r} must be a whole number from 1 to {MAX_DESIGNS}"], source)
    seed = sweep.get("seed", 0)
    base_data = load_preset(sweep.get("preset", "tutorial")).model_dump(exclude_none=True)
    swept: dict[str, Any] = {}
    for section, table in data.items():
        if not isinstance(table, dict):
            raise ParameterError([f"{section}: expected a table of parameters"], source)
        for key, value in table.items():
            if isinstance(value, list) or (isinstance(value, dict) and "min" in value):
                swept[f"{section}.{key}"] = value
            else:
                base_data.setdefault(section, {})[key] = value
                if section != "meta":  # the preset's note was for its own value
                    notes = base_data["meta"].setdefault("provenance", {})
                    notes[f"{section}.{key}"] = f"given in {source or 'the space file'}"
    if "inclination" in data.get("flaps", {}) and "strip_curvature" not in data.get("flaps", {}):
        base_data["flaps"].pop("strip_curvature", None)
    base = design_from_dict(base_data, source)
    numeric = set(numeric_fields(base))
    axes = []
    errors = []
    for dotted, value in swept.items():
        if dotted not in numeric:
            errors.append(f"{dotted}: not a numeric parameter that can be swept")
            continue
        whole = _is_int_field(base, dotted)
        if isinstance(value, list):
            if not value or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
                errors.append(f"{dotted}: a list of numbers is required")
                continue
            vals = np.array(value, dtype=float)
            axes.append(Axis(dotted, vals, float(vals.min()), float(vals.max()), whole))
            continue
        extra = sorted(set(value) - {"min", "max", "steps"})
        if extra:
            errors.append(f"{dotted}: unknown key {extra[0]!r} in a range (known: min, max, steps)")
            continue
        lo, hi = value.get("min"), value.get("max")
        if not all(isinstance(x, int | float) and not isinstance(x, bool) for x in (lo, hi)) or lo > hi:
            errors.append(f"{dotted}: a range needs numbers min <= max")
            continue
        steps = value.get("steps")
        if sample == "grid":
            if not isinstance(steps, int) or isinstance(steps, bool) or steps < 1:
                errors.append(f"{dotted}: a grid range needs steps (a whole number >= 1)")
                continue
            vals = np.linspace(lo, hi, steps)
            if whole:
                vals = np.unique(np.round(vals))
            axes.append(Axis(dotted, vals, float(lo), float(hi), whole))
        else:
            axes.append(Axis(dotted, None, float(lo), float(hi), whole))
    if errors:
        raise ParameterError(errors, source)
    if sample == "grid":
        total = int(np.prod([len(a.values) for a in axes if a.values is not None] or [1]))
        if total > MAX_DESIGNS:
            raise ParameterError([f"sweep: the grid has {total} designs, more than {MAX_DESIGNS}"], source)
        n = total
    return Space(base, axes, sample, int(n), int(seed))


def columns(space: Space) -> dict[str, np.ndarray]:
    """The swept parameters' values, one entry per design (flattened)."""
    rng = np.random.default_rng(space.seed)
    if not space.axes:
        return {}
    if space.sample == "grid":
        mesh = np.meshgrid(*[a.values for a in space.axes if a.values is not None], indexing="ij")
        return {a.name: m.ravel() for a, m in zip(space.axes, mesh, strict=True)}
    n, out = space.n, dict[str, np.ndarray]()
    for a in space.axes:
        if space.sample == "lhs":
            u = (rng.permutation(n) + rng.random(n)) / n
        else:
            u = rng.random(n)
        if a.values is not None:  # a list: its items with equal chance
            out[a.name] = a.values[np.minimum((u * len(a.values)).astype(int), len(a.values) - 1)]
        elif a.whole:
            out[a.name] = np.floor(a.low + u * (a.high - a.low + 1)).clip(a.low, a.high)
        else:
            out[a.name] = a.low + u * (a.high - a.low)
    return out


def evaluate_chunk(base: LinkDesign, cols: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The table rows of one chunk: parameters, derived keys, ok, failing codes, each rule."""
    batch = DesignArrays(cols, base=base)
    ev = evaluate(batch)
    n = len(batch)
    table: dict[str, np.ndarray] = {k: np.broadcast_to(v, (n,)).copy() for k, v in cols.items()}
    for key, value in ev.derived.columns().items():
        table[key] = np.broadcast_to(value, (n,)).astype(float)
    valid = batch.within_bounds()
    table["ok"] = ev.ok & valid
    table["failing"] = np.broadcast_to(ev.failing_codes(Severity.ERROR), (n,)).astype(str)
    table["failing"] = np.where(
        valid, table["failing"], np.char.strip(np.char.add(table["failing"], " bounds"))
    )
    for code, ok in ev.passed().items():
        table[code] = np.broadcast_to(ok, (n,)).copy()
    return table


def run(
    space: Space, submit: Callable[..., Any] | None = None, progress: Callable[[int, int], None] | None = None
) -> dict[str, np.ndarray]:
    """Evaluate ``space`` in chunks of :data:`CHUNK` designs; ``submit`` (a Dask client's) runs
    them as tasks, else they run here. Returns the whole table."""
    cols = columns(space)
    n = space.n if cols else 1
    starts = list(range(0, n, CHUNK))
    pieces = [{k: v[s : s + CHUNK] for k, v in cols.items()} for s in starts]
    if submit is not None:
        futures = [submit(evaluate_chunk, space.base, p) for p in pieces]
        parts = []
        for i, fut in enumerate(futures):
            parts.append(fut.result())
            if progress:
                progress(i + 1, len(futures))
    else:
        parts = []
        for i, p in enumerate(pieces):
            parts.append(evaluate_chunk(space.base, p))
            if progress:
                progress(i + 1, len(pieces))
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def pareto(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the points not dominated when both ``x`` and ``y`` are to be maximised, in
    increasing ``x``."""
    order = np.lexsort((-y, -x))
    best = -np.inf
    keep = []
    for i in order:
        if y[i] > best:
            keep.append(i)
            best = y[i]
    return np.array(keep[::-1], dtype=int)


__all__ = ["Axis", "Space", "columns", "evaluate_chunk", "pareto", "read_space", "run"]
