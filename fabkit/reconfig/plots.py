"""Pictures of the reconfiguration (matplotlib, imported here so that fabkit.reconfig itself needs
only numpy, scipy and trimesh): the reachable regions and a synthesis overview, as PNG bytes."""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import Any

import numpy as np

from fabkit.reconfig.synthesis import Candidate
from fabkit.reconfig.workspace import ReconfigurableWorkspace

REGION_STYLE = {
    "joint": ("tab:blue", "distal joint"),
    "p5": ("tab:green", "end effector, distal joint straight"),
    "p5_free": ("tab:olive", "end effector, distal joint free"),
}


def _frame_3d(ax3: Any, ws: ReconfigurableWorkspace, ext: float) -> None:
    """Equal axes, ``ext`` mm either side of the base axis (x, y) and of the base height (z)."""
    ax3.set_box_aspect((1, 1, 1))
    for setter in (ax3.set_xlim, ax3.set_ylim):
        setter(-ext, ext)
    ax3.set_zlim(ws.base_height - ext, ws.base_height + ext)
    ax3.set_xlabel("x (mm)")
    ax3.set_ylabel("y (mm)")
    ax3.set_zlabel("z (mm)")


def _figure(size: tuple[float, float]) -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    return Figure(figsize=size, dpi=110)


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", metadata={"Software": "fabkit"})
    return buf.getvalue()


def _section(ax: Any, ws: ReconfigurableWorkspace, which: str, alpha: float = 0.35) -> None:
    """The region's section through the base axis (both sides: the profile and its mirror)."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    colour, label = REGION_STYLE[which]
    for sign in (1.0, -1.0):
        verts, codes = [], []
        for lp in ws.boundary(which):
            pts = lp * [sign, 1.0]
            verts += [*pts, pts[0]]
            codes += [Path.MOVETO] + [Path.LINETO] * (len(pts) - 1) + [Path.CLOSEPOLY]
        patch = PathPatch(
            Path(np.array(verts), codes),
            facecolor=colour,
            edgecolor=colour,
            alpha=alpha,
            lw=0.8,
            label=label if sign > 0 else None,
        )
        ax.add_patch(patch)


def workspace_png(ws: ReconfigurableWorkspace, which: str = "p5", title: str | None = None) -> bytes:
    """The region: its section through the base axis with the chapter's curves' region of the
    joint for reference, and the solid in 3D."""
    fig = _figure((11.0, 5.2))
    ax = fig.add_subplot(1, 2, 1)
    regions = ["joint"] if which == "joint" else ["joint", which]
    for w in reversed(regions):
        _section(ax, ws, w)
    ext = ws.extent(which)
    ax.plot([0, 0], [ws.base_height - ext, ws.base_height + ext], color="0.5", lw=0.6, ls="--")
    ax.plot([0, 0], [0, ws.base_height], color="k", lw=4, solid_capstyle="butt")
    ax.set_xlim(-ext * 1.02, ext * 1.02)
    ax.set_ylim(ws.base_height - ext * 1.02, ws.base_height + ext * 1.02)
    ax.set_aspect("equal")
    ax.set_xlabel("distance from the base axis (mm), both sides")
    ax.set_ylabel("z (mm)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title("section through the base axis", fontsize=10)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    v, f = ws.mesh_arrays(which, 48)
    keep = v[f][:, :, 1].min(axis=1) <= 0  # cut away the half y > 0 to show the inside
    colour = REGION_STYLE[which][0]
    ax3.plot_trisurf(v[:, 0], v[:, 1], v[:, 2], triangles=f[keep], color=colour, alpha=0.5, linewidth=0)
    _frame_3d(ax3, ws, ext)
    ax3.view_init(elev=18, azim=-60)
    ax3.set_title(f"{REGION_STYLE[which][1]}: {ws.volume_m3(which):.3f} m$^3$ (half cut away)", fontsize=10)
    fig.suptitle(
        title
        or f"reconfigurable workspace (r_min {ws.r_min:g} mm, L {ws.length_min:g}-"
        f"{ws.length_max:g} mm, a {ws.bend_max:g} rad)",
        fontsize=11,
    )
    return _png(fig)


def synthesis_png(
    ws: ReconfigurableWorkspace, candidates: Sequence[Candidate], p5: Any, p6: Any, title: str | None = None
) -> bytes:
    """Overview of a synthesis: the target in the regions' section (left) and the best candidate
    in 3D with its workspace surface and the other candidates' distal axes (right)."""
    p5 = np.asarray(p5, dtype=float)
    p6 = np.asarray(p6, dtype=float)
    fig = _figure((12.0, 5.6))
    ax = fig.add_subplot(1, 2, 1)
    for w in ("p5", "joint"):
        _section(ax, ws, w, alpha=0.25)
    azimuth = np.arctan2(p5[1], p5[0])
    e = np.array([np.cos(azimuth), np.sin(azimuth), 0.0])

    def meridian(p: np.ndarray) -> np.ndarray:
        return np.stack([p @ e, p[..., 2]], -1)

    for c in candidates:
        if c.link_shape is None:
            continue
        line = c.link_shape.centre_line(80)
        side = np.sign(np.array(c.link_shape.direction) @ e) or 1.0
        rho = np.hypot(line[:, 0], line[:, 1]) * side
        ax.plot(rho, line[:, 2], color="tab:orange", lw=0.6, alpha=0.5)
    q5, q6 = meridian(p5), meridian(p6)
    ax.plot(*q5, marker="*", color="red", ms=12, label="P5 (target)", ls="")
    ax.plot(*q6, marker="o", color="darkorange", ms=6, label="P6", ls="")
    ext = ws.extent("p5")
    ax.set_xlim(-ext, ext)
    ax.set_ylim(ws.base_height - ext, ws.base_height + ext)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_xlabel("along the target's azimuth (mm)")
    ax.set_ylabel("z (mm)")
    n_valid = sum(c.valid for c in candidates)
    ax.set_title(f"{n_valid} valid candidates (link centre lines in their bending planes)", fontsize=10)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    if candidates:
        best = candidates[0]
        v, f = best.workspace_vertices, best.workspace_faces
        ax3.plot_trisurf(v[:, 0], v[:, 1], v[:, 2], triangles=f, color="tab:purple", alpha=0.12, linewidth=0)
        for c in candidates[1:]:
            ax3.plot(*c.points[3:5].T, color="0.5", lw=0.8, alpha=0.6)
        if best.link_shape is not None:
            line = np.vstack([best.link_shape.centre_line(100), best.link_shape.joint_point])
            ax3.plot(*line.T, color="tab:orange", lw=3, label="link")
        ax3.plot(*best.points[3:5].T, color="k", lw=4, label="distal axis P3 P4")
        foot = best.link_shape.joint_point if best.link_shape is not None else best.points[3:5].mean(0)
        ax3.plot(*np.array([foot, best.points[5]]).T, color="0.3", lw=3, label="distal link")
        ax3.plot([0, 0], [0, 0], [0, ws.base_height], color="k", lw=6)
        ax3.set_title(
            f"best: candidate {best.index} (psi {np.degrees(best.dihedral):.0f} deg, score {best.score:.2f})",
            fontsize=10,
        )
    ax3.scatter(*p5, color="red", s=60, marker="*")
    _frame_3d(ax3, ws, ext)
    ax3.legend(loc="upper left", fontsize=8)
    fig.suptitle(title or f"synthesis for P5 = {np.round(p5, 1).tolist()} mm", fontsize=11)
    return _png(fig)
