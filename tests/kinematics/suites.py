"""Synthetic robots of each topology class, seeded."""

from __future__ import annotations

import numpy as np

from fabkit.kinematics.robot import MalleableRobot


def _unit(v):
    return v / np.linalg.norm(v)


def random_robot(rng: np.random.Generator, cls: str) -> MalleableRobot:
    """A random robot of topology class ``cls`` (sizes of a few hundred mm)."""
    p1, p2 = np.zeros(3), np.array([0.0, 0.0, rng.uniform(50, 200)])
    p0 = np.array([rng.uniform(50, 200), 0.0, rng.uniform(-50, 50)])
    while True:
        w = _unit(rng.normal(size=3))
        if abs(w[2]) < 0.95:
            break
    t1, t2 = rng.uniform(100, 400), rng.uniform(-400, -100)
    if cls == "spherical":
        p3, p4 = t1 * w, t2 * w
    elif cls == "puma":
        x = np.array([0.0, 0.0, rng.uniform(300, 700)])
        p3, p4 = x + t1 * w, x + t2 * w
    elif cls == "scara":
        q = np.array([rng.uniform(200, 500), rng.uniform(-100, 100), rng.uniform(200, 600)])
        p3, p4 = q + np.array([0, 0, t1 / 4]), q + np.array([0, 0, t2 / 4])
    else:
        p3 = rng.uniform(-500, 500, size=3) + np.array([0, 0, 500])
        p4 = p3 + rng.uniform(50, 200) * _unit(rng.normal(size=3))
    p5 = p3 + rng.uniform(200, 500) * _unit(rng.normal(size=3))
    return MalleableRobot.from_points(np.array([p0, p1, p2, p3, p4, p5]))


def rotate(points, origin, axis, angle):
    """Rodrigues rotation of points (..., 3) about the line through origin along axis."""
    k = _unit(np.asarray(axis, float))
    v = np.asarray(points, float) - origin
    cos, sin = np.cos(angle)[..., None], np.sin(angle)[..., None]
    return origin + v * cos + np.cross(k, v) * sin + (v @ k)[..., None] * k * (1 - cos)
