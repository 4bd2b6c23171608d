"""Laser outputs: flap-pattern sheets and membrane blanks (DXF + SVG) and the sewing-route guide
(SVG + PDF)."""

from __future__ import annotations

from fabkit import __version__
from fabkit.bundle import BuildContext, Product, output


def provenance(ctx: BuildContext, **extra: str) -> dict[str, str]:
    return {"fabkit_version": __version__, "design": ctx.design.meta.name,
            "params_sha256": ctx.params_sha256, **extra}


@output("flap-sheets", "laser")
def flap_sheet_files(ctx: BuildContext) -> list[Product]:
    from fabkit.exporters.dxf import dxf_bytes
    from fabkit.exporters.svg import svg_bytes
    from fabkit.outputs import shared

    products = []
    for n, drawing in enumerate(shared.flap_sheets(ctx), start=1):
        drawing.metadata["sheet"] = str(n)
        ctx.progress(f"flap sheet {n}")
        products += [Product("flap-sheet", f"laser/flap-sheet-{n:02d}.dxf", dxf_bytes(drawing)),
                     Product("flap-sheet", f"laser/flap-sheet-{n:02d}.svg", svg_bytes(drawing))]
    return products


@output("membranes", "laser")
def membrane_files(ctx: BuildContext) -> list[Product]:
    from fabkit.exporters.dxf import dxf_bytes
    from fabkit.exporters.svg import svg_bytes
    from fabkit.outputs import shared

    drawings = shared.membrane_sheets(ctx)
    products = []
    for n, drawing in enumerate(drawings, start=1):
        stem = f"laser/{shared.membrane_stem(n, len(drawings))}"
        products += [Product("membrane", f"{stem}.dxf", dxf_bytes(drawing)),
                     Product("membrane", f"{stem}.svg", svg_bytes(drawing))]
    return products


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
