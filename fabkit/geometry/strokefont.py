"""Text as single-stroke vector lines (the Hershey "futural" font), for laser files.

Laser software drops or substitutes DXF TEXT and SVG <text>; a vector-engraved single-stroke
font is what an engraver draws as it is, once per stroke. The font comes from the Hershey-Fonts
package (the public-domain Hershey glyphs); this module only scales, places and turns them.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

FONT = "futural"
_CAP_TOP, _BASELINE = -12.0, 9.0  # Hershey units of a capital's top and its baseline (y down)


@lru_cache(maxsize=1)
def _font():
    from HersheyFonts import HersheyFonts

    font = HersheyFonts()
    font.load_default_font(FONT)
    return font


@lru_cache(maxsize=4096)
def _unit_strokes(text: str) -> tuple[tuple[tuple[float, float], ...], ...]:
    """Strokes of ``text`` with capital height 1, baseline at y = 0, y up, starting at x = 0."""
    scale = 1.0 / (_BASELINE - _CAP_TOP)
    strokes = []
    for stroke in _font().strokes_for_text(text):
        strokes.append(tuple(((x * scale), (_BASELINE - y) * scale) for x, y in stroke))
    if not strokes:
        return ()
    x0 = min(x for s in strokes for x, _ in s)
    return tuple(tuple((x - x0, y) for x, y in s) for s in strokes)


def text_width(text: str, height: float) -> float:
    """Width (mm) of ``text`` drawn with capital height ``height`` (mm)."""
    strokes = _unit_strokes(text)
    return height * max((x for s in strokes for x, _ in s), default=0.0)


def text_strokes(
    text: str, height: float, position: tuple[float, float], rotation_deg: float = 0.0, centred: bool = False
) -> list[np.ndarray]:
    """The strokes of ``text`` as open polylines, each an (n, 2) array in mm.

    Parameters
    ----------
    text : the characters (ASCII).
    height : capital height, mm.
    position : the start of the baseline, or the middle of the text when ``centred``, mm.
    rotation_deg : turn of the baseline from +x, counter-clockwise, degrees.
    centred : ``position`` is the centre of the text box (capital height), not its start.
    """
    strokes = [np.asarray(s, float) * height for s in _unit_strokes(text)]
    if centred:
        shift = np.array([text_width(text, height) / 2, height / 2])
        strokes = [s - shift for s in strokes]
    a = math.radians(rotation_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    origin = np.asarray(position, float)
    return [s @ rot.T + origin for s in strokes if len(s) >= 2]
