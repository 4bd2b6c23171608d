"""Step figures for the guide: schematics with their labels as text, drawn (not blank), all of
each drawing inside its panel's view, reproducible."""

from __future__ import annotations

import pytest

from fabkit.derived import derive
from fabkit.generators.guide_figures import FIGURES, guide_figures
from fabkit.generators.schematic import Arrow, Callout, Disc, Label, Poly, Schematic
from fabkit.params.load import load_preset


def _points(item) -> list[tuple[float, float]]:
    if isinstance(item, Poly):
        return list(item.points)
    if isinstance(item, Disc):
        (x, y), r = item.centre, item.radius
        return [(x - r, y - r), (x + r, y + r)]
    if isinstance(item, Arrow):
        return [item.start, item.end]
    if isinstance(item, Callout):
        return [item.target, item.label.at]
    if isinstance(item, Label) and not item.in_panel:
        return [item.at]
    return []


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_every_step_figure_is_drawn_labelled_and_inside_its_view(preset):
    design = load_preset(preset)
    figures = guide_figures(design, derive(design))
    assert list(figures) == list(FIGURES)
    for name, figure in figures.items():
        assert isinstance(figure, Schematic), name
        assert len([t for t in figure.labels if t.strip()]) >= 2, f"{name}: fewer than two labels"
        drawn = [i for p in figure.panels for i in p.items if not isinstance(i, Label)]
        assert len(drawn) >= 3, f"{name} is nearly blank"
        for panel in figure.panels:
            (x0, x1), (y0, y1) = panel.xlim, panel.ylim
            for item in panel.items:
                for x, y in _points(item):
                    assert x0 - 1e-9 <= x <= x1 + 1e-9 and y0 - 1e-9 <= y <= y1 + 1e-9, (name, item)


def test_figures_are_reproducible():
    design = load_preset("tutorial")
    d = derive(design)
    make = FIGURES["hole-over-slot"][1]
    assert make(design, d) == make(design, d)
