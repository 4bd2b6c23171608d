"""The zero set of a margin function in the meridian half-plane, as closed polylines, and the solid
of revolution they bound (a watertight triangle mesh).

Coordinates are (rho, z), rho >= 0 the distance from the base axis. A margin is a function of
(rho, z) arrays that is >= 0 inside, continuous and Lipschitz. :func:`contour_loops` samples it on a
grid whose column rho = 0 lies on the axis (with a ghost column outside at rho = -h, so that loops
close along the axis), traces the crossings with contourpy (marching squares), moves every crossing
onto the zero set by root finding along its grid edge, and then splits chords until each chord's midpoint is
within ``tol`` of the zero set. Loops run with the region on their left.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Margin = Callable[[FloatArray, FloatArray], FloatArray]


def _root_on_segments(
    margin: Margin,
    a: FloatArray,
    b: FloatArray,
    fa: FloatArray,
    fb: FloatArray,
    iterations: int = 60,
    tol: float = 1e-10,
) -> FloatArray:
    """Points where the margin is zero on segments a -> b (n, 2), the margin >= 0 at one end and
    < 0 at the other (Illinois false position on the bracket; stops where |margin| <= tol mm)."""
    lo, hi = np.zeros(len(a)), np.ones(len(a))
    flo, fhi = fa.astype(float).copy(), fb.astype(float).copy()
    side = np.zeros(len(a), dtype=int)
    d = b - a
    best_t = np.where(np.abs(flo) <= np.abs(fhi), lo, hi)
    best_f = np.minimum(np.abs(flo), np.abs(fhi))
    active = np.nonzero(best_f > tol)[0]
    for _ in range(iterations):
        if len(active) == 0:
            break
        lw, hh, fl, fh = lo[active], hi[active], flo[active], fhi[active]
        denom = fl - fh
        t = np.where(denom != 0, lw + fl * (hh - lw) / np.where(denom == 0, 1.0, denom), 0.5 * (lw + hh))
        t = np.where((t <= lw) | (t >= hh), 0.5 * (lw + hh), t)
        ft = margin(a[active, 0] + t * d[active, 0], a[active, 1] + t * d[active, 1])
        improved = np.abs(ft) < best_f[active]
        best_t[active[improved]] = t[improved]
        best_f[active[improved]] = np.abs(ft[improved])
        same_lo = (ft >= 0) == (fl >= 0)
        sd = side[active]
        lo[active] = np.where(same_lo, t, lw)
        flo[active] = np.where(same_lo, ft, np.where(sd == -1, 0.5 * fl, fl))
        hi[active] = np.where(same_lo, hh, t)
        fhi[active] = np.where(same_lo, np.where(sd == 1, 0.5 * fh, fh), ft)
        side[active] = np.where(same_lo, 1, -1)
        active = active[(best_f[active] > tol) & ((hi[active] - lo[active]) > 1e-15)]
    return a + best_t[:, None] * d


def contour_loops(
    margin: Margin,
    rho_max: float,
    z_min: float,
    z_max: float,
    h: float,
    tol: float = 1e-3,
    node_margin: Margin | None = None,
) -> list[FloatArray]:
    """Closed loops (n, 2) (rho, z) mm of {margin >= 0} in the half-plane rho >= 0; the first point
    is not repeated; region on the left; vertices on the axis have rho exactly 0.

    contourpy traces the grid's zero level (its serial algorithm: marching squares, a saddle
    decided by the mean of its corners, closed lines with the higher values on their left); each
    of its points lies on a grid edge, found again here, and is moved onto the zero set by root
    finding along that edge before the chords are refined."""
    import contourpy

    node_margin = margin if node_margin is None else node_margin
    nr = int(np.ceil(rho_max / h)) + 2
    nz = int(np.ceil((z_max - z_min) / h)) + 3
    rho = np.arange(-1, nr) * h  # column 0 is the ghost column at -h
    z = z_min - h + np.arange(nz) * h
    rr, zz = np.meshgrid(rho, z)  # (nz, nr + 1)
    values = np.full(rr.shape, -1.0)
    values[:, 1:] = node_margin(rr[:, 1:].ravel(), zz[:, 1:].ravel()).reshape(nz, nr)
    values[0, :] = values[-1, :] = values[:, -1] = -1.0
    # a node exactly on the zero set is inside (margin >= 0), where contourpy's level test puts
    # it outside: traced as the least positive number, its crossings sit on the node itself
    traced = np.where(values == 0.0, np.finfo(float).tiny, values)
    generator = contourpy.contour_generator(rho, z, traced, name="serial", line_type="Separate")
    lines: list[FloatArray] = [np.asarray(line, dtype=float) for line in generator.lines(0.0)]
    loops = [line[:-1] if len(line) > 1 and np.array_equal(line[0], line[-1]) else line for line in lines]
    loops = [loop for loop in loops if len(loop) >= 3]
    if not loops:
        return []
    pts: FloatArray = np.concatenate(loops)
    # the grid edge of every point: on a column (rho a grid value) or on a row (z a grid value)
    col = np.rint(pts[:, 0] / h).astype(int) + 1  # index into rho
    row = np.rint((pts[:, 1] - z[0]) / h).astype(int)  # index into z
    on_col = np.abs(pts[:, 0] - rho[np.clip(col, 0, len(rho) - 1)]) <= 1e-9 * h
    i = np.where(on_col, np.floor((pts[:, 1] - z[0]) / h).astype(int), row).clip(0, nz - 2 + (~on_col))
    j = np.where(on_col, col, np.floor(pts[:, 0] / h).astype(int) + 1).clip(0, nr - 1 + on_col)
    i1, j1 = i + on_col, j + (~on_col)
    a = np.stack([rho[j], z[i]], 1)
    b = np.stack([rho[j1], z[i1]], 1)
    fa, fb = values[i, j], values[i1, j1]
    xy = np.empty_like(pts)
    # crossings between the ghost column and the axis sit on the axis node itself
    ghost = (~on_col) & (j == 0)
    xy[ghost] = b[ghost]
    rest = ~ghost
    if rest.any():
        xy[rest] = _root_on_segments(margin, a[rest], b[rest], fa[rest], fb[rest])
    xy[np.abs(xy[:, 0]) < 1e-12, 0] = 0.0
    ends = np.cumsum([len(loop) for loop in loops])[:-1]
    return [_refine(margin, loop, h, tol) for loop in np.split(xy, ends)]


def _refine(margin: Margin, loop: FloatArray, h: float, tol: float, rounds: int = 30) -> FloatArray:
    """Split chords whose midpoint is farther than ``tol`` (in margin units) from the zero set,
    moving the new point onto it along the chord's normal; chords that passed are not looked at
    again."""
    checked = np.zeros(len(loop), dtype=bool)  # chord i (loop[i] -> loop[i + 1]) is fine
    checked |= (loop[:, 0] == 0) & (np.roll(loop, -1, axis=0)[:, 0] == 0)  # runs along the axis
    for _ in range(rounds):
        todo = np.nonzero(~checked)[0]
        if len(todo) == 0:
            break
        nxt = np.roll(loop, -1, axis=0)
        mid = 0.5 * (loop[todo] + nxt[todo])
        f_mid = margin(mid[:, 0], mid[:, 1])
        bad = np.abs(f_mid) > tol
        checked[todo[~bad]] = True
        todo, mid, f_mid = todo[bad], mid[bad], f_mid[bad]
        if len(todo) == 0:
            break
        d = nxt[todo] - loop[todo]
        length = np.linalg.norm(d, axis=1)
        normal = np.stack([-d[:, 1], d[:, 0]], 1) / np.maximum(length, 1e-300)[:, None]  # left
        reach = np.maximum(length, 1e-6 * h)
        # inside (f > 0): the zero set lies towards the outside, on the right
        sign = np.where(f_mid > 0, -1.0, 1.0)[:, None]
        far = mid + sign * reach[:, None] * normal
        f_far = margin(far[:, 0], far[:, 1])
        ok = (f_far >= 0) != (f_mid >= 0)
        checked[todo[~ok]] = True  # no bracket within a chord length: leave it
        if not ok.any():
            break
        new = _root_on_segments(margin, mid[ok], far[ok], f_mid[ok], f_far[ok])
        new[:, 0] = np.maximum(new[:, 0], 0.0)
        after = todo[ok]
        loop = np.insert(loop, after + 1, new, axis=0)
        checked = np.insert(checked, after + 1, False)
        checked[after + np.arange(len(after))] = False  # indices shift by the earlier insertions
    return loop


def loops_area_moment(loops: list[FloatArray]) -> tuple[float, float]:
    """(area mm^2, first moment about the axis int rho dA mm^3) of the region the loops bound."""
    area = moment = 0.0
    for p in loops:
        x, y = p[:, 0], p[:, 1]
        x1, y1 = np.roll(x, -1), np.roll(y, -1)
        cross = x * y1 - x1 * y
        area += 0.5 * float(cross.sum())
        moment += float(((x + x1) * cross).sum()) / 6.0
    return area, moment


def revolve(loops: list[FloatArray], segments: int = 128) -> tuple[FloatArray, NDArray[np.int64]]:
    """The surface of revolution about the z axis of the loops: vertices (n, 3) mm, faces (m, 3),
    watertight and oriented outwards (each run of off-axis vertices between two axis vertices becomes
    a closed surface with two poles; a loop off the axis becomes a torus-like band)."""
    phi = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    cos, sin = np.cos(phi), np.sin(phi)
    verts: list[FloatArray] = []
    faces: list[NDArray[np.int64]] = []
    count = 0

    def ring(p: FloatArray) -> FloatArray:
        return np.stack([p[0] * cos, p[0] * sin, np.full(segments, p[1])], 1)

    k = np.arange(segments)
    k1 = (k + 1) % segments
    for loop in loops:
        on_axis = loop[:, 0] == 0
        if not on_axis.any():
            rings = np.concatenate([ring(p) for p in loop])
            n = len(loop)
            base = count + np.arange(n)[:, None] * segments
            nb = count + ((np.arange(n) + 1) % n)[:, None] * segments
            quads_a = np.stack([base + k, nb + k, nb + k1], -1).reshape(-1, 3)
            quads_b = np.stack([base + k, nb + k1, base + k1], -1).reshape(-1, 3)
            verts.append(rings)
            faces += [quads_a, quads_b]
            count += len(rings)
            continue
        start = int(np.nonzero(on_axis)[0][0])
        p = np.roll(loop, -start, axis=0)
        p = np.vstack([p, p[:1]])
        axis_idx = np.nonzero(p[:, 0] == 0)[0]
        for s, e in zip(axis_idx[:-1], axis_idx[1:], strict=True):
            if e - s < 2:
                continue  # a run along the axis: nothing to revolve
            inner = p[s + 1 : e]
            n = len(inner)
            pole_a, pole_b = count, count + 1
            first = count + 2
            chain_verts = [np.array([[0.0, 0.0, p[s, 1]], [0.0, 0.0, p[e, 1]]])]
            chain_verts += [ring(q) for q in inner]
            verts.append(np.concatenate(chain_verts))
            faces.append(np.stack([np.full(segments, pole_a), first + k, first + k1], -1))
            if n > 1:
                base = first + np.arange(n - 1)[:, None] * segments
                nb = base + segments
                faces.append(np.stack([base + k, nb + k, nb + k1], -1).reshape(-1, 3))
                faces.append(np.stack([base + k, nb + k1, base + k1], -1).reshape(-1, 3))
            last = first + (n - 1) * segments
            faces.append(np.stack([np.full(segments, pole_b), last + k1, last + k], -1))
            count += 2 + n * segments
    if not verts:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    v = np.concatenate(verts)
    f = np.concatenate(faces).astype(np.int64)
    # orientation: the signed volume must be positive
    tri = v[f]
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0
    if vol < 0:
        f = f[:, ::-1]
    return v, f
