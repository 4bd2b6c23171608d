"""Document: the neutral artefact of a printed guide (headings, paragraphs, tables, figures, page
breaks). The PDF exporter lays it out on the page; nothing here knows about PDF."""

from __future__ import annotations

from dataclasses import dataclass, field

from fabkit.generators.schematic import Schematic


@dataclass(frozen=True)
class Heading:
    text: str
    level: int = 2  # 1: the title


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Table:
    rows: list[list[str]]
    widths_mm: list[float | None]  # None: the rest of the text width
    header: bool = True
    font_size: float = 7.5


@dataclass(frozen=True)
class Figure:
    picture: bytes | Schematic  # PNG bytes, or a schematic drawn as vector graphics
    max_height_mm: float = 110.0


@dataclass(frozen=True)
class Space:
    height_mm: float


@dataclass(frozen=True)
class PageBreak:
    pass


Block = Heading | Paragraph | Table | Figure | Space | PageBreak


@dataclass
class Document:
    title: str
    paper: str  # "A4" or "Letter"
    metadata: dict[str, str] = field(default_factory=dict)
    blocks: list[Block] = field(default_factory=list)

    def add(self, *blocks: Block) -> None:
        self.blocks.extend(blocks)
