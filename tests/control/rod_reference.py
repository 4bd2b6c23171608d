"""An independent static Cosserat rod for the tests: the chapter's Eq. X1/X4 written over the
*compressed* arc length sigma, as Algorithm 1 integrates (ERRATA 4), solved by scipy's solve_bvp.

Nothing here is shared with :mod:`fabkit.control.rod`: the state is the total force and moment of
rod plus tendons (the tendons' distributed loads are internal to the pair, so ``N' = -f`` and ``M' =
-p' x N``), the constitutive law is solved pointwise for the strains by fixed-point iteration, the
rod's length l (compressed) is an unknown parameter of the boundary-value problem, and the unloaded
arc length s0 is a state with ``d s0 / d sigma = 1 / lam`` that must reach the unloaded length at
the tip. Per compressed length: ``v = (n_x / GA, n_y / GA, 1)``, ``u = K_bt^-1 m`` (Eq. X1, X2); the
weight per compressed length is the weight per unloaded length over lam (mass is kept). lam is the
compressed over the unloaded length, ``1 - (c_spine / l_sec) F`` for an axial compression F within
the limit, ``- F / EA`` beyond it and in tension.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_bvp


def _lam(f: np.ndarray, c_per_mm: float, limit: float, ea: float) -> np.ndarray:
    """Compressed over unloaded length for an axial compression f (N)."""
    capped = np.clip(f, 0.0, limit)
    return 1.0 - (c_per_mm * capped + (f - capped) / ea)


def _local(nw, mw, rot, tau, r, p, iterations=60):
    """Body strains per compressed length (3, k) and lam (k,) from the total force and moment."""
    k = nw.shape[1]
    nb_tot = np.einsum("jik,jk->ik", rot, nw)
    mb_tot = np.einsum("jik,jk->ik", rot, mw)
    v = np.tile([[0.0], [0.0], [1.0]], (1, k))
    u = np.zeros((3, k))
    for _ in range(iterations):
        nb, mb = nb_tot.copy(), mb_tot.copy()
        for i, ri in enumerate(r):
            q = v + np.cross(u.T, ri).T
            t = q / np.linalg.norm(q, axis=0)
            nb -= tau[i] * t
            mb -= tau[i] * np.cross(ri, t.T).T
        v = np.vstack([nb[0] / p["ga"], nb[1] / p["ga"], np.ones(k)])
        u = mb / np.array([[p["ei"]], [p["ei"]], [p["gj"]]])
    lam = _lam(-nb[2], p["c_per_mm"], p["limit"], p["ea"])
    return v, u, lam


def reference_tip(
    *,
    length0: float,
    ei: float,
    gj: float,
    ga: float,
    ea: float,
    c_per_mm: float,
    limit: float,
    offsets: np.ndarray,
    tau: np.ndarray,
    line_load: np.ndarray,
    f_tip: np.ndarray | None = None,
    nodes: int = 61,
) -> tuple[np.ndarray, float]:
    """Tip position (3,) mm and compressed length (mm) of a rod clamped at the origin along z.

    ``length0`` unloaded length, ``c_per_mm`` c_spine per unloaded section length (1/N),
    ``offsets`` (T, 3) tendon offsets in the body frame, ``tau`` (T,) tensions, ``line_load`` (3,)
    N per mm of unloaded length, ``f_tip`` (3,) N on the tip."""
    p = dict(ei=ei, gj=gj, ga=ga, ea=ea, c_per_mm=c_per_mm, limit=limit)
    f_tip = np.zeros(3) if f_tip is None else np.asarray(f_tip, float)
    tau = np.asarray(tau, float)

    def fun(t, y, par):
        ell = par[0]
        rot = y[3:12].reshape(3, 3, -1)
        nw, mw = y[12:15], y[15:18]
        v, u, lam = _local(nw, mw, rot, tau, offsets, p)
        dp = np.einsum("ijk,jk->ik", rot, v)
        uh = np.zeros((3, 3, y.shape[1]))
        uh[0, 1], uh[0, 2], uh[1, 0], uh[1, 2], uh[2, 0], uh[2, 1] = -u[2], u[1], u[2], -u[0], -u[1], u[0]
        drot = np.einsum("ijk,jlk->ilk", rot, uh).reshape(9, -1)
        dn = -line_load[:, None] / lam  # weight per compressed length
        dm = -np.cross(dp.T, nw.T).T
        ds0 = 1.0 / lam
        return ell * np.vstack([dp, drot, dn, dm, ds0[None]])

    def bc(ya, yb, par):
        return np.concatenate(
            [
                ya[:3],
                ya[3:12] - np.eye(3).reshape(9),
                yb[12:15] - f_tip,
                yb[15:18],
                [ya[18], yb[18] - length0],
            ]
        )

    t = np.linspace(0.0, 1.0, nodes)
    y0 = np.zeros((19, t.size))
    y0[2] = length0 * t
    y0[3:12] = np.eye(3).reshape(9, 1)
    y0[18] = length0 * t
    sol = solve_bvp(fun, bc, t, y0, p=[length0], tol=1e-8, max_nodes=50000)
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol.y[:3, -1], float(sol.p[0])


def constant_curvature_tip(
    tau: float, radius: float, ei: float, length0: float, c_per_mm: float, angle: float = 0.0
) -> np.ndarray:
    """Tip of one tendon's pull on a weightless rod, the constant-curvature estimate: curvature
    tau r / EI over the compressed length length0 (1 - c tau), bending towards the tendon at
    ``angle`` (rad)."""
    kappa = tau * radius / ei
    ell = length0 * (1.0 - c_per_mm * tau)
    x = (1.0 - np.cos(kappa * ell)) / kappa
    z = np.sin(kappa * ell) / kappa
    return np.array([x * np.cos(angle), x * np.sin(angle), z])
