"""The one code that writes files: a bundle's products and its manifest, atomically, and every
other file a command writes.

:func:`write_bundle` writes into a hidden temporary folder beside the target and renames it into
place when everything succeeded, so a failed or killed build leaves no partial bundle behind; it
never replaces a folder that is not a fabkit bundle. :func:`write_file` (and :func:`write_text`)
write one file the same way, through a hidden temporary file beside it; :func:`write_folder`
a folder of files (a trained model). Every failure to write is a :class:`BundleError` naming the
path (exit 3); the hidden names (``.NAME.partial-PID...``, ``.NAME.old-PID-...``) are this
module's, and :func:`remove_partials` removes those of an interrupted process.

After Ctrl-C a process that builds in other threads than its main one (`fabkit app`'s pages) calls
:func:`stop_writing`: from then on nothing is written (every write checks under one lock before
it puts a file or a folder in place, so a bundle is either complete or absent) and the builds
still running end at their next step (:func:`check_stopped`) with :class:`Interrupted`.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import threading
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from fabkit.bundle.graph import GROUPS
from fabkit.bundle.rebuild import carry_user_files, kept_notice, new_folder, plan_rebuild
from fabkit.errors import BundleError, Interrupted
from fabkit.version import __version__

MANIFEST_SCHEMA = "fabkit.manifest"


@dataclass(frozen=True)
class Product:
    """One file of a bundle: its role (manifest), path relative to the bundle, and bytes."""

    role: str
    path: str
    data: bytes
    group: str = ""
    """The step group (core, laser, print, docs) that made it; recorded in the manifest so that a
    partial rebuild (``--only``) knows which files to keep."""

    def __repr__(self) -> str:  # not the bytes: a bundle's files run to megabytes
        return (
            f"Product(role={self.role!r}, path={self.path!r}, {len(self.data)} bytes, group={self.group!r})"
        )


@dataclass(frozen=True)
class Provenance:
    """What every file of a bundle says about where it comes from."""

    design: str
    source: str
    params_sha256: str
    drc_ok: bool

    def fields(self, **extra: str) -> dict[str, str]:
        return {
            "fabkit_version": __version__,
            "design": self.design,
            "params_sha256": self.params_sha256,
            **extra,
        }


class _Writes:
    """The builds and writes running in this process, and whether it is stopping."""

    def __init__(self) -> None:
        self.changed = threading.Condition()
        self.stopped = False
        self.running: list[str] = []
        self.in_place: set[str] = set()
        """Of those running, the ones whose write is done (put in place): they are complete."""


_WRITES = _Writes()


@contextlib.contextmanager
def writing(what: Path | str) -> Iterator[None]:
    """A build or write of ``what`` in progress: :func:`stop_writing` waits for it to end. Raises
    :class:`Interrupted` when the process is already stopping."""
    with _WRITES.changed:
        if _WRITES.stopped:
            raise Interrupted(f"{what}: interrupted; nothing written")
        _WRITES.running.append(str(what))
    try:
        yield
    finally:
        with _WRITES.changed:
            _WRITES.running.remove(str(what))
            if str(what) not in _WRITES.running:  # a build and its write have the same name
                _WRITES.in_place.discard(str(what))
            _WRITES.changed.notify_all()


def refuse_writes() -> None:
    """From now on nothing is written and the builds running end at their next step, without
    waiting for them: what a signal handler calls (it takes no lock), so that an interrupt which
    the code it landed in swallowed (a library's ``except ImportError`` around an optional
    import: an extension module reports a KeyboardInterrupt in its initialisation so) still
    stops the build."""
    _WRITES.stopped = True


def stopping() -> bool:
    """True once :func:`stop_writing` or :func:`refuse_writes` was called: the process is stopping."""
    return _WRITES.stopped


def check_stopped(what: Path | str = "the build") -> None:
    """Raise :class:`Interrupted` once the process is stopping (a build's loop asks between steps)."""
    if _WRITES.stopped:
        raise Interrupted(f"{what}: interrupted; nothing written")


@contextlib.contextmanager
def _putting_in_place(what: Path | str) -> Iterator[None]:
    """Around the one operation that makes a write visible (a rename, a new folder): it happens
    wholly before :func:`stop_writing` or not at all."""
    with _WRITES.changed:
        check_stopped(what)
        yield
        if str(what) in _WRITES.running:
            _WRITES.in_place.add(str(what))


def stop_writing(timeout: float = 30.0) -> list[str]:
    """After Ctrl-C, in a process whose other threads may be building: nothing is written from now
    on, and this waits (at most ``timeout`` s) until the builds and writes still running have
    ended and removed what they had begun. Returns what they were building (none of it was
    written)."""
    with _WRITES.changed:
        _WRITES.stopped = True
        stopped = [w for w in dict.fromkeys(_WRITES.running) if w not in _WRITES.in_place]
        _WRITES.changed.wait_for(lambda: not _WRITES.running, timeout)
    return stopped


def _cannot(path: Path | str, exc: OSError, what: str = "cannot write") -> BundleError:
    return BundleError(f"{path}: {what} ({exc.strerror or exc})")


def write_file(path: str | Path, data: bytes, *, parents: bool = False) -> None:
    """``data`` into the file ``path``, atomically: written beside it under a hidden name and renamed
    into place, so the file is either what it was or all of ``data``. ``parents``: create the
    missing folders first. Raises :class:`BundleError` when it cannot be written."""
    path = Path(path)
    if parents:
        make_folder(path.parent)
    if path.exists() and not path.is_file() and not path.is_dir():
        # a device or a pipe (-o /dev/null, -o /dev/stdout, a FIFO): written into, never replaced
        # by a file (as root, a rename onto /dev/null replaces the machine's /dev/null)
        check_stopped(path)
        try:
            with path.open("wb") as stream:
                stream.write(data)
        except OSError as exc:
            raise _cannot(path, exc) from None
        return
    tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
    try:
        with writing(path):
            tmp.write_bytes(data)
            with _putting_in_place(path):
                os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):  # a folder that is a file, say: no partial file either
            tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise _cannot(path, exc) from None
        raise


def write_text(text: str, dest: str | Path | None) -> None:
    """``text`` to standard output (``dest`` None or "-") or, atomically, to the file ``dest``
    (UTF-8)."""
    import sys

    if not dest or dest == "-":
        sys.stdout.write(text)
        return
    write_file(dest, text.encode("utf-8"))


def make_folder(folder: str | Path) -> None:
    """``folder`` and its missing parents; a :class:`BundleError` when that cannot be done."""
    try:
        if not Path(folder).is_dir():
            with _putting_in_place(folder):
                Path(folder).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _cannot(folder, exc, "cannot create the folder") from None


def check_writable(path: str | Path) -> None:
    """Refuse, before any work is done, a file whose folder does not exist (:class:`BundleError`)."""
    path = Path(path)
    parent = path.parent if path.parent != Path("") else Path(".")
    if not parent.is_dir():
        raise BundleError(f"{path}: the folder {parent} does not exist")


def write_folder(folder: str | Path, files: dict[str, bytes]) -> list[str]:
    """``files`` (name -> bytes) as the folder ``folder``, atomically: written into a hidden folder
    beside it and renamed into place, replacing the folder that was there. Returns the names."""
    folder = Path(os.path.abspath(folder))
    if folder.exists() and not folder.is_dir():
        raise BundleError(f"{folder}: exists and is not a folder")
    tmp: Path | None = None
    try:
        with writing(folder):
            tmp = new_folder(folder.parent, f".{folder.name}.partial-{os.getpid()}-")
            for name, data in files.items():
                dest = tmp / _safe_relative(name)
                dest.parent.mkdir(parents=True, exist_ok=True)  # "meshes/NAME.stl"
                dest.write_bytes(data)
            _swap_in(tmp, folder)
    except OSError as exc:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        raise _cannot(folder, exc) from None
    except BaseException:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        raise
    return list(files)


def _swap_in(tmp: Path, target: Path) -> None:
    """Put the finished folder ``tmp`` in place of ``target`` (which may exist), as one step for
    :func:`stop_writing`: a second Ctrl-C's cleanup finds ``target`` whole, the old or the new."""
    with _putting_in_place(target):
        if target.exists():
            old = new_folder(target.parent, f".{target.name}.old-{os.getpid()}-")
            os.rename(target, old / "bundle")
            os.rename(tmp, target)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, target)


def remove_partials(target: str | Path) -> None:
    """Remove the hidden files and folders this process made beside ``target`` and put back a
    folder that an interrupted swap had moved aside (after Ctrl-C)."""
    target = Path(os.path.abspath(target))
    parent, name, pid = target.parent, target.name, os.getpid()
    for old in parent.glob(f".{name}.old-{pid}-*"):
        if (old / "bundle").is_dir() and not target.exists():
            os.rename(old / "bundle", target)
        shutil.rmtree(old, ignore_errors=True)
    for partial in parent.glob(f".{name}.partial-{pid}*"):
        if partial.is_dir():
            shutil.rmtree(partial, ignore_errors=True)
        else:
            partial.unlink(missing_ok=True)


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


def manifest_bytes(provenance: Provenance, products: list[Product]) -> bytes:
    manifest = {
        "schema": MANIFEST_SCHEMA,
        "schema_version": 1,
        "fabkit_version": __version__,
        "design": provenance.design,
        "source": provenance.source,
        "params_sha256": provenance.params_sha256,
        "drc_ok": provenance.drc_ok,
        "files": [
            {
                "role": p.role,
                "path": p.path,
                "sha256": hashlib.sha256(p.data).hexdigest(),
                "bytes": len(p.data),
                **({"group": p.group} if p.group else {}),
            }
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
                "refusing to overwrite it; choose another folder with -o"
            )


def write_bundle(
    target: Path,
    provenance: Provenance,
    products: list[Product],
    *,
    groups: Iterable[str] = GROUPS,
    clean: bool = False,
    replace: bool = False,
    notice: Callable[[str], None] = lambda message: None,
    progress: Callable[[str], None] = lambda message: None,
) -> list[Product]:
    """Write ``products`` and the manifest into ``target`` atomically; return what was written
    (``progress`` is told how many files: the manifest and the kept files count).

    What is already in ``target`` is planned by :func:`fabkit.bundle.rebuild.plan_rebuild`: the files of
    the groups not in ``groups`` are kept under the one new manifest, the user's own files are
    carried over unless ``clean`` (``notice`` is told which), a file the user changed is not
    overwritten without ``clean``, and a bundle of another design is replaced only with
    ``replace``. Folders get the permissions the umask gives."""
    target = Path(os.path.abspath(target))
    check_target(target)
    parent = target.parent
    make_folder(parent)
    _remove_stale_partials(parent, target.name)
    seen: set[PurePosixPath] = set()
    for p in products:
        rel = _safe_relative(p.path)
        if rel in seen or rel == PurePosixPath("manifest.json"):
            raise BundleError(f"two outputs want to write {p.path}")
        seen.add(rel)
    plan = plan_rebuild(
        target,
        design=provenance.design,
        params_sha256=provenance.params_sha256,
        new_paths=[p.path for p in products],
        groups=groups,
        all_groups=GROUPS,
        clean=clean,
        replace=replace,
    )
    products = [*products, *(Product(k.role, k.path, k.data, k.group) for k in plan.keep)]
    manifest = Product("manifest", "manifest.json", manifest_bytes(provenance, products))
    written = [*products, manifest]
    progress(f"write {len(written)} files")
    with writing(target):
        try:
            tmp = new_folder(parent, f".{target.name}.partial-{os.getpid()}-")
        except OSError as exc:
            raise _cannot(target, exc) from None
        try:
            for p in written:
                dest = tmp / _safe_relative(p.path)
                dest.parent.mkdir(parents=True, exist_ok=True)
                dest.write_bytes(p.data)
            carry_user_files(target, tmp, plan.user_files)
            _swap_in(tmp, target)
        except OSError as exc:
            shutil.rmtree(tmp, ignore_errors=True)
            raise _cannot(target, exc) from None
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
    if plan.user_files:
        notice(kept_notice(plan))
    return written
