"""Pictures of the continuum robot: simulated shapes and the benchmark's errors (PNG bytes)."""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np


def _figure(width: float, height: float):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt, plt.figure(figsize=(width, height), dpi=110)


def _png(plt, fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": "fabkit"})
    plt.close(fig)
    return buf.getvalue()


def shape_png(
    shapes: Sequence[np.ndarray], labels: Sequence[str], tendon_radius_mm: float, title: str = ""
) -> bytes:
    """Centre lines ``(k, 3)`` mm in two views (x-z and y-z) and from the tip (x-y)."""
    plt, fig = shape_figure(shapes, labels, tendon_radius_mm, title)
    return _png(plt, fig)


def shape_figure(
    shapes: Sequence[np.ndarray], labels: Sequence[str], tendon_radius_mm: float, title: str = ""
):
    """(pyplot, the figure) of :func:`shape_png`."""
    plt, fig = _figure(10.5, 4.4)
    axes = [fig.add_subplot(1, 3, i + 1) for i in range(3)]
    views = [(0, 2, "x (mm)", "z (mm)"), (1, 2, "y (mm)", "z (mm)"), (0, 1, "x (mm)", "y (mm)")]
    for shape, label in zip(shapes, labels, strict=True):
        for ax, (a, b, _, _) in zip(axes, views, strict=True):
            ax.plot(shape[:, a], shape[:, b], "-", lw=2, label=label)
            ax.plot(shape[-1, a], shape[-1, b], "o", ms=4, color=ax.lines[-1].get_color())
    ang = 2 * np.pi * np.arange(4) / 4
    axes[2].plot(tendon_radius_mm * np.cos(ang), tendon_radius_mm * np.sin(ang), "k+", ms=8)
    # each tendon's number outside its mark, inside the view (a label is not data: the view
    # would leave out the one on the side the robot does not bend to)
    at = 1.5 * tendon_radius_mm * np.column_stack([np.cos(ang), np.sin(ang)])
    for i, xy in enumerate(at):
        axes[2].annotate(f"{i + 1}", tuple(xy), ha="center", va="center", fontsize=8)
    axes[2].update_datalim(1.2 * at)
    axes[2].autoscale_view()
    for ax, (_, _, xl, yl) in zip(axes, views, strict=True):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[2].set_title("seen from the tip (tendons +)", fontsize=9)
    axes[0].legend(fontsize=7, loc="lower left")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return plt, fig


def errors_png(errors: dict[str, np.ndarray], chapter_mm: float = 15.0) -> bytes:
    """Goal error per policy (mm): box plots with the mean marked, and the chapter's 15 mm for A."""
    plt, fig = _figure(7.0, 4.2)
    ax = fig.add_subplot(1, 1, 1)
    names = list(errors)
    ax.boxplot([errors[n] for n in names], tick_labels=names, showmeans=True, whis=(0, 90))
    ax.axhline(chapter_mm, color="tab:red", ls="--", lw=1)
    ax.text(0.55, chapter_mm + 0.4, "chapter: policy A mean 15 mm (real robot)", color="tab:red", fontsize=8)
    ax.set_ylabel("goal error (mm)")
    ax.set_title("sim-to-real benchmark: 50 held-out targets (whiskers: 0-90th percentile)", fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return _png(plt, fig)
