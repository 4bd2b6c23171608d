"""Schematic step figures for the assembly guide, drawn from the design (2D, large, labelled):
wrapping a piece, a guide hole over its slot, joining piece k to piece k + 1, the trim line, the
seam of a membrane and the order of the parts on a termination.

Each function returns PNG bytes (matplotlib, Agg backend, fixed size and metadata so that the same
design gives the same bytes); :data:`FIGURES` lists them by name for the guide. Dimensions are the
design's, in mm; the drawings are schematic (not to scale where a real scale would hide the step),
and every label says what the hands do.
"""

from __future__ import annotations

import io
import math
from collections.abc import Callable

import numpy as np

from fabkit.derived import Derived
from fabkit.params.model import LinkDesign

SIZE_IN = (7.0, 4.6)
DPI = 150
INK, CUT, LINE, GLUE, GREY = "#202020", "#d02020", "#108040", "#0090b0", "#a0a0a0"


def _figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=SIZE_IN, dpi=DPI)
    ax.set_aspect("equal")
    ax.axis("off")
    return plt, fig, ax


def _png(plt, fig, title: str) -> bytes:
    fig.suptitle(title, fontsize=13, x=0.02, ha="left")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": "fabkit"})
    plt.close(fig)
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


def wrap_piece(design: LinkDesign, derived: Derived) -> bytes:
    """A flat piece (annular sector of the developed cone) rolled into a loop of the tube."""
    plt, fig, ax = _figure()
    f = design.flaps
    s, span = derived.development_radius_mm, math.radians(derived.strip_curvature_deg)
    r0, r1 = s - f.central_strip_height / 2, s + f.central_strip_height / 2
    psi = np.linspace(math.pi / 2 - span / 2, math.pi / 2 + span / 2, 100)
    for r in (r0, r1):
        ax.plot(r * np.cos(psi), r * np.sin(psi) - s, color=INK, lw=1.5)
    for r in (r0 - f.flap_length, r1 + f.flap_length):
        ax.plot(r * np.cos(psi), r * np.sin(psi) - s, color=GREY, lw=0.8, ls="--")
    ax.text(
        0, r1 + f.flap_length - s + 4, "one turn of the flat piece (flaps dashed)", ha="center", fontsize=9
    )
    # the tube, side view, to the right
    x0, width, height = 1.6 * r1 * math.sin(span / 2) + 20, f.diameter, 1.4 * f.central_strip_height
    ax.add_patch(plt.Rectangle((x0, -height), width, 2 * height, fill=False, ec=INK, lw=1.5))
    ax.plot([x0, x0 + width], [0, 0], color=LINE, lw=2)
    _label(
        ax,
        (x0 + width / 2, 0),
        f"wrap it round: the strip's centre line\nbecomes a circle of {f.diameter:g} mm",
        (x0 - 10, height + 15),
    )
    ax.annotate(
        "",
        xy=(x0 - 4, 0),
        xytext=(r1 * math.sin(span / 2) + 4, 0),
        arrowprops={"arrowstyle": "-|>", "color": INK, "lw": 1.5},
    )
    ax.text(
        0,
        -s + r0 - f.flap_length - 10 + s * (1 - math.cos(span / 2)),
        f"engraved side out; arrow points to the distal end; cone half-angle "
        f"{derived.inclination_deg:.2f} deg",
        ha="center",
        fontsize=9,
    )
    ax.autoscale()
    return _png(plt, fig, "1  Wrap a piece into a loop")


def hole_over_slot(design: LinkDesign, derived: Derived) -> bytes:
    """The guide hole of loop k + 1 laid over the slot of loop k, the line through both."""
    plt, fig, ax = _figure()
    f = design.flaps
    D, d, w = f.slot_length, f.slot_hole_distance, f.slot_width
    strip = f.central_strip_height
    ax.add_patch(plt.Rectangle((-30, -strip / 2), 60, strip, fc="#f4f4f4", ec=INK, lw=1))
    ax.add_patch(plt.Rectangle((-30, -strip / 2 + d), 60, strip, fc="#e6eef8", ec=INK, lw=1, alpha=0.8))
    slot = plt.Rectangle((-w / 2, -D / 2), w, D, fc="white", ec=CUT, lw=1.5)
    ax.add_patch(slot)
    ax.add_patch(plt.Circle((0, 0), f.guide_hole_diameter / 2, fc="white", ec=CUT, lw=1.5))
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
    return _png(plt, fig, "2  A hole over its slot")


def join_pieces(design: LinkDesign, derived: Derived) -> bytes:
    """Piece k's last loop and piece k + 1's first loop: the same hole-over-slot joint."""
    plt, fig, ax = _figure()
    f = design.flaps
    n = f.flaps_per_turn
    pitch = derived.hole_pitch_mm
    for row, (name, colour, y) in enumerate(
        (("piece k, last loop", "#f4f4f4", 0.0), ("piece k+1, first loop", "#e6eef8", f.slot_hole_distance))
    ):
        ax.add_patch(plt.Rectangle((0, y - 4), n * pitch, 8, fc=colour, ec=INK, lw=1))
        ax.text(-2, y, name, ha="right", va="center", fontsize=9)
        for j in range(n):
            x = (j + 0.5) * pitch
            if row == 1:
                ax.add_patch(plt.Circle((x, y - 2), 0.6, fc="white", ec=CUT))
            elif j % (n // f.slots_per_turn) == 0:
                ax.add_patch(plt.Rectangle((x - 0.5, y + 1), 1.0, 3.0, fc="white", ec=CUT))
    for j in range(0, n, n // f.slots_per_turn):
        x = (j + 0.5) * pitch
        ax.plot([x, x], [2, f.slot_hole_distance - 2], color=LINE, lw=2)
    ax.text(
        n * pitch / 2,
        -12,
        f"every {n // f.slots_per_turn}th hole of piece k+1 over a slot "
        "of piece k, P/L numbers in order:\nsew on as if it were the next loop of the same "
        "piece",
        ha="center",
        va="top",
        fontsize=9,
    )
    ax.set_xlim(-45, n * pitch + 3)
    ax.set_ylim(-24, f.slot_hole_distance + 7)
    ax.set_aspect("auto")
    return _png(plt, fig, "3  Join piece k to piece k+1")


def trim_line(design: LinkDesign, derived: Derived) -> bytes:
    """Where the layer tube is trimmed at a termination: flush with the layer seat's top."""
    plt, fig, ax = _figure()
    lay = derived.termination
    ax.add_patch(plt.Rectangle((0, 0), lay.inner_seat_radius, lay.inner_seat_top, fc="#dddddd", ec=INK))
    x_layer, t_stack = lay.inner_seat_radius, derived.layer_stack_mm + 0.5
    ax.add_patch(
        plt.Rectangle(
            (x_layer, lay.outer_seat_top),
            t_stack,
            lay.inner_seat_top - lay.outer_seat_top + 25,
            fc="#b8d4f0",
            ec=INK,
        )
    )
    ax.add_patch(
        plt.Rectangle(
            (x_layer, lay.outer_seat_top - 12), t_stack, 12, fc="white", ec=INK, ls=":", hatch="///"
        )
    )
    ax.text(x_layer + t_stack + 2, lay.outer_seat_top - 8, "excess: cut off", fontsize=9)
    y = lay.outer_seat_top
    ax.plot([-5, lay.collar_radius + 10], [y, y], color=CUT, lw=2, ls="--")
    _label(
        ax,
        (lay.inner_seat_radius + 1, y),
        "trim the layers here, flush with the seat's "
        f"shoulder\n({lay.outer_seat_top:.0f} mm above the flange)",
        (lay.inner_seat_radius + 8, y + 6),
    )
    ax.text(lay.inner_seat_radius + 4, lay.inner_seat_top + 10, "layer tube", fontsize=9)
    ax.set_xlim(-8, lay.collar_radius + 40)
    ax.set_ylim(y - 18, lay.inner_seat_top + 28)
    ax.set_aspect("auto")
    return _png(plt, fig, "4  The trim line")


def membrane_seam(design: LinkDesign, derived: Derived) -> bytes:
    """A membrane blank closed into a tube: glue on the scored band, overlap, press."""
    plt, fig, ax = _figure()
    ov = design.membranes.glue_overlap
    w, h = derived.outer_membrane_width_mm, derived.outer_membrane_height_mm
    k = 0.35  # schematic: the blank shortened to fit the page
    ax.add_patch(plt.Rectangle((0, 0), w * k, h * k, fill=False, ec=INK, lw=1.5))
    ax.add_patch(plt.Rectangle((w * k - ov, 0), ov, h * k, fc=GLUE, alpha=0.4, ec=GLUE))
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
    ax.text(w * k / 2, h * k + 14, "roll the blank and lay this edge over the band", ha="center", fontsize=9)
    ax.text(
        w * k + 15, h * k * 0.25, "press flat, no folds;\nwait until dry before the next step", fontsize=9
    )
    ax.set_xlim(-5, w * k + 90)
    ax.set_ylim(-5, h * k + 22)
    return _png(plt, fig, "5  The seam of a membrane")


def termination_order(design: LinkDesign, derived: Derived) -> bytes:
    """Half section of a termination: the order the parts go on, numbered."""
    plt, fig, ax = _figure()
    lay = derived.termination
    steps = [
        (0, lay.flange_radius, 0, lay.flange_top),
        (0, lay.collar_radius, lay.flange_top, lay.collar_top),
        (0, lay.outer_seat_radius, lay.collar_top, lay.outer_seat_top),
        (0, lay.inner_seat_radius, lay.outer_seat_top, lay.inner_seat_top),
        (0, lay.support_radius, lay.inner_seat_top, lay.support_top),
    ]
    for x0, x1, y0, y1 in steps:
        ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, fc="#dddddd", ec=INK, lw=1))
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
                plt.Rectangle((x, y0), max(derived.layer_stack_mm / 2, t_m), top - y0, fc=c, ec=INK, lw=0.8)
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
    return _png(plt, fig, "6  The order of parts on a termination")


FIGURES: dict[str, Callable[[LinkDesign, Derived], bytes]] = {
    "wrap-piece": wrap_piece,
    "hole-over-slot": hole_over_slot,
    "join-pieces": join_pieces,
    "trim-line": trim_line,
    "membrane-seam": membrane_seam,
    "termination-order": termination_order,
}
"""The step figures by name, in the order of the guide."""


def guide_figures(design: LinkDesign, derived: Derived) -> dict[str, bytes]:
    """Every step figure as PNG bytes, by name."""
    return {name: make(design, derived) for name, make in FIGURES.items()}
