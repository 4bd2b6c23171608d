"""Laser outputs: flap-pattern sheets and membrane blanks (DXF + SVG) and the sewing-route guide
(SVG + PDF)."""

from __future__ import annotations

from fabkit.version import __version__
from fabkit.bundle import BuildContext, Product, output


def provenance(ctx: BuildContext, **extra: str) -> dict[str, str]:
    return {"fabkit_version": __version__, "design": ctx.design.meta.name,
            "params_sha256": ctx.params_sha256, **extra}


def _drawing_files(role: str, stems: list[str], drawings) -> list[Product]:
    """Each laser sheet as DXF (for the cutter) and SVG (to look at)."""
    from fabkit.exporters.dxf import dxf_bytes
    from fabkit.exporters.svg import svg_bytes

    products = []
    for stem, drawing in zip(stems, drawings, strict=True):
        products += [Product(role, f"laser/{stem}.dxf", dxf_bytes(drawing)),
                     Product(role, f"laser/{stem}.svg", svg_bytes(drawing))]
    return products


@output("flap-sheets", "laser")
def flap_sheet_files(ctx: BuildContext) -> list[Product]:
    from fabkit.outputs import shared

    drawings = shared.flap_sheets(ctx)
    for n, drawing in enumerate(drawings, start=1):
        drawing.metadata["sheet"] = str(n)
    ctx.progress(f"{len(drawings)} flap sheets")
    return _drawing_files("flap-sheet", shared.sheet_stems("flap-sheet", len(drawings)), drawings)


@output("membranes", "laser")
def membrane_files(ctx: BuildContext) -> list[Product]:
    from fabkit.outputs import shared

    drawings = shared.membrane_sheets(ctx)
    return _drawing_files("membrane", shared.sheet_stems("membranes", len(drawings)), drawings)


@output("sewing-route", "laser")
def sewing_route_files(ctx: BuildContext) -> list[Product]:
    from fabkit.exporters.pdf import sewing_guide_pdf
    from fabkit.exporters.svg import svg_bytes
    from fabkit.outputs import shared

    guide = shared.sewing(ctx)
    title = f"fabkit sewing route: {ctx.design.meta.name}"
    return [Product("sewing-route", "guides/sewing-route.svg", svg_bytes(guide.drawing)),
            Product("sewing-route", "guides/sewing-route.pdf",
                    sewing_guide_pdf(guide, ctx.design.documents.paper, provenance(ctx), title))]
