"""A schematic as the PDF guide draws it, read back with poppler (pdftoppm's raster, pdftotext's
word boxes): one scale for both axes in an equal panel, the view centred in its box, labels as
text where their anchor puts them."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

from fabkit.generators.schematic import Label, Panel, Schematic, Style
from tests.pdf_pages import first_page

pytestmark = pytest.mark.skipif(
    shutil.which("pdftoppm") is None or shutil.which("pdftotext") is None, reason="needs poppler"
)
DPI = 144


def _pdf(schematic: Schematic, tmp_path):
    from reportlab.graphics import renderPDF

    from fabkit.exporters.pdf import schematic_drawing

    path = tmp_path / "figure.pdf"
    path.write_bytes(renderPDF.drawToString(schematic_drawing(schematic)))
    return path


def _raster(pdf) -> np.ndarray:
    return first_page(pdf, DPI, "L")


def test_an_equal_panel_draws_a_square_as_a_square_centred_in_its_box(tmp_path):
    from fabkit.exporters.pdf import SCHEMATIC_PAD_PT

    # a view twice as wide as tall in a box of another shape: the square keeps its shape
    panel = Panel((0, 100), (0, 50))
    panel.rectangle(45, 20, 10, 10, Style(None, "#000000"))
    image = _raster(_pdf(Schematic("square", [panel], size_in=(4.0, 3.0)), tmp_path))
    rows, cols = np.nonzero(image < 128)
    height, width = np.ptp(rows) + 1, np.ptp(cols) + 1
    assert width == pytest.approx(height, abs=2)
    # one scale: the box's width limits it (4 in wide for a 2:1 view, 3 in tall)
    box_w = 4.0 * 72 - 2 * SCHEMATIC_PAD_PT
    scale_px = box_w / 100 * DPI / 72
    assert width == pytest.approx(10 * scale_px, abs=2)
    # centred: the square's middle is the page's middle
    assert cols.mean() == pytest.approx(image.shape[1] / 2, abs=2)
    assert rows.mean() == pytest.approx(image.shape[0] / 2, abs=2)


def test_labels_are_text_anchored_where_they_say(tmp_path):
    from lxml import etree

    panel = Panel((0, 100), (0, 100), equal=False)
    panel.add(
        Label((0.5, 0.5), "middle", ha="center", va="center", in_panel=True),
        Label((0, 100), "corner", ha="left", va="top"),
    )
    pdf = _pdf(Schematic("labels", [panel], size_in=(3.0, 3.0)), tmp_path)
    html = subprocess.run(["pdftotext", "-bbox", str(pdf), "-"], capture_output=True, check=True).stdout
    words = {w.text: w for w in etree.fromstring(html, etree.HTMLParser()).iter("word")}
    assert set(words) == {"middle", "corner"}
    box = {k: [float(w.get(a)) for a in ("xmin", "ymin", "xmax", "ymax")] for k, w in words.items()}
    x0, y0, x1, y1 = box["middle"]
    assert (x0 + x1) / 2 == pytest.approx(3 * 72 / 2, abs=1.5)
    assert (y0 + y1) / 2 == pytest.approx(3 * 72 / 2, abs=3)
    from fabkit.exporters.pdf import SCHEMATIC_PAD_PT

    x0, y0, _, _ = box["corner"]  # y down from the page's top
    assert x0 == pytest.approx(SCHEMATIC_PAD_PT, abs=1.5)
    assert y0 == pytest.approx(SCHEMATIC_PAD_PT, abs=3)
