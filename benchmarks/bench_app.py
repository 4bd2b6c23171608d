"""`fabkit app`'s speed on a real viser server (issue 25), without a browser: the page's own
handlers run on a server's scene and GUI (the handles a tab's are), so what is timed is the work
from an event reaching the server to its update being queued for sending.

- drag -> green/red shown: the gizmo's handler (membership, certificate, the verdict's text and
  colour, the target's balls and the certificate's tube); budget 50 ms;
- "Synthesize" -> 72 candidates with their workspaces computed, listed best first, and the first
  shown in the scene (its link, the distal link, its workspace surface, the guidance): budget 0.3 s;
  "Next candidate" -> the next one shown (its meshes are sent when it is first shown);
- tendon sliders: shape updates per second (a solve warm-started from the last, and the spline);
  budget at least 30.

Each figure is also given as a ratio to a baseline timed in the same process on the same machine
(numpy: a 256 x 256 matrix product), so that a shared machine's load shows in both.

Run: python benchmarks/bench_app.py [repeats]
"""

from __future__ import annotations

import sys

import numpy as np
from _timing import median_time


def main() -> None:
    import viser

    from fabkit.app.scene import MM
    from fabkit.app.server import AppConfig, ReconfigurePage, Shared
    from fabkit.app.tendon import TendonPage

    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    a = np.random.default_rng(0).standard_normal((256, 256))
    baseline = median_time(lambda: a @ a, 50)
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        shared = Shared(AppConfig())
        page = ReconfigurePage(server, shared)  # a server has a tab's scene, GUI and atomic()
        start = page.state.p5.copy()
        moves = iter(np.random.default_rng(1).normal(0.0, 60.0, (repeats + 1, 3)))

        def drag() -> None:
            page.handles["gizmo"].position = tuple((start + next(moves)) * MM)
            page.dragged()

        drag_s = median_time(drag, repeats)
        page.handles["gizmo"].position = tuple(start * MM)
        page.dragged()
        synth_s = median_time(page.synthesize, max(3, repeats // 4))
        step_s = median_time(lambda: page.show(1), 71)  # each candidate shown for the first time
        tendon = TendonPage(server, AppConfig())
        pulls = iter(np.abs(np.random.default_rng(2).normal(0.0, 2.0, (10 * repeats, 4))))

        def pull() -> None:
            for slider, value in zip(tendon.sliders, next(pulls), strict=True):
                slider._impl.value = float(value)  # the value a drag sets, then its callback
            tendon.pulled()

        pull_s = median_time(pull, 5 * repeats)
    finally:
        server.stop()
    rows = [
        ("baseline (256^2 matmul)", f"{baseline * 1e3:8.3f} ms", "", 1.0),
        ("drag -> verdict sent", f"{drag_s * 1e3:8.2f} ms", "budget 50 ms", drag_s / baseline),
        ("synthesize -> 72 listed", f"{synth_s * 1e3:8.1f} ms", "budget 300 ms", synth_s / baseline),
        ("next candidate -> shown", f"{step_s * 1e3:8.2f} ms", "", step_s / baseline),
        ("tendon slider -> shape", f"{1 / pull_s:8.1f} /s", "budget >= 30/s", pull_s / baseline),
    ]
    for name, value, budget, ratio in rows:
        print(f"{name:<26} {value}  {budget:<15} x{ratio:7.2f} baseline")


if __name__ == "__main__":
    main()
