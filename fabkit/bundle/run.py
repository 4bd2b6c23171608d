"""Run a build's steps: independent steps side by side in worker processes, each artefact computed
once per build and handed to every step that needs it; then one atomic write."""

from __future__ import annotations

import importlib
import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from fabkit.bundle import steps as _steps  # noqa: F401  (declares the steps)
from fabkit.bundle.graph import GROUPS, STEPS, Step, plan
from fabkit.bundle.writer import Product, Provenance, check_target, write_bundle
from fabkit.checks import Report, check_design
from fabkit.errors import BuildError
from fabkit.params.hashing import params_sha256
from fabkit.params.model import LinkDesign

Progress = Callable[[str], None]


def default_workers() -> int:
    """Worker processes for a build: ``FABKIT_WORKERS`` or the machine's cores (1: run inline)."""
    value = os.environ.get("FABKIT_WORKERS", "")
    if value.isdigit() and int(value) >= 1:
        return int(value)
    return max(1, min(os.cpu_count() or 1, 4))


def _context(steps: list[Step]) -> multiprocessing.context.BaseContext:
    """Workers are forked from this process while it runs no other thread (the command line);
    otherwise (a script with a Dask client, a test session) from a clean server process, since a
    child forked from a threaded process can deadlock on a lock another thread held. The server
    imports the steps and, when the build needs CAD, cadquery once for all workers."""
    preload = ["fabkit.bundle.steps"]
    if any(s.heavy for s in steps):
        preload += ["cadquery", "fabkit.generators.parts"]
    if threading.active_count() == 1:
        for module in preload:
            importlib.import_module(module)
        return multiprocessing.get_context("fork")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(preload)
    return context


def _run(name: str, kwargs: dict[str, Any]) -> Any:
    s = STEPS[name]
    value = s.func(**kwargs)
    return list(value) if s.writes_files else tuple(value)


def _result(s: Step, value: Any, artefacts: dict[str, Any], products: list[Product]) -> None:
    if s.writes_files:
        products.extend(value)
    else:
        artefacts.update(zip(s.makes, value, strict=True))


def _failure(s: Step, exc: BaseException, report: Report) -> BuildError:
    failed = ", ".join(sorted({f.code for f in report.errors}))
    why = f"; the design fails {failed}" if failed else ""
    return BuildError(f"{s.name} ({s.group}): {type(exc).__name__}: {exc}{why}; nothing written")


def run_steps(steps: list[Step], inputs: dict[str, Any], report: Report, progress: Progress,
              workers: int) -> list[Product]:
    """Run ``steps`` (ordered so that each comes after what it needs) and return their files."""
    artefacts = dict(inputs)
    products: list[Product] = []
    if workers <= 1:
        for s in steps:
            progress(s.name)
            try:
                value = _run(s.name, {n: artefacts[n] for n in s.needs})
            except (KeyboardInterrupt, SystemExit, MemoryError):
                raise
            except Exception as exc:
                raise _failure(s, exc, report) from exc
            _result(s, value, artefacts, products)
        return products
    pending = list(steps)
    running: dict[Future[Any], Step] = {}
    with ProcessPoolExecutor(max_workers=workers, mp_context=_context(steps)) as pool:
        try:
            while pending or running:
                for s in [s for s in pending if all(n in artefacts for n in s.needs)]:
                    pending.remove(s)
                    progress(s.name)
                    running[pool.submit(_run, s.name, {n: artefacts[n] for n in s.needs})] = s
                if not running:
                    missing = {n for s in pending for n in s.needs if n not in artefacts}
                    raise BuildError(f"no step makes {', '.join(sorted(missing))}")
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    s = running.pop(future)
                    try:
                        value = future.result()
                    except (KeyboardInterrupt, SystemExit, MemoryError):
                        raise
                    except Exception as exc:
                        raise _failure(s, exc, report) from exc
                    _result(s, value, artefacts, products)
        except BaseException:
            for process in list(getattr(pool, "_processes", {}).values()):
                process.terminate()  # an interrupted or failed build stops its workers now
            pool.shutdown(wait=False, cancel_futures=True)
            raise
    return products


def make_products(design: LinkDesign, source: str, report: Report | None = None, *,
                  groups: Iterable[str] = GROUPS, progress: Progress = lambda message: None,
                  workers: int | None = None) -> list[Product]:
    """Every file of the bundle of ``design`` for ``groups``, in memory (nothing is written)."""
    report = report if report is not None else check_design(design)
    provenance = Provenance(design.meta.name, source, params_sha256(design), report.ok)
    inputs = {"design": design, "derived": report.derived, "report": report, "source": source,
              "provenance": provenance}
    steps = plan(groups)
    return run_steps(steps, inputs, report, progress,
                     default_workers() if workers is None else workers)


def build(design: LinkDesign, source: str, target: Path, *, groups: Iterable[str] = GROUPS,
          progress: Progress = lambda message: None, report: Report | None = None,
          workers: int | None = None) -> list[Product]:
    """Build the bundle of ``design`` for ``groups`` and write it to ``target`` atomically."""
    report = report if report is not None else check_design(design)
    check_target(Path(os.path.abspath(target)))
    started = time.perf_counter()
    products = make_products(design, source, report, groups=groups, progress=progress,
                             workers=workers)
    progress(f"write {len(products)} files ({time.perf_counter() - started:.1f} s)")
    provenance = Provenance(design.meta.name, source, params_sha256(design), report.ok)
    return write_bundle(target, provenance, products)
