"""Artefacts several outputs need, computed once per build through ``ctx.memo``."""

from __future__ import annotations

from fabkit.bundle import BuildContext

COLOURS = {"rigid": "#1e6ec8", "flexible": "#f08c14"}


def parts(ctx: BuildContext):
    from fabkit.generators.parts import printable_parts

    return ctx.memo("parts", lambda: printable_parts(ctx.design, ctx.derived))


def assembly(ctx: BuildContext):
    from fabkit.generators.parts import spine_assembly

    return ctx.memo("spine-assembly", lambda: spine_assembly(ctx.design))


def mesh(ctx: BuildContext, name: str, solid):
    from fabkit.exporters.solids import mesh_of

    return ctx.memo(f"mesh:{name}", lambda: mesh_of(solid))


def placed_pieces(ctx: BuildContext):
    from fabkit.generators.laser import place_pieces

    return ctx.memo("placed-pieces", lambda: place_pieces(ctx.design, ctx.derived))


def flap_sheets(ctx: BuildContext):
    from fabkit.generators.laser import flap_sheets as make
    from fabkit.outputs.laser import provenance

    return ctx.memo("flap-sheets", lambda: make(ctx.design, ctx.derived, provenance(ctx),
                                                placed_pieces(ctx)))


def membrane_sheets(ctx: BuildContext):
    from fabkit.generators.laser import membrane_sheets as make
    from fabkit.outputs.laser import provenance

    return ctx.memo("membrane-sheets", lambda: make(ctx.design, ctx.derived, provenance(ctx)))


def sheet_stems(kind: str, count: int) -> list[str]:
    """File stems of a kind of laser sheet: flap sheets always numbered (flap-sheet-01, ...);
    membranes numbered only when there is more than one sheet."""
    if kind == "membranes" and count == 1:
        return ["membranes"]
    return [f"{kind}-{n:02d}" for n in range(1, count + 1)]


def sewing(ctx: BuildContext):
    from fabkit.generators.sewing import sewing_guide
    from fabkit.outputs.laser import provenance

    return ctx.memo("sewing", lambda: sewing_guide(ctx.design, ctx.derived, provenance(ctx)))
