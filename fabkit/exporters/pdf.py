"""PDF exporters (reportlab): drawings at 1:1 tiled over A4 or Letter pages with alignment marks
and a 100 mm scale bar, and the sewing-route guide. ``invariant`` output: the same parameters give
the same bytes."""

from __future__ import annotations

import io
import math

from fabkit.generators.document import Document, Figure, Heading, PageBreak, Paragraph, Space, Table
from fabkit.generators.drawing import Circle, Drawing2D, Line, Polyline, Text, entity_points

MM = 72.0 / 25.4  # points per millimetre
PAGE_MARGIN = 10.0
HEADER = 12.0
FOOTER = 16.0
TILE_OVERLAP = 10.0
PAPER = {"A4": (210.0, 297.0), "Letter": (215.9, 279.4)}


def _canvas(buf, paper: str, metadata: dict[str, str], title: str):
    from reportlab.pdfgen import canvas

    w, h = PAPER[paper]
    c = canvas.Canvas(buf, pagesize=(w * MM, h * MM), invariant=1, pageCompression=1)
    c.setTitle(title)
    c.setAuthor("fabkit")
    c.setCreator(f"fabkit {metadata.get('fabkit_version', '')}".strip())
    c.setSubject(
        f"design {metadata.get('design', '')}, parameters sha256 {metadata.get('params_sha256', '')}"
    )
    c.setKeywords(" ".join(f"{k}={v}" for k, v in sorted(metadata.items())))
    return c


def _hex(rgb: str):
    from reportlab.lib.colors import HexColor

    return HexColor(rgb)


def draw_entities(c, drawing: Drawing2D) -> None:
    """Draw every entity in drawing millimetres (the caller has set up the transform)."""
    for e in drawing.entities:
        layer = e.layer
        c.setStrokeColor(_hex(layer.rgb))
        c.setFillColor(_hex(layer.rgb))
        c.setLineWidth(layer.width)
        c.setDash(list(layer.dash) if layer.dash else [])
        if isinstance(e, Circle):
            c.circle(e.centre[0], e.centre[1], e.radius, stroke=1, fill=0)
        elif isinstance(e, Polyline):
            pts = entity_points(e)
            path = c.beginPath()
            path.moveTo(*pts[0])
            for p in pts[1:]:
                path.lineTo(*p)
            if e.closed:
                path.close()
            c.drawPath(path, stroke=1, fill=0)
        elif isinstance(e, Line):
            c.line(*e.start, *e.end)
        elif isinstance(e, Text):
            c.saveState()
            c.translate(*e.position)
            c.rotate(e.rotation)
            c.setFont("Helvetica", e.height * 1.4)
            if e.centred:
                c.drawCentredString(0, -e.height * 0.5, e.text)
            else:
                c.drawString(0, 0, e.text)
            c.restoreState()
    c.setDash([])


def scale_bar(c, x: float, y: float) -> None:
    """A 100 mm scale bar at (x, y) mm on the page, ticks every 10 mm."""
    c.setStrokeColorRGB(0, 0, 0)
    c.setFillColorRGB(0, 0, 0)
    c.setLineWidth(0.6)
    c.line(x * MM, y * MM, (x + 100) * MM, y * MM)
    for k in range(11):
        tick = 3.0 if k in (0, 5, 10) else 1.5
        c.line((x + 10 * k) * MM, y * MM, (x + 10 * k) * MM, (y + tick) * MM)
    c.setFont("Helvetica", 7)
    c.drawString((x + 102) * MM, (y - 1) * MM, "100 mm: measure this bar; print at 100 % (no 'fit to page')")


def _mark(c, x: float, y: float) -> None:
    """An alignment cross-hair at drawing coordinates (x, y)."""
    c.setStrokeColorRGB(0, 0, 0)
    c.setLineWidth(0.3)
    c.setDash([])
    c.line(x - 4, y, x + 4, y)
    c.line(x, y - 4, x, y + 4)
    c.circle(x, y, 2, stroke=1, fill=0)


def tiles(width: float, height: float, paper: str) -> tuple[list[tuple[float, float]], float, float, bool]:
    """Tile origins (drawing mm) covering width x height, the tile size, and the orientation."""
    best = None
    for landscape in (False, True):
        pw, ph = PAPER[paper][::-1] if landscape else PAPER[paper]
        tw, th = pw - 2 * PAGE_MARGIN, ph - 2 * PAGE_MARGIN - HEADER - FOOTER
        nx = max(1, math.ceil((width - TILE_OVERLAP) / (tw - TILE_OVERLAP)))
        ny = max(1, math.ceil((height - TILE_OVERLAP) / (th - TILE_OVERLAP)))
        key = (nx * ny, nx * ny * tw * th)  # fewest pages, then least paper
        if best is None or key < best[0]:
            best = (key, nx, ny, tw, th, landscape)
    assert best is not None  # the loop above ran at least once
    _, nx, ny, tw, th, landscape = best
    origins = [
        (i * (tw - TILE_OVERLAP), j * (th - TILE_OVERLAP)) for j in reversed(range(ny)) for i in range(nx)
    ]
    return origins, tw, th, landscape


def tiled_pages(c, drawing: Drawing2D, paper: str, heading: str) -> int:
    """Draw ``drawing`` at 1:1 over as many pages as it needs; returns the number of pages."""
    origins, tw, th, landscape = tiles(drawing.width, drawing.height, paper)
    pw, ph = PAPER[paper][::-1] if landscape else PAPER[paper]
    xs = sorted({o[0] for o in origins})
    ys = sorted({o[1] for o in origins})
    marks = [
        (x + TILE_OVERLAP / 2, y + TILE_OVERLAP / 2)
        for x in xs[1:]
        for y in [*ys, ys[-1] + th - TILE_OVERLAP]
    ] + [
        (x + TILE_OVERLAP / 2, y + TILE_OVERLAP / 2)
        for y in ys[1:]
        for x in [*xs, xs[-1] + tw - TILE_OVERLAP]
    ]
    for n, (ox, oy) in enumerate(origins, start=1):
        c.setPageSize((pw * MM, ph * MM))
        c.setFont("Helvetica-Bold", 9)
        c.setFillColorRGB(0, 0, 0)
        col, row = xs.index(ox) + 1, len(ys) - ys.index(oy)
        c.drawString(
            PAGE_MARGIN * MM,
            (ph - PAGE_MARGIN - 5) * MM,
            f"{heading}: tile {n} of {len(origins)} (row {row}, column {col}); "
            "overlap the cross-hairs of neighbouring tiles",
        )
        x0, y0 = PAGE_MARGIN, PAGE_MARGIN + FOOTER
        c.saveState()
        c.setLineWidth(0.2)
        c.setStrokeColorRGB(0.7, 0.7, 0.7)
        c.rect(x0 * MM, y0 * MM, tw * MM, th * MM)
        clip = c.beginPath()
        clip.rect(x0 * MM, y0 * MM, tw * MM, th * MM)
        c.clipPath(clip, stroke=0, fill=0)
        c.translate((x0 - ox) * MM, (y0 - oy) * MM)
        c.scale(MM, MM)
        draw_entities(c, drawing)
        for mx, my in marks:
            _mark(c, mx, my)
        c.restoreState()
        scale_bar(c, PAGE_MARGIN, PAGE_MARGIN + 5)
        c.showPage()
    return len(origins)


def fit_drawing(c, drawing: Drawing2D, x: float, y: float, w: float, h: float) -> float:
    """Draw ``drawing`` scaled to fit the box (page mm); returns the scale used."""
    scale = min(w / drawing.width, h / drawing.height)
    c.saveState()
    c.translate(x * MM, y * MM)
    c.scale(scale * MM, scale * MM)
    draw_entities(c, drawing)
    c.restoreState()
    return scale


def wrap_text(text: str, width: int = 100) -> list[str]:
    import textwrap

    return textwrap.wrap(text, width) or [""]


def sewing_guide_pdf(guide, paper: str, metadata: dict[str, str], title: str) -> bytes:
    buf = io.BytesIO()
    c = _canvas(buf, paper, metadata, title)
    pw, ph = PAPER[paper]
    c.setFont("Helvetica-Bold", 14)
    c.drawString(PAGE_MARGIN * MM, (ph - PAGE_MARGIN - 8) * MM, title)
    y = ph - PAGE_MARGIN - 18
    c.setFont("Helvetica", 9)
    for note in guide.notes:
        for line in wrap_text(note, 105):
            c.drawString(PAGE_MARGIN * MM, y * MM, line)
            y -= 4.5
        y -= 1.5
    pieces = list(guide.pieces) or [guide.drawing]
    c.setFont("Helvetica-Oblique", 8)
    c.drawString(
        PAGE_MARGIN * MM,
        (y - 2) * MM,
        f"Overview of the {len(pieces)} pieces (not to scale); each piece at 1:1 on the tiles that follow.",
    )
    fit_drawing(
        c,
        guide.drawing,
        PAGE_MARGIN,
        PAGE_MARGIN + FOOTER,
        pw - 2 * PAGE_MARGIN,
        y - 8 - PAGE_MARGIN - FOOTER,
    )
    scale_bar(c, PAGE_MARGIN, PAGE_MARGIN + 5)
    c.showPage()
    for k, piece in enumerate(pieces, start=1):
        tiled_pages(c, piece, paper, f"Sewing route, piece {k} of {len(pieces)}, 1:1")
    c.save()
    return buf.getvalue()


def page_count_for(drawing: Drawing2D, paper: str) -> int:
    return len(tiles(drawing.width, drawing.height, paper)[0])


def _figure(data: bytes, width_mm: float, max_height_mm: float):
    """A picture as large as ``width_mm`` allows (at most ``max_height_mm`` tall): PNG as an image,
    SVG (the step figures) as vector graphics whose text stays text (svglib)."""
    from PIL import Image as PILImage
    from reportlab.lib.units import mm
    from reportlab.platypus import Image

    if data.lstrip()[:5] in (b"<?xml", b"<svg "):
        from svglib.svglib import svg2rlg

        drawing = svg2rlg(io.BytesIO(data))
        if drawing is None:
            raise ValueError("a figure's SVG could not be read")
        scale = min(width_mm * mm / drawing.width, max_height_mm * mm / drawing.height)
        drawing.scale(scale, scale)
        drawing.width, drawing.height = drawing.width * scale, drawing.height * scale
        drawing.hAlign = "CENTER"
        return drawing

    w, h = PILImage.open(io.BytesIO(data)).size
    scale = min(width_mm / w, max_height_mm / h)
    return Image(io.BytesIO(data), width=w * scale * mm, height=h * scale * mm)


def _table(rows: list[list[str]], widths_mm: list[float], header: bool, font: float):
    from reportlab.lib import colors
    from reportlab.lib.styles import ParagraphStyle
    from reportlab.lib.units import mm
    from reportlab.platypus import Paragraph, Table, TableStyle

    style = ParagraphStyle("cell", fontName="Helvetica", fontSize=font, leading=font * 1.2)
    bold = ParagraphStyle("head", parent=style, fontName="Helvetica-Bold")
    data = [
        [Paragraph(str(c), bold if (header and i == 0) else style) for c in row] for i, row in enumerate(rows)
    ]
    t = Table(data, colWidths=[w * mm for w in widths_mm], repeatRows=1 if header else 0)
    t.setStyle(
        TableStyle(
            [
                ("GRID", (0, 0), (-1, -1), 0.25, colors.HexColor("#bbbbbb")),
                ("BACKGROUND", (0, 0), (-1, 0), colors.HexColor("#e8eef4") if header else colors.white),
                ("VALIGN", (0, 0), (-1, -1), "TOP"),
                ("TOPPADDING", (0, 0), (-1, -1), 1.5),
                ("BOTTOMPADDING", (0, 0), (-1, -1), 1.5),
            ]
        )
    )
    return t


def document_pdf(doc: Document) -> bytes:
    """A :class:`~fabkit.generators.document.Document` laid out on its paper (reportlab
    platypus), 18 mm side margins; the same document gives the same bytes."""
    from reportlab.lib.pagesizes import A4, letter
    from reportlab.lib.styles import getSampleStyleSheet
    from reportlab.lib.units import mm
    from reportlab.platypus import PageBreak as RLPageBreak
    from reportlab.platypus import Paragraph as RLParagraph
    from reportlab.platypus import SimpleDocTemplate, Spacer

    page = A4 if doc.paper == "A4" else letter
    width_mm = page[0] / mm - 36
    buf = io.BytesIO()
    meta = doc.metadata
    template = SimpleDocTemplate(
        buf,
        pagesize=page,
        invariant=1,
        title=doc.title,
        author="fabkit",
        creator=f"fabkit {meta.get('fabkit_version', '')}",
        subject=f"parameters sha256 {meta.get('params_sha256', '')}",
        leftMargin=18 * mm,
        rightMargin=18 * mm,
        topMargin=16 * mm,
        bottomMargin=16 * mm,
    )
    styles = getSampleStyleSheet()
    story: list = []
    for block in doc.blocks:
        if isinstance(block, Heading):
            story.append(
                RLParagraph(block.text, styles["Title" if block.level == 1 else f"Heading{block.level}"])
            )
        elif isinstance(block, Paragraph):
            story.append(RLParagraph(block.text, styles["BodyText"]))
        elif isinstance(block, Table):
            fixed = sum(w for w in block.widths_mm if w is not None)
            widths = [width_mm - fixed if w is None else w for w in block.widths_mm]
            story.append(_table(block.rows, widths, block.header, block.font_size))
        elif isinstance(block, Figure):
            story.append(_figure(block.png, width_mm, block.max_height_mm))
        elif isinstance(block, Space):
            story.append(Spacer(1, block.height_mm * mm))
        elif isinstance(block, PageBreak):
            story.append(RLPageBreak())
    template.build(story)
    return buf.getvalue()
