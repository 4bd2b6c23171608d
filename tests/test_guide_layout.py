"""The guide's step pages as a reader sees them, read with poppler's pdftotext -bbox (word boxes in
points): every figure carries the number of the step it belongs to, no two words (figure labels
included: the step figures are vector graphics whose text stays text) overlap, and the trim step
quotes the trimmed tube length."""

from __future__ import annotations

import re
import shutil
import subprocess
from itertools import combinations

import pytest
from lxml import etree

from fabkit.derived import derive
from fabkit.params.load import load_preset

pytestmark = pytest.mark.skipif(shutil.which("pdftotext") is None, reason="needs poppler's pdftotext")


def _pages(pdf) -> list[list[tuple[float, float, float, float, str]]]:
    """Words of every page: (x0, y0, x1, y1, text), y downwards, points."""
    html = subprocess.run(["pdftotext", "-bbox", str(pdf), "-"], capture_output=True, check=True).stdout
    root = etree.fromstring(html, etree.HTMLParser())
    return [
        [
            (
                float(w.get("xmin")),
                float(w.get("ymin")),
                float(w.get("xmax")),
                float(w.get("ymax")),
                w.text or "",
            )
            for w in page.iter("word")
        ]
        for page in root.iter("page")
    ]


def _step_pages(pages):
    """(step number, words) of every page from Step 1 to the end of the steps."""
    step, out = 0, []
    for words in pages:
        for a, b in zip(words, words[1:], strict=False):
            if a[4] == "Step" and re.fullmatch(r"\d+:", b[4]):
                step = int(b[4][:-1])
        if any(w[4] == "Design-rule" for w in words) and step:
            break
        if step:
            out.append((step, words))
    return out


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_every_figure_is_numbered_by_its_step(preset, full_bundles):
    steps = _step_pages(_pages(full_bundles[preset] / "assembly-guide.pdf"))
    assert {s for s, _ in steps} == set(range(1, 11))  # ten steps (issue 23: the passive layers)
    numbers = []
    for step, words in steps:
        for a, b in zip(words, words[1:], strict=False):
            if a[4] == "Figure" and re.fullmatch(r"\d+[a-h]?:", b[4]):
                numbers.append(b[4][:-1])
                assert int(re.match(r"\d+", b[4])[0]) == step, (step, b[4])
    assert len(numbers) == len(set(numbers)) >= 9  # each once
    for n in {re.match(r"\d+", x)[0] for x in numbers}:
        mine = [x for x in numbers if re.match(r"\d+", x)[0] == n]
        assert mine == ([n] if len(mine) == 1 else [f"{n}{c}" for c in "abcdefgh"[: len(mine)]])


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_no_two_labels_overlap_on_the_step_pages(preset, full_bundles):
    steps = _step_pages(_pages(full_bundles[preset] / "assembly-guide.pdf"))
    labels = 0
    for step, words in steps:
        boxes = [w for w in words if w[4].strip()]
        labels += len(boxes)
        for a, b in combinations(boxes, 2):
            dx = min(a[2], b[2]) - max(a[0], b[0])
            dy = min(a[3], b[3]) - max(a[1], b[1])
            assert dx <= 0.5 or dy <= 0.5, f"step {step}: {a[4]!r} overlaps {b[4]!r}"
    assert labels > 500  # the figures' labels are text the reader finds


def test_trim_step_draws_the_trim_line_and_quotes_the_trimmed_length(full_bundles):
    design = load_preset("tutorial")
    t = design.terminations
    length = derive(design).layer_tube_length_mm
    loops = length - 2 * (t.seat_length + t.layer_clearance)  # trimmed inside both seats
    steps = _step_pages(_pages(full_bundles["tutorial"] / "assembly-guide.pdf"))
    text = " ".join(w[4] for step, words in steps if step == 4 for w in words)
    assert "TRIM" in text and f"{loops:.1f}" in text and "19 junctions" in text
    assert f"trimmed loops {loops:.1f} mm" in text and "Figure 4:" in text  # the figure's label
    # the next step cuts the passive layers the seats hold, and the whole tube is as long as before
    passive = " ".join(w[4] for step, words in steps if step == 5 for w in words)
    assert "passive-layers-01.dxf" in passive and f"{length:.1f}" in passive and "Figure 5:" in passive
