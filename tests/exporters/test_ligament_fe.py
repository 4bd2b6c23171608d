"""The spine's spring against a finite-element model of the printed part (issue 23, item 2).

The written ``spine-assembly.step`` is read back with OCCT's XCAF reader; its first ligament is
meshed by gmsh into tetrahedra and solved as a linear-elastic solid with quadratic elements
(scikit-fem), bonded wherever it touches the end support below it and the disc above it (its
seats): nothing of fabkit's stiffness model enters. Two load cases, as the spine sees them:

* the disc moves away from the end support along the axis (each by half): the axial force on
  the disc per mm is the ligament's axial stiffness;
* the two bodies turn by half an angle each, in opposite senses, about the tangential axis
  through the spine's axis at the gap's mid-plane: the moment on the disc per radian is what
  the ligament adds to the spine's bending stiffness when it lies on the bending plane.

Both agree with fabkit.derived.stiffness within 10 % for both presets.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fabkit.derived import derive
from fabkit.derived.stiffness import POISSON_TPU
from fabkit.params import load_preset
from tests.ligament_fe import LigamentFE
from tests.step_files import named_solids

pytestmark = pytest.mark.cad

MESH_MM = 0.35
"""Largest tetrahedron edge, under half the 0.8 mm beam (quadratic elements; from 0.4 to 0.28 mm
the tutorial's ligament comes out 3 % softer axially and 3 % in turning)."""


@pytest.fixture(scope="module")
def fe_results(print_bundles):
    out = {}
    for preset, bundle in print_bundles.items():
        design = load_preset(preset)
        s = design.spine
        solids = named_solids(bundle / "print" / "spine-assembly.step")
        fe = LigamentFE(
            solids["ligament-01"],
            solids["end-support-proximal"],
            solids["disc-01"],
            design.materials.flexible.modulus,
            POISSON_TPU,
            MESH_MM,
        )
        # the assembly stands on the proximal end support's outer face: the first gap's
        # mid-plane is e + G_n / 2 above it; ligament-01 lies in the x-z plane, on +x
        mid = np.array([0.0, 0.0, s.end_support + s.neutral_gap / 2])
        delta, phi = 1e-3, 1e-4

        def shift(dz):
            return lambda p: np.tile([0.0, 0.0, dz], (len(p), 1))

        def turn(angle, mid=mid):
            def motion(p):
                q = p - mid
                c, sn = math.cos(angle), math.sin(angle)
                moved = np.stack([q[:, 0] * c + q[:, 2] * sn, q[:, 1], -q[:, 0] * sn + q[:, 2] * c], axis=1)
                return moved - q

            return motion

        _, r = fe.solve(shift(delta / 2), shift(-delta / 2))
        up = fe.up
        axial = r[up][fe.component[up] == 2].sum() / delta
        _, r = fe.solve(turn(phi / 2), turn(-phi / 2))
        q = fe.locs[up] - mid
        f = np.zeros((len(up), 3))
        f[np.arange(len(up)), fe.component[up]] = r[up]
        moment = (q[:, 2] * f[:, 0] - q[:, 0] * f[:, 2]).sum() / phi
        out[preset] = (axial, moment, len(fe.low), len(fe.up))
    return out


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_ligament_bonded_at_both_ends_only_in_its_seats(fe_results, preset):
    _, _, low, up = fe_results[preset]
    assert low > 100 and up > 100  # both seats bond the part; the tips (in the bore) touch nothing


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_axial_stiffness_of_the_printed_ligament(fe_results, preset):
    d = derive(load_preset(preset))
    axial, _, _, _ = fe_results[preset]
    assert d.ligament_axial_stiffness_n_per_mm == pytest.approx(axial, rel=0.10)
    # the spine: n_l ligaments per gap, the gaps in series
    s = load_preset(preset).spine
    assert d.spine_axial_stiffness_n_per_mm == pytest.approx(
        s.ligaments_per_gap * axial / (s.segment_count + 1), rel=0.10
    )


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_bending_moment_of_the_printed_ligament(fe_results, preset):
    d = derive(load_preset(preset))
    _, moment, _, _ = fe_results[preset]
    assert d.ligament_turn_stiffness_nmm_per_rad == pytest.approx(moment, rel=0.10)
