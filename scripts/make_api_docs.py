"""Write docs/api.md, the public API, from the packages' ``__all__`` and docstrings.

Run: ``python scripts/make_api_docs.py`` (``--check`` exits 1 when docs/api.md is out of date).
tests/test_api.py fails when the page and the code disagree. Needs the full install: the page
documents the CAD exporters too.
"""

from __future__ import annotations

import enum
import importlib
import inspect
import re
import sys
import textwrap
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "api.md"

# the public surface, in reading order: what a script uses first, then each subpackage
MODULES = [
    "fabkit",
    "fabkit.api",
    "fabkit.errors",
    "fabkit.params",
    "fabkit.checks",
    "fabkit.derived",
    "fabkit.geometry",
    "fabkit.generators",
    "fabkit.exporters",
    "fabkit.bundle",
    "fabkit.kinematics",
    "fabkit.reconfig",
    "fabkit.control",
]

_ADDRESS = re.compile(r" at 0x[0-9a-fA-F]+")


_LITERAL = re.compile(r"^(?P<text>.*?)(?P<colons>::)\s*$")
_CODE_BLOCK = re.compile(r"^\.\. code-block::\s*(?P<lang>\w+)\s*$")
_MARKER = re.compile(r"^\.\. doctest:\s*(?P<tokens>.+?)\s*$")


def _fenced(text: str) -> str:
    """A docstring's examples as the fenced blocks tests/test_docs.py runs: a reST literal block
    (a paragraph ending in ``::``) becomes a ``python`` block, ``.. code-block:: LANG`` a block of
    that language, a paragraph of ``>>>`` lines a ``python`` block without the prompts, and a
    ``.. doctest: TOKENS`` comment the HTML comment that marks the next block (docs/README: see
    tests/doc_blocks.py)."""
    lines = text.split("\n")
    out: list[str] = []
    marker: str | None = None
    i = 0

    def block(lang: str, body: list[str]) -> None:
        nonlocal marker
        while body and not body[-1].strip():
            body.pop()
        if marker is not None:
            out.append(f"<!-- doctest: {marker} -->")
            marker = None
        out.extend([f"```{lang}", *textwrap.dedent("\n".join(body)).split("\n"), "```"])

    while i < len(lines):
        line = lines[i]
        found = _MARKER.match(line)
        if found:
            marker = found["tokens"]
            i += 1
            if i < len(lines) and not lines[i].strip():
                i += 1  # the comment's paragraph break
            continue
        code = _CODE_BLOCK.match(line)
        literal = None if code else _LITERAL.match(line)
        if (code or literal) and i + 2 < len(lines) and not lines[i + 1].strip() and lines[i + 2][:1] == " ":
            if literal and literal["text"].strip():
                out += [literal["text"].rstrip() + ":", ""]
            j = i + 2
            while j < len(lines) and (not lines[j].strip() or lines[j][:1] == " "):
                j += 1
            block(code["lang"] if code else "python", lines[i + 2 : j])
            if j < len(lines):
                out.append("")
            i = j
            continue
        if line.startswith(">>> "):
            j = i
            while j < len(lines) and lines[j].strip():
                if not lines[j].startswith((">>> ", "... ")):
                    raise ValueError(f"a doctest with output (write it as a literal block ::): {lines[j]!r}")
                j += 1
            block("python", [s[4:] for s in lines[i:j]])
            i = j
            continue
        out.append(line)
        i += 1
    if marker is not None:
        raise ValueError(f".. doctest: {marker} marks no block")
    return "\n".join(out)


def _doc(obj: Any) -> str:
    return _fenced(inspect.cleandoc(inspect.getdoc(obj) or ""))


def _annotation(ann: Any) -> str:
    return ann if isinstance(ann, str) else inspect.formatannotation(ann)


def _signature(obj: Any) -> str:
    """``(a: float, *, b: str = 'x') -> int``, annotations as written (no quotes)."""
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return ""
    parts, star = [], False
    for p in sig.parameters.values():
        if p.kind is p.KEYWORD_ONLY and not star:
            parts.append("*")
            star = True
        stars = "*" if p.kind is p.VAR_POSITIONAL else "**" if p.kind is p.VAR_KEYWORD else ""
        text = stars + p.name
        if p.kind is p.VAR_POSITIONAL:
            star = True
        if p.annotation is not p.empty:
            text += f": {_annotation(p.annotation)}"
        if p.default is not p.empty:
            text += f" = {_ADDRESS.sub('', repr(p.default))}"
        parts.append(text)
    text = f"({', '.join(parts)})"
    if sig.return_annotation is not sig.empty and sig.return_annotation not in (None, "None"):
        text += f" -> {_annotation(sig.return_annotation)}"
    return text


def _is_model(obj: Any) -> bool:
    return any(c.__name__ == "BaseModel" for c in inspect.getmro(obj)[1:])


def _methods(cls: type) -> list[str]:
    lines = []
    for name, member in sorted(vars(cls).items()):
        if name.startswith("_") or _is_model(cls):
            continue
        func = member.fget if isinstance(member, property) else getattr(member, "__func__", member)
        if not callable(func) and not isinstance(member, property):
            continue
        first = (_doc(func).split("\n\n")[0] or "").replace("\n", " ")
        shown = f"`{name}`" if isinstance(member, property) else f"`{name}{_signature(func)}`"
        lines.append(f"- {shown}: {first}" if first else f"- {shown}")
    return lines


def _entry(qualified: str, name: str, obj: Any) -> list[str]:
    if inspect.ismodule(obj):
        return [f"### `{qualified}.{name}` (module)", "", _doc(obj).split("\n\n")[0], ""]
    if inspect.isclass(obj):
        if issubclass(obj, enum.Enum):
            head = f"### `class {name}` (enum: {', '.join(repr(m.value) for m in obj)})"
        elif _is_model(obj):
            head = f"### `class {name}` (parameter model)"
        elif len(_signature(obj)) > 160:  # a record of many fields: its docstring lists them
            head = f"### `class {name}` ({len(inspect.signature(obj).parameters)} fields)"
        else:
            head = f"### `class {name}{_signature(obj)}`"
        body = [head, "", _doc(obj), ""]
        methods = _methods(obj)
        return body + (methods + [""] if methods else [])
    if callable(obj):
        return [f"### `{name}{_signature(obj)}`", "", _doc(obj), ""]
    shown = _ADDRESS.sub("", repr(obj))
    shown = (
        shown
        if len(shown) <= 100
        else f"{type(obj).__name__} ({len(obj)} entries)"
        if hasattr(obj, "__len__")
        else type(obj).__name__
    )
    return [f"### `{name}`", "", f"`{shown}`", ""]


def module_section(qualified: str) -> list[str]:
    module: ModuleType = importlib.import_module(qualified)
    names = getattr(module, "__all__", None)
    lines = [f"## `{qualified}`", "", _doc(module), ""]
    if names is None:
        return lines + ["(no `__all__`: not a public surface)", ""]
    for name in names:
        if name == "__version__":
            continue
        lines += _entry(qualified, name, getattr(module, name))
    return lines


def api_markdown() -> str:
    lines = [
        "# API",
        "",
        "The public surface of fabkit, generated from the packages' `__all__` and docstrings "
        "by `python scripts/make_api_docs.py`; do not edit by hand. A name not listed here is "
        "internal and may change. Every error fabkit raises on purpose is a "
        "`fabkit.FabkitError`; lengths are mm, angles deg in parameter files and rad in the "
        "geometry and kinematics.",
        "",
    ]
    lines += ["Contents: " + ", ".join(f"[`{m}`](#{m.replace('.', '')})" for m in MODULES), ""]
    for qualified in MODULES:
        lines += module_section(qualified)
    text = "\n".join(lines)
    text = re.sub(r"\n{3,}", "\n\n", text)
    return text.rstrip() + "\n"


def main(argv: list[str]) -> int:
    text = api_markdown()
    if "--check" in argv:
        current = PAGE.read_text("utf-8") if PAGE.exists() else ""
        if current != text:
            print(f"{PAGE.relative_to(ROOT)} is out of date: run python scripts/make_api_docs.py")
            return 1
        return 0
    PAGE.write_text(text, "utf-8")
    print(f"wrote {PAGE.relative_to(ROOT)} ({len(text.splitlines())} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
