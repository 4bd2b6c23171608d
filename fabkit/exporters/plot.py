"""Pictures as PNG bytes (matplotlib, Agg backend)."""

from __future__ import annotations

import io

import numpy as np


def workspace_png(vertices: np.ndarray, faces: np.ndarray, points: np.ndarray, title: str,
                  size_px: int = 900) -> bytes:
    """A shaded view of a workspace mesh with the robot's points P0..P5 drawn in."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    ax = fig.add_subplot(projection="3d")
    tris = vertices[faces]
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    shade = np.abs((normals / np.where(lengths > 0, lengths, 1)) @ np.array([0.3, -0.4, 0.87]))
    colours = plt.cm.viridis(0.25 + 0.6 * shade)
    colours[:, 3] = 0.35
    ax.add_collection3d(Poly3DCollection(tris, facecolors=colours, edgecolors="none"))
    chain = points[[1, 2, 3, 4, 5]]
    ax.plot(*points[[1, 2]].T, color="black", lw=3, label="base axis P1-P2")
    ax.plot(*points[[1, 3]].T, color="tab:orange", lw=2, label="malleable link topology (P1-P3)")
    ax.plot(*points[[3, 4]].T, color="black", lw=3, label="distal axis P3-P4")
    ax.plot(*points[[3, 5]].T, color="tab:red", lw=2, label="distal link P3-P5")
    ax.scatter(*chain.T, color="black", s=12)
    for i, p in enumerate(points):
        ax.text(*p, f" P{i}", fontsize=8)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre, strict=True):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=7)
    return _png(fig)


def drawing_png(drawing, dpi: int = 60) -> bytes:
    """A Drawing2D (a laser sheet) as a PNG preview at its true proportions."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from fabkit.generators.drawing import Circle, Line, Polyline, Text, entity_points

    inch = 25.4
    fig = plt.figure(figsize=(drawing.width / inch, drawing.height / inch), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, drawing.width)
    ax.set_ylim(0, drawing.height)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.add_patch(plt.Rectangle((0, 0), drawing.width, drawing.height, fill=False, lw=1,
                               edgecolor="#999999"))
    for e in drawing.entities:
        colour = e.layer.rgb
        if isinstance(e, Polyline | Circle):
            pts = entity_points(e)
            pts = np.vstack([pts, pts[:1]]) if (isinstance(e, Circle) or e.closed) else pts
            ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=0.5)
        elif isinstance(e, Line):
            ax.plot(*np.array([e.start, e.end]).T, color=colour, lw=0.7)
        elif isinstance(e, Text):
            ax.text(*e.position, e.text, rotation=e.rotation, fontsize=e.height * 72 / inch * 1.4,
                    color=colour, rotation_mode="anchor",
                    va="center" if e.centred else "baseline", ha="center" if e.centred else "left")
    return _png(fig, dpi=dpi)


def _frame_3d(ax, lo: np.ndarray, hi: np.ndarray, elevation: float, azimuth: float,
              title: str) -> None:
    """True-proportion 3D axes around the box lo..hi (mm)."""
    for setter, a, b in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lo, hi, strict=True):
        setter(a, b)
    ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-6)))
    ax.view_init(elevation, azimuth)
    ax.tick_params(labelsize=6)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.set_title(title)


def _png(fig, **kwargs) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None}, **kwargs)
    plt.close(fig)
    return buf.getvalue()


def meshes_png(meshes: list[tuple[np.ndarray, np.ndarray, str]], title: str, size_px: int = 700,
               elevation: float = 20.0, azimuth: float = -60.0, max_faces: int = 60000,
               labels: list[tuple[tuple[float, float, float], str]] = ()) -> bytes:
    """A shaded 3D view of meshes ((vertices, faces, colour) each), equal axes, in mm."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.colors as mcolors
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    ax = fig.add_subplot(projection="3d")
    light = np.array([0.4, -0.5, 0.77])
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    all_tris, all_colours = [], []
    budget = max(1, max_faces // max(len(meshes), 1))
    for vertices, faces, colour in meshes:
        if len(faces) > budget * 4:
            faces = faces[:: int(np.ceil(len(faces) / (budget * 4)))]
        tris = vertices[faces]
        n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
        shade = 0.45 + 0.55 * np.clip(n @ light, 0, 1)
        all_tris.append(tris)
        all_colours.append(shade[:, None] * np.array(mcolors.to_rgb(colour)))
        lo, hi = np.minimum(lo, vertices.min(0)), np.maximum(hi, vertices.max(0))
    # one collection, so that faces of different parts are depth-sorted together
    ax.add_collection3d(Poly3DCollection(np.concatenate(all_tris),
                                         facecolors=np.concatenate(all_colours),
                                         edgecolors="none"))
    _frame_3d(ax, lo, hi, elevation, azimuth, title)
    for xyz, text in labels:
        ax.text(*xyz, text, fontsize=8, zorder=10)
    return _png(fig, bbox_inches="tight")


def lines3d_png(lines: list[tuple[np.ndarray, str]], title: str, size_px: int = 700,
                elevation: float = 15.0, azimuth: float = -60.0) -> bytes:
    """3D polylines ((n, 3) points, colour), equal axes, in mm."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    ax = fig.add_subplot(projection="3d")
    pts = np.concatenate([p for p, _ in lines])
    for p, colour in lines:
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=colour, lw=0.5)
    _frame_3d(ax, pts.min(0), pts.max(0), elevation, azimuth, title)
    return _png(fig, bbox_inches="tight")
