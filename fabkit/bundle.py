"""The build: params -> checks -> generators -> exporters -> one atomic bundle writer.

Outputs are registered by name in groups (``core``, ``laser``, ``print``, ``docs``); each returns
:class:`Product` objects (role, relative path, bytes) and never touches the disk. Only
:func:`write_bundle` writes files: into a hidden temporary folder beside the target, renamed into place
when everything succeeded, so a failed or killed build leaves no partial bundle behind.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
import os
import shutil
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from fabkit.version import __version__
from fabkit.checks.formats import report_json
from fabkit.checks.report import Report, check_design
from fabkit.derived import Derived
from fabkit.errors import BuildError, BundleError
from fabkit.params.hashing import params_sha256
from fabkit.params.model import LinkDesign

MANIFEST_SCHEMA = "fabkit.manifest"
GROUPS = ("core", "laser", "print", "docs")

# modules whose import registers outputs; imported only by a build, so `fabkit check` stays light
OUTPUT_MODULES = ["fabkit.outputs.core", "fabkit.outputs.laser", "fabkit.outputs.printing",
                  "fabkit.outputs.documents"]


@dataclass(frozen=True)
class Product:
    role: str
    path: str
    data: bytes
    group: str = ""


@dataclass
class BuildContext:
    design: LinkDesign
    report: Report
    source: str
    progress: Callable[[str], None] = field(default=lambda message: None)
    cache: dict = field(default_factory=dict)

    def memo(self, key: str, make: Callable[[], object]):
        """Compute ``make()`` once per build (CAD parts, meshes) and share it between outputs."""
        if key not in self.cache:
            self.cache[key] = make()
        return self.cache[key]

    @property
    def derived(self) -> Derived:
        return self.report.derived

    @property
    def params_sha256(self) -> str:
        return params_sha256(self.design)


@dataclass(frozen=True)
class Output:
    name: str
    group: str
    make: Callable[[BuildContext], Iterable[Product]]


OUTPUTS: dict[str, Output] = {}


def output(name: str, group: str):
    """Register a function ``ctx -> Iterable[Product]`` as a named output of ``group``."""
    if group not in GROUPS:
        raise ValueError(f"unknown output group {group!r}")

    def register(func: Callable[[BuildContext], Iterable[Product]]):
        if name in OUTPUTS:
            raise ValueError(f"output {name!r} is registered twice")
        OUTPUTS[name] = Output(name, group, func)
        return func

    return register


def load_outputs() -> dict[str, Output]:
    for module in OUTPUT_MODULES:
        importlib.import_module(module)
    return OUTPUTS


def _safe_relative(path: str) -> PurePosixPath:
    rel = PurePosixPath(path)
    if rel.is_absolute() or ".." in rel.parts or not rel.parts:
        raise BundleError(f"refusing to write {path!r} outside the bundle folder")
    return rel


def is_bundle(folder: Path) -> bool:
    manifest = folder / "manifest.json"
    try:
        return json.loads(manifest.read_text("utf-8")).get("schema") == MANIFEST_SCHEMA
    except (OSError, ValueError, AttributeError):
        return False


def _remove_stale_partials(parent: Path, name: str) -> None:
    for stale in parent.glob(f".{name}.partial-*"):
        try:
            pid = int(stale.name.rsplit("-", 2)[-2])
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(stale, ignore_errors=True)
        except (ValueError, IndexError, PermissionError, OSError):
            continue


def manifest_bytes(ctx: BuildContext, products: list[Product]) -> bytes:
    manifest = {
        "schema": MANIFEST_SCHEMA,
        "schema_version": 1,
        "fabkit_version": __version__,
        "design": ctx.design.meta.name,
        "source": ctx.source,
        "params_sha256": ctx.params_sha256,
        "drc_ok": ctx.report.ok,
        "files": [
            {"role": p.role, "path": p.path, "sha256": hashlib.sha256(p.data).hexdigest(),
             "bytes": len(p.data), **({"group": p.group} if p.group else {})}
            for p in sorted(products, key=lambda p: p.path)
        ],
    }
    return (json.dumps(manifest, indent=2) + "\n").encode()


def check_target(target: Path) -> None:
    """Refuse a target that exists and is not a fabkit bundle (an empty folder is fine)."""
    if target.exists() or target.is_symlink():
        if not target.is_dir() or target.is_symlink():
            raise BundleError(f"{target} exists and is not a folder; refusing to replace it")
        if any(target.iterdir()) and not is_bundle(target):
            raise BundleError(
                f"{target} is not empty and is not a fabkit bundle (no fabkit manifest.json); "
                "refusing to overwrite it; choose another folder with -o")


def write_bundle(target: Path, ctx: BuildContext, products: list[Product], *,
                 groups: Iterable[str] = GROUPS, clean: bool = False, replace: bool = False,
                 notice: Callable[[str], None] = lambda message: None) -> list[Product]:
    """Write ``products`` and the manifest into ``target`` atomically; return what was written.

    What is already in ``target`` is planned by :func:`fabkit.rebuild.plan_rebuild`: the files of
    the groups not in ``groups`` are kept (one manifest lists them), the user's files are carried
    over unless ``clean``, and a bundle of another design is replaced only with ``replace``."""
    from fabkit.rebuild import carry_user_files, kept_notice, new_folder, plan_rebuild

    target = Path(os.path.abspath(target))
    check_target(target)
    parent = target.parent
    parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_partials(parent, target.name)
    seen: set[PurePosixPath] = set()
    for p in products:
        rel = _safe_relative(p.path)
        if rel in seen or rel == PurePosixPath("manifest.json"):
            raise BundleError(f"two outputs want to write {p.path}")
        seen.add(rel)
    plan = plan_rebuild(target, design=ctx.design.meta.name, params_sha256=ctx.params_sha256,
                        new_paths=[p.path for p in products], groups=groups, all_groups=GROUPS,
                        clean=clean, replace=replace)
    products = [*products, *(Product(k.role, k.path, k.data, k.group) for k in plan.keep)]
    manifest = Product("manifest", "manifest.json", manifest_bytes(ctx, products))
    written = [*products, manifest]
    tmp = new_folder(parent, f".{target.name}.partial-{os.getpid()}-")
    try:
        for p in written:
            dest = tmp / _safe_relative(p.path)
            dest.parent.mkdir(parents=True, exist_ok=True)
            dest.write_bytes(p.data)
        carry_user_files(target, tmp, plan.user_files)
        if target.exists():
            old = new_folder(parent, f".{target.name}.old-{os.getpid()}-")
            os.rename(target, old / "bundle")
            os.rename(tmp, target)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if kept_notice(plan):
        notice(kept_notice(plan))
    return written


def build(design: LinkDesign, source: str, target: Path, *, groups: Iterable[str] = GROUPS,
          progress: Callable[[str], None] = lambda message: None,
          report: Report | None = None, clean: bool = False, replace: bool = False,
          notice: Callable[[str], None] = lambda message: None) -> list[Product]:
    """Run every registered output of ``groups`` and write the bundle to ``target``."""
    report = report if report is not None else check_design(design)
    ctx = BuildContext(design, report, source, progress)
    check_target(Path(os.path.abspath(target)))
    wanted = set(groups) | {"core"}
    products: list[Product] = [Product("drc", "drc.json", report_json(report, source).encode(),
                                       "core")]
    for out in load_outputs().values():
        if out.group in wanted:
            progress(f"{out.name}")
            try:
                products.extend(dataclasses.replace(p, group=out.group) for p in out.make(ctx))
            except (KeyboardInterrupt, SystemExit, MemoryError):
                raise
            except Exception as exc:
                failed = ", ".join(sorted({f.code for f in report.errors}))
                why = f"; the design fails {failed}" if failed else ""
                raise BuildError(f"{out.name} ({out.group}): {type(exc).__name__}: {exc}{why}; "
                                 "nothing written") from exc
    return write_bundle(target, ctx, products, groups=wanted, clean=clean, replace=replace,
                        notice=notice)
