"""The feasible-region picture of a sweep draws each (x, y) point once (issue 28: on the README's
grid the three slot_hole_distance values were drawn over each other at every point)."""

from __future__ import annotations

import numpy as np

from fabkit.sizing.plots import feasible_region, region_points


def test_feasible_region_draws_each_grid_point_once():
    x, y, z = np.meshgrid(np.arange(10, 13), [2.0, 3.0], [8.0, 9.5, 11.0], indexing="ij")
    x, y, z = x.ravel(), y.ravel(), z.ravel()
    ok = (z == 9.5) | ((x == 12) & (y == 3.0))  # one point feasible at all three, others at one
    table = {"flaps.turns": x, "flaps.slot_length": y, "ok": ok}
    points, designs, feasible = region_points(table, "flaps.turns", "flaps.slot_length")
    assert len(points) == 6 == len(np.unique(points, axis=0))
    assert designs.tolist() == [3] * 6
    by_point = {(int(px), float(py)): int(k) for (px, py), k in zip(points, feasible, strict=True)}
    assert by_point[(12, 3.0)] == 3 and by_point[(10, 2.0)] == 1 and sum(by_point.values()) == ok.sum()
    assert feasible_region(table, "flaps.turns", "flaps.slot_length").startswith(b"\x89PNG")
