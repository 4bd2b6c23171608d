"""Run a build's steps: independent steps side by side in worker processes, each artefact computed
once per build and handed to every step that needs it; then one atomic write."""

from __future__ import annotations

import contextlib
import dataclasses
import multiprocessing
import os
import pickle
import queue
import signal
import tempfile
import threading
import time
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from fabkit.bundle import continuum_steps as _continuum_steps  # noqa: F401  (declares the steps)
from fabkit.bundle import robot_steps as _robot_steps  # noqa: F401  (declares the steps)
from fabkit.bundle import steps as _steps  # noqa: F401  (declares the steps)
from fabkit.bundle.graph import CAD_ARTEFACTS, GROUPS, INPUTS, STEPS, Step, left_out, plan, plan_artefacts
from fabkit.bundle.lifetime import die_with_parent
from fabkit.bundle.rebuild import plan_rebuild
from fabkit.bundle.workers import (
    CAD_MODULES,
    cad_available,
    default_workers,
    main_reimported,
    refuse_build_in_worker,
    start_server,
    uninterrupted,
)
from fabkit.bundle.writer import (
    Product,
    Provenance,
    check_stopped,
    check_target,
    stopping,
    write_bundle,
    writing,
)
from fabkit.checks import Report, check_design
from fabkit.errors import BuildError, PartialBuildError
from fabkit.generators.bom import CAD_INSTALL
from fabkit.params.continuum import ContinuumDesign
from fabkit.params.hashing import params_sha256
from fabkit.params.model import LinkDesign
from fabkit.params.robot import RobotFile

Design = LinkDesign | ContinuumDesign | RobotFile
"""A design of any kind; ``design.KIND`` ("link", "continuum", "robot": a robot file) picks its
build from the tables kept per kind: its steps (:attr:`Step.kind <fabkit.bundle.graph.Step.kind>`), its rules
(:func:`fabkit.checks.registry.rules_of`) and its derivation (:data:`fabkit.derived.DERIVATIONS`)."""

Progress = Callable[[str], None]


def _context(steps: list[Step]) -> tuple[multiprocessing.context.BaseContext, Callable[[], bool]]:
    """The workers come from a server process (multiprocessing's forkserver,
    :func:`fabkit.bundle.workers.start_server`; ``fabkit build`` starts it before it loads the
    design): it imports the steps and, when the build makes CAD parts, cadquery once for all
    workers, while this process runs the light steps itself (:func:`_first_steps`). Forking the
    workers from this process instead would make it import cadquery first, with nothing else
    running (measured: 10.9 s against 8.9 s for the tutorial), and a child forked from a threaded
    process (a BLAS pool, a Dask client) can deadlock on a lock another thread held.

    Returns the context and a test that is true once the server has imported its modules."""
    cad = any(set(s.makes) & set(CAD_ARTEFACTS) for s in steps)
    return start_server(cad, tuple(sorted({s.kind for s in steps})))


def _first_steps(steps: list[Step]) -> list[Step]:
    """The steps this process runs itself while the workers' server starts (it would wait
    otherwise): the light ones (not heavy) that need nothing but the build's inputs and what the
    light steps before them make: the core files, the laser files, the sewing guide."""
    made = set(INPUTS)
    first = []
    for s in steps:
        if not s.heavy and all(n in made for n in s.needs):
            first.append(s)
            made.update(s.makes)
    return first


def _worker_signals(scratch: str) -> None:
    """In a worker: a Ctrl-C (sent by a terminal to the whole process group) is the parent's to
    handle, which stops the workers; SIGTERM ends a worker at once, without a traceback. A worker
    ends with the process that started it: the build, or the server the build started, which
    itself ends with the build (:mod:`fabkit.bundle.lifetime`).

    A worker ended at once does not remove the temporary files of the step it was in (OCCT's
    STEP and STL files): they go into ``scratch``, the build's own temporary folder, which the
    build removes when its workers have ended."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    die_with_parent()
    tempfile.tempdir = scratch


@dataclasses.dataclass(frozen=True)
class _Packed:
    """An artefact as a worker pickled it. The parent hands it on to the next worker as it is:
    unpickling a CAD solid in the parent would import cadquery there (seconds) for nothing."""

    data: bytes


def _chains(steps: list[Step]) -> dict[str, float]:
    """For every step, the costliest chain of steps from it to the end of the build (itself
    included, by :attr:`Step.cost`): the steps that more work waits for go to a worker first."""
    made_by = {a: s.name for s in steps for a in s.makes}
    after: dict[str, set[str]] = {s.name: set() for s in steps}
    for s in steps:
        for n in s.needs:
            if n in made_by:
                after[made_by[n]].add(s.name)
    chain: dict[str, float] = {}
    for s in reversed(steps):  # each step comes after what it needs
        chain[s.name] = s.cost + max((chain[t] for t in after[s.name]), default=0.0)
    return chain


def _arguments(s: Step, artefacts: dict[str, Any]) -> dict[str, Any]:
    """A planned step's arguments: what it needs, and None for the optional artefacts this build
    does not make."""
    optional = set(STEPS[s.name].optional)
    return {n: artefacts[n] if n not in optional else artefacts.get(n) for n in s.needs} | dict.fromkeys(
        s.optional
    )


def _run(name: str, kwargs: dict[str, Any]) -> Any:
    s = STEPS[name]
    value = s.func(**kwargs)
    return list(value) if s.writes_files else tuple(value)


def _run_packed(name: str, kwargs: dict[str, Any]) -> Any:
    """:func:`_run` in a worker: packed artefacts in, packed artefacts (or files) out."""
    kwargs = {k: pickle.loads(v.data) if isinstance(v, _Packed) else v for k, v in kwargs.items()}
    value = _run(name, kwargs)
    if STEPS[name].writes_files:
        return value
    return tuple(_Packed(pickle.dumps(v, pickle.HIGHEST_PROTOCOL)) for v in value)


def _result(s: Step, value: Any, artefacts: dict[str, Any], products: list[Product]) -> None:
    if s.writes_files:
        products.extend(dataclasses.replace(p, group=s.group) for p in value)
    else:
        artefacts.update(zip(s.makes, value, strict=True))


def _as_from_worker(s: Step, value: Any) -> Any:
    """A step's artefacts as the next step would receive them from a worker: through a pickle (a
    CAD solid comes out of one without its mesh, and OCCT meshes it afresh), so that a build in
    one process writes the same files as one over workers."""
    if s.writes_files:
        return value
    return tuple(pickle.loads(pickle.dumps(v, pickle.HIGHEST_PROTOCOL)) for v in value)


def _fails(report: Any) -> str:
    """``"; the design fails LC401, ..."`` for a report with rule errors, else ``""``."""
    errors = (
        report.errors
        if hasattr(report, "errors")  # the link's report; the continuum's:
        else [f for f in report.findings if not f.passed and f.severity == "error"]
    )
    failed = ", ".join(sorted({f.code for f in errors}))
    return f"; the design fails {failed}" if failed else ""


def _failure(s: Step, exc: BaseException, report: Any) -> BuildError:
    return BuildError(f"{s.name} ({s.group}): {type(exc).__name__}: {exc}{_fails(report)}; nothing written")


def _lacking(s: Step, unmade: Iterable[str]) -> list[str]:
    """What ``s`` needs, and cannot go without, among the artefacts ``unmade`` (by steps that
    failed): an optional one is passed as None instead."""
    return [n for n in s.needs if n in unmade and n not in STEPS[s.name].optional]


_POLL_S = 0.005
"""How often the build looks for a light step's outcome while it waits on its workers (s)."""
_STOP_POLL_S = 0.1
"""How often a build waiting on its workers only looks whether the process is stopping
(:func:`fabkit.bundle.writer.stop_writing`, after Ctrl-C in `fabkit app`) (s)."""
_STARTED = object()
"""A light step has started (its progress line is the build loop's to print)."""
_SKIPPED = object()
"""A light step's outcome when a light step before it failed and left out what it needs."""


class _LightSteps:
    """The light first steps (:func:`_first_steps`), run one after another in a thread of the
    build's process while the workers' server imports cadquery and the workers run what is
    ready. The build hands out work as soon as a worker is idle, whatever light step is running
    (run in the build's own loop, a long one kept the workers idle until it ended).

    The thread keeps its own artefacts (the build's inputs and what its steps make) and reports
    each step's outcome to :meth:`done`, which the build reads: the build's artefacts, files
    and failures are the build loop's alone."""

    def __init__(self, steps: list[Step], inputs: dict[str, Any]) -> None:
        self._steps = list(steps)
        self._inputs = dict(inputs)
        self._outcomes: queue.SimpleQueue[tuple[Step, Any, Any]] = queue.SimpleQueue()
        self._stopped = threading.Event()
        self._posted = threading.Event()
        self._thread = threading.Thread(target=self._run, name="fabkit-light-steps", daemon=True)
        self.left = len(self._steps)

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        """No light step starts after this one (a failed or interrupted build)."""
        self._stopped.set()

    def _run(self) -> None:
        artefacts: dict[str, Any] = self._inputs
        missing: set[str] = set()
        for s in self._steps:
            if self._stopped.is_set() or stopping():  # the build loop raises the interrupt
                return
            if _lacking(s, missing):
                missing.update(s.makes)
                self._post(s, None, _SKIPPED)
                continue
            self._post(s, None, _STARTED)
            try:
                value = _run(s.name, _arguments(s, artefacts))
            except BaseException as exc:  # handed to the build, which decides
                missing.update(s.makes)
                self._post(s, None, exc)
                continue
            if not s.writes_files:
                artefacts.update(zip(s.makes, value, strict=True))
            self._post(s, value, None)

    def _post(self, s: Step, value: Any, outcome: Any) -> None:
        self._outcomes.put((s, value, outcome))
        self._posted.set()

    def wait(self, timeout: float) -> None:
        """Until a light step starts or ends, or ``timeout`` (s)."""
        self._posted.wait(timeout)

    def done(self) -> list[tuple[Step, Any, Any]]:
        """What happened since the last call, in the steps' order: (step, None,
        :data:`_STARTED`), then (step, value, None), or (step, None, the exception it raised); or
        (step, None, :data:`_SKIPPED`)."""
        self._posted.clear()
        out = []
        with contextlib.suppress(queue.Empty):
            while True:
                out.append(self._outcomes.get_nowait())
        self.left -= sum(outcome is not _STARTED for _, _, outcome in out)
        return out


Failed = Callable[[Step, str], None]


def _pool(workers: int, context: multiprocessing.context.BaseContext, scratch: str) -> ProcessPoolExecutor:
    """The build's worker pool, made with SIGINT and SIGTERM held: its queues' semaphores are
    named ones, each registered with multiprocessing's resource tracker and then given the
    finaliser that removes it, and an interrupt between the two leaves one behind (the tracker
    warns of it as the build exits)."""
    with uninterrupted():
        return ProcessPoolExecutor(
            max_workers=workers, mp_context=context, initializer=_worker_signals, initargs=(scratch,)
        )


def run_steps(
    steps: list[Step],
    inputs: dict[str, Any],
    report: Any,
    progress: Progress,
    workers: int,
    failed: Failed | None = None,
) -> list[Product]:
    """Run ``steps`` (ordered so that each comes after what it needs) and return their files.

    A step that raises stops the build with a :class:`BuildError`; with ``failed`` (``--force``:
    keep going) it is reported instead, ``failed(step, reason)``, every step that needs what it
    makes is skipped and reported the same way, and the other steps run."""
    artefacts = dict(inputs)
    products: list[Product] = []
    lost: dict[str, str] = {}  # artefact a failed step did not make -> why

    def fail(s: Step, exc: Exception) -> None:
        why_broken = main_reimported() if isinstance(exc, BrokenProcessPool) else None
        if why_broken:  # no step can run: a forced build stops too
            raise BuildError(f"{why_broken}; nothing written") from None
        if failed is None:
            raise _failure(s, exc, report) from exc
        why = f"{s.name} failed: {type(exc).__name__}: {exc}{_fails(report)}"
        lost.update(dict.fromkeys(s.makes, why))
        failed(s, why)

    def skipped(s: Step) -> bool:
        # an optional artefact a failed step did not make is passed as None, as one the build
        # cannot make at all; a needed one skips the step
        missing = _lacking(s, lost)
        if missing:
            lost.update(dict.fromkeys(s.makes, lost[missing[0]]))
            if failed is not None:
                failed(s, f"needs {missing[0]}: {lost[missing[0]]}")
        return bool(missing)

    def inline(todo: list[Step], roundtrip: bool = False) -> None:
        for s in todo:
            check_stopped()
            if skipped(s):
                continue
            progress(s.name)
            try:
                value = _run(s.name, _arguments(s, artefacts))
                if roundtrip:
                    value = _as_from_worker(s, value)
            except (KeyboardInterrupt, SystemExit, MemoryError):
                raise
            except Exception as exc:
                fail(s, exc)
                continue
            _result(s, value, artefacts, products)

    if workers <= 1:
        inline(steps, roundtrip=True)  # the same files as over workers
        return products
    first = _first_steps(steps)
    pending = [s for s in steps if s not in first]
    if not pending:  # light steps only (--only laser, say): no worker would get one
        inline(first)
        return products
    context, server_ready = _context(steps)
    chain = _chains(steps)
    running: dict[Future[Any], Step] = {}
    light = _LightSteps(first, inputs)
    with (
        # removed after the pool, whose end waits for its workers (stopped ones too) to end
        tempfile.TemporaryDirectory(prefix="fabkit-build-", ignore_cleanup_errors=True) as scratch,
        _pool(workers, context, scratch) as pool,
    ):
        try:
            light.start()
            while pending or running or light.left:
                check_stopped()  # a build in another thread than the one Ctrl-C stopped
                # the light first steps run in a thread of this process meanwhile (the workers'
                # server imports cadquery); what they make or how they fail is taken here
                for s, value, outcome in light.done():
                    if outcome is _STARTED:
                        progress(s.name)
                    elif outcome is _SKIPPED:
                        skipped(s)
                    elif outcome is not None:
                        if isinstance(outcome, KeyboardInterrupt | SystemExit | MemoryError):
                            raise outcome
                        fail(s, outcome)
                    else:
                        _result(s, value, artefacts, products)
                for s in [s for s in pending if skipped(s)]:
                    pending.remove(s)
                # the workers get steps once their server can fork them (asking earlier would
                # keep this process waiting on the server's imports)
                if not light.left or server_ready():
                    ready = [s for s in pending if all(n in artefacts or n in lost for n in s.needs)]
                    # as many as there are idle workers, the costliest chain of work still to
                    # come first (the build's critical path)
                    ready.sort(key=lambda s: -chain[s.name])
                    for s in ready[: max(0, workers - len(running))]:
                        pending.remove(s)
                        progress(s.name)
                        with uninterrupted():  # a submit may start a worker
                            running[pool.submit(_run_packed, s.name, _arguments(s, artefacts))] = s
                if light.left:
                    # a short wait: what a light step makes may be what a waiting step needs
                    if running:
                        done, _ = wait(running, timeout=_POLL_S, return_when=FIRST_COMPLETED)
                    else:
                        done = set()
                        light.wait(_POLL_S)
                elif not running:
                    if not pending:
                        break
                    missing = {n for s in pending for n in s.needs if n not in artefacts}
                    raise BuildError(f"no step makes {', '.join(sorted(missing))}")
                else:
                    done, _ = wait(running, timeout=_STOP_POLL_S, return_when=FIRST_COMPLETED)
                for future in done:
                    s = running.pop(future)
                    try:
                        value = future.result()
                    except (KeyboardInterrupt, SystemExit, MemoryError):
                        raise
                    except Exception as exc:
                        fail(s, exc)
                        continue
                    _result(s, value, artefacts, products)
        except BaseException:
            light.stop()
            for process in list(getattr(pool, "_processes", {}).values()):
                process.terminate()  # an interrupted or failed build stops its workers now
            # A worker stopped in the middle of sending a result leaves half a message in the
            # result pipe, and the pool's reader thread would wait for the rest for ever (and the
            # interpreter's exit with it): this process's own write end of that pipe, which it
            # never uses, is all that keeps the pipe open, and closing it ends the wait.
            with contextlib.suppress(AttributeError, OSError):
                pool._result_queue._writer.close()  # type: ignore[attr-defined]
            pool.shutdown(wait=False, cancel_futures=True)
            raise
    return products


def without_cad(groups: Iterable[str], cad: bool | None = None, kind: str = "link") -> list[Step]:
    """The file steps of ``groups`` that are left out because the CAD stack is not installed
    (none when it is; ``cad`` None: find out)."""
    if cad if cad is not None else cad_available():
        return []
    return left_out(groups, CAD_ARTEFACTS, kind)


def design_kind(design: Design) -> str:
    """The kind of build a design takes: its model's ``KIND`` ("link", "continuum")."""
    return design.KIND


def _inputs(
    design: Design, source: str, report: Report, options: dict[str, Any] | None = None
) -> dict[str, Any]:
    provenance = Provenance(design.meta.name, source, params_sha256(design), report.ok)
    return {
        "design": design,
        "derived": report.derived,  # the derivation of the design's kind, made by its check
        "report": report,
        "source": source,
        "provenance": provenance,
        "options": dict(options or {}),
    }


def make_products(
    design: Design,
    source: str,
    report: Report | None = None,
    *,
    groups: Iterable[str] = GROUPS,
    progress: Progress = lambda message: None,
    workers: int | None = None,
    cad: bool | None = None,
    notice: Progress = lambda message: None,
    options: dict[str, Any] | None = None,
    keep_going: bool = False,
) -> list[Product]:
    """Every file of the bundle of ``design`` for ``groups``, in memory (nothing is written). The
    design's kind decides the steps, the rules and the derivation: a :class:`LinkDesign` builds
    the link, a :class:`ContinuumDesign` the continuum robot (:mod:`fabkit.bundle.continuum_steps`).
    ``options`` are the build's options, handed to the steps (``{"slice": True}``).

    Without the CAD stack (``cad`` False, or None and cadquery/lib3mf do not import) the steps
    that need the printed parts are left out and ``notice`` is told, in one line, what to
    install. With ``keep_going`` (``--force``) a step that fails does not stop the build: the
    outputs that cannot be made are named to ``notice``, one line each, and listed in
    ``not-built.json`` (:data:`NOT_BUILT`), a file of the bundle."""
    refuse_build_in_worker()  # a script that builds when imported, imported again by a worker
    report = report if report is not None else check_design(design)
    inputs = _inputs(design, source, report, options)
    groups = tuple(groups)
    kind = design_kind(design)
    skipped = without_cad(groups, cad, kind)
    if skipped:
        notice(
            f"fabkit: the CAD stack ({', '.join(CAD_MODULES)}) is not installed, so these were "
            f"not built: {', '.join(s.name for s in skipped)}; for the printed parts: "
            f"{CAD_INSTALL}"
        )
    steps = plan(groups, kind, CAD_ARTEFACTS if skipped else ())
    not_built: list[tuple[Step, str]] = []
    products = run_steps(
        steps,
        inputs,
        report,
        progress,
        default_workers() if workers is None else workers,
        (lambda s, why: not_built.append((s, why))) if keep_going else None,
    )
    outputs = [(s, why) for s, why in not_built if s.writes_files]
    for s, why in outputs:
        notice(f"fabkit: not built: {s.name} ({s.group}): {why}")
    if outputs:
        products.append(Product("not-built", NOT_BUILT, _not_built_json(outputs, not_built), "core"))
    return products


def make_artefacts(
    design: Design,
    names: Iterable[str],
    source: str = "api",
    report: Report | None = None,
    *,
    cad: bool | None = None,
) -> dict[str, Any]:
    """The named artefacts of the build of ``design`` (``"sheet_previews"``, ``"link_assembly"``),
    made in this process by the steps that make them and what they need: the same steps a build
    runs, no file step. Raises :class:`BuildError` for an artefact that needs the CAD stack when
    it is not installed (``cad`` None: find out), and the step's own error when a step fails."""
    names = tuple(names)
    report = report if report is not None else check_design(design)
    kind = design_kind(design)
    has_cad = cad if cad is not None else cad_available()
    try:
        steps = plan_artefacts(names, kind, () if has_cad else CAD_ARTEFACTS)
    except ValueError as exc:
        raise BuildError(
            f"{exc}; for the printed parts: {CAD_INSTALL}" if not has_cad else str(exc)
        ) from None
    artefacts = _inputs(design, source, report)
    for s in steps:  # the artefacts the files of a build are made from, the same bytes
        check_stopped(f"the {', '.join(names)} of {design.meta.name}")
        _result(s, _as_from_worker(s, _run(s.name, _arguments(s, artefacts))), artefacts, [])
    return {n: artefacts[n] for n in names}


NOT_BUILT = "not-built.json"
"""The file of a bundle built with ``--force`` that lists the outputs that could not be made."""


def _not_built_json(outputs: list[tuple[Step, str]], failed: list[tuple[Step, str]]) -> bytes:
    return _not_built_document(
        [{"step": s.name, "group": s.group, "reason": why} for s, why in outputs],
        [{"step": s.name, "group": s.group, "reason": why} for s, why in failed],
    )


def _not_built_document(outputs: list[dict[str, str]], failed: list[dict[str, str]]) -> bytes:
    import json

    doc = {"schema": "fabkit.not-built", "schema_version": 1, "outputs": outputs, "failed_steps": failed}
    return (json.dumps(doc, indent=2) + "\n").encode()


def _carry_not_built(
    target: Path, groups: tuple[str, ...], products: list[Product], notice: Progress
) -> list[Product]:
    """A rebuild of some groups (``--only``) keeps the record of the outputs an earlier
    ``--force`` build could not make in the groups it does not rebuild (``core`` is always
    rebuilt, and ``not-built.json`` with it): those are still missing, and ``notice`` says so."""
    import json

    rebuilt = set(groups) | {"core"}
    try:
        old = json.loads((target / NOT_BUILT).read_text("utf-8"))
        carried = {k: [e for e in old[k] if e["group"] not in rebuilt] for k in ("outputs", "failed_steps")}
    except (OSError, ValueError, KeyError, TypeError):
        return products
    if not carried["outputs"]:
        return products
    for e in carried["outputs"]:
        notice(f"fabkit: still not built (by an earlier build): {e['step']} ({e['group']}): {e['reason']}")
    new = next((p for p in products if p.path == NOT_BUILT), None)
    doc = json.loads(new.data) if new is not None else {"outputs": [], "failed_steps": []}
    merged = {k: [*doc[k], *carried[k]] for k in ("outputs", "failed_steps")}
    data = _not_built_document(merged["outputs"], merged["failed_steps"])
    return [p for p in products if p.path != NOT_BUILT] + [Product("not-built", NOT_BUILT, data, "core")]


def build(
    design: Design,
    source: str,
    target: Path,
    *,
    groups: Iterable[str] = GROUPS,
    progress: Progress = lambda message: None,
    report: Report | None = None,
    workers: int | None = None,
    clean: bool = False,
    replace: bool = False,
    notice: Progress = lambda message: None,
    options: dict[str, Any] | None = None,
    keep_going: bool = False,
) -> list[Product]:
    """Build the bundle of ``design`` for ``groups`` and write it to ``target`` atomically,
    keeping what the bundle already holds as :func:`~fabkit.bundle.writer.write_bundle` says.

    With ``keep_going`` (``--force``) every output that can be made is written and the others
    are listed in ``not-built.json``; then :class:`~fabkit.errors.PartialBuildError` (a
    :class:`BuildError`, exit 4) says so, with the files written."""
    with writing(os.path.abspath(target)):  # Ctrl-C in another thread: stopped at its next step
        report = report if report is not None else check_design(design)
        groups = tuple(groups)
        provenance = _inputs(design, source, report)["provenance"]
        absolute = Path(os.path.abspath(target))
        check_target(absolute)
        # refuse before the work: another design's bundle, changed files, mixed parameters
        plan_rebuild(
            absolute,
            design=provenance.design,
            params_sha256=provenance.params_sha256,
            new_paths=[],
            groups=groups,
            all_groups=GROUPS,
            clean=clean,
            replace=replace,
        )
        started = time.perf_counter()
        skipped = without_cad(groups, kind=design_kind(design))
        products = make_products(
            design,
            source,
            report,
            groups=groups,
            progress=progress,
            workers=workers,
            cad=not skipped,
            notice=notice,
            options=options,
            keep_going=keep_going,
        )
        # a group left out in part keeps its files in the bundle (when the parameters are the same)
        groups = tuple(g for g in groups if g not in {s.group for s in skipped})
        missing = next((p for p in products if p.path == NOT_BUILT), None)  # by this build
        products = _carry_not_built(absolute, groups, products, notice)
        written = write_bundle(
            target,
            provenance,
            products,
            groups=groups,
            clean=clean,
            replace=replace,
            notice=notice,
            progress=lambda message: progress(f"{message} ({time.perf_counter() - started:.1f} s)"),
        )
        if missing is not None:
            import json

            names = [o["step"] for o in json.loads(missing.data)["outputs"]]
            raise PartialBuildError(
                f"{len(names)} outputs could not be made ({', '.join(names)}); everything else is "
                f"written to {target}, and {NOT_BUILT} says why",
                written,
            )
        return written
