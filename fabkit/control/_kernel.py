"""The RK4 integration of :func:`fabkit.control.rod.rhs`, compiled with numba.

The same equations as the numpy ``rhs`` (tests/control/test_rod.py checks that both give the same
derivative to 1e-12), written row by row so that numba compiles them to a loop without temporaries.
Measured on the 2-core test machine (benchmarks/bench_control.py): the numpy RHS costs ~190 us for a
batch of 11 rows (the shooting's finite-difference batch), dominated by numpy's per-call overhead; the
compiled one ~0.5 us per row, so a length-control solve drops from ~50 ms to a few ms. Without numba,
:mod:`fabkit.control.rod` falls back to numpy.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _ramp(f, w):
    if w <= 0.0:
        if f > 0.0:
            return f, 1.0
        return 0.0, 0.0
    if f <= 0.0:
        return 0.0, 0.0
    if f < w:
        return f * f / (2.0 * w), f / w
    return f - 0.5 * w, 1.0


@njit(cache=True)
def _rhs_row(y, tau, prm, r, ll, out, mat, vec):
    ga, ei, gj, ea, kc, fmax, w = prm[0], prm[1], prm[2], prm[3], prm[4], prm[5], prm[6]
    nt = r.shape[0]
    nb0, nb1, nb2 = y[12], y[13], y[14]
    mb0, mb1, mb2 = y[15], y[16], y[17]
    f = -nb2
    hi, dhi = _ramp(f - fmax, w)
    s = f - hi
    ds = 1.0 - dhi
    strain = -(f / ea + (kc - 1.0 / ea) * s)
    slope = 1.0 / ea + (kc - 1.0 / ea) * ds
    # strains per unloaded length: the compressed length lam bends, shears and stretches
    lam = 1.0 + strain
    v0, v1, v2 = lam * nb0 / ga, lam * nb1 / ga, lam
    u0, u1, u2 = lam * mb0 / ei, lam * mb1 / ei, lam * mb2 / gj
    a = np.zeros((3, 3))
    g = np.zeros((3, 3))
    b = np.zeros((3, 3))
    h = np.zeros((3, 3))
    au0 = au1 = au2 = 0.0
    bu0 = bu1 = bu2 = 0.0
    ai = np.empty((3, 3))
    ar = np.empty((3, 3))
    for i in range(nt):
        rx, ry, rz = r[i, 0], r[i, 1], r[i, 2]
        q0 = v0 + u1 * rz - u2 * ry
        q1 = v1 + u2 * rx - u0 * rz
        q2 = v2 + u0 * ry - u1 * rx
        qn = np.sqrt(q0 * q0 + q1 * q1 + q2 * q2)
        out[18 + i] = qn
        ti = tau[i]
        if ti == 0.0:
            continue
        t0, t1, t2 = q0 / qn, q1 / qn, q2 / qn
        c = ti / qn
        ai[0, 0] = c * (1.0 - t0 * t0)
        ai[1, 1] = c * (1.0 - t1 * t1)
        ai[2, 2] = c * (1.0 - t2 * t2)
        ai[0, 1] = ai[1, 0] = -c * t0 * t1
        ai[0, 2] = ai[2, 0] = -c * t0 * t2
        ai[1, 2] = ai[2, 1] = -c * t1 * t2
        # ar = ai @ hat(r); hat(r) = [[0, -rz, ry], [rz, 0, -rx], [-ry, rx, 0]]
        for k in range(3):
            ar[k, 0] = ai[k, 1] * rz - ai[k, 2] * ry
            ar[k, 1] = -ai[k, 0] * rz + ai[k, 2] * rx
            ar[k, 2] = ai[k, 0] * ry - ai[k, 1] * rx
        for k in range(3):
            for j in range(3):
                a[k, j] += ai[k, j]
                g[k, j] -= ar[k, j]
                b[k, j] -= ar[j, k]  # hat(r) @ ai = -(ai @ hat(r))^T for symmetric ai
        # h -= hat(r) @ ai @ hat(r), and hat(r) @ ai = -ar^T, so h += ar^T @ hat(r)
        for k in range(3):
            h[k, 0] += ar[1, k] * rz - ar[2, k] * ry
            h[k, 1] += -ar[0, k] * rz + ar[2, k] * rx
            h[k, 2] += ar[0, k] * ry - ar[1, k] * rx
        # u x q, then ai (u x q)
        w0 = u1 * q2 - u2 * q1
        w1 = u2 * q0 - u0 * q2
        w2 = u0 * q1 - u1 * q0
        x0 = ai[0, 0] * w0 + ai[0, 1] * w1 + ai[0, 2] * w2
        x1 = ai[1, 0] * w0 + ai[1, 1] * w1 + ai[1, 2] * w2
        x2 = ai[2, 0] * w0 + ai[2, 1] * w1 + ai[2, 2] * w2
        au0 += x0
        au1 += x1
        au2 += x2
        bu0 += ry * x2 - rz * x1
        bu1 += rz * x0 - rx * x2
        bu2 += rx * x1 - ry * x0
    # body-frame line load R^T f
    fb0 = y[3] * ll[0] + y[6] * ll[1] + y[9] * ll[2]
    fb1 = y[4] * ll[0] + y[7] * ll[1] + y[10] * ll[2]
    fb2 = y[5] * ll[0] + y[8] * ll[1] + y[11] * ll[2]
    # v' = Jv n', u' = Jun n' + diag(lam / K) m' (lam depends on n_z: the third columns)
    jd = lam / ga
    jv0, jv1, jv2 = slope * nb0 / ga, slope * nb1 / ga, slope
    ju0, ju1, ju2 = slope * mb0 / ei, slope * mb1 / ei, slope * mb2 / gj
    c0, c1, c2 = lam / ei, lam / ei, lam / gj
    for k in range(3):
        mat[k, 0] = a[k, 0] * jd
        mat[k, 1] = a[k, 1] * jd
        mat[k, 2] = (
            a[k, 0] * jv0 + a[k, 1] * jv1 + a[k, 2] * jv2 + g[k, 0] * ju0 + g[k, 1] * ju1 + g[k, 2] * ju2
        )
        mat[k, 3] = g[k, 0] * c0
        mat[k, 4] = g[k, 1] * c1
        mat[k, 5] = g[k, 2] * c2
        mat[3 + k, 0] = b[k, 0] * jd
        mat[3 + k, 1] = b[k, 1] * jd
        mat[3 + k, 2] = (
            b[k, 0] * jv0 + b[k, 1] * jv1 + b[k, 2] * jv2 + h[k, 0] * ju0 + h[k, 1] * ju1 + h[k, 2] * ju2
        )
        mat[3 + k, 3] = h[k, 0] * c0
        mat[3 + k, 4] = h[k, 1] * c1
        mat[3 + k, 5] = h[k, 2] * c2
    for k in range(6):
        mat[k, k] += 1.0
    vec[0] = -(u1 * nb2 - u2 * nb1) - fb0 - au0
    vec[1] = -(u2 * nb0 - u0 * nb2) - fb1 - au1
    vec[2] = -(u0 * nb1 - u1 * nb0) - fb2 - au2
    vec[3] = -(u1 * mb2 - u2 * mb1) - (v1 * nb2 - v2 * nb1) - bu0
    vec[4] = -(u2 * mb0 - u0 * mb2) - (v2 * nb0 - v0 * nb2) - bu1
    vec[5] = -(u0 * mb1 - u1 * mb0) - (v0 * nb1 - v1 * nb0) - bu2
    # Gaussian elimination with partial pivoting, 6 x 6
    for col in range(6):
        piv = col
        best = abs(mat[col, col])
        for rr in range(col + 1, 6):
            if abs(mat[rr, col]) > best:
                best = abs(mat[rr, col])
                piv = rr
        if piv != col:
            for cc in range(6):
                tmp = mat[col, cc]
                mat[col, cc] = mat[piv, cc]
                mat[piv, cc] = tmp
            tmp = vec[col]
            vec[col] = vec[piv]
            vec[piv] = tmp
        inv = 1.0 / mat[col, col]
        for rr in range(col + 1, 6):
            fac = mat[rr, col] * inv
            if fac != 0.0:
                for cc in range(col, 6):
                    mat[rr, cc] -= fac * mat[col, cc]
                vec[rr] -= fac * vec[col]
    for rr in range(5, -1, -1):
        acc = vec[rr]
        for cc in range(rr + 1, 6):
            acc -= mat[rr, cc] * out[12 + cc]
        out[12 + rr] = acc / mat[rr, rr]
    # p' = R v, R' = R hat(u)
    for k in range(3):
        rk0, rk1, rk2 = y[3 + 3 * k], y[4 + 3 * k], y[5 + 3 * k]
        out[k] = rk0 * v0 + rk1 * v1 + rk2 * v2
        out[3 + 3 * k] = rk1 * u2 - rk2 * u1
        out[4 + 3 * k] = -rk0 * u2 + rk2 * u0
        out[5 + 3 * k] = rk0 * u1 - rk1 * u0


@njit(cache=True)
def rhs_batch(y, tau, prm, r, ll):
    """Derivatives of a batch, ``y (B, S)`` -> (B, S) (for tests against the numpy RHS)."""
    out = np.empty_like(y)
    mat = np.empty((6, 6))
    vec = np.empty(6)
    for row in range(y.shape[0]):
        _rhs_row(y[row], tau[row], prm, r, ll, out[row], mat, vec)
    return out


@njit(cache=True)
def rk4_batch(y0, tau, prm, r, ll, steps, length, pts):
    """Integrate every row of ``y0 (B, S)`` from 0 to ``length`` in ``steps`` RK4 steps; write the
    centre line into ``pts (B, steps + 1, 3)`` and return the tip states (B, S)."""
    nrow, ns = y0.shape
    h = length / steps
    out = np.empty_like(y0)
    k1 = np.empty(ns)
    k2 = np.empty(ns)
    k3 = np.empty(ns)
    k4 = np.empty(ns)
    yt = np.empty(ns)
    y = np.empty(ns)
    mat = np.empty((6, 6))
    vec = np.empty(6)
    for row in range(nrow):
        for j in range(ns):
            y[j] = y0[row, j]
        tr = tau[row]
        pts[row, 0, 0], pts[row, 0, 1], pts[row, 0, 2] = y[0], y[1], y[2]
        for step in range(steps):
            _rhs_row(y, tr, prm, r, ll, k1, mat, vec)
            for j in range(ns):
                yt[j] = y[j] + 0.5 * h * k1[j]
            _rhs_row(yt, tr, prm, r, ll, k2, mat, vec)
            for j in range(ns):
                yt[j] = y[j] + 0.5 * h * k2[j]
            _rhs_row(yt, tr, prm, r, ll, k3, mat, vec)
            for j in range(ns):
                yt[j] = y[j] + h * k3[j]
            _rhs_row(yt, tr, prm, r, ll, k4, mat, vec)
            for j in range(ns):
                y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            pts[row, step + 1, 0], pts[row, step + 1, 1], pts[row, step + 1, 2] = y[0], y[1], y[2]
        for j in range(ns):
            out[row, j] = y[j]
    return out
