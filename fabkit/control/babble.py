"""Motor babbling: random offsets on the tendon inputs, solved by the model, as a table.

A babbling run is a set of independent random walks in tendon-input space (each walk one task, its
random stream spawned from one seed, so the table does not depend on how many workers ran it). Row k
of a walk holds the chapter's (u_i, p_i, p_{i+1}): the tendon lengths applied, the tip before and the
tip after.

Columns (lengths mm, forces N, the robot's frame):

=====================  ==============================================================================
``walk``, ``step``     the walk and the step within it
``L1_mm`` .. ``LT_mm``  tendon lengths l_i applied (the control input u_i)
``d1_mm`` .. ``dT_mm``  pull of each tendon from its rest length (rest - L; negative: let out)
``x0_mm y0_mm z0_mm``   tip before the step (p_i)
``x_mm y_mm z_mm``      tip after the step (p_{i+1})
``tau1_n`` ..           tendon tensions
``C1_mm`` ..            canonical lengths: a slack tendon's length replaced by its just-taut length
                        (ERRATA 4: a slack tendon's length does not matter; the inverse map is trained
                        on these)
``converged``           the solve converged
=====================  ==============================================================================

The engine is Dask (:func:`client`): a local cluster by default, or a scheduler's address.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fabkit.control.robot import TendonRobot


@dataclass(frozen=True)
class BabbleSpec:
    """How to babble: pulls (mm, from the rest lengths) in [pull_min, pull_max], random offsets of at
    most ``step`` mm per tendon and step, reflected at the bounds."""

    pull_min: float = -2.0
    pull_max: float = 14.0
    step: float = 4.0
    walk_length: int = 250


def walk_pulls(spec: BabbleSpec, tendons: int, steps: int, rng: np.random.Generator) -> np.ndarray:
    """(steps + 1, T) pulls of one random walk; row 0 is its start (uniform in the box)."""
    lo, hi = spec.pull_min, spec.pull_max
    out = np.empty((steps + 1, tendons))
    out[0] = rng.uniform(lo, hi, tendons)
    for k in range(1, steps + 1):
        x = out[k - 1] + rng.uniform(-spec.step, spec.step, tendons)
        x = np.where(x > hi, 2 * hi - x, x)
        out[k] = np.where(x < lo, 2 * lo - x, x)
    return out


def columns(tendons: int) -> list[str]:
    t = range(1, tendons + 1)
    return (
        ["walk", "step"]
        + [f"L{i}_mm" for i in t]
        + [f"d{i}_mm" for i in t]
        + ["x0_mm", "y0_mm", "z0_mm", "x_mm", "y_mm", "z_mm"]
        + [f"tau{i}_n" for i in t]
        + [f"C{i}_mm" for i in t]
        + ["converged"]
    )


def babble_walk(
    robot: TendonRobot, spec: BabbleSpec, walk: int, steps: int, seed: np.random.SeedSequence
) -> dict[str, np.ndarray]:
    """One walk as columns (see the module docstring)."""
    rng = np.random.default_rng(seed)
    nt = robot.tendons
    pulls = walk_pulls(spec, nt, steps, rng)
    rest = robot.rest_lengths_mm
    lengths = rest - pulls
    sol = robot.solve_batch(lengths, mode="length")
    canon = lengths - sol.slack_mm
    out: dict[str, np.ndarray] = {"walk": np.full(steps, walk), "step": np.arange(steps)}
    for i in range(nt):
        out[f"L{i + 1}_mm"] = lengths[1:, i]
        out[f"d{i + 1}_mm"] = pulls[1:, i]
    for j, a in enumerate("xyz"):
        out[f"{a}0_mm"] = sol.tip_mm[:-1, j]
        out[f"{a}_mm"] = sol.tip_mm[1:, j]
    for i in range(nt):
        out[f"tau{i + 1}_n"] = sol.tensions_n[1:, i]
        out[f"C{i + 1}_mm"] = canon[1:, i]
    out["converged"] = sol.converged[1:] & sol.converged[:-1]
    return out


def babble(
    robot: TendonRobot,
    n: int,
    *,
    seed: int = 0,
    spec: BabbleSpec | None = None,
    dask_client: Any = None,
    progress: bool | Callable[[int, int], None] = False,
) -> Any:
    """``n`` babbling samples of ``robot`` as a pandas DataFrame (columns: :func:`columns`).

    ``dask_client``: run the walks as tasks on this client (None: in this process).
    ``progress``: True for a tqdm bar on stderr, or a callable (done, total).
    """
    import pandas as pd

    spec = spec or BabbleSpec()
    walks = max(1, -(-n // spec.walk_length))
    seeds = np.random.SeedSequence(seed).spawn(walks)
    sizes = [min(spec.walk_length, n - k * spec.walk_length) for k in range(walks)]
    bar = None
    if progress is True:
        from tqdm import tqdm

        bar = tqdm(total=n, unit="sample", desc="babbling", dynamic_ncols=True)

    def tick(k: int) -> None:
        if bar is not None:
            bar.update(k)
        elif callable(progress):
            tick.done += k  # type: ignore[attr-defined]
            progress(tick.done, n)  # type: ignore[attr-defined]

    tick.done = 0  # type: ignore[attr-defined]
    parts: list[dict[str, np.ndarray] | None] = [None] * walks
    try:
        if dask_client is None:
            for k in range(walks):
                parts[k] = babble_walk(robot, spec, k, sizes[k], seeds[k])
                tick(sizes[k])
        else:
            from dask.distributed import as_completed

            remote = dask_client.scatter(robot, broadcast=True, hash=False)
            futures = {
                dask_client.submit(babble_walk, remote, spec, k, sizes[k], seeds[k], pure=False): k
                for k in range(walks)
            }
            for fut in as_completed(futures):
                k = futures[fut]
                parts[k] = fut.result()
                tick(sizes[k])
    finally:
        if bar is not None:
            bar.close()
    frame = pd.DataFrame(
        {c: np.concatenate([p[c] for p in parts if p is not None]) for c in columns(robot.tendons)}
    )
    return frame


def table_bytes(frame: Any, suffix: str) -> bytes:
    """A DataFrame as the bytes of a Parquet file (or CSV for ``suffix`` ".csv"); the command line
    writes them (:func:`fabkit.bundle.writer.write_file`)."""
    import io

    buf = io.BytesIO()
    if suffix.lower() == ".csv":
        buf.write(frame.to_csv(index=False).encode("utf-8"))
    else:
        frame.to_parquet(buf, index=False)
    return buf.getvalue()


def read_table(path: str | Path) -> Any:
    """A babbling table (.parquet, or .csv) as a DataFrame; a DataError when it cannot be read."""
    import pandas as pd

    from fabkit.control.learn import DataError

    path = Path(path)
    try:
        if path.suffix.lower() == ".csv":
            return pd.read_csv(path)
        return pd.read_parquet(path)
    except (OSError, ValueError) as exc:
        raise DataError(f"{path}: cannot read the table ({exc})") from None
