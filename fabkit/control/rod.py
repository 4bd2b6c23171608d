"""Static Cosserat rod with tendons and a compressible spine, solved by shooting.

The model is the chapter's (Eq. X1-X5), with Rucker and Webster's tendon load terms (IEEE T-RO 27(6),
2011, "Statics and dynamics of continuum robots with general tendon routing and external loading";
no friction) and the corrections of ERRATA 2.6 and 4:

- the torsion stiffness is G J with J = I_xx + I_yy, not E I_zz;
- the tendon-length residual is ``l^q + l^B_i + beta_i - L_i (1 + tau_i / (E A)_t)``: path plus slack
  equals the (stretched) tendon, so a tendon can go slack instead of pushing; the slack mapping is
  piecewise linear, ``tau = max(g, 0)``, ``beta = s max(-g, 0)``;
- the compressible spine (Algorithm 1): a section of unloaded length l_sec under an axial compression
  F shortens by ``c_spine min(F, F_max)``, the ratio of compressed to unloaded length ``lam = 1 -
  (c_spine / l_sec) min(F, F_max)``; this is Algorithm 1's law for a force constant over a section,
  updated from the unloaded length at every evaluation (never shortened twice), and it keeps the
  shooting smooth. The force is the rod's compressive axial force ``-e3 . R^T n``; c is the printed
  section's (:mod:`fabkit.derived.continuum`, a frame analysis of its rings), which open under
  tension (a hanging robot) by the same law. Algorithm 1 integrates p, R, n and m over
  the reduced step, so the *compressed* length bends: s is the unloaded arc length and the strains
  of the constitutive law (per compressed length) are multiplied by lam, ``v = lam (n_x / GA, n_y /
  GA, 1)``, ``u = lam K_bt^-1 m`` (:func:`strains`); the weight stays per unloaded length (a
  compressed section keeps its mass);
- four taut tendons are made determinate by the tendons' own stretch, and a solve that needs more
  than the motors' largest tension is reported as not converged.

Frames and units: base frame at the base disc's centre, z along the unloaded spine, tendon 1 at +x,
tendons counter-clockwise seen from the tip. mm, N, N mm, N/mm2. Everything is vectorised over a
leading batch dimension; the integrator is a fixed-step RK4 in numpy (benchmarks/bench_control.py
compares it with scipy's solve_ivp), the root finder a damped Newton method with a forward-difference
Jacobian computed in the same batched integration.

State along the rod (body-frame force and moment): ``y = [p (3), R (9, row-major), n_b (3), m_b (3),
l_1..l_T]`` with ``n = R n_b``, ``m = R m_b`` and l_i the tendons' path lengths from the base.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

Mode = Literal["tension", "length"]
SLACK_MM_PER_N = 1.0
"""s of the slack mapping beta = s max(-g, 0): about the robot's own compliance (1.3 mm/N bending,
2.2 mm/N axial for the chapter's robot), so that Newton's steps are of a similar size either side."""
FD_STEP = 1e-7
"""Forward-difference step on the scaled unknowns (unit scale: EI/L^2 forces, EI/L moments)."""

_I3 = np.eye(3)


def hat(v: np.ndarray) -> np.ndarray:
    """Skew matrices: ``v (..., 3) -> (..., 3, 3)`` with ``hat(a) @ b == cross(a, b)``."""
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.stack(
        (
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ),
        axis=-1,
    )


@dataclass(frozen=True)
class RodModel:
    """The numbers of the Cosserat model (mm, N). Build it with :meth:`from_design`; perturb it with
    :meth:`replace` (the sim-to-real stand-in does)."""

    length_mm: float
    sections: int
    ei: float
    """Bending stiffness E I_xx = E I_yy, N mm2."""
    gj: float
    """Torsional stiffness G J, J = I_xx + I_yy (ERRATA 2.6), N mm2."""
    ga: float
    """Shear stiffness G A, N."""
    ea: float
    """Axial stiffness E A of the spines beyond the compression limit (the rings closed), N."""
    compressibility: float
    """c_spine, mm/N per section, in compression and in tension (the printed section's)."""
    compression_limit: float
    """F_max, N."""
    tendon_offsets: np.ndarray
    """r_i, (T, 3) mm in the body frame."""
    conduit_mm: float = 0.0
    tendon_ea: float = np.inf
    """E A of one tendon, N."""
    line_load: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Distributed weight f (3,), N/mm, in the base frame."""
    tip_force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Force on the tip disc (3,), N, base frame (a tip mass's weight, an external load)."""
    tip_moment: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Moment on the tip disc (3,), N mm, base frame."""
    smoothing: float = 0.02
    steps_per_section: int = 2
    tolerance: float = 1e-9
    max_iterations: int = 40
    max_tension: float = np.inf
    base_rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    """Orientation of the base frame in the world (tracking) frame; tips are reported in the world."""
    base_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Position of the base frame's origin in the world frame, mm."""

    @classmethod
    def from_design(cls, design: Any, **overrides: Any) -> RodModel:
        """The model of a :class:`~fabkit.params.continuum.ContinuumDesign`."""
        from fabkit.derived.continuum import derive_continuum

        d = derive_continuum(design)
        s, t = design.spines, design.tendons
        angles = 2 * np.pi * np.arange(t.count) / t.count
        offsets = t.radius * np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
        gravity_dir = {
            "upright": (0.0, 0.0, -1.0),
            "hanging": (0.0, 0.0, 1.0),
            "horizontal": (-1.0, 0.0, 0.0),
        }[design.base.orientation]
        g = design.solver.gravity * np.array(gravity_dir)  # m/s2
        kwargs: dict[str, Any] = dict(
            length_mm=d.length_mm,
            sections=d.sections,
            ei=d.section_bending_stiffness_nmm2,
            gj=d.section_torsion_stiffness_nmm2,
            ga=d.section_shear_stiffness_n,
            ea=d.section_solid_ea_n,
            compressibility=d.section_compressibility_mm_per_n,
            compression_limit=s.compression_limit,
            tendon_offsets=offsets,
            conduit_mm=t.conduit_length,
            tendon_ea=t.modulus * np.pi * t.diameter**2 / 4,
            line_load=d.line_density_g_per_mm * 1e-3 * g,
            tip_force=design.base.tip_mass * 1e-3 * g,
            smoothing=design.solver.smoothing,
            steps_per_section=design.solver.steps_per_section,
            tolerance=design.solver.tolerance,
            max_iterations=design.solver.max_iterations,
            max_tension=t.max_tension,
        )
        kwargs.update(overrides)
        return cls(**kwargs)

    def replace(self, **changes: Any) -> RodModel:
        return replace(self, **changes)

    @property
    def tendons(self) -> int:
        return int(self.tendon_offsets.shape[0])

    @property
    def steps(self) -> int:
        return self.sections * self.steps_per_section

    @property
    def force_scale(self) -> float:
        return self.ei / self.length_mm**2

    @property
    def moment_scale(self) -> float:
        return self.ei / self.length_mm

    @property
    def tension_scale(self) -> float:
        r = float(np.max(np.linalg.norm(self.tendon_offsets, axis=1)))
        return self.ei / (self.length_mm * r)

    @property
    def section_mm(self) -> float:
        return self.length_mm / self.sections


# ---------------------------------------------------------------------------------------------
# the compressible spine: axial strain as a function of the body-frame axial force


def _ramp(f: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """A C1 ramp and its slope: 0 below 0, f^2 / 2w up to w, f - w/2 above."""
    if w <= 0:
        return np.maximum(f, 0.0), (f > 0).astype(float)
    val = np.where(f <= 0, 0.0, np.where(f < w, f * f / (2 * w), f - w / 2))
    slope = np.where(f <= 0, 0.0, np.where(f < w, f / w, 1.0))
    return val, slope


def clip_smooth(f: np.ndarray, limit: float, w: float) -> tuple[np.ndarray, np.ndarray]:
    """``min(f, limit)`` with its corner rounded over ``w`` (C1), and its slope."""
    hi, dhi = _ramp(f - limit, w)
    return f - hi, 1.0 - dhi


def axial_strain(n_z: np.ndarray, m: RodModel) -> tuple[np.ndarray, np.ndarray]:
    """Axial strain ``lam - 1`` and its slope ``d lam / d n_z`` for a body axial force n_z (N).

    Compression F = -n_z: up to the limit a section shortens by c F, c the compressibility of the
    printed section (its rings bend; in tension they open by the same law, the ring being
    symmetric); beyond the limit the ring has closed and only the walls' E A acts.
    """
    k = m.compressibility / m.section_mm
    f = -n_z
    s, ds = clip_smooth(f, m.compression_limit, m.smoothing)
    strain = -(f / m.ea + (k - 1.0 / m.ea) * s)
    slope = 1.0 / m.ea + (k - 1.0 / m.ea) * ds
    return strain, slope


# ---------------------------------------------------------------------------------------------
# the ODE


def strains(
    n_b: np.ndarray, m_b: np.ndarray, m: RodModel
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Strains per unloaded length for body force and moment (B, 3): ``v = lam (n_x / GA, n_y / GA,
    1)``, ``u = lam K_bt^-1 m_b``, with ``lam = 1 + eps`` the section's compressed length over its
    unloaded one (Algorithm 1: the compressed length bends, shears and stretches; the moment gives a
    curvature per compressed length, m / EI, so per unloaded length lam m / EI). Also lam and its
    slope d lam / d n_z."""
    strain, slope = axial_strain(n_b[:, 2], m)
    lam = 1.0 + strain
    v = lam[:, None] * np.stack([n_b[:, 0] / m.ga, n_b[:, 1] / m.ga, np.ones_like(lam)], axis=-1)
    u = lam[:, None] * m_b / np.array([m.ei, m.ei, m.gj])
    return v, u, lam, slope


def rhs(y: np.ndarray, tau: np.ndarray, m: RodModel) -> np.ndarray:
    """d y / d s for states ``y (B, 18 + T)`` and tensions ``tau (B, T)`` N; s is the unloaded arc
    length, so every derivative carries the factor lam of the compressed length (ERRATA 4)."""
    b = y.shape[0]
    rot = y[:, 3:12].reshape(b, 3, 3)
    n_b, m_b = y[:, 12:15], y[:, 15:18]
    v, u, lam, slope = strains(n_b, m_b, m)
    r = m.tendon_offsets  # (T, 3)
    q = v[:, None, :] + _cross(u[:, None, :], r[None, :, :])  # (B, T, 3) tendon tangents, body
    qn = np.sqrt(np.einsum("bti,bti->bt", q, q))
    t = q / qn[..., None]
    a_i = (tau / qn)[..., None, None] * (_I3 - t[..., :, None] * t[..., None, :])  # (B, T, 3, 3)
    rh = hat(r)  # (T, 3, 3)
    a_r = a_i @ rh
    r_a = rh @ a_i
    mat_a = a_i.sum(1)
    mat_g = -a_r.sum(1)
    mat_b = r_a.sum(1)
    mat_h = -(r_a @ rh).sum(1)
    uq = _cross(u[:, None, :], q)
    a_uq = np.einsum("btij,btj->bti", a_i, uq)
    a_u = a_uq.sum(1)
    b_u = _cross(r[None, :, :], a_uq).sum(1)
    f_b = np.einsum("bji,j->bi", rot, m.line_load)
    # v' = Jv n', u' = Jun n' + diag(jum) m': lam depends on n_z
    kvec = np.array([m.ei, m.ei, m.gj])
    jv = np.zeros((b, 3, 3))
    jv[:, 0, 0] = jv[:, 1, 1] = lam / m.ga
    jv[:, 0, 2] = slope * n_b[:, 0] / m.ga
    jv[:, 1, 2] = slope * n_b[:, 1] / m.ga
    jv[:, 2, 2] = slope
    jun = np.zeros((b, 3, 3))
    jun[:, :, 2] = slope[:, None] * m_b / kvec
    jum = lam[:, None] / kvec  # (B, 3)
    lhs = np.empty((b, 6, 6))
    lhs[:, :3, :3] = mat_a @ jv + mat_g @ jun
    lhs[:, :3, 3:] = mat_g * jum[:, None, :]
    lhs[:, 3:, :3] = mat_b @ jv + mat_h @ jun
    lhs[:, 3:, 3:] = mat_h * jum[:, None, :]
    lhs += np.eye(6)
    rvec = np.empty((b, 6))
    rvec[:, :3] = -_cross(u, n_b) - f_b - a_u
    rvec[:, 3:] = -_cross(u, m_b) - _cross(v, n_b) - b_u
    d_nm = np.linalg.solve(lhs, rvec[..., None])[..., 0]
    out = np.empty_like(y)
    out[:, 0:3] = np.einsum("bij,bj->bi", rot, v)
    out[:, 3:12] = (rot @ hat(u)).reshape(b, 9)
    out[:, 12:18] = d_nm
    out[:, 18:] = qn
    return out


def kernel_params(m: RodModel) -> np.ndarray:
    """The scalars the compiled kernel reads, in its order."""
    return np.array(
        [m.ga, m.ei, m.gj, m.ea, m.compressibility / m.section_mm, m.compression_limit, m.smoothing], float
    )


def _compiled() -> Any:
    global _KERNEL
    if _KERNEL is None:
        try:
            from fabkit.control import _kernel

            _KERNEL = _kernel
        except ImportError:  # numba missing: the numpy integrator below
            _KERNEL = False
    return _KERNEL


_KERNEL: Any = None  # the compiled module, False when numba is missing
DEFAULT_BACKEND = "auto"
"""What ``integrate(backend="auto")`` uses: "auto" (numba when installed) or "numpy"."""


def integrate(
    y0: np.ndarray,
    tau: np.ndarray,
    m: RodModel,
    *,
    shape: bool = False,
    steps: int | None = None,
    backend: str = "auto",
) -> tuple[np.ndarray, np.ndarray | None]:
    """RK4 from the base to the tip in ``steps`` equal steps (default ``m.steps``).

    Returns the tip state (B, 18 + T) and, when ``shape``, the centre line (B, steps + 1, 3) mm.
    ``backend``: "numba" (compiled), "numpy" or "auto" (numba when installed).
    """
    n = m.steps if steps is None else steps
    if backend == "auto":
        backend = DEFAULT_BACKEND
    kernel: Any = _compiled() if backend != "numpy" else False
    if backend == "numba" and not kernel:
        raise RuntimeError("numba is not installed")
    if kernel:
        pts_c = np.empty((y0.shape[0], n + 1, 3))
        tip = kernel.rk4_batch(
            np.ascontiguousarray(y0, float),
            np.ascontiguousarray(tau, float),
            kernel_params(m),
            np.ascontiguousarray(m.tendon_offsets, float),
            np.ascontiguousarray(m.line_load, float),
            n,
            m.length_mm,
            pts_c,
        )
        return tip, (pts_c if shape else None)
    h = m.length_mm / n
    y = y0
    pts = np.empty((y0.shape[0], n + 1, 3)) if shape else None
    if pts is not None:
        pts[:, 0] = y0[:, :3]
    for k in range(n):
        k1 = rhs(y, tau, m)
        k2 = rhs(y + 0.5 * h * k1, tau, m)
        k3 = rhs(y + 0.5 * h * k2, tau, m)
        k4 = rhs(y + h * k3, tau, m)
        y = y + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        if pts is not None:
            pts[:, k + 1] = y[:, :3]
    return y, pts


def initial_state(n0: np.ndarray, m0: np.ndarray, tendons: int) -> np.ndarray:
    """Base state for body force ``n0 (B, 3)`` and moment ``m0 (B, 3)``: p = 0, R = I, l = 0."""
    b = n0.shape[0]
    y = np.zeros((b, 18 + tendons))
    y[:, 3:12] = np.eye(3).reshape(9)
    y[:, 12:15], y[:, 15:18] = n0, m0
    return y


def tensions_from_g(g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Piecewise-linear slack mapping (ERRATA 4): tau = max(g, 0), beta = s max(-g, 0)."""
    return np.maximum(g, 0.0), SLACK_MM_PER_N * np.maximum(-g, 0.0)


def tip_residual(
    y: np.ndarray, tau: np.ndarray, m: RodModel, f_ext: np.ndarray, l_ext: np.ndarray
) -> np.ndarray:
    """Tip balance in the body frame: rod force + tendon pulls = external force (and moments).

    ``n(L) = F - sum tau_i t_i``, ``m(L) = M - sum (R r_i) x tau_i t_i`` with t_i the tendon's unit
    tangent at the tip; returned as [n_b + sum tau t - R^T F, m_b + sum r x tau t - R^T M] (B, 6).
    """
    b = y.shape[0]
    rot = y[:, 3:12].reshape(b, 3, 3)
    n_b, m_b = y[:, 12:15], y[:, 15:18]
    v, u, _, _ = strains(n_b, m_b, m)
    q = v[:, None, :] + _cross(u[:, None, :], m.tendon_offsets[None])
    t = q / np.linalg.norm(q, axis=-1, keepdims=True)
    pull = tau[..., None] * t  # (B, T, 3) body-frame tension vectors along the tendons
    e_f = n_b + pull.sum(1) - np.einsum("bji,bj->bi", rot, f_ext)
    e_m = m_b + _cross(m.tendon_offsets[None], pull).sum(1) - np.einsum("bji,bj->bi", rot, l_ext)
    return np.concatenate([e_f, e_m], axis=1)


# ---------------------------------------------------------------------------------------------
# shooting


@dataclass
class Solution:
    """A batch of solves. Arrays have the batch as their first dimension."""

    tip_mm: np.ndarray
    """(B, 3) tip (centre of the tip disc) in the world frame."""
    tensions_n: np.ndarray
    """(B, T)."""
    shape_mm: np.ndarray | None
    """(B, k, 3) centre line in the world frame, k = steps + 1."""
    converged: np.ndarray
    """(B,) bool."""
    iterations: np.ndarray
    """(B,) Newton iterations taken."""
    residual: np.ndarray
    """(B,) largest scaled residual."""
    unknowns: np.ndarray
    """(B, 6 or 6 + T) the shooting unknowns (scaled), for warm starts."""
    path_mm: np.ndarray
    """(B, T) tendon path lengths through the spine, l^B."""
    slack_mm: np.ndarray
    """(B, T) slack beta of each tendon (0 for tension control)."""
    tip_rotation: np.ndarray
    """(B, 3, 3) orientation of the tip disc in the world frame."""
    reason: list[str] = field(default_factory=list)


def _external(m: RodModel, b: int, f_tip: np.ndarray | None, l_tip: np.ndarray | None):
    f = np.broadcast_to(m.tip_force if f_tip is None else m.tip_force + f_tip, (b, 3))
    l_ = np.broadcast_to(m.tip_moment if l_tip is None else m.tip_moment + l_tip, (b, 3))
    return np.array(f, float), np.array(l_, float)


def initial_guess(m: RodModel, f_ext: np.ndarray, l_ext: np.ndarray) -> np.ndarray:
    """Scaled unknowns [N0, M0] of the straight rod: the total force and moment at the base.

    The shooting unknowns are the total (rod plus tendons) force and moment at the base, ``N0 = n0 +
    sum tau_i e3`` and ``M0 = m0 + sum r_i x tau_i e3``: for tendons that leave the base disc along
    the axis they do not depend on the tensions, so tensions and shape decouple in the Newton
    iteration. Without gravity and tip loads N0 = M0 = 0 exactly; otherwise the loads are carried to
    the base along the straight line.
    """
    length = m.length_mm
    e3 = np.array([0.0, 0.0, 1.0])
    total_f = f_ext + m.line_load * length
    total_m = l_ext + np.cross(length * e3, f_ext) + np.cross(0.5 * length**2 * e3, m.line_load)
    return np.concatenate([total_f / m.force_scale, total_m / m.moment_scale], axis=1)


def _rod_base(x: np.ndarray, tau: np.ndarray, m: RodModel) -> tuple[np.ndarray, np.ndarray]:
    """Rod force and moment at the base (B, 3) from the scaled total ones and the tensions."""
    pull = tau[..., None] * np.array([0.0, 0.0, 1.0])
    n0 = x[:, :3] * m.force_scale - pull.sum(1)
    m0 = x[:, 3:6] * m.moment_scale - _cross(m.tendon_offsets[None], pull).sum(1)
    return n0, m0


def _compliance_diag(m: RodModel, nt: int) -> np.ndarray:
    r = m.tendon_offsets
    comp = m.length_mm * (r @ r.T) / m.ei + m.sections * m.compressibility + m.length_mm / m.ea
    return (comp + np.diag(np.full(nt, (m.length_mm + m.conduit_mm) / m.tendon_ea))).T


def tension_guess(m: RodModel, lengths: np.ndarray, rest: np.ndarray) -> np.ndarray:
    """Tensions (B, T) N of the linearised robot for tendon lengths (B, T): the complementarity
    problem ``C tau - beta = rest - L``, ``tau, beta >= 0``, ``tau . beta = 0``, with C the compliance
    of constant-curvature bending (L r_i . r_j / EI), of the compressible spine (sections c_spine) and
    of the tendons' stretch. Solved exactly by trying every set of taut tendons (T <= 8)."""
    pull = rest - lengths
    b, nt = pull.shape
    comp = _compliance_diag(m, nt).T
    if nt > 8:
        return np.maximum(np.linalg.solve(comp, pull.T).T, 0.0)
    best = np.zeros((b, nt))
    found = np.zeros(b, bool)
    for mask in range(1, 2**nt):
        sel = np.array([(mask >> i) & 1 for i in range(nt)], bool)
        sub = comp[np.ix_(sel, sel)]
        tau_s = np.linalg.solve(sub, pull[:, sel].T).T
        tau = np.zeros((b, nt))
        tau[:, sel] = tau_s
        slack = tau @ comp.T - pull
        ok = (tau_s >= -1e-12).all(1) & (slack[:, ~sel] >= -1e-12).all(1) & ~found
        best[ok] = tau[ok]
        found |= ok
    return best


def _evaluate(
    x: np.ndarray,
    mode: Mode,
    inputs: np.ndarray,
    m: RodModel,
    f_ext: np.ndarray,
    l_ext: np.ndarray,
    shape: bool = False,
):
    """Scaled residuals (B, nres) for scaled unknowns ``x`` (B, nx); also the tip state and shape."""
    if mode == "tension":
        tau, beta = inputs, np.zeros_like(inputs)
    else:
        tau, beta = tensions_from_g(x[:, 6:] * m.tension_scale)
    n0, m0 = _rod_base(x, tau, m)
    y0 = initial_state(n0, m0, m.tendons)
    y, pts = integrate(y0, tau, m, shape=shape)
    res = tip_residual(y, tau, m, f_ext, l_ext)
    res[:, :3] /= m.force_scale
    res[:, 3:] /= m.moment_scale
    if mode == "length":
        path = y[:, 18:] + m.conduit_mm
        stretched = inputs * (1.0 + tau / m.tendon_ea)
        e_l = (path + beta - stretched) / m.length_mm
        res = np.concatenate([res, e_l], axis=1)
    return res, y, pts, tau, beta


def shoot(
    mode: Mode,
    inputs: np.ndarray,
    m: RodModel,
    *,
    x0: np.ndarray | None = None,
    f_tip: np.ndarray | None = None,
    l_tip: np.ndarray | None = None,
    rest_lengths: np.ndarray | None = None,
    shape: bool = True,
) -> Solution:
    """Solve a batch: tensions ``inputs (B, T)`` N (mode "tension") or tendon lengths ``(B, T)`` mm,
    l_i = l^q + l^B_i (mode "length").

    ``x0``: scaled unknowns to start from (a warm start: ``Solution.unknowns`` of a nearby solve);
    ``f_tip``, ``l_tip``: extra tip force (N) and moment (N mm) in the base frame, (3,) or (B, 3).
    Rows converge independently; converged rows leave the active set.
    """
    inputs = np.atleast_2d(np.asarray(inputs, float))
    b, nt = inputs.shape
    if nt != m.tendons:
        raise ValueError(f"inputs: {nt} values per row for a robot with {m.tendons} tendons")
    f_ext, l_ext = _external(m, b, f_tip, l_tip)
    nx = 6 if mode == "tension" else 6 + nt
    if x0 is not None:
        x = np.array(np.broadcast_to(x0, (b, nx)), float)
    elif mode == "tension":
        x = initial_guess(m, f_ext, l_ext)
    else:
        rest = np.full(nt, m.length_mm + m.conduit_mm) if rest_lengths is None else rest_lengths
        tau0 = tension_guess(m, inputs, np.broadcast_to(rest, inputs.shape))
        slack0 = np.maximum(tau0 @ _compliance_diag(m, nt) - (rest - inputs), 0.0)
        g = np.where(tau0 > 0, tau0, -slack0 / SLACK_MM_PER_N - 1e-3) / m.tension_scale
        x = np.concatenate([initial_guess(m, f_ext, l_ext), g], axis=1)
    alpha = np.ones(b)
    best = np.full(b, np.inf)
    best_x = x.copy()
    jac = np.zeros((b, nx, nx))
    res_best = np.zeros((b, nx))
    y_best = np.zeros((b, 18 + nt))
    pts_best = np.zeros((b, m.steps + 1, 3))
    iters = np.zeros(b, int)
    done = np.zeros(b, bool)
    eye = np.eye(nx)
    while True:
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        xa = x[act]
        pert = np.concatenate([xa[:, None, :], xa[:, None, :] + FD_STEP * eye[None]], axis=1)
        k = nx + 1
        res, y, pts, _, _ = _evaluate(
            pert.reshape(-1, nx),
            mode,
            np.repeat(inputs[act], k, 0),
            m,
            np.repeat(f_ext[act], k, 0),
            np.repeat(l_ext[act], k, 0),
            shape=True,
        )
        res = res.reshape(act.size, k, nx)
        r0 = res[:, 0]
        norm = np.max(np.abs(r0), axis=1)
        norm = np.where(np.isfinite(norm), norm, np.inf)
        better = norm < best[act]
        # accept an improving point; otherwise go back to the best one and halve the step
        ia = act[better]
        best[ia], best_x[ia], res_best[ia] = norm[better], x[ia], r0[better]
        jac[ia] = np.swapaxes(res[better, 1:] - r0[better, None], 1, 2) / FD_STEP
        y_best[ia] = y.reshape(act.size, k, -1)[better, 0]
        pts_best[ia] = pts.reshape(act.size, k, m.steps + 1, 3)[better, 0]
        alpha[ia] = np.minimum(1.0, alpha[ia] * 2.0)
        alpha[act[~better]] *= 0.5
        stop = (best[act] < m.tolerance) | (iters[act] >= m.max_iterations) | (alpha[act] < 1e-4)
        done[act[stop]] = True
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        try:
            step = -np.linalg.solve(jac[act], res_best[act][..., None])[..., 0]
        except np.linalg.LinAlgError:
            step = -np.stack([np.linalg.lstsq(jac[i], res_best[i], rcond=None)[0] for i in act])
        size = np.max(np.abs(step), axis=1)
        scale = np.minimum(1.0, 2.0 / np.maximum(size, 1e-300))  # at most 2 scale units per step
        x[act] = best_x[act] + (alpha[act] * scale)[:, None] * step
        iters[act] += 1
    x = best_x
    y, pts, final_res = y_best, (pts_best if shape else None), best
    if mode == "tension":
        tau, beta = inputs, np.zeros_like(inputs)
    else:
        tau, beta = tensions_from_g(x[:, 6:] * m.tension_scale)
    converged = final_res < max(m.tolerance * 1e3, 1e-7)
    reasons = ["" for _ in range(b)]
    for i in np.flatnonzero(~converged):
        reasons[i] = f"shooting residual {final_res[i]:.3g} after {iters[i]} iterations"
    over = np.any(tau > m.max_tension, axis=1)
    for i in np.flatnonzero(over):
        reasons[i] = (
            f"needs {tau[i].max():.4g} N in a tendon, more than the motors' "
            f"{m.max_tension:g} N (tendons.max_tension)"
        )
    converged &= ~over
    rot_base, off = m.base_rotation, m.base_offset
    tip_local = y[:, :3]
    tip = tip_local @ rot_base.T + off
    shape_w = pts @ rot_base.T + off if pts is not None else None
    rot_tip = rot_base[None] @ y[:, 3:12].reshape(b, 3, 3)
    return Solution(
        tip_mm=tip,
        tensions_n=tau,
        shape_mm=shape_w,
        converged=converged,
        iterations=iters,
        residual=final_res,
        unknowns=x,
        path_mm=y[:, 18:],
        slack_mm=beta,
        tip_rotation=rot_tip,
        reason=reasons,
    )
