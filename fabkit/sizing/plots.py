"""Pictures of a sweep (PNG bytes): the feasible region over two swept parameters, and the
trade-offs a designer weighs among the feasible designs with their Pareto front."""

from __future__ import annotations

import io

import numpy as np

from fabkit.derived.quantities import HOLDING_FORCES
from fabkit.sizing.sweep import pareto

#: the trade-offs plotted: (x key, y key, x label, y label, file name); a pair whose keys the table
#: lacks is skipped (a hand-force quantity, when the model has one, is plotted against the force)
TRADEOFFS = [
    (
        "bend_angle_max_deg",
        "length_range_mm",
        "maximum bending angle (deg)",
        "length range l_max - l_min (mm)",
        "tradeoff-bend-length.png",
    ),
    (
        "friction_force_n",
        "bend_angle_max_deg",
        f"{HOLDING_FORCES['friction_force_n']} (N)",
        "maximum bending angle (deg)",
        "tradeoff-force-bend.png",
    ),
    (
        "friction_force_n",
        "hand_force_n",
        f"{HOLDING_FORCES['friction_force_n']} (N)",
        "hand force to reshape (N)",
        "tradeoff-force-hand.png",
    ),
]
_MAX_POINTS = 20_000


def _figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": "fabkit"})
    _figure().close(fig)
    return buf.getvalue()


def _thin(mask: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    idx = np.flatnonzero(mask)
    return rng.choice(idx, _MAX_POINTS, replace=False) if len(idx) > _MAX_POINTS else idx


def region_points(table: dict[str, np.ndarray], x: str, y: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The distinct (x, y) points of the designs in ``table``, ``(m, 2)``, with how many designs
    lie at each and how many of those are feasible: on a grid the other swept parameters put
    several designs at one point, drawn once (issue 28: they were drawn over each other)."""
    xy = np.column_stack([np.asarray(table[x], dtype=float), np.asarray(table[y], dtype=float)])
    points, at = np.unique(xy, axis=0, return_inverse=True)
    at = at.reshape(-1)
    designs = np.bincount(at, minlength=len(points))
    feasible = np.bincount(at, weights=table["ok"].astype(bool), minlength=len(points)).astype(int)
    return points, designs, feasible


def feasible_region(table: dict[str, np.ndarray], x: str, y: str) -> bytes:
    """Each (x, y) swept point once: green where every design there is feasible, light green
    where some are (for some values of the other swept parameters), grey where none is."""
    plt = _figure()
    rng = np.random.default_rng(0)
    points, designs, feasible = region_points(table, x, y)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    several = designs.max(initial=0) > 1
    classes = [
        (feasible == 0, 8, "0.75", "every design fails a rule" if several else "fails a rule"),
        ((feasible > 0) & (feasible < designs), 12, "tab:olive", "feasible at some of the other values"),
        (
            (feasible > 0) & (feasible == designs),
            12,
            "tab:green",
            "feasible at all of them" if several else "feasible",
        ),
    ]
    for mask, size, colour, label in classes:
        if mask.any():
            shown = _thin(mask, rng)
            ax.scatter(points[shown, 0], points[shown, 1], s=size, c=colour, label=f"{label} ({mask.sum()})")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    title = "Feasible region (every error rule passes)"
    if several:
        title += f"\n{designs.max()} designs at a point: the other swept parameters' values"
    ax.set_title(title, fontsize=10)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return _png(fig)


def tradeoff(table: dict[str, np.ndarray], x: str, y: str, xlabel: str, ylabel: str) -> bytes:
    """The feasible designs in (x, y), both to be maximised, with their Pareto front."""
    plt = _figure()
    ok = table["ok"].astype(bool)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    xs, ys = table[x][ok], table[y][ok]
    keep = _thin(np.ones(len(xs), dtype=bool), np.random.default_rng(0))
    ax.scatter(xs[keep], ys[keep], s=8, c="tab:blue", alpha=0.5, label="feasible designs")
    if len(xs):
        front = pareto(xs, ys)
        ax.plot(xs[front], ys[front], "-o", c="tab:red", ms=4, label=f"Pareto front ({len(front)})")
    else:
        ax.text(0.5, 0.5, "no feasible design", transform=ax.transAxes, ha="center")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title("Trade-off among the feasible designs")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return _png(fig)
