"""Validations of the Cosserat model (issue 15, item 2). Expectations come from closed forms and from
an independent formulation over the compressed length solved by scipy's solve_bvp
(tests/control/rod_reference.py), never from the program's own output."""

from __future__ import annotations

import numpy as np
import pytest

from fabkit.control import TendonRobot
from fabkit.control.rod import RodModel, initial_state, kernel_params, rhs, shoot
from fabkit.derived.continuum import derive_continuum as derive
from fabkit.params import ContinuumDesign, load_preset
from tests.control.rod_reference import constant_curvature_tip, reference_tip

DESIGN = load_preset("chapter-continuum", ContinuumDesign)
D = derive(DESIGN)
EI = D.section_bending_stiffness_nmm2  # the printed section's, by its frame analysis
C_SPINE = D.section_compressibility_mm_per_n
EA = D.section_solid_ea_n
L = 220.0
R_T = DESIGN.tendons.radius


def robot(**changes) -> TendonRobot:
    return TendonRobot(DESIGN).with_model(**changes)


def weightless(**changes) -> TendonRobot:
    return robot(line_load=np.zeros(3), **changes)


def circle_fit(xz: np.ndarray) -> tuple[float, np.ndarray]:
    """Kasa's algebraic circle fit: (radius, centre) of points (k, 2)."""
    a = np.column_stack([2 * xz, np.ones(len(xz))])
    rhs_ = (xz**2).sum(1)
    (cx, cz, c), *_ = np.linalg.lstsq(a, rhs_, rcond=None)
    return float(np.sqrt(c + cx**2 + cz**2)), np.array([cx, cz])


def test_geometry_reading_of_the_chapter():
    # 12 discs, a 10 mm disc plus a 10 mm gap: 11 pitches of 20 mm = 0.22 m (ERRATA 4)
    assert D.sections == 11 and D.pitch_mm == 20.0 and D.length_mm == pytest.approx(220.0)


def test_straight_rod_at_zero_load_keeps_its_length():
    r = weightless()
    res = r.solve_tensions([0, 0, 0, 0])
    assert res.converged
    np.testing.assert_allclose(res.tip_mm, [0, 0, L], atol=1e-9)
    np.testing.assert_allclose(res.shape_mm[:, :2], 0, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(np.diff(res.shape_mm, axis=0), axis=1).sum(), L, rtol=1e-12)
    np.testing.assert_allclose(r.rest_lengths_mm, L + DESIGN.tendons.conduit_length, rtol=1e-12)
    res = r.solve_lengths(r.rest_lengths_mm)
    np.testing.assert_allclose(res.tip_mm, [0, 0, L], atol=1e-9)
    np.testing.assert_allclose(res.tensions_n, 0, atol=1e-9)


@pytest.mark.parametrize("tendon", [0, 1, 2, 3])
def test_small_tension_on_one_tendon_gives_constant_curvature(tendon):
    tau = 0.3
    tensions = np.zeros(4)
    tensions[tendon] = tau
    res = weightless().solve_tensions(tensions)
    assert res.converged
    angle = np.pi / 2 * tendon
    direction = np.array([np.cos(angle), np.sin(angle)])
    in_plane = np.column_stack([res.shape_mm[:, :2] @ direction, res.shape_mm[:, 2]])
    out_of_plane = res.shape_mm[:, :2] @ np.array([-direction[1], direction[0]])
    np.testing.assert_allclose(out_of_plane, 0, atol=1e-9)
    radius, centre = circle_fit(in_plane)
    kappa = tau * R_T / EI  # bends towards the pulled tendon
    assert 1 / radius == pytest.approx(kappa, rel=0.02)
    assert centre[0] > 0  # centre of curvature on the side of the tendon


def test_axial_compression_under_equal_tensions_is_c_spine_times_the_force():
    c = C_SPINE
    for tau in (0.5, 2.0, 4.0):
        res = weightless().solve_tensions([tau] * 4)
        assert res.converged
        np.testing.assert_allclose(res.tip_mm[:2], 0, atol=1e-9)
        shortening = L - res.tip_mm[2]
        expected = D.sections * c * 4 * tau  # 11 sections, each by c_spine times the force
        assert shortening == pytest.approx(expected, rel=0.01)


def test_compression_is_capped_at_the_limit():
    c, limit, ea = C_SPINE, DESIGN.spines.compression_limit, EA
    force = 30.0
    res = weightless().solve_tensions([force / 4] * 4)
    expected = D.sections * c * limit + L * (force - limit) / ea  # beyond the cap only E A
    assert L - res.tip_mm[2] == pytest.approx(expected, rel=0.01)


def test_hanging_robot_is_stretched_by_its_weight():
    # under tension (ERRATA 4, compression force sign) the printed rings open by the same law
    w = D.line_density_g_per_mm * 9.81e-3  # N/mm
    res = robot(line_load=np.array([0, 0, w])).solve_tensions([0, 0, 0, 0])
    expected = C_SPINE / D.pitch_mm * w * L**2 / 2  # integral of the strain k w (L - s)
    assert res.tip_mm[2] - L == pytest.approx(expected, rel=1e-3)


def test_upright_robot_shortens_under_its_weight():
    w = D.line_density_g_per_mm * 9.81e-3
    res = robot().solve_tensions([0, 0, 0, 0])
    k = C_SPINE / D.pitch_mm
    expected = k * w * L**2 / 2  # strain k F(s), F = w (L - s)
    assert L - res.tip_mm[2] == pytest.approx(expected, rel=0.02)


def test_converges_as_the_grid_is_refined():
    tips = []
    for n in (1, 2, 4, 8, 32):
        r = TendonRobot(DESIGN).with_model(steps_per_section=n)
        res = r.solve_lengths(r.rest_lengths_mm - [14, 4, 0, 0])
        assert res.converged
        tips.append(res.tip_mm)
    errors = [np.linalg.norm(t - tips[-1]) for t in tips[:-1]]
    assert errors[0] > errors[1] > errors[2] > errors[3]
    assert errors[1] / errors[2] > 8  # fourth order: a factor 16 per halving, allow 8
    assert errors[1] < 0.05  # the default two steps per section: within 0.05 mm


@pytest.mark.parametrize("pair", [(0, 2), (1, 3)])
def test_mirror_symmetry_between_opposite_tendons(pair):
    r = robot()
    pull = np.zeros(4)
    pull[pair[0]] = 8.0
    a = r.solve_lengths(r.rest_lengths_mm - pull)
    pull = np.roll(pull, pair[1] - pair[0])
    b = r.solve_lengths(r.rest_lengths_mm - pull)
    axis = 0 if pair == (0, 2) else 1
    mirror = np.ones(3)
    mirror[axis] = -1
    np.testing.assert_allclose(b.tip_mm, a.tip_mm * mirror, atol=1e-6)
    np.testing.assert_allclose(b.tensions_n, np.roll(a.tensions_n, 2), atol=1e-6)


def test_quarter_turn_symmetry():
    r = robot()
    a = r.solve_tensions([2.0, 0.5, 0, 0])
    b = r.solve_tensions([0, 2.0, 0.5, 0])
    rot = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    np.testing.assert_allclose(b.tip_mm, rot @ a.tip_mm, atol=1e-6)


def test_length_control_inverts_tension_control():
    r = robot()
    tensions = np.array([3.0, 1.0, 0.4, 0.0])
    fwd = r.solve_tensions(tensions)
    back = r.solve_lengths(fwd.lengths_mm)
    assert back.converged
    np.testing.assert_allclose(back.tensions_n, tensions, atol=1e-5)
    np.testing.assert_allclose(back.tip_mm, fwd.tip_mm, atol=1e-5)


def test_a_let_out_tendon_goes_slack_instead_of_pushing():
    r = robot()
    lengths = r.rest_lengths_mm - [10, 0, 0, 0]
    lengths[2] += 15.0  # more than the opposite path's 10 mm of lengthening
    res = r.solve_lengths(lengths)
    assert res.converged
    assert res.tensions_n[2] == 0 and res.slack_mm[2] > 5.0
    # path + slack = tendon length (ERRATA 4's residual)
    np.testing.assert_allclose(
        res.path_mm + DESIGN.tendons.conduit_length + res.slack_mm,
        lengths * (1 + res.tensions_n / r.model.tendon_ea),
        atol=1e-6,
    )
    assert np.all(res.tensions_n >= 0)


def test_four_taut_tendons_have_no_fake_pretension():
    r = weightless()
    res = r.solve_lengths(r.rest_lengths_mm - 4.0)
    c = C_SPINE
    # the spine shortens by 4 mm: 11 sections of c_spine under the sum of the four tensions
    np.testing.assert_allclose(res.tensions_n, 4.0 / (D.sections * c) / 4, rtol=0.02)


def test_numba_and_numpy_derivatives_agree():
    m = RodModel.from_design(DESIGN)
    rng = np.random.default_rng(3)
    y = initial_state(rng.normal(size=(6, 3)), 50 * rng.normal(size=(6, 3)), 4)
    y[:, 3:12] = np.linalg.qr(rng.normal(size=(3, 3)))[0].reshape(9)
    y[:, 12] -= 3
    tau = 4 * rng.random((6, 4))
    from fabkit.control import _kernel

    fast = _kernel.rhs_batch(y, tau, kernel_params(m), m.tendon_offsets, m.line_load)
    np.testing.assert_allclose(fast, rhs(y, tau, m), atol=1e-12)
    slow = shoot("tension", tau[:2], m.replace(), shape=False)
    np.testing.assert_allclose(slow.tip_mm, shoot("tension", tau[:2], m, shape=False).tip_mm)


# ---------------------------------------------------------------------------------------------
# an independent formulation over the compressed length (tests/control/rod_reference.py)


def _reference(m: RodModel, tau, f_tip=None):
    return reference_tip(
        length0=m.length_mm,
        ei=m.ei,
        gj=m.gj,
        ga=m.ga,
        ea=m.ea,
        c_per_mm=m.compressibility / m.section_mm,
        limit=m.compression_limit,
        offsets=m.tendon_offsets,
        tau=np.asarray(tau, float),
        line_load=m.line_load,
        f_tip=f_tip,
    )


# one tendon at 5, 10 and 15 N and two mixed tension sets (the table, docs/control.md)
TENSION_SETS = [(5, 0, 0, 0), (10, 0, 0, 0), (15, 0, 0, 0), (6, 3, 0, 0), (10, 0, 2.5, 4)]


@pytest.mark.parametrize("tensions", TENSION_SETS, ids=str)
def test_bends_the_compressed_length_as_the_independent_rod(tensions):
    """Weightless, so that one tendon's pull is exactly a constant curvature tau r / EI over the
    compressed length L (1 - c tau): both the reference and that closed form hold fabkit within 1 mm."""
    m = RodModel.from_design(DESIGN).replace(line_load=np.zeros(3), steps_per_section=8)
    tau = np.array(tensions, float)
    expected, compressed = _reference(m, tau)
    got = shoot("tension", tau[None], m).tip_mm[0]
    assert np.linalg.norm(got - expected) < 1.0
    if np.count_nonzero(tau) == 1:
        c = m.compressibility / m.section_mm
        cc = constant_curvature_tip(tau[0], R_T, m.ei, m.length_mm, c)
        assert np.linalg.norm(got - cc) < 1.0
        assert compressed == pytest.approx(m.length_mm * (1 - c * tau[0]), rel=1e-3)
        # the tip angle is the curvature times the compressed length, not the unloaded one
        rot = shoot("tension", tau[None], m).tip_rotation[0]
        angle = np.arctan2(rot[0, 2], rot[2, 2]) % (2 * np.pi)  # it may bend beyond 180 deg
        assert angle == pytest.approx(tau[0] * R_T / m.ei * compressed, rel=2e-3)


@pytest.mark.parametrize("tau", [0.2, 0.5, 1.0])
def test_small_loads_agree_with_constant_curvature(tau):
    m = RodModel.from_design(DESIGN).replace(line_load=np.zeros(3))
    got = shoot("tension", np.array([[0.0, tau, 0.0, 0.0]]), m).tip_mm[0]
    c = m.compressibility / m.section_mm
    cc = constant_curvature_tip(tau, R_T, m.ei, m.length_mm, c, angle=np.pi / 2)
    assert np.linalg.norm(got - cc) < 0.05


@pytest.mark.parametrize("case", ["one tendon, upright", "two tendons, horizontal, tip load"])
def test_independent_solve_with_gravity_and_a_tip_load(case):
    m = RodModel.from_design(DESIGN).replace(steps_per_section=8)
    w = D.line_density_g_per_mm * 9.81e-3
    if case == "one tendon, upright":
        tau, f_tip = np.array([4.0, 0, 0, 0]), np.zeros(3)
        m = m.replace(line_load=np.array([0, 0, -w]))
    else:
        tau, f_tip = np.array([3.0, 1.5, 0, 0]), np.array([0.0, 0.2, -0.3])
        m = m.replace(line_load=np.array([-w, 0, 0]))
    expected, _ = _reference(m, tau, f_tip)
    got = shoot("tension", tau[None], m, f_tip=f_tip).tip_mm[0]
    np.testing.assert_allclose(got, expected, atol=0.05)
    assert np.linalg.norm(expected - [0, 0, L]) > 10  # a real deflection, not the straight rod
