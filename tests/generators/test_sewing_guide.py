"""The sewing guide draws every piece and how each joins the next: read back from the written
SVG (lxml) and PDF (pypdf), expectations from the parameters (pieces = ceil(turns / turns per
piece), stitch k of piece p = (p - 1) x holes per piece + k)."""

from __future__ import annotations

import math

import pytest
from lxml import etree
from pypdf import PdfReader

from fabkit.derived import derive
from fabkit.params.load import load_preset

SVG = "{http://www.w3.org/2000/svg}"


def _layer(root, name):
    return next(g for g in root.iter(f"{SVG}g") if g.get("id") == name)


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_every_piece_is_drawn_with_its_stitches_and_joins(preset, request):
    bundle = request.getfixturevalue(f"{preset}_laser_bundle")
    design = load_preset(preset)
    f = design.flaps
    pieces = math.ceil(f.turns / f.turns_per_piece)
    assert derive(design).pieces == pieces
    root = etree.parse(str(bundle / "guides" / "sewing-route.svg")).getroot()
    outlines = _layer(root, "PART").findall(f"{SVG}path")
    assert len(outlines) == pieces  # one cut outline per piece
    holes = _layer(root, "HOLES")
    assert len(holes.findall(f"{SVG}circle")) == f.turns * f.flaps_per_turn  # every guide hole
    assert len(holes.findall(f"{SVG}path")) == f.turns * f.slots_per_turn  # every slot
    texts = [t.text for t in _layer(root, "TEXT").iter(f"{SVG}text")]
    per_piece = f.turns_per_piece * f.flaps_per_turn
    for p in range(1, pieces + 1):
        first = (p - 1) * per_piece + 1
        assert any(t.startswith(f"P{p}: stitches {first}-") for t in texts), p
    # the join: the ringed holes of piece p + 1's first loop (every flaps/slots-th flap) go over
    # the slots of piece p's last loop, whose labels name them and the piece they are on
    every = f.flaps_per_turn // f.slots_per_turn
    joins = {t for t in texts if t.startswith("[") and " P" in t}
    expected = {
        f"[{p * per_piece + flap + 1} P{p + 1}]"
        for p in range(1, pieces)
        for flap in range(0, f.flaps_per_turn, every)
    }
    assert joins == expected
    # and the PDF says it in words, one join per pair of pieces
    text = PdfReader(bundle / "guides" / "sewing-route.pdf").pages[0].extract_text()
    for p in range(1, pieces):
        assert f"P{p} to P{p + 1}:" in text.replace("\n", " ")
