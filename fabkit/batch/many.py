"""`fabkit build-many`: one bundle per design, built as Dask tasks.

Each task calls the public :func:`fabkit.api.build_bundle`, so each bundle is as atomic as a single
`fabkit build` (written to a temporary folder renamed into place). A design that fails (its rules,
an output that cannot be made, a file that cannot be read) is reported in its result and the others
go on. The cluster is a :class:`distributed.LocalCluster` on this machine's cores unless a scheduler
address is given.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class BuildResult:
    """What became of one design."""

    file: str
    name: str
    ok: bool
    files: int = 0
    bytes: int = 0
    seconds: float = 0.0
    error: str = ""
    kind: str = ""

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def build_one(
    path: str, target: str, groups: tuple[str, ...] | None = None, force: bool = False
) -> BuildResult:
    """Build the design in ``path`` into ``target``; never raises (a failure is a result)."""
    from fabkit.api import build_bundle
    from fabkit.errors import FabkitError, InputError
    from fabkit.params import load_design

    started = time.perf_counter()
    name = Path(target).name
    try:
        design = load_design(path)
        products = build_bundle(design, target, source=path, groups=groups, force=force)
        return BuildResult(
            path, name, True, len(products), sum(len(p.data) for p in products), time.perf_counter() - started
        )
    except InputError as exc:
        return BuildResult(
            path,
            name,
            False,
            seconds=time.perf_counter() - started,
            error="; ".join(exc.messages),
            kind=type(exc).__name__,
        )
    except (FabkitError, OSError) as exc:
        return BuildResult(
            path, name, False, seconds=time.perf_counter() - started, error=str(exc), kind=type(exc).__name__
        )
    except Exception as exc:  # a bug in one design's outputs must not stop the others
        return BuildResult(
            path,
            name,
            False,
            seconds=time.perf_counter() - started,
            error=f"{type(exc).__name__}: {exc}",
            kind="internal error",
        )


def targets(paths: Sequence[str], out: Path) -> tuple[dict[str, Path], list[BuildResult]]:
    """The bundle folder of each readable design (``out/<meta.name>``) and a failed result for each
    file that cannot be read or whose name another design already has."""
    from fabkit.errors import InputError
    from fabkit.params import load_design

    where: dict[str, Path] = {}
    failed: list[BuildResult] = []
    seen: dict[str, str] = {}
    for path in paths:
        try:
            name = load_design(path).meta.name
        except InputError as exc:
            failed.append(
                BuildResult(
                    path, Path(path).stem, False, error="; ".join(exc.messages), kind=type(exc).__name__
                )
            )
            continue
        if name in seen:
            failed.append(
                BuildResult(
                    path,
                    name,
                    False,
                    kind="InputError",
                    error=f"meta.name {name!r} is also the name of {seen[name]}; "
                    "each design needs its own bundle folder",
                )
            )
            continue
        seen[name] = path
        where[path] = out / name
    return where, failed


def build_many(
    paths: Sequence[str],
    out: str | Path,
    *,
    scheduler: str | None = None,
    groups: tuple[str, ...] | None = None,
    force: bool = False,
    workers: int | None = None,
    progress: Callable[[int, int, BuildResult], None] | None = None,
) -> list[BuildResult]:
    """Build every design of ``paths`` into ``out/<name>/`` on a Dask cluster.

    Parameters
    ----------
    paths : sequence of str
        Parameter files.
    out : path
        The folder that receives one bundle folder per design.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:8786``); default: a local cluster of
        ``workers`` processes (default: this machine's cores), one thread each.
    groups, force
        As :func:`fabkit.api.build_bundle`.
    progress : callable, optional
        Called as ``progress(done, total, result)`` as each design finishes.

    Returns
    -------
    list of BuildResult
        One per path, in the order given.
    """
    from distributed import as_completed

    from fabkit.bundle.writer import make_folder
    from fabkit.cluster import dask_client

    out = Path(out)
    make_folder(out)
    where, failed = targets(paths, out)
    results: dict[str, BuildResult] = {r.file: r for r in failed}
    total = len(paths)
    done = 0
    for r in failed:
        done += 1
        if progress:
            progress(done, total, r)
    if where:
        n = workers or os.cpu_count() or 1
        with dask_client(scheduler, min(n, len(where))) as client:
            futures = {
                client.submit(build_one, path, str(target), groups, force, pure=False): path
                for path, target in where.items()
            }
            for fut in as_completed(futures):
                path = futures[fut]
                try:
                    result = fut.result()
                except Exception as exc:  # a worker lost, a task that could not run
                    result = BuildResult(
                        path,
                        where[path].name,
                        False,
                        error=f"{type(exc).__name__}: {exc}",
                        kind="task failed",
                    )
                results[path] = result
                done += 1
                if progress:
                    progress(done, total, result)
    return [results[p] for p in paths]


def summary_table(results: Sequence[BuildResult]) -> str:
    """The results as a text table, and a count line."""
    rows = [("design", "status", "files", "bytes", "seconds", "file / error")]
    for r in results:
        rows.append(
            (
                r.name,
                "ok" if r.ok else "FAILED",
                str(r.files) if r.ok else "-",
                str(r.bytes) if r.ok else "-",
                f"{r.seconds:.1f}",
                r.file if r.ok else f"{r.file}: {r.kind}: {r.error}",
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    lines = [
        "  ".join(c.ljust(w) for c, w in zip(row[:5], widths, strict=True)) + "  " + row[5] for row in rows
    ]
    ok = sum(r.ok for r in results)
    lines.append(f"{ok} of {len(results)} designs built, {len(results) - ok} failed")
    return "\n".join(lines) + "\n"
