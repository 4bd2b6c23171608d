"""Schematic step figures for the assembly guide, drawn from the design (2D, large, labelled):
wrapping a piece, a guide hole over its slot, joining piece k to piece k + 1, the trim line, the
seam of a membrane and the order of the parts on a termination.

Each function returns SVG bytes (matplotlib; text kept as text, so that the PDF guide holds it as
text a reader can find and measure; fixed hash salt and no date, so that the same design gives the
same bytes); :data:`FIGURES` lists them by name with their titles. The guide numbers them by the
step they belong to. Dimensions are the design's, in mm; the drawings are schematic (not to scale
where a real scale would hide the step), and every label says what the hands do.
"""

from __future__ import annotations

import io
import math
from collections.abc import Callable

import numpy as np

from fabkit.derived import Derived
from fabkit.params.model import LinkDesign

SIZE_IN = (7.0, 4.6)
INK, CUT, LINE, GLUE, GREY = "#202020", "#d02020", "#108040", "#0090b0", "#a0a0a0"


def _figure(ncols: int = 1, widths: tuple[float, ...] | None = None):
    """matplotlib's patches module, a figure and its axes (a figure of its own, not pyplot's:
    pyplot and its backends are not imported)."""
    import matplotlib.patches as patches
    from matplotlib.figure import Figure

    fig = Figure(figsize=SIZE_IN)
    axes = fig.subplots(1, ncols, gridspec_kw={"width_ratios": widths} if widths else None)
    for ax in np.atleast_1d(axes):
        ax.set_aspect("equal")
        ax.axis("off")
    return patches, fig, axes


def _svg(fig) -> bytes:
    """The figure as SVG with its text as text (the guide's PDF keeps it searchable)."""
    import matplotlib

    fig.tight_layout(pad=0.3)
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "fabkit"}):
        fig.savefig(buf, format="svg", metadata={"Date": None})
    return buf.getvalue()


def _label(ax, xy, text, xytext, **kw) -> None:
    ax.annotate(
        text,
        xy=xy,
        xytext=xytext,
        fontsize=9,
        color=INK,
        arrowprops={"arrowstyle": "->", "color": INK, "lw": 0.8},
        **kw,
    )


def _flat(pattern, angle: float, dy: float = 0.0):
    """A piece's outline, guide holes and slots (development mm), turned by ``angle`` so that its
    arc opens downwards and moved ``dy`` up: (outline (k, 2), holes [(centre, r)], slots [(k, 2)])."""
    from fabkit.geometry.contour import polyline_points

    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])

    def place(pts) -> np.ndarray:
        return np.asarray(pts, float)[..., :2] @ rot.T + np.array([0.0, dy])

    outline = place(polyline_points(pattern.outline()))
    holes = [(place(h.centre), h.diameter / 2) for h in pattern.holes]
    slots = [place(polyline_points(pattern.slot_outline(sl))) for sl in pattern.slots]
    return outline, holes, slots, place


def _draw_flat(patches, ax, pattern, angle: float, dy: float, colour: str = INK) -> None:
    outline, holes, slots, _ = _flat(pattern, angle, dy)
    ax.fill(outline[:, 0], outline[:, 1], fc="#f6f6f6", ec=colour, lw=0.8)
    for centre, r in holes:
        ax.add_patch(patches.Circle(tuple(centre), r, fc="white", ec=CUT, lw=0.6))
    for slot in slots:
        ax.fill(slot[:, 0], slot[:, 1], fc="white", ec=CUT, lw=0.6)


def wrap_piece(design: LinkDesign, derived: Derived) -> bytes:
    """One loop of a flat piece (its real outline, holes and slots) and the loop it becomes."""
    from fabkit.geometry.flap_pattern import FlapPattern

    patches, fig, (ax, ax2) = _figure(2, (2.4, 1.0))
    f = design.flaps
    pattern = FlapPattern(design, derived, turns=1)
    angle = math.pi / 2 - pattern.span / 2
    _draw_flat(patches, ax, pattern, angle, -derived.development_radius_mm)
    outline = _flat(pattern, angle, -derived.development_radius_mm)[0]
    x0, x1 = outline[:, 0].min(), outline[:, 0].max()
    y0, y1 = outline[:, 1].min(), outline[:, 1].max()
    ax.set_xlim(x0 - 2, x1 + 2)
    ax.set_ylim(y0 - 0.32 * (y1 - y0), y1 + 0.12 * (y1 - y0))
    ax.text(
        0.5,
        0.02,
        f"one loop of a piece, flat: {f.flaps_per_turn} flaps of {f.flap_length:g} mm on each side of\n"
        f"the {f.central_strip_height:g} mm strip, guide holes and slots (red)",
        transform=ax.transAxes,
        ha="center",
        va="bottom",
        fontsize=9,
    )
    # the loop it becomes, side view
    d, h = f.diameter, f.central_strip_height + 2 * f.flap_length
    ax2.add_patch(patches.Rectangle((0, 0), d, h, fc="#f6f6f6", ec=INK, lw=1.2))
    ax2.plot([0, d], [h / 2 - f.central_strip_height / 2] * 2, color=GREY, lw=0.6)
    ax2.plot([0, d], [h / 2 + f.central_strip_height / 2] * 2, color=GREY, lw=0.6)
    ax2.plot([0, d], [h / 2, h / 2], color=LINE, lw=2)
    ax2.set_xlim(-0.25 * d, 1.25 * d)
    ax2.set_ylim(-0.45 * h, 1.1 * h)
    ax2.text(
        0.5,
        0.02,
        f"wrapped round, engraved side out:\nthe strip's centre line (green)\nbecomes a circle "
        f"of {f.diameter:g} mm;\nthe arrow points to the distal end",
        transform=ax2.transAxes,
        ha="center",
        va="bottom",
        fontsize=9,
    )
    return _svg(fig)


def hole_over_slot(design: LinkDesign, derived: Derived) -> bytes:
    """The guide hole of loop k + 1 laid over the slot of loop k, the line through both."""
    patches, fig, ax = _figure()
    f = design.flaps
    D, d, w = f.slot_length, f.slot_hole_distance, f.slot_width
    strip = f.central_strip_height
    ax.add_patch(patches.Rectangle((-30, -strip / 2), 60, strip, fc="#f4f4f4", ec=INK, lw=1))
    ax.add_patch(patches.Rectangle((-30, -strip / 2 + d), 60, strip, fc="#e6eef8", ec=INK, lw=1, alpha=0.8))
    slot = patches.Rectangle((-w / 2, -D / 2), w, D, fc="white", ec=CUT, lw=1.5)
    ax.add_patch(slot)
    ax.add_patch(patches.Circle((0, 0), f.guide_hole_diameter / 2, fc="white", ec=CUT, lw=1.5))
    ax.plot([0, 0], [-strip / 2 - 6, d + strip / 2 + 6], color=LINE, lw=2)
    _label(ax, (w / 2, D / 2), f"slot of loop k: {D:g} x {w:g} mm", (8, D / 2 + 3))
    _label(
        ax,
        (0.3, 0),
        f"guide hole of loop k+1 ({f.guide_hole_diameter:g} mm)\nsits over the slot's centre",
        (8, -strip / 2 + 1),
    )
    _label(ax, (0, -strip / 2 - 4), "line: out through the hole, in through the slot", (-29, -strip / 2 - 9))
    ax.annotate("", xy=(-20, d), xytext=(-20, 0), arrowprops={"arrowstyle": "<->", "lw": 1})
    ax.text(
        -19,
        d / 2,
        f"d = {d:g} mm at neutral length;\nthe loops slide +-{D / 2:g} mm",
        fontsize=9,
        va="center",
    )
    ax.set_xlim(-32, 45)
    ax.set_ylim(-strip / 2 - 12, d + strip / 2 + 8)
    return _svg(fig)


def join_pieces(design: LinkDesign, derived: Derived) -> bytes:
    """Piece k's last loop and piece k + 1's first loop: the same hole-over-slot joint."""
    patches, fig, ax = _figure()
    f = design.flaps
    n = f.flaps_per_turn
    every = n // f.slots_per_turn
    width = n * 10.0  # schematic: one loop unrolled, 10 units a flap
    rows = (("piece k, last loop", "#f4f4f4", 0.0), ("piece k+1, first loop", "#e6eef8", 14.0))
    for row, (name, colour, y) in enumerate(rows):
        ax.add_patch(patches.Rectangle((0, y - 5), width, 10, fc=colour, ec=INK, lw=1))
        ax.text(
            width / 2,
            y + (6.5 if row else -6.5),
            name,
            ha="center",
            va="bottom" if row else "top",
            fontsize=9,
        )
        for j in range(n):
            x = (j + 0.5) * 10.0
            if row == 1:
                ax.add_patch(patches.Circle((x, y - 2.5), 1.0, fc="white", ec=CUT, lw=1))
            elif j % every == 0:
                ax.add_patch(patches.Rectangle((x - 0.9, y + 0.5), 1.8, 4.0, fc="white", ec=CUT, lw=1))
    for j in range(0, n, every):
        x = (j + 0.5) * 10.0
        ax.plot([x, x], [2.0, 11.5], color=LINE, lw=2)
    ax.text(
        width / 2,
        -16,
        f"every {every}th hole of piece k+1 (green) goes over a slot of piece k: lay the first loop "
        f"of\npiece k+1 over the last loop of piece k, P/L numbers in order, and sew it on as the "
        f"next loop.\nThe sewing route (guides/sewing-route.pdf) names the stitches: [25 P2] by "
        f"a slot of P1.",
        ha="center",
        va="top",
        fontsize=9,
    )
    ax.set_xlim(-3, width + 3)
    ax.set_ylim(-30, 24)
    ax.set_aspect("auto")
    return _svg(fig)


def trim_line(design: LinkDesign, derived: Derived) -> bytes:
    """The TRIM line of the cut files on the first piece, and the sewn tube cut to its trimmed
    length (``derived.layer_tube_length_mm``) between the two trim planes."""
    from fabkit.geometry.flap_pattern import pattern_pieces, trim_lines

    patches, fig, (ax, ax2) = _figure(2, (2.2, 1.0))
    f = design.flaps
    pieces = pattern_pieces(design, derived)
    crossed = [k + 1 for k, pattern in enumerate(pieces) if trim_lines(pattern, k)]
    pattern = pieces[0]
    angle = math.pi / 2 - pattern.span / 2
    dy = -derived.development_radius_mm
    _draw_flat(patches, ax, pattern, angle, dy, colour=GREY)
    place = _flat(pattern, angle, dy)[3]
    for line in trim_lines(pattern, 0):
        pts = place(line)
        ax.plot(pts[:, 0], pts[:, 1], color="#ff7f00", lw=2.2, ls=(0, (3, 2)))
    outline = _flat(pattern, angle, dy)[0]
    y0, y1 = outline[:, 1].min(), outline[:, 1].max()
    ax.set_xlim(outline[:, 0].min() - 2, outline[:, 0].max() + 2)
    ax.set_ylim(y0 - 0.6 * (y1 - y0), y1 + 0.05 * (y1 - y0))
    ax.text(
        0.5,
        0.02,
        "TRIM line (orange, dashed; layer TRIM of the flap sheets) on P1;\n"
        f"it crosses pieces {', '.join(f'P{k}' for k in crossed)}. Sew first, then cut the\n"
        "tube along it with scissors, all layers at once.",
        transform=ax.transAxes,
        ha="center",
        va="bottom",
        fontsize=9,
    )
    # the sewn tube, side view, in the wrap's frame: z = 0 at the first loop's strip centre line
    reach = (f.central_strip_height / 2 + f.flap_length) * math.cos(math.radians(derived.inclination_deg))
    z0, z1 = -reach, -reach + derived.layer_tube_untrimmed_mm
    lo, hi, d = derived.trim_low_mm, derived.trim_high_mm, f.diameter
    ax2.add_patch(patches.Rectangle((0, lo), d, hi - lo, fc="#b8d4f0", ec=INK, lw=1))
    for a, b in ((z0, lo), (hi, z1)):
        ax2.add_patch(patches.Rectangle((0, a), d, b - a, fc="#fbe3cf", ec=INK, lw=0.6, ls=":"))
        ax2.text(d * 1.08, (a + b) / 2, "cut off", va="center", fontsize=9)
    for z in (lo, hi):
        ax2.plot([-0.15 * d, 1.15 * d], [z, z], color="#ff7f00", lw=2, ls=(0, (3, 2)))
    ax2.annotate("", xy=(-0.3 * d, hi), xytext=(-0.3 * d, lo), arrowprops={"arrowstyle": "<->", "lw": 1})
    ax2.text(
        -0.38 * d,
        (lo + hi) / 2,
        f"trimmed tube {derived.layer_tube_length_mm:.1f} mm",
        rotation=90,
        ha="right",
        va="center",
        fontsize=9,
    )
    ax2.set_xlim(-0.75 * d, 1.75 * d)
    ax2.set_ylim(z0 - 0.02 * (z1 - z0), z1 + 0.02 * (z1 - z0))
    ax2.set_aspect("auto")
    return _svg(fig)


def membrane_seam(design: LinkDesign, derived: Derived) -> bytes:
    """A membrane blank closed into a tube: glue on the scored band, overlap, press."""
    patches, fig, ax = _figure()
    ov = design.membranes.glue_overlap
    w, h = derived.outer_membrane_width_mm, derived.outer_membrane_height_mm
    k = 0.35  # schematic: the blank shortened to fit the page
    ax.add_patch(patches.Rectangle((0, 0), w * k, h * k, fill=False, ec=INK, lw=1.5))
    ax.add_patch(patches.Rectangle((w * k - ov, 0), ov, h * k, fc=GLUE, alpha=0.4, ec=GLUE))
    _label(
        ax,
        (w * k - ov / 2, h * k / 2),
        f"latex adhesive on the {ov:g} mm band\n(the SCORE line marks its edge)",
        (w * k + 15, h * k * 0.7),
    )
    ax.annotate(
        "",
        xy=(w * k - ov / 2, h * k + 6),
        xytext=(4, h * k + 6),
        arrowprops={"arrowstyle": "-|>", "connectionstyle": "arc3,rad=-0.3", "lw": 1.2},
    )
    ax.text(w * k / 2, h * k + 22, "roll the blank and lay this edge over the band", ha="center", fontsize=9)
    ax.text(
        w * k + 15, h * k * 0.25, "press flat, no folds;\nwait until dry before the next step", fontsize=9
    )
    ax.set_xlim(-5, w * k + 90)
    ax.set_ylim(-5, h * k + 30)
    return _svg(fig)


def termination_order(design: LinkDesign, derived: Derived) -> bytes:
    """Half section of a termination: the order the parts go on, numbered."""
    patches, fig, ax = _figure()
    lay = derived.termination
    steps = [
        (0, lay.flange_radius, 0, lay.flange_top),
        (0, lay.collar_radius, lay.flange_top, lay.collar_top),
        (0, lay.outer_seat_radius, lay.collar_top, lay.outer_seat_top),
        (0, lay.inner_seat_radius, lay.outer_seat_top, lay.inner_seat_top),
        (0, lay.support_radius, lay.inner_seat_top, lay.support_top),
    ]
    for x0, x1, y0, y1 in steps:
        ax.add_patch(patches.Rectangle((x0, y0), x1 - x0, y1 - y0, fc="#dddddd", ec=INK, lw=1))
    t_m = max(design.membranes.thickness, 0.6)
    parts: list[tuple[str, float, float, float | None]] = [
        ("1  spine end support, glued (cyanoacrylate)", lay.support_radius - 2, lay.support_top + 4, None),
        (
            "2  inner membrane on its seat (epoxy)",
            lay.inner_seat_radius,
            lay.outer_seat_top,
            lay.inner_seat_top + 10,
        ),
        (
            "3  layer tube over it, trimmed at the shoulder (epoxy)",
            lay.inner_seat_radius + t_m,
            lay.outer_seat_top,
            lay.inner_seat_top + 10,
        ),
        (
            "4  outer membrane on the lower seat (epoxy), then the clamp",
            lay.outer_seat_radius,
            lay.collar_top,
            lay.inner_seat_top + 10,
        ),
    ]
    colours = ["#ffffff", "#f0a040", "#4080d0", "#f0a040"]
    for (_text, x, y0, top), c in zip(parts, colours, strict=True):
        if top is not None:
            ax.add_patch(
                patches.Rectangle(
                    (x, y0), max(derived.layer_stack_mm / 2, t_m), top - y0, fc=c, ec=INK, lw=0.8
                )
            )
    for i, (text, x, y0, top) in enumerate(parts):
        yy = (y0 + (top if top is not None else y0)) / 2
        _label(ax, (x + 0.5, yy), text, (lay.flange_radius + 6, lay.support_top + 8 - 11 * i))
    if design.terminations.vacuum_end:
        ax.text(
            lay.channel_radius,
            -6,
            "vacuum hose socket\n(this end only if it has the port)",
            fontsize=8,
            ha="center",
        )
    ax.set_xlim(-2, lay.flange_radius + 95)
    ax.set_ylim(-12, lay.support_top + 16)
    ax.set_aspect("auto")
    return _svg(fig)


FIGURES: dict[str, tuple[str, Callable[[LinkDesign, Derived], bytes]]] = {
    "wrap-piece": ("Wrap a piece into a loop", wrap_piece),
    "hole-over-slot": ("A hole over its slot", hole_over_slot),
    "join-pieces": ("Join piece k to piece k+1", join_pieces),
    "trim-line": ("The trim line", trim_line),
    "membrane-seam": ("The seam of a membrane", membrane_seam),
    "termination-order": ("The order of parts on a termination", termination_order),
}
"""The step figures by name: (title, function), in the order of the guide. The guide numbers each
by the step it belongs to."""


def guide_figures(design: LinkDesign, derived: Derived) -> dict[str, bytes]:
    """Every step figure as SVG bytes, by name."""
    return {name: make(design, derived) for name, (_, make) in FIGURES.items()}
