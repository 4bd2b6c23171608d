"""Schematic: the neutral artefact of a labelled 2D figure (the assembly guide's step figures).

A schematic is a row of panels side by side, each with its own view (``xlim``, ``ylim``, in the
drawing's units, mm for the step figures) drawn at equal scale on both axes or stretched to the
panel (``equal``). What a panel holds is in those units; line widths, dashes and text sizes are in
points (1/72 in) whatever the scale, so that a label reads at its size on the page. Nothing here
knows about PDF: :func:`fabkit.exporters.pdf.schematic_drawing` lays a schematic out as vector
graphics whose text stays text.
"""

from __future__ import annotations

from dataclasses import dataclass, field

INK = "#202020"


@dataclass(frozen=True)
class Style:
    stroke: str | None = INK  # None: no outline
    fill: str | None = None  # None: not filled
    width: float = 1.0  # pt
    dash: tuple[float, ...] = ()  # pt, on and off
    opacity: float = 1.0  # of the fill


@dataclass(frozen=True)
class Poly:
    """A polyline, or a polygon when ``closed``."""

    points: tuple[tuple[float, float], ...]
    style: Style = Style()
    closed: bool = True


@dataclass(frozen=True)
class Disc:
    centre: tuple[float, float]
    radius: float
    style: Style = Style()


@dataclass(frozen=True)
class Arrow:
    """A line from ``start`` to ``end`` with a head at ``end`` (and at ``start`` when ``both``),
    bowed by ``bend`` (the control point off the chord's middle, as a fraction of the chord,
    to the left of the direction of travel: matplotlib's ``arc3`` connection)."""

    start: tuple[float, float]
    end: tuple[float, float]
    both: bool = False
    bend: float = 0.0
    width: float = 0.8  # pt
    colour: str = INK


@dataclass(frozen=True)
class Label:
    """Text, one line per ``\\n``, its block anchored at ``at`` by ``ha`` (left, center, right)
    and ``va`` (bottom, center, top); ``at`` is in the panel's units, or in fractions of the
    panel (0..1) when ``in_panel``."""

    at: tuple[float, float]
    text: str
    size: float = 9.0  # pt
    ha: str = "left"
    va: str = "bottom"
    rotation: float = 0.0  # degrees, anticlockwise
    in_panel: bool = False
    colour: str = INK


@dataclass(frozen=True)
class Callout:
    """A label with an arrow to ``target``, from the edge of the label's block (matplotlib's
    ``annotate``)."""

    label: Label
    target: tuple[float, float]
    width: float = 0.8  # pt


Item = Poly | Disc | Arrow | Label | Callout


@dataclass
class Panel:
    xlim: tuple[float, float]
    ylim: tuple[float, float]
    equal: bool = True  # one scale for x and y
    share: float = 1.0  # of the schematic's width, relative to the other panels
    items: list[Item] = field(default_factory=list)

    def add(self, *items: Item) -> None:
        self.items.extend(items)

    def rectangle(self, x: float, y: float, w: float, h: float, style: Style = Style()) -> None:
        self.add(Poly(((x, y), (x + w, y), (x + w, y + h), (x, y + h)), style))

    def line(self, xs: tuple[float, float], ys: tuple[float, float], style: Style = Style()) -> None:
        self.add(Poly(tuple(zip(xs, ys, strict=True)), style, closed=False))

    def callout(self, target: tuple[float, float], text: str, at: tuple[float, float]) -> None:
        """A label at ``at`` with an arrow from it to ``target``."""
        self.add(Callout(Label(at, text), target))


@dataclass
class Schematic:
    title: str
    panels: list[Panel]
    size_in: tuple[float, float] = (7.0, 4.6)

    @property
    def labels(self) -> list[str]:
        return [
            i.text if isinstance(i, Label) else i.label.text
            for p in self.panels
            for i in p.items
            if isinstance(i, Label | Callout)
        ]
