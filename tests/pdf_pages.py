"""Rasterising the PDF pages fabkit writes with poppler's pdftoppm: the tests' independent
renderer of the guides."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np


def first_page(pdf: Path, dpi: int, mode: str = "RGB") -> np.ndarray:
    """The first page of ``pdf`` as poppler draws it at ``dpi``, as an array of Pillow ``mode``
    (the PNG is written beside the PDF)."""
    from PIL import Image

    stem = pdf.with_suffix("")
    subprocess.run(["pdftoppm", "-r", str(dpi), "-png", "-singlefile", str(pdf), str(stem)], check=True)
    return np.asarray(Image.open(stem.with_suffix(".png")).convert(mode))
