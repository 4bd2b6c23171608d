"""The axial stack-up of the assembled link, from one set of numbers (docs/assembly.md).

Assembly frame: z along the link axis from the proximal termination's mounting face (z = 0). Each
termination holds, from its mounting face, the flange, the collar, the outer-membrane seat, the
layer and inner-membrane seat and the end support (heights in fabkit.derived.termination); the
spine's free span, the segments and the G + 1 gaps at neutral length, runs between the two
end-support faces. The layer tube and the inner membrane run from the outer end of one layer seat
to the other's (so each covers its whole seat), the outer membrane from the top of one collar to
the other's (over the layers and its own seats). Broadcasts over numpy arrays.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def spine_span(segments: ArrayLike, segment_height: ArrayLike, gap: ArrayLike) -> Any:
    """Free span (mm) of the spine between the end-support faces: n w + (n + 1) G."""
    n = np.asarray(segments, float)
    return n * np.asarray(segment_height) + (n + 1.0) * np.asarray(gap)


def layer_tube_length(span: ArrayLike, termination_length: ArrayLike, layer_seat_start: ArrayLike) -> Any:
    """Trimmed length (mm) of the layer tube: span + 2 (termination length - seat start), the
    seat start being the height of the layer seat's outer end on the termination."""
    return np.asarray(span) + 2.0 * (np.asarray(termination_length) - np.asarray(layer_seat_start))


def untrimmed_length(
    loops: ArrayLike, pitch: ArrayLike, strip_height: ArrayLike, flap_length: ArrayLike, alpha_rad: ArrayLike
) -> Any:
    """Axial extent (mm) of the sewn tube before trimming: (N - 1) d + (h + 2L) cos(alpha)."""
    return np.asarray(loops, float) * np.asarray(pitch) + (
        np.asarray(strip_height) + 2.0 * np.asarray(flap_length)
    ) * np.cos(alpha_rad)


def tube_ends(middle: ArrayLike, tube_length: ArrayLike) -> tuple[Any, Any]:
    """Heights (mm) of the layer tube's two ends (the outer ends of the layer seats), in the wrap's
    frame (z = 0 on the first loop's strip centre line at its start): ``tube_length`` apart,
    centred on ``middle``, the middle of the sewn junctions (fabkit.derived.ends). The sewn loops
    are trimmed a seat and a clearance inside them."""
    half = np.asarray(tube_length) / 2.0
    return np.asarray(middle) - half, np.asarray(middle) + half
