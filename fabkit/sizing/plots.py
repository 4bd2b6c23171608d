"""Pictures of a sweep (PNG bytes): the feasible region over two swept parameters, and the
trade-offs a designer weighs among the feasible designs with their Pareto front."""

from __future__ import annotations

import io

import numpy as np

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
        "holding force (N)",
        "maximum bending angle (deg)",
        "tradeoff-force-bend.png",
    ),
    (
        "friction_force_n",
        "hand_force_n",
        "holding force (N)",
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


def feasible_region(table: dict[str, np.ndarray], x: str, y: str) -> bytes:
    """Every design at its (x, y) swept values: feasible ones green, the others grey."""
    plt = _figure()
    rng = np.random.default_rng(0)
    ok = table["ok"].astype(bool)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    bad, good = _thin(~ok, rng), _thin(ok, rng)
    ax.scatter(table[x][bad], table[y][bad], s=8, c="0.75", label=f"fails a rule ({(~ok).sum()})")
    ax.scatter(table[x][good], table[y][good], s=10, c="tab:green", label=f"feasible ({ok.sum()})")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title("Feasible region (every error rule passes)")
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
