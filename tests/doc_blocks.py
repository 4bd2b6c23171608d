"""The fenced blocks of README.md and docs/*.md, as tests/test_docs.py runs them.

Every ``python`` and ``sh`` block runs, in the order of its file, in one temporary folder per file:

- a ``sh`` block's commands run one by one with bash, with the installed ``fabkit`` command first on
  the PATH (``python -m fabkit`` where there is none), each expected to exit 0; in a transcript
  (lines ``$ command``) the lines after a command are an excerpt of what it prints;
- a file's ``python`` blocks, after its ``sh`` blocks, make one script, run as a script is (saved
  to a file, by this Python): one namespace, ``__name__ == "__main__"``, each block's lines on
  the same line numbers as in the Markdown file, so a traceback points into the doc.

An HTML comment on the line right before a fence marks the block, ``<!-- doctest: TOKENS -->``,
with TOKENS separated by commas:

- ``skip (reason)``: not run; the reason is required (the README's install commands, a command
  that needs the network);
- ``exit N``: every command of the ``sh`` block is expected to exit N;
- ``slow``: the file's test carries the ``slow`` marker (it still runs by default);
- ``cad``: needs the CAD stack; the light install's run (``FABKIT_LIGHT=1``) skips it, saying so;
- ``slicer``: needs PrusaSlicer (``prusa-slicer`` on the PATH); skipped without it, saying so;
- ``file NAME``: a block of any language is written to NAME (an input the next blocks use);
- ``output`` / ``output NAME``: the block is an excerpt of what the command before printed
  (stdout, then stderr) / of the file NAME as the blocks before left it.

An excerpt matches when its lines appear in that order, one after another: a line holding only
``...`` (after a comment sign) stands for any number of lines, ``...`` inside a line for any text.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

RUN_LANGS = {"python", "sh"}
_FENCE = re.compile(r"^```(?P<lang>[\w-]*)\s*$")
_MARKER = re.compile(r"^<!--\s*doctest:(?P<tokens>.*?)-->\s*$")
_TOKEN = re.compile(
    r"^(?:skip \((?P<skip>.+)\)|exit (?P<exit>\d+)|slow|cad|slicer|file (?P<file>\S+)"
    r"|output(?: (?P<out>\S+))?)$"
)


class MarkerError(ValueError):
    """A doctest marker that cannot be read (unknown token, a skip without a reason, no block)."""


@dataclasses.dataclass
class Block:
    lang: str
    text: str
    line: int
    """The line number of the block's first line in its Markdown file (1-based)."""
    skip: str | None = None
    exit: int = 0
    slow: bool = False
    cad: bool = False
    slicer: bool = False
    file: str | None = None
    output: bool = False
    output_file: str | None = None

    @property
    def runs(self) -> bool:
        return self.lang in RUN_LANGS and self.skip is None and not self.output and self.file is None


def parse(markdown: str, where: str = "") -> list[Block]:
    """The fenced blocks of ``markdown`` with their markers; :class:`MarkerError` on a marker that
    cannot be read or marks no block."""
    lines = markdown.split("\n")
    blocks: list[Block] = []
    marker: tuple[str, int] | None = None
    i = 0
    while i < len(lines):
        found = _MARKER.match(lines[i])
        if found:
            after = _FENCE.match(lines[i + 1]) if i + 1 < len(lines) else None
            if after is None or not after["lang"]:
                raise MarkerError(f"{where}:{i + 1}: a doctest marker must be right before a block's fence")
            marker = (found["tokens"], i + 1)
            i += 1
            continue
        fence = _FENCE.match(lines[i])
        if fence:
            end = i + 1
            while end < len(lines) and lines[end].rstrip() != "```":
                end += 1
            if fence["lang"]:  # a block without a language is a diagram
                block = Block(fence["lang"], "\n".join(lines[i + 1 : end]), i + 2)
                if marker:
                    _apply(block, marker[0], f"{where}:{marker[1]}")
                    marker = None
                blocks.append(block)
            i = end + 1
            continue
        i += 1
    return blocks


def _apply(block: Block, tokens: str, where: str) -> None:
    for token in (t.strip() for t in re.split(r",(?![^()]*\))", tokens)):  # a reason may hold commas
        found = _TOKEN.match(token)
        if not found:
            if token.startswith("skip"):
                raise MarkerError(f"{where}: a skip needs its reason: <!-- doctest: skip (why) -->")
            raise MarkerError(f"{where}: unknown doctest marker {token!r}")
        if found["skip"]:
            block.skip = found["skip"].strip()
        elif found["exit"]:
            block.exit = int(found["exit"])
        elif token == "slow":
            block.slow = True
        elif token == "cad":
            block.cad = True
        elif token == "slicer":
            block.slicer = True
        elif found["file"]:
            block.file = found["file"]
        else:
            block.output, block.output_file = True, found["out"]


@dataclasses.dataclass
class Command:
    text: str
    line: int
    expected: str | None = None
    """The excerpt a transcript shows after the command, if any."""


def commands(block: Block) -> list[Command]:
    """The commands of a ``sh`` block (a line ending in a backslash goes on on the next line;
    comment lines are left out), with a transcript's excerpts."""
    lines = block.text.split("\n")
    transcript = any(line.startswith("$ ") for line in lines)
    out: list[Command] = []
    pending = ""
    start = block.line
    for n, line in enumerate(lines, block.line):
        if transcript and not pending and not line.startswith("$ "):
            if out:
                out[-1].expected = (out[-1].expected or "") + line + "\n"
            continue
        text = line[2:] if transcript and line.startswith("$ ") else line
        if not pending and (not text.strip() or text.lstrip().startswith("#")):
            continue
        if not pending:
            start = n
        if text.endswith("\\"):
            pending += text[:-1] + " "
            continue
        out.append(Command(pending + text, start))
        pending = ""
    return out


def excerpt_pattern(excerpt: str) -> re.Pattern[str]:
    """The lines of ``excerpt`` in order, one after another (see the module's docstring)."""
    parts = []
    for line in excerpt.rstrip("\n").split("\n"):
        if line.strip().lstrip("#").strip() == "...":
            parts.append(r"(?:[^\n]*\n)*?")
        else:
            parts.append(".*?".join(re.escape(p) for p in line.rstrip().split("...")) + r"[ \t]*\n")
    return re.compile("^" + "".join(parts), re.M)


def matches(excerpt: str, output: str) -> bool:
    text = "\n".join(line.rstrip() for line in output.split("\n"))
    return excerpt_pattern(excerpt).search(text if text.endswith("\n") else text + "\n") is not None


def script(blocks: list[Block], skipped: set[int]) -> str:
    """The python blocks as one script, each line on its line number in the Markdown file; the
    blocks whose first line is in ``skipped`` left out."""
    lines: list[str] = []
    for b in blocks:
        if b.lang != "python" or not b.runs or b.line in skipped:
            continue
        lines += [""] * (b.line - 1 - len(lines))
        lines += b.text.split("\n")
    return "\n".join(lines) + "\n"


def docs(root: Path) -> list[Path]:
    return [root / "README.md", *sorted((root / "docs").glob("*.md"))]
