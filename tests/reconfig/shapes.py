"""Independent helpers: random link shapes within the limits and their tips, integrated here (not
with fabkit.reconfig's code)."""

from __future__ import annotations

import numpy as np


def integrate(lengths: np.ndarray, kappas: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tips (u, v) and end angles of piecewise-constant-curvature curves starting at the origin
    along +v. lengths, kappas : (n, k) mm, 1/mm. Returns u (n,), v (n,), theta (n,)."""
    u = np.zeros(len(lengths))
    v = np.zeros(len(lengths))
    theta = np.zeros(len(lengths))
    for j in range(lengths.shape[1]):
        ln, k = lengths[:, j], kappas[:, j]
        t1 = theta + k * ln
        straight = np.abs(k * ln) < 1e-12
        safe = np.where(straight, 1.0, k)
        du = np.where(straight, ln * np.sin(theta), (np.cos(theta) - np.cos(t1)) / safe)
        dv = np.where(straight, ln * np.cos(theta), (np.sin(t1) - np.sin(theta)) / safe)
        u, v, theta = u + du, v + dv, t1
    return u, v, theta


def random_shapes(
    rng: np.random.Generator, n: int, r_min: float, l_min: float, l_max: float, a: float, pieces: int = 6
) -> tuple[np.ndarray, np.ndarray]:
    """n random shapes: lengths (n, pieces) summing to a length in [l_min, l_max], curvatures in
    [0, 1 / r_min] (half of them bang-bang, 0 or 1 / r_min, which end on the boundary) scaled down
    so the total bend is at most a."""
    total = rng.uniform(l_min, l_max, n)
    total[: n // 10] = l_max
    total[n // 10 : n // 5] = l_min
    cuts = np.sort(rng.uniform(0, 1, (n, pieces - 1)), axis=1)
    frac = np.diff(np.concatenate([np.zeros((n, 1)), cuts, np.ones((n, 1))], axis=1), axis=1)
    lengths = frac * total[:, None]
    kappa = rng.uniform(0, 1 / r_min, (n, pieces))
    bang = rng.uniform(size=n) < 0.5
    kappa[bang] = np.where(rng.uniform(size=(int(bang.sum()), pieces)) < 0.5, 0.0, 1 / r_min)
    bend = (lengths * kappa).sum(axis=1)
    scale = np.where(bend > a, a / np.maximum(bend, 1e-300), 1.0)
    return lengths, kappa * scale[:, None]


def to_3d(u: np.ndarray, v: np.ndarray, azimuth: np.ndarray, base_height: float) -> np.ndarray:
    """(n, 3) mm: the bending-plane point (u, v) in the plane at ``azimuth`` about +z."""
    return np.stack([u * np.cos(azimuth), u * np.sin(azimuth), v + base_height], 1)
