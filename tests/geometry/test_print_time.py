"""The print model's time: moves and loops worked by hand (trapezoidal speed profiles)."""

from __future__ import annotations

import math

import pytest

from fabkit.geometry.printmodel import line_time_s, ring_time_s


def test_a_long_move_pays_its_two_ramps():
    # 100 mm at 80 mm/s from and to rest, 1250 mm/s2: ramps of 80/1250 s over 80^2/2500 mm each
    ramp_t, ramp_d = 80 / 1250, 80**2 / (2 * 1250)
    assert line_time_s(100.0, 80.0, 1250.0, 0.0) == pytest.approx(2 * ramp_t + (100 - 2 * ramp_d) / 80)


def test_a_short_move_never_reaches_its_speed():
    # 2 mm from rest: accelerate over 1 mm, brake over 1 mm: 2 sqrt(2 x 1 / 1250)
    assert line_time_s(2.0, 80.0, 1250.0, 0.0) == pytest.approx(2 * math.sqrt(2 / 1250))
    # starting and ending at the cruise speed: no ramps at all
    assert line_time_s(2.0, 80.0, 1250.0, 80.0) == pytest.approx(2 / 80)


def test_a_square_loop_slows_at_its_four_corners():
    # 20 mm square at 45 mm/s: a 90 deg corner allows 8 / (2 sin 45 deg) mm/s; each side ramps
    # from and to that speed
    side, v, a, jerk = 20.0, 45.0, 1250.0, 8.0
    corner = jerk / (2 * math.sin(math.radians(45)))
    ramp = (v - corner) / a
    ramp_d = (v**2 - corner**2) / (2 * a)
    by_hand = 4 * (2 * ramp + (side - 2 * ramp_d) / v)
    square = [(0, 0), (side, 0), (side, side), (0, side), (0, 0)]
    times, length = ring_time_s(square, [v, 25.0], a, jerk)
    assert length == pytest.approx(4 * side)
    assert times[0] == pytest.approx(by_hand)
    assert times[1] > times[0]  # the external perimeter's slower speed
    # a circle of 200 segments turns 1.8 deg a vertex: no slowing, just the length at speed
    circle = [(10 * math.cos(t), 10 * math.sin(t)) for t in [2 * math.pi * k / 200 for k in range(201)]]
    times, length = ring_time_s(circle, [v], a, jerk)
    assert times[0] == pytest.approx(length / v, rel=1e-9)
