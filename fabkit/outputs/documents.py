"""Documents: PNG previews of every part and sheet, bom.csv and the assembly guide PDF.

Figures are rendered from the design's own geometry (the CAD parts, the nested sheets, the 3D wrap
of the flap pattern), never stock images.
"""

from __future__ import annotations

import math

import numpy as np

from fabkit.bundle import BuildContext, Product, output
from fabkit.outputs import shared
from fabkit.outputs.laser import provenance
from fabkit.outputs.printing import print_report

LAYER_GREY = "#9aa4ad"
MEMBRANE = "#3c3c3c"


def _tube(r_in: float, r_out: float, z0: float, z1: float, start: float = 0.0,
          sweep: float = 2 * math.pi, n: int = 72) -> tuple[np.ndarray, np.ndarray]:
    """A (partial) thick-walled tube as a triangle mesh, mm."""
    a = start + np.linspace(0, sweep, n + 1)
    rings = [np.column_stack([r * np.cos(a), r * np.sin(a), np.full_like(a, z)])
             for r, z in ((r_out, z0), (r_out, z1), (r_in, z1), (r_in, z0))]
    v = np.concatenate(rings)
    m = n + 1
    faces = []
    for ring in range(4):
        nxt = (ring + 1) % 4
        for k in range(n):
            a0, a1 = ring * m + k, ring * m + k + 1
            b0, b1 = nxt * m + k, nxt * m + k + 1
            faces += [(a0, b0, b1), (a0, b1, a1)]
    return v, np.array(faces)


def _placed_terminations(ctx: BuildContext):
    """Both terminations as meshes placed on the spine assembly (assembly frame, mm)."""
    t, s = ctx.design.terminations, ctx.design.spine
    parts = {p.name: p for p in shared.parts(ctx)}
    layout_end = ctx.derived.spine_length_neutral_mm - s.end_support  # distal support face
    prox = shared.mesh(ctx, "termination-proximal", parts["termination-proximal"].solid)
    dist = shared.mesh(ctx, "termination-distal", parts["termination-distal"].solid)
    pv = prox.vertices + np.array([0, 0, s.end_support - t.length])
    dv = dist.vertices * np.array([1, -1, -1]) + np.array([0, 0, layout_end + t.length])
    return [(pv, prox.faces, shared.COLOURS["rigid"]),
            (dv, dist.faces[:, ::-1], shared.COLOURS["rigid"])]


def link_render(ctx: BuildContext) -> bytes:
    """The assembled link, cut away: terminations, spine, and half of the layer tube."""
    from fabkit.exporters.plot import meshes_png

    f, d, s = ctx.design.flaps, ctx.derived, ctx.design.spine
    meshes = _placed_terminations(ctx)
    for b in shared.assembly(ctx).bodies:
        if b.name.startswith("end-support"):
            continue
        m = shared.mesh(ctx, f"asm:{b.name}", b.solid)
        meshes.append((m.vertices, m.faces, shared.COLOURS[b.material]))
    z0 = s.end_support
    z1 = d.spine_length_neutral_mm - s.end_support
    v, fc = _tube(d.layer_inner_radius_mm, d.layer_outer_radius_mm, z0, z1,
                  start=math.radians(60), sweep=math.radians(180))
    meshes.append((v, fc, LAYER_GREY))
    return meshes_png(meshes, f"{ctx.design.meta.name}: the assembled link (layers cut away)",
                      elevation=10, azimuth=-30, max_faces=120000)


def exploded_termination(ctx: BuildContext) -> bytes:
    """The termination stack from the inside out, pulled apart along the axis."""
    from fabkit.exporters.plot import meshes_png
    d, t = ctx.derived, ctx.design.terminations
    lay = d.termination
    term = shared.mesh(ctx, "termination-proximal",
                       {p.name: p for p in shared.parts(ctx)}["termination-proximal"].solid)
    tm = ctx.design.membranes.thickness * 4  # drawn thicker to be seen
    seat_z = lay.outer_seat_top
    gap, height = 32.0, 20.0
    stack = [
        ("inner membrane", lay.inner_seat_radius, lay.inner_seat_radius + tm, MEMBRANE, 1),
        ("layers", lay.inner_seat_radius + tm, lay.outer_seat_radius, LAYER_GREY, 2),
        ("outer membrane", lay.outer_seat_radius, lay.outer_seat_radius + tm, MEMBRANE, 3),
    ]
    meshes = [(term.vertices, term.faces, shared.COLOURS["rigid"])]
    labels = [((lay.flange_radius + 5, 0, 5), "termination")]
    for name, r0, r1, colour, k in stack:
        z0 = seat_z - (t.seat_length if name == "outer membrane" else 0) + k * gap
        v, fc = _tube(r0, r1, z0, z0 + height, start=math.radians(90), sweep=math.radians(270))
        meshes.append((v, fc, colour))
        labels.append(((r1 + 4, 0, z0 + height / 2), f"{k}. {name}"))
    return meshes_png(meshes, "final assembly from the inside out (exploded)", elevation=12,
                      azimuth=-40, labels=labels)


def spine_detail(ctx: BuildContext) -> bytes:
    """Two gaps of the spine: the proximal end support, two discs and their beam pairs."""
    from fabkit.exporters.plot import meshes_png

    s = ctx.design.spine
    keep = {"end-support-proximal", "disc-01", "disc-02"} | {
        f"ligament-{k + 1:02d}" for k in range(2 * s.ligaments_per_gap)}
    meshes = [(m.vertices, m.faces, shared.COLOURS[b.material])
              for b in shared.assembly(ctx).bodies if b.name in keep
              for m in [shared.mesh(ctx, f"asm:{b.name}", b.solid)]]
    return meshes_png(meshes, "two gaps: discs, seats and beam pairs", elevation=8,
                      azimuth=-75, max_faces=200000)


def wrap_render(ctx: BuildContext) -> bytes:
    """The first cut piece wrapped onto the tube, from the geometry model's 3D wrap."""
    from fabkit.exporters.plot import lines3d_png
    from fabkit.geometry.contour import polyline_points
    from fabkit.geometry.flap_pattern import pattern_pieces

    pieces = pattern_pieces(ctx.design, ctx.derived)
    lines = []
    for p, colour in zip(range(min(2, len(pieces))), ("#c03030", "#3050c0"), strict=False):
        pts = polyline_points(pieces[p].outline(), max_step_deg=0.2)
        lines.append((pieces[p].wrap(pts, piece=p), colour))
    return lines3d_png(lines, "pieces 1 and 2 wrapped onto the tube (3D model)")


def previews(ctx: BuildContext) -> list[Product]:
    from fabkit.exporters.plot import drawing_png, meshes_png

    out = []
    for kind, sheets in (("flap-sheet", shared.flap_sheets(ctx)),
                         ("membranes", shared.membrane_sheets(ctx))):
        for stem, sheet in zip(shared.sheet_stems(kind, len(sheets)), sheets, strict=True):
            out.append(Product("preview", f"previews/{stem}.png", drawing_png(sheet)))
    out.append(Product("preview", "previews/sewing-route.png",
                       drawing_png(shared.sewing(ctx).drawing, dpi=100)))
    for part in shared.parts(ctx):
        m = shared.mesh(ctx, part.name, part.solid)
        out.append(Product("preview", f"previews/{part.name}.png", meshes_png(
            [(m.vertices, m.faces, shared.COLOURS[part.material])], part.name,
            elevation=25 if part.name.startswith("spine") else -25)))
    bodies = [(shared.mesh(ctx, f"asm:{b.name}", b.solid), b.material)
              for b in shared.assembly(ctx).bodies]
    out.append(Product("preview", "previews/spine-assembly.png", meshes_png(
        [(m.vertices, m.faces, shared.COLOURS[k]) for m, k in bodies], "spine assembly",
        elevation=12)))
    out.append(Product("preview", "previews/link.png", ctx.memo("link-render",
                                                                lambda: link_render(ctx))))
    return out


def bom_rows(ctx: BuildContext):
    from fabkit.generators.bom import bill_of_materials
    from fabkit.generators.laser import membrane_blanks

    report = print_report(ctx)
    blanks = membrane_blanks(ctx.design, ctx.derived)
    counts = {p["name"]: p["count"] for p in report["parts"]}
    return bill_of_materials(
        ctx.design, sheets=len(shared.flap_sheets(ctx)),
        latex_area_mm2=sum(b.width * b.height for b in blanks),
        latex_sheet_mm=(sum(b.width for b in blanks) + ctx.design.laser.spacing,
                        max(b.height for b in blanks)),
        filament_g=report["filament_mass_g"], line_mm=shared.sewing(ctx).route.line_mm,
        part_counts=counts)


@output("documents", "docs")
def documents(ctx: BuildContext) -> list[Product]:
    from fabkit.exporters.guide import assembly_guide_pdf
    from fabkit.generators.bom import bom_csv

    ctx.progress("bill of materials")
    rows = bom_rows(ctx)
    ctx.progress("previews")
    products = previews(ctx)
    ctx.progress("figures and assembly guide")
    figures = {
        "link": ctx.memo("link-render", lambda: link_render(ctx)),
        "sheet": next(p.data for p in products if p.path.endswith("flap-sheet-01.png")),
        "sewing": next(p.data for p in products if p.path.endswith("sewing-route.png")),
        "wrap": wrap_render(ctx),
        "membranes": next(p.data for p in products if "previews/membranes" in p.path),
        "spine": spine_detail(ctx),
        "exploded": exploded_termination(ctx),
    }
    pdf = assembly_guide_pdf(ctx, rows, figures, provenance(ctx))
    return [*products, Product("bom", "bom.csv", bom_csv(rows)),
            Product("assembly-guide", "assembly-guide.pdf", pdf)]
