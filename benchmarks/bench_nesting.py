"""Nesting benchmark: sheets and utilisation of the flap pieces, before (columns of upright
pieces, ``nest``) and after (rotation-aware bottom-left on the real outlines, ``nest_turning``),
for both presets and a long link (tests/fixtures/designs/link-40mm-120deg.toml).

Run: ``PYTHONPATH=$PWD python benchmarks/bench_nesting.py``. Times are ratios against the
baseline run in the same process; utilisation is the pieces' area over the sheets' area.
"""

from __future__ import annotations

import time
from pathlib import Path

from fabkit.derived import derive
from fabkit.generators.laser import _piece_frame
from fabkit.geometry.flap_pattern import pattern_pieces
from fabkit.geometry.nesting import nest, nest_turning, utilisation
from fabkit.params.load import load_design, load_preset

LONG_LINK = Path(__file__).parents[1] / "tests" / "fixtures" / "designs" / "link-40mm-120deg.toml"


def main() -> None:
    print(
        f"{'design':22s} {'pieces':>6s} {'sheets before':>13s} {'util.':>6s} "
        f"{'sheets after':>12s} {'util.':>6s} {'time ratio':>10s}"
    )
    for name, design in (
        ("tutorial", load_preset("tutorial")),
        ("chapter", load_preset("chapter")),
        ("40 mm, 120 deg link", load_design(LONG_LINK)),
    ):
        d, lz = derive(design), design.laser
        usable = (d.laser_usable_width_mm, d.laser_usable_height_mm)
        polys = [_piece_frame(p, lz.kerf / 2, usable)[1] for p in pattern_pieces(design, d)]
        args = (lz.bed_width, lz.bed_height, lz.margin, lz.spacing)
        t0 = time.perf_counter()
        before = max(p.sheet for p in nest(polys, *args, reserve_bottom=lz.label_strip)) + 1
        t1 = time.perf_counter()
        after = max(p.sheet for p in nest_turning(polys, *args, reserve_bottom=lz.label_strip)) + 1
        t2 = time.perf_counter()
        ub = utilisation(polys, before, lz.bed_width, lz.bed_height)
        ua = utilisation(polys, after, lz.bed_width, lz.bed_height)
        print(
            f"{name:22s} {len(polys):6d} {before:13d} {ub:6.1%} {after:12d} {ua:6.1%} "
            f"{(t2 - t1) / max(t1 - t0, 1e-9):10.0f}"
        )


if __name__ == "__main__":
    main()
