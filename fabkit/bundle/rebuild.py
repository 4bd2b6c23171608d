"""What a build does with the bundle already in its target folder: rebuilds lose nothing.

The bundle writer asks :func:`plan_rebuild` before it writes. A bundle of another design is
replaced only when asked; a partial build (``--only``) keeps the files of the groups it does not
rebuild, under one manifest, and refuses to mix two designs; a file the user changed since fabkit
wrote it is never overwritten without ``clean``; a file the user added is carried into the new
bundle unless ``clean``. Every refusal is a :class:`~fabkit.errors.BundleError` (exit 3) naming the
files, and nothing is written.
"""

from __future__ import annotations

import hashlib
import json
import os
import secrets
import shutil
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from fabkit.errors import BundleError


@dataclass(frozen=True)
class KeptFile:
    """A file fabkit wrote in an earlier build, kept as it is: its manifest entry and bytes."""

    role: str
    path: str
    data: bytes
    group: str = ""


@dataclass
class Rebuild:
    """The plan for the files already in the target folder."""

    keep: list[KeptFile] = field(default_factory=list)
    """fabkit's files of the groups this build does not rebuild; listed in the new manifest."""
    user_files: list[PurePosixPath] = field(default_factory=list)
    """Files fabkit did not write (not in the old manifest): carried over, never listed."""


def new_folder(parent: Path, prefix: str) -> Path:
    """A new folder in ``parent`` with the permissions the umask gives. (``tempfile.mkdtemp``
    makes it 0700, and renamed into place it would be the bundle's root.)"""
    while True:
        path = parent / f"{prefix}{secrets.token_hex(4)}"
        try:
            os.mkdir(path, 0o777)
            return path
        except FileExistsError:
            continue


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _listing(names: list[str], most: int = 6) -> str:
    shown = ", ".join(names[:most])
    return shown + (f" and {len(names) - most} more" if len(names) > most else "")


def _files(n: int) -> str:
    return "1 file" if n == 1 else f"{n} files"


def plan_rebuild(
    target: Path,
    *,
    design: str,
    params_sha256: str,
    new_paths: Iterable[str],
    groups: Iterable[str],
    all_groups: Iterable[str],
    clean: bool = False,
    replace: bool = False,
) -> Rebuild:
    """Decide what happens to the files of the bundle at ``target`` when a build of ``design``
    (``params_sha256``) writes ``new_paths`` for ``groups`` (of ``all_groups``); raise BundleError
    rather than lose a user's work or mix two designs."""
    plan = Rebuild()
    manifest = target / "manifest.json"
    if not manifest.is_file():
        return plan
    try:
        old = json.loads(manifest.read_text("utf-8"))
    except (OSError, ValueError) as exc:
        raise BundleError(f"{manifest}: cannot read the bundle's manifest ({exc})") from None
    old_name = old.get("design")
    if old_name != design and not replace:
        raise BundleError(
            f"{target} holds the bundle of design '{old_name}', not '{design}'; refusing to "
            "replace it: choose another folder with -o, or give --replace to replace it"
        )
    rebuilt = set(groups) | {"core"}
    partial = not set(all_groups) <= rebuilt
    written = {PurePosixPath(p) for p in new_paths}
    entries = {
        PurePosixPath(e["path"]): e for e in old.get("files", []) if isinstance(e, dict) and "path" in e
    }
    entries.pop(PurePosixPath("manifest.json"), None)
    on_disk = {
        PurePosixPath(p.relative_to(target).as_posix())
        for p in target.rglob("*")
        if p.is_file() or p.is_symlink()
    } - {PurePosixPath("manifest.json")}
    changed = sorted(
        str(rel)
        for rel, e in entries.items()
        if rel in on_disk and not (target / rel).is_symlink() and _sha256(target / rel) != e.get("sha256")
    )
    if changed and not clean:
        raise BundleError(
            f"{target}: {_files(len(changed))} changed since fabkit wrote them: "
            f"{_listing(changed)}; refusing to overwrite your changes: move them out of the "
            "bundle, or give --clean to discard them"
        )
    for rel, e in sorted(entries.items()):
        group = str(e.get("group") or "")
        # an entry of a manifest without groups (an older fabkit): kept when not rewritten
        other_group = group not in rebuilt if group else (partial and rel not in written)
        if other_group and rel in on_disk and rel not in written and str(rel) not in changed:
            plan.keep.append(KeptFile(str(e.get("role", "")), str(rel), (target / rel).read_bytes(), group))
    if plan.keep and old.get("params_sha256") != params_sha256:
        raise BundleError(
            f"{target} was built from other parameters (params_sha256 "
            f"{str(old.get('params_sha256'))[:12]}, this design {params_sha256[:12]}); building "
            f"only {', '.join(sorted(rebuilt))} would mix two designs in one bundle: build every "
            "group (without --only), or build into another folder with -o"
        )
    unknown = sorted(on_disk - set(entries))
    clash = [str(rel) for rel in unknown if rel in written]
    if clash and not clean:
        raise BundleError(
            f"{target}: this build writes {_listing(clash)}, which fabkit did not write; refusing "
            "to overwrite your files: move them out of the bundle, or give --clean to replace them"
        )
    if not clean:
        plan.user_files = [rel for rel in unknown if rel not in written]
    return plan


def carry_user_files(old: Path, new: Path, files: Iterable[PurePosixPath]) -> None:
    """Copy the user's ``files`` from the bundle ``old`` into the new one (symlinks as links)."""
    for rel in files:
        dest = new / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(old / rel, dest, follow_symlinks=False)


def kept_notice(plan: Rebuild) -> str:
    """The line a build prints when it kept a user's files ("" when there are none)."""
    if not plan.user_files:
        return ""
    names = [str(p) for p in plan.user_files]
    return (
        f"fabkit: kept {_files(len(names))} of yours in the bundle: {_listing(names)} (--clean removes them)"
    )
