"""Step figures for the guide: valid PNGs at their size, drawn (not blank), reproducible."""

from __future__ import annotations

import io

import pytest
from PIL import Image

from fabkit.derived import derive
from fabkit.generators.guide_figures import DPI, FIGURES, SIZE_IN, guide_figures
from fabkit.params.load import load_preset


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_every_step_figure_is_a_drawn_png(preset):
    design = load_preset(preset)
    figures = guide_figures(design, derive(design))
    assert list(figures) == list(FIGURES)
    for name, data in figures.items():
        image = Image.open(io.BytesIO(data))
        assert image.format == "PNG"
        assert image.size == (round(SIZE_IN[0] * DPI), round(SIZE_IN[1] * DPI)), name
        grey = image.convert("L")
        dark = sum(grey.histogram()[:128])
        assert dark > 0.002 * image.size[0] * image.size[1], f"{name} is nearly blank"


def test_figures_are_reproducible():
    design = load_preset("tutorial")
    d = derive(design)
    assert FIGURES["hole-over-slot"](design, d) == FIGURES["hole-over-slot"](design, d)
