"""Radii and heights of the printed terminations, as numbers (docs/spine.md): the rules check them
and the CAD generator builds from them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fabkit.params.model import LinkDesign


@dataclass(frozen=True)
class TerminationLayout:
    """Radii and heights of a termination, z from the flange's underside (its print bed) up to the
    end support's face on the link side (mm)."""

    flange_radius: float
    flange_top: float
    collar_radius: float
    collar_top: float
    outer_seat_radius: float  # outer membrane seat, further down (chapter)
    outer_seat_top: float
    inner_seat_radius: float  # inner membrane, with the layers over it
    inner_seat_top: float
    support_radius: float
    support_top: float
    bore: float
    channel_radius: float  # radial position of the vacuum channel
    channel_diameter: float
    socket_depth: float
    bolt_depth: float
    pocket_radius: float  # the body is hollow inside the bolt circle, open to the flange side
    pocket_top: float


def termination_layout(design: LinkDesign | Any, radius: Any, layer_stack: Any, min_wall: Any
                       ) -> TerminationLayout:
    """The termination of ``design`` around a layer stack ``layer_stack`` (mm) thick centred on the
    tube radius ``radius`` (mm); ``min_wall`` is the printer's thinnest wall (mm). Broadcasts over
    a batch (:class:`~fabkit.derived.arrays.DesignArrays`): then every field is an array."""
    t, s = design.terminations, design.spine
    outer_seat = radius + layer_stack / 2
    inner_seat = radius - layer_stack / 2 - design.membranes.thickness
    channel_r = outer_seat - min_wall - t.port_channel_diameter / 2
    collar = np.maximum(outer_seat, channel_r + t.port_outer_diameter / 2) + t.wall
    flange = np.maximum(collar, t.bolt_circle_diameter / 2 + t.bolt_diameter / 2 + t.wall)
    support_top = t.length
    inner_top = support_top - s.end_support
    outer_top = inner_top - t.seat_length
    collar_top = outer_top - t.seat_length
    return TerminationLayout(
        flange_radius=flange, flange_top=t.flange_thickness, collar_radius=collar,
        collar_top=collar_top, outer_seat_radius=outer_seat, outer_seat_top=outer_top,
        inner_seat_radius=inner_seat, inner_seat_top=inner_top,
        support_radius=s.segment_diameter / 2, support_top=support_top, bore=s.bore,
        channel_radius=channel_r, channel_diameter=t.port_channel_diameter,
        socket_depth=np.maximum(collar_top - t.wall, 0.0),
        bolt_depth=np.minimum(8.0, np.maximum(collar_top - t.wall, 0.0)),
        pocket_radius=np.minimum(np.minimum(t.bolt_circle_diameter / 2 - t.bolt_diameter / 2 - t.wall,
                                            channel_r - t.port_outer_diameter / 2 - t.wall),
                                 inner_seat - 2 * t.wall),
        pocket_top=inner_top - t.wall)
