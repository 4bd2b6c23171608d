"""The chapter's distance-geometry identities, closed forms against the determinant definitions."""

from __future__ import annotations

import numpy as np
import pytest

from fabkit.kinematics import distance as dg

RNG = np.random.default_rng(20260101)
P = RNG.normal(scale=150.0, size=(500, 4, 3))
S = dg.edm_from_points(P)
IDX = (0, 1, 2, 3)
I, J, K, L = IDX  # noqa: E741


def test_edm_matches_pairwise_distances():
    ref = np.linalg.norm(P[:, :, None] - P[:, None, :], axis=-1) ** 2
    np.testing.assert_allclose(S, ref, rtol=1e-12)


def test_triangle_cm_is_four_area_squared():
    area = 0.5 * np.linalg.norm(np.cross(P[:, J] - P[:, I], P[:, K] - P[:, I]), axis=-1)
    det = dg.cayley_menger(S, [I, J, K])
    closed = dg.cm_triangle(S[:, I, J], S[:, I, K], S[:, J, K])
    np.testing.assert_allclose(det, 4 * area**2, rtol=1e-9)
    np.testing.assert_allclose(closed, 4 * area**2, rtol=1e-9)
    np.testing.assert_allclose(dg.triangle_area(S[:, I, J], S[:, I, K], S[:, J, K]), area, rtol=1e-9)


def test_tetrahedron_cm_is_36_volume_squared():
    v = dg.oriented_volume(P[:, I], P[:, J], P[:, K], P[:, L])
    det = dg.cayley_menger(S, [I, J, K, L])
    closed = dg.cm_tetrahedron(S[:, I, J], S[:, I, K], S[:, I, L], S[:, J, K], S[:, J, L], S[:, K, L])
    np.testing.assert_allclose(det, 36 * v**2, rtol=1e-7)
    np.testing.assert_allclose(closed, 36 * v**2, rtol=1e-7)


def test_bideterminant_is_4AA_cos_phi():
    bi = dg.cayley_menger_bideterminant(S, [I, J, K], [I, K, L])
    closed = dg.cm_bideterminant3(S[:, I, J], S[:, I, K], S[:, I, L], S[:, J, K], S[:, J, L], S[:, K, L])
    a1 = dg.triangle_area(S[:, I, J], S[:, I, K], S[:, J, K])
    a2 = dg.triangle_area(S[:, I, K], S[:, I, L], S[:, K, L])
    phi = dg.dihedral_angle(P[:, I], P[:, J], P[:, K], P[:, L])
    np.testing.assert_allclose(bi, 4 * a1 * a2 * np.cos(phi), rtol=1e-7, atol=1e-3)
    np.testing.assert_allclose(closed, bi, rtol=1e-9, atol=1e-3)


def test_five_points_in_space_have_zero_cm():
    p5 = RNG.normal(scale=150.0, size=(200, 5, 3))
    s5 = dg.edm_from_points(p5)
    scale = np.max(s5, axis=(-1, -2)) ** 4
    assert np.max(np.abs(dg.cayley_menger(s5)) / scale) < 1e-12


def test_dihedral_sign_is_the_volume_sign():
    phi = dg.dihedral_angle(P[:, I], P[:, J], P[:, K], P[:, L])
    v = dg.oriented_volume(P[:, I], P[:, J], P[:, K], P[:, L])
    assert np.all((phi < np.pi) == (v > 0))


def test_dihedral_convention_normals_not_interior():
    # ERRATA 3: a flat tetrahedron with P_j and P_l on opposite sides of edge ik (interior
    # dihedral 180 deg) has phi = 0 in the chapter's normal-to-normal convention
    flat = np.array([[0, 0, 0], [0, 1, 0], [1, 0, 0], [0, -1, 0]], float)
    assert dg.dihedral_angle(*flat) == pytest.approx(0.0)


def test_trilateration_recovers_the_point():
    six_v = 6 * dg.oriented_volume(P[:, I], P[:, J], P[:, K], P[:, L])
    got = dg.trilaterate(P[:, I], P[:, J], P[:, K], S[:, I, L], S[:, J, L], S[:, K, L], six_v)
    np.testing.assert_allclose(got, P[:, L], atol=1e-8)


def test_place_by_dihedral_recovers_the_point():
    phi = dg.dihedral_angle(P[:, I], P[:, J], P[:, K], P[:, L])
    got = dg.place_by_dihedral(P[:, I], P[:, J], P[:, K], S[:, I, L], S[:, K, L], phi)
    np.testing.assert_allclose(got, P[:, L], atol=1e-8)
