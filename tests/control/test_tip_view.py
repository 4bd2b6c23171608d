"""The tip view of `fabkit control solve -o shape.png` labels every tendon inside the picture
(issue 28: the label of tendon 3, on the side the robot did not bend to, fell outside it)."""

from __future__ import annotations

import numpy as np

from fabkit.control.plots import shape_figure


def test_tip_view_labels_every_tendon_inside_the_view():
    radius = 15.0
    s = np.linspace(0, 1, 50)
    bent = np.column_stack([26 * s**2, 0 * s, 210 * s])  # bent towards tendon 1 (+x)
    plt, fig = shape_figure([bent], ["tip"], radius)
    try:
        fig.canvas.draw()
        tip = fig.axes[2]
        labels = {t.get_text(): t for t in tip.texts}
        assert sorted(labels) == ["1", "2", "3", "4"]
        renderer = fig.canvas.get_renderer()
        view = tip.get_window_extent(renderer)
        for name, text in labels.items():
            box = text.get_window_extent(renderer)
            assert view.x0 <= box.x0 and box.x1 <= view.x1 and view.y0 <= box.y0 and box.y1 <= view.y1, name
    finally:
        plt.close(fig)
