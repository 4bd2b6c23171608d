"""The assembly guide PDF (reportlab platypus): cover, parameters, design-rule report, bill of
materials, cut and print lists, and the numbered steps of the chapter's tutorial with figures
rendered from the design. ``invariant`` output: the same inputs give the same bytes."""

from __future__ import annotations

import io

STEPS = [
    ("Cut the layers", "sheet",
     "Cut every flap-sheet file from {sheet_material} on the laser ({sheets} sheets, {pieces} "
     "pieces), one sheet at a time, all lines set to CUT except the green ENGRAVE layer. Check the "
     "100 mm reference line with a ruler: kerf compensation ({kerf:g} mm) assumes the cutter is "
     "calibrated. Keep the pieces in order: each is engraved P (piece) and L (loop)."),
    ("Sew the layers into a tube", "sewing",
     "Tie the line at stitch 1 of piece 1 and sew a running stitch through the guide holes in "
     "number order, back and forth through the sheet, one circumference per loop. Curve the "
     "layers to the tube diameter ({diameter:g} mm) so that each loop's ringed holes lie on the "
     "slots of the loop before, every 120 deg, and pass hole and slot together from the outside "
     "in. Join the next piece the same way. Tighten enough to hold the shape while the layers "
     "can still slide. Line: {line_m:.2f} m (guides/sewing-route.pdf, printed at 1:1)."),
    ("Trim the end flaps", "wrap",
     "Cut off the flaps that stand beyond the first and the last loop, so that each end of the "
     "tube is flat where it meets its termination."),
    ("Make the membranes", "membranes",
     "Cut the inner and outer blanks from {membrane_material} (laser/membranes.dxf, or by hand "
     "with the printed sizes). Close each into a tube with latex adhesive over the marked "
     "{overlap:g} mm overlap; the seal must be airtight, so overlap generously and let it cure."),
    ("Assemble the spine", "spine",
     "Either print spine-assembly.3mf pre-assembled on a two-material printer, or print "
     "{discs} discs and {ligaments} ligaments (on their side) and glue each ligament into its "
     "seats with superglue. The spine's rigid length is {rigid:.0f} mm ({discs} x "
     "{w:g} mm + 2 x {e:g} mm of end support in the terminations)."),
    ("Final assembly, from the inside out", "exploded",
     "Superglue the PVC hose into the vacuum termination's socket. Fix the spine to that "
     "termination only (superglue in the ligament seats). Slide the inner membrane over the spine "
     "and glue it to the termination with slow epoxy: a continuous dark band through the latex "
     "shows the seal. Slide the layers over the inner membrane and fix them with epoxy, keeping it "
     "out of the rest of the layers. Fix the outer membrane further down the termination, on its "
     "own seat. Then attach the other termination, from the centre outwards, with the same "
     "adhesive for each part."),
    ("Vacuum test", "link",
     "Apply vacuum to the hose: the link must stiffen; vent it and it must go flexible again. Bend "
     "it in all four directions to check that nothing binds. A leak is almost always an incomplete "
     "seal: add adhesive. Expected holding force at {pressure:g} kPa: {force:.0f} N."),
]


def _image(data: bytes, width_mm: float, max_height_mm: float):
    from PIL import Image as PILImage
    from reportlab.lib.units import mm
    from reportlab.platypus import Image

    w, h = PILImage.open(io.BytesIO(data)).size
    scale = min(width_mm / w, max_height_mm / h)
    return Image(io.BytesIO(data), width=w * scale * mm, height=h * scale * mm)


def _table(rows, widths_mm, header=True, font=7.5):
    from reportlab.lib import colors
    from reportlab.lib.styles import ParagraphStyle
    from reportlab.lib.units import mm
    from reportlab.platypus import Paragraph, Table, TableStyle

    style = ParagraphStyle("cell", fontName="Helvetica", fontSize=font, leading=font * 1.2)
    bold = ParagraphStyle("head", parent=style, fontName="Helvetica-Bold")
    data = [[Paragraph(str(c), bold if (header and i == 0) else style) for c in row]
            for i, row in enumerate(rows)]
    t = Table(data, colWidths=[w * mm for w in widths_mm], repeatRows=1 if header else 0)
    t.setStyle(TableStyle([
        ("GRID", (0, 0), (-1, -1), 0.25, colors.HexColor("#bbbbbb")),
        ("BACKGROUND", (0, 0), (-1, 0), colors.HexColor("#e8eef4") if header else colors.white),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5), ("BOTTOMPADDING", (0, 0), (-1, -1), 1.5),
    ]))
    return t


def _params_rows(design) -> list[list[str]]:
    from fabkit.params.document import _unit, iter_fields

    rows = [["parameter", "value", "unit"]]
    for dotted, info in iter_fields():
        value = design
        for part in dotted.split("."):
            value = getattr(value, part)
        unit = _unit(info)
        rows.append([dotted, "(derived)" if value is None else str(value),
                     "" if unit in ("1", "count") else unit])
    return rows


def key_figures(ctx, rows) -> list[list[str]]:
    d, design = ctx.derived, ctx.design
    filament = sum(r.quantity for r in rows if r.unit == "g")
    from shapely.geometry import Polygon

    from fabkit.generators.laser import membrane_blanks
    from fabkit.geometry.contour import polyline_points
    from fabkit.geometry.flap_pattern import pattern_pieces

    mylar_area = sum(Polygon(polyline_points(p.outline())).area
                     for p in pattern_pieces(design, d))
    mylar_g = mylar_area * design.flaps.sheet_thickness * 1e-3 * design.materials.sheet.density
    latex_g = sum(b.width * b.height for b in membrane_blanks(design, d)) * \
        design.membranes.thickness * 1e-3 * design.materials.membrane.density
    return [
        ["length range", f"{d.length_min_mm:.0f} - {d.length_max_mm:.0f} mm"],
        ["maximum bending angle", f"{d.bend_angle_max_deg:.0f} deg"],
        ["holding force", f"{d.friction_force_n:.0f} N at {design.jamming.pressure:g} kPa "
                          f"({d.overlap_layers} layers in contact)"],
        ["tube diameter", f"{design.flaps.diameter:g} mm, {design.flaps.turns} loops, "
                          f"{d.pieces} cut pieces"],
        ["mass", f"{filament + mylar_g + latex_g:.0f} g (printed {filament:.0f} g, layers "
                 f"{mylar_g:.0f} g, membranes {latex_g:.0f} g)"],
    ]


def assembly_guide_pdf(ctx, rows, figures: dict[str, bytes], metadata: dict[str, str]) -> bytes:
    from reportlab.lib.pagesizes import A4, letter
    from reportlab.lib.styles import getSampleStyleSheet
    from reportlab.lib.units import mm
    from reportlab.platypus import PageBreak, Paragraph, SimpleDocTemplate, Spacer

    design, d, report = ctx.design, ctx.derived, ctx.report
    page = A4 if design.documents.paper == "A4" else letter
    width_mm = page[0] / mm - 36
    buf = io.BytesIO()
    title = f"fabkit assembly guide: {design.meta.name}"
    doc = SimpleDocTemplate(buf, pagesize=page, invariant=1, title=title, author="fabkit",
                            creator=f"fabkit {metadata.get('fabkit_version', '')}",
                            subject=f"parameters sha256 {metadata.get('params_sha256', '')}",
                            leftMargin=18 * mm, rightMargin=18 * mm, topMargin=16 * mm,
                            bottomMargin=16 * mm)
    styles = getSampleStyleSheet()
    h1, h2, body = styles["Title"], styles["Heading2"], styles["BodyText"]
    story = [Paragraph(title, h1), Paragraph(design.meta.description or "", body),
             Spacer(1, 4 * mm), _image(figures["link"], width_mm, 130),
             _table(key_figures(ctx, rows), [55, width_mm - 55], header=False, font=9),
             Spacer(1, 3 * mm),
             Paragraph(f"Design-rule check: {'passed' if report.ok else 'FAILED'} "
                       f"({report.counts()['passed']} passed, {report.counts()['errors']} errors,"
                       f" {report.counts()['warnings']} warnings). fabkit "
                       f"{metadata.get('fabkit_version', '')}, parameters sha256 "
                       f"{metadata.get('params_sha256', '')[:16]}...", body),
             PageBreak()]

    story += [Paragraph("Bill of materials", h2),
              _table([["item", "quantity", "unit", "notes"]] +
                     [[r.item, r.quantity_text(), r.unit, r.notes] for r in rows],
                     [55, 18, 14, width_mm - 87])]
    from fabkit.outputs import shared

    sheets = shared.placed_pieces(ctx)
    cut = [["file", "material", "count", "notes"]]
    for stem, pieces in zip(shared.sheet_stems("flap-sheet", len(sheets)), sheets, strict=True):
        cut.append([f"laser/{stem}.dxf", design.materials.sheet.name, "1",
                    "pieces " + ", ".join(f"P{p.number}" for p in pieces)])
    stems = shared.sheet_stems("membranes", len(shared.membrane_sheets(ctx)))
    for stem in stems:
        cut.append([f"laser/{stem}.dxf", design.materials.membrane.name, "1",
                    "inner and outer membrane blanks" if len(stems) == 1 else "a membrane blank"])
    story += [Paragraph("Cut list", h2), _table(cut, [50, 50, 14, width_mm - 114])]
    prints = [["file", "material", "count", "print orientation"]]
    for p in ctx.cache.get("print-report", {}).get("parts", []):
        prints.append([f"print/{p['name']}.3mf", p["material"], str(p["count"]), p["orientation"]])
    prints.append(["print/spine-assembly.3mf", f"{design.materials.rigid.name} + "
                   f"{design.materials.flexible.name}", "1",
                   "standing; instead of the discs and ligaments, on a two-material printer"])
    story += [Paragraph("Print list", h2), _table(prints, [55, 40, 14, width_mm - 109]),
              PageBreak()]

    values = {
        "sheet_material": design.materials.sheet.name, "sheets": len(sheets), "pieces": d.pieces,
        "kerf": design.laser.kerf, "diameter": design.flaps.diameter,
        "line_m": next((r.quantity for r in rows if r.unit == "m"), 0.0),
        "membrane_material": design.materials.membrane.name,
        "overlap": design.membranes.glue_overlap, "discs": design.spine.segment_count,
        "ligaments": design.spine.ligaments_per_gap * (design.spine.segment_count + 1),
        "rigid": d.rigid_total_mm, "w": design.spine.segment_height, "e": design.spine.end_support,
        "pressure": design.jamming.pressure, "force": d.friction_force_n,
    }
    for n, (name, figure, text) in enumerate(STEPS, start=1):
        story += [Paragraph(f"Step {n}: {name}", h2), Paragraph(text.format(**values), body),
                  Spacer(1, 2 * mm), _image(figures[figure], width_mm, 105 if n % 2 else 110)]
        if n % 2 == 0:
            story.append(PageBreak())
    story += [PageBreak(), Paragraph("Design-rule report", h2),
              _table([["code", "rule", "result", "comparison"]] +
                     [[f.code, f.name, "ok" if f.passed else f.severity.value.upper(), f.message]
                      for f in report.findings], [14, 38, 14, width_mm - 66], font=7),
              PageBreak(), Paragraph("Parameters", h2),
              _table(_params_rows(design), [60, 40, 20], font=7)]
    doc.build(story)
    return buf.getvalue()

