"""Distance-geometry core: squared-distance matrices, Cayley-Menger (bi)determinants, areas,
oriented volumes, dihedral angles and trilateration (the chapter's W matrix).

Conventions (docs/kinematics.md): ``s_ij`` is the squared distance between P_i and P_j (mm^2);
``p_ij = P_j - P_i``. The Cayley-Menger bideterminant is normalised as in the chapter,
``D(i_1..i_n; j_1..j_n) = 2 (-1/2)^n det(...)``, so that D(i,j,k) = 4 A^2, D(i,j,k,l) = 36 V^2 and
D(i,j,k; i,k,l) = (p_ij x p_ik) . (p_ik x p_il) = 4 A_ijk A_ikl cos(phi), phi the angle between the
two oriented face normals. Every function broadcasts over leading dimensions; the closed forms are
used on the hot paths, the generic determinants only as references.
"""

from __future__ import annotations

import numpy as np

TAU = 2.0 * np.pi


def edm_from_points(points: np.ndarray) -> np.ndarray:
    """Squared-distance matrix. points : (..., n, 3) mm -> (..., n, n) mm^2."""
    p = np.asarray(points, dtype=float)
    diff = p[..., :, None, :] - p[..., None, :, :]
    return np.einsum("...k,...k->...", diff, diff)


def _bordered(block: np.ndarray) -> np.ndarray:
    shape = block.shape[:-2] + (block.shape[-2] + 1, block.shape[-1] + 1)
    m = np.ones(shape)
    m[..., 0, 0] = 0.0
    m[..., 1:, 1:] = block
    return m


def cayley_menger_bideterminant(sqdist: np.ndarray, rows, cols) -> np.ndarray:
    """D(rows; cols) = 2 (-1/2)^n det of the bordered block ``sqdist[rows][:, cols]``.

    sqdist : (..., m, m) mm^2; rows, cols : n indices each. Generic (a determinant call): use the
    closed forms below where speed matters.
    """
    rows, cols = list(rows), list(cols)
    if len(rows) != len(cols):
        raise ValueError("a bideterminant needs two point sequences of the same length")
    s = np.asarray(sqdist, dtype=float)
    block = s[..., rows, :][..., :, cols]
    n = len(rows)
    return 2.0 * (-0.5) ** n * np.linalg.det(_bordered(block))


def cayley_menger(sqdist: np.ndarray, idx=None) -> np.ndarray:
    """Cayley-Menger determinant D(idx) of the points ``idx`` (all points when None)."""
    idx = list(range(np.shape(sqdist)[-1])) if idx is None else list(idx)
    return cayley_menger_bideterminant(sqdist, idx, idx)


def _dot(s_ij, s_ik, s_jk):
    """p_ij . p_ik from squared distances."""
    return 0.5 * (s_ij + s_ik - s_jk)


def cm_triangle(s_ij, s_ik, s_jk):
    """D(i,j,k) = 4 A^2 (Heron's formula in squared distances), mm^4."""
    return s_ij * s_ik - _dot(s_ij, s_ik, s_jk) ** 2


def triangle_area(s_ij, s_ik, s_jk):
    """Area of the triangle with squared sides s_ij, s_ik, s_jk (mm^2); 0 for a degenerate one."""
    return 0.5 * np.sqrt(np.maximum(cm_triangle(s_ij, s_ik, s_jk), 0.0))


def cm_bideterminant3(s_ij, s_ik, s_il, s_jk, s_jl, s_kl):
    """D(i,j,k; i,k,l) = (p_ij x p_ik) . (p_ik x p_il) in squared distances, mm^4."""
    return _dot(s_ij, s_ik, s_jk) * _dot(s_ik, s_il, s_kl) - _dot(s_ij, s_il, s_jl) * s_ik


def cm_tetrahedron(s_ij, s_ik, s_il, s_jk, s_jl, s_kl):
    """D(i,j,k,l) = 36 V^2, the Gram determinant of p_ij, p_ik, p_il, mm^6."""
    ab, ac, bc = _dot(s_ij, s_ik, s_jk), _dot(s_ij, s_il, s_jl), _dot(s_ik, s_il, s_kl)
    aa, bb, cc = s_ij, s_ik, s_il
    return aa * (bb * cc - bc * bc) - ab * (ab * cc - bc * ac) + ac * (ab * bc - bb * ac)


def oriented_volume(p_i, p_j, p_k, p_l) -> np.ndarray:
    """Oriented volume V_ijkl = det(p_ij, p_ik, p_il) / 6 (mm^3): positive when P_l lies on the side
    of triangle (i, j, k) that p_ij x p_ik points to. points : (..., 3) mm."""
    a, b, c = (np.asarray(p, float) - np.asarray(p_i, float) for p in (p_j, p_k, p_l))
    return np.einsum("...k,...k->...", np.cross(a, b), c) / 6.0


def dihedral_angle(p_i, p_j, p_k, p_l) -> np.ndarray:
    """Signed dihedral angle phi_ijkl in [0, 2 pi) between triangles (i,j,k) and (i,k,l).

    phi is the angle from the normal p_ij x p_ik to the normal p_ik x p_il, measured about the edge
    direction p_ik by the right-hand rule: cos(phi) = D(i,j,k;i,k,l) / (4 A_ijk A_ikl) (chapter) and
    sin(phi) has the sign of V_ijkl (chapter: V > 0 when phi < 180 deg).
    """
    a, b, c = (np.asarray(p, float) - np.asarray(p_i, float) for p in (p_j, p_k, p_l))
    n1, n2 = np.cross(a, b), np.cross(b, c)
    cos_part = np.einsum("...k,...k->...", n1, n2)
    sin_part = np.einsum("...k,...k->...", np.cross(n1, n2), b) / np.linalg.norm(b, axis=-1)
    return np.mod(np.arctan2(sin_part, cos_part), TAU)


def trilaterate(p_i, p_j, p_k, s_il, s_jl, s_kl, six_volume) -> np.ndarray:
    """P_l from three sites and its squared distances to them: P_l = P_i + W_ijkl q_ijk.

    W^T = 1/(4 A_ijk^2) (-D(i,j,k;i,k,l) I, D(i,j,k;i,j,l) I, 6 V_ijkl I) (chapter, eq. W), with
    q_ijk = (p_ij, p_ik, p_ij x p_ik). ``six_volume`` = 6 V_ijkl chooses the side (mm^3).
    """
    p_i = np.asarray(p_i, float)
    a, b = np.asarray(p_j, float) - p_i, np.asarray(p_k, float) - p_i
    n = np.cross(a, b)
    s_ij = np.einsum("...k,...k->...", a, a)
    s_ik = np.einsum("...k,...k->...", b, b)
    s_jk = s_ij + s_ik - 2.0 * np.einsum("...k,...k->...", a, b)
    four_a2 = cm_triangle(s_ij, s_ik, s_jk)
    d_ikl = cm_bideterminant3(s_ij, s_ik, s_il, s_jk, s_jl, s_kl)
    d_ijl = cm_bideterminant3(s_ik, s_ij, s_il, s_jk, s_kl, s_jl)  # D(i,k,j; i,j,l)
    # D(i,j,k;i,j,l) = -D(i,k,j;i,j,l): swapping j and k flips the first normal
    w = np.stack([-d_ikl, -d_ijl, six_volume * np.ones_like(d_ikl)], axis=-1) / four_a2[..., None]
    return p_i + w[..., 0:1] * a + w[..., 1:2] * b + w[..., 2:3] * n


def place_by_dihedral(p_i, p_j, p_k, s_il, s_kl, phi) -> np.ndarray:
    """P_l at squared distances s_il, s_kl from P_i, P_k such that phi_ijkl = ``phi`` (rad).

    The chapter's forward step: D(i,j,k;i,k,l) = 4 A_ijk A_ikl cos(phi) fixes the unknown s_jl, and
    6 V_ijkl = 4 A_ijk A_ikl sin(phi) / d_ik, then trilateration. Broadcasts over phi and points.
    """
    p_i = np.asarray(p_i, float)
    a, b = np.asarray(p_j, float) - p_i, np.asarray(p_k, float) - p_i
    n = np.cross(a, b)
    ab = np.einsum("...k,...k->...", a, b)
    bb = np.einsum("...k,...k->...", b, b)
    four_a2_ijk = np.einsum("...k,...k->...", n, n)
    bx = 0.5 * (bb + s_il - s_kl)
    four_aa = np.sqrt(four_a2_ijk * np.maximum(bb * s_il - bx * bx, 0.0))
    d_ikl = four_aa * np.cos(phi)  # D(i,j,k;i,k,l) = (a.b)(b.x) - (a.x)(b.b)
    six_v = four_aa * np.sin(phi) / np.sqrt(bb)
    ax = (ab * bx - d_ikl) / bb
    alpha = -d_ikl / four_a2_ijk
    gamma = (np.einsum("...k,...k->...", a, a) * bx - ab * ax) / four_a2_ijk
    c = six_v / four_a2_ijk
    return p_i + alpha[..., None] * a + gamma[..., None] * b + c[..., None] * n
