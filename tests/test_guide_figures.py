"""Step figures for the guide: valid SVG (lxml) with their labels as text, drawn (not blank),
reproducible."""

from __future__ import annotations

import pytest
from lxml import etree

from fabkit.derived import derive
from fabkit.generators.guide_figures import FIGURES, guide_figures
from fabkit.params.load import load_preset

SVG = "{http://www.w3.org/2000/svg}"


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_every_step_figure_is_a_drawn_svg_with_text_labels(preset):
    design = load_preset(preset)
    figures = guide_figures(design, derive(design))
    assert list(figures) == list(FIGURES)
    for name, data in figures.items():
        root = etree.fromstring(data)
        assert root.tag == f"{SVG}svg", name
        texts = [t for t in root.iter(f"{SVG}text") if "".join(t.itertext()).strip()]
        assert len(texts) >= 2, f"{name}: its labels are not text"
        assert len(list(root.iter(f"{SVG}path"))) >= 3, f"{name} is nearly blank"


def test_figures_are_reproducible():
    design = load_preset("tutorial")
    d = derive(design)
    make = FIGURES["hole-over-slot"][1]
    assert make(design, d) == make(design, d)
