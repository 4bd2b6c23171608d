"""The one writer's artefacts as a script sees them."""

from __future__ import annotations

from fabkit.bundle.writer import Product


def test_printing_a_product_shows_its_size_not_its_bytes():
    product = Product("flap-sheet", "laser/flap-sheet-01.dxf", b"0\nSECTION\n" * 100_000, "laser")
    text = repr(product)
    assert len(text) < 120
    assert "laser/flap-sheet-01.dxf" in text and "1000000 bytes" in text and "SECTION" not in text
