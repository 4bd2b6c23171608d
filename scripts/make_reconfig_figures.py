"""Render the pictures of docs/reconfiguration.md and the README from the code.

Run: python scripts/make_reconfig_figures.py   (writes docs/images/reconfig-*.png)
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fabkit.api import load_robot as robot_from_file  # noqa: E402
from fabkit.reconfig import ReconfigurableWorkspace, synthesize_topologies  # noqa: E402
from fabkit.reconfig.curves import chapter_cycloid, chapter_involute, cycloid, involute  # noqa: E402
from fabkit.reconfig.plots import synthesis_png, workspace_png  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "docs" / "images"
R, LMIN, LMAX, A = 110.0, 550.0, 700.0, 5.0


def curves_figure(path: Path) -> None:
    ws = ReconfigurableWorkspace.chapter()
    fig, axes = plt.subplots(1, 2, figsize=(12, 6.4), dpi=110)
    ax = axes[0]
    t = np.linspace(0, A, 400)
    ax.plot(
        *chapter_involute(t, R, A).T,
        color="tab:red",
        ls="--",
        lw=1.2,
        label="chapter's involute (L_min = r a)",
    )
    ax.plot(
        *chapter_cycloid(-t, R, LMIN).T, color="tab:green", ls="--", lw=1.2, label="chapter's cycloid (L_min)"
    )
    ax.plot(*involute(t, R, LMAX).T, color="tab:red", lw=2, label="involute of L_max (outer boundary)")
    ax.plot(*cycloid(-t, R, LMAX).T, color="tab:green", lw=2, label="cycloid of L_max")
    end = np.array([R * (1 - math.cos(A)), R * math.sin(A)])
    m2 = LMAX - R * A
    chord = np.array([end + m2 * np.array([0.0, 1.0]), end + m2 * np.array([math.sin(A), math.cos(A)])])
    ax.plot(*chord.T, color="tab:purple", lw=2, label="bend limit a: arc a, straight ends (L_max)")
    circle = np.linspace(0, 2 * np.pi, 200)
    ax.plot(
        R * (1 - np.cos(circle)), R * np.sin(circle), color="0.6", lw=0.8, ls=":", label="circle of r_min"
    )
    for shape_pts in _examples():
        ax.plot(*shape_pts.T, color="0.3", lw=1)
        ax.plot(*shape_pts[-1], "o", color="0.3", ms=3)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel("u: towards the bend (mm)")
    ax.set_ylabel("v: along the base axis (mm)")
    ax.set_title("tips of a planar link bent one way (r_min 110, L 550-700 mm, a 5 rad)", fontsize=10)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
    ax = axes[1]
    for lp in ws.boundary("joint"):
        c = np.vstack([lp, lp[:1]])
        ax.fill(c[:, 0], c[:, 1], color="tab:blue", alpha=0.3)
        ax.plot(c[:, 0], c[:, 1], color="tab:blue", lw=1)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel("distance from the base axis (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_title(
        f"the region revolved: profile of the joint region ({ws.volume_m3('joint'):.3f} m$^3$)", fontsize=10
    )
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _examples() -> list[np.ndarray]:
    """Centre lines (n, 2) of a few shapes in the bending plane."""
    out = []
    for segs in (
        [(R * 2.0, 1 / R), (LMAX - R * 2.0, 0.0)],
        [(300.0, 0.0), (R * 2.5, 1 / R)],
        [(R * 1.0, 1 / R), (200.0, 0.0), (R * 1.5, 1 / R), (LMIN - R * 2.5 - 200.0, 0.0)],
        [(LMAX * 0.5, 1 / 600.0), (LMAX * 0.5, 1 / 300.0)],
    ):
        u = v = th = 0.0
        pts = [(0.0, 0.0)]
        for length, k in segs:
            for s in np.linspace(0, length, 40)[1:]:
                ds = length / 39
                th2 = th + k * ds
                if k:
                    u, v = u + (math.cos(th) - math.cos(th2)) / k, v + (math.sin(th2) - math.sin(th)) / k
                else:
                    u, v = u + ds * math.sin(th), v + ds * math.cos(th)
                th = th2
                pts.append((u, v))
                del s
        out.append(np.array(pts))
    return out


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    curves_figure(OUT / "reconfig-curves.png")
    robot, spec, _ = robot_from_file(None)
    ws = ReconfigurableWorkspace.chapter(
        base_height=spec.base.height, joint_offset=spec.distal.joint_offset, reach=spec.distal.reach
    )
    (OUT / "reconfig-workspace.png").write_bytes(
        workspace_png(
            ws, "p5", "the chapter's robot: reconfigurable workspace of the distal joint and the end effector"
        )
    )
    (OUT / "reconfig-workspace-free.png").write_bytes(workspace_png(ws, "p5_free"))
    p5 = np.array([-736.9, -73.7, 663.1])
    p6 = np.array([-600.0, -60.0, 640.0])
    cands = synthesize_topologies(robot, p5, p6, workspace=ws)
    (OUT / "reconfig-synthesis.png").write_bytes(
        synthesis_png(
            ws,
            cands,
            p5,
            p6,
            f"synthesis for P5 = {p5.tolist()} mm, P6 = {p6.tolist()} mm (72 dihedral samples)",
        )
    )
    for name in sorted(OUT.glob("reconfig-*.png")):
        print(name)


if __name__ == "__main__":
    main()
