"""The sim-to-real benchmark (issue 15, item 4): a "real robot" the learner never sees.

The stand-in is the same Cosserat model with perturbed parameters (:data:`STAND_IN`): a stiffer TPU,
a different compressibility, a tilted and shifted mounting (so gravity acts off-axis and the tracker
sees an offset frame) and 1 mm of tracking noise. The learner gets 100 tracked samples of it (motor
babbling), calibrates its modulus on 20 of them, babbles 10 000 samples from its own calibrated model,
trains the networks and the GP, and then drives the stand-in to 50 held-out targets (tips the stand-in
reached under other random inputs). Errors are the true distance from the target (not the tracked
one), in mm.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from fabkit.control.babble import BabbleSpec, babble, walk_pulls
from fabkit.control.learn import E_C_MM, ControlModel, calibrate_modulus, train, with_modulus_factor
from fabkit.control.robot import TendonRobot
from fabkit.derived.continuum import derive_continuum


@dataclass(frozen=True)
class StandIn:
    """How the stand-in differs from the design's model."""

    modulus_factor: float = 1.3
    """Stiffer TPU: E x 1.3."""
    compressibility_factor: float = 1.3
    """The printed section's compressibility x 1.3 (on top of the stiffer TPU's: a print that is
    softer than its CAD)."""
    tendon_radius_play: tuple[float, ...] = (1.0, -0.6, 0.3, -1.0)
    """Where each tendon runs in its hole, in units of the hole play (``tendon_radius_play_mm`` of
    the derived figures, hole less wire, halved): +1 at the hole's outer edge, -1 at its inner; the
    moment arms of the stand-in differ from the model's by that much (issue 24, item 5)."""
    mount_tilt_deg: float = 4.0
    """The base is mounted tilted by this much about the axis (1, 1, 0)/sqrt(2)."""
    mount_offset_mm: tuple[float, float, float] = (2.0, -1.5, 1.0)
    """The base frame's origin in the tracker's frame."""
    tip_mass_g: float = 8.0
    """A tracking marker on the tip, which the design does not have."""
    noise_mm: float = 1.0
    """Standard deviation of the tracking noise, per axis."""


STAND_IN = StandIn()
FULL = {"n_sim": 10_000, "max_iter": 400}
"""The full benchmark's sizes (``fabkit control benchmark --full``)."""
QUICK = {"n_sim": 3_000, "max_iter": 200}
"""The default benchmark's sizes."""


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    a = axis / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def stand_in_robot(robot: TendonRobot, spec: StandIn = STAND_IN) -> TendonRobot:
    """The "real robot": ``robot`` with the perturbations of ``spec`` (noise excluded)."""
    m = with_modulus_factor(robot, spec.modulus_factor).model
    rot = _rotation(np.array([1.0, 1.0, 0.0]), math.radians(spec.mount_tilt_deg))
    g_world = m.line_load / max(np.linalg.norm(m.line_load), 1e-300)
    g = robot.design.solver.gravity
    line = rot.T @ m.line_load  # gravity in the tilted base frame
    tip = rot.T @ (g_world * spec.tip_mass_g * 1e-3 * g) + m.tip_force
    play = derive_continuum(robot.design).tendon_radius_play_mm
    offsets = m.tendon_offsets.copy()
    for i, f in enumerate(spec.tendon_radius_play[: len(offsets)]):
        r = float(np.linalg.norm(offsets[i, :2]))
        offsets[i, :2] *= (r + f * play) / r
    return TendonRobot(
        robot.design,
        m.replace(
            compressibility=robot.model.compressibility * spec.compressibility_factor,
            tendon_offsets=offsets,
            line_load=line,
            tip_force=tip,
            base_rotation=rot,
            base_offset=np.array(spec.mount_offset_mm),
        ),
        robot.source,
    )


class TrackedRobot:
    """A plant: tendon lengths -> tracked tips (true tip plus Gaussian noise); counts its moves."""

    def __init__(self, robot: TendonRobot, noise_mm: float, rng: np.random.Generator) -> None:
        self.robot, self.noise, self.rng = robot, noise_mm, rng
        self.moves = 0

    def true_tips(self, lengths: np.ndarray) -> np.ndarray:
        sol = self.robot.solve_batch(np.atleast_2d(lengths), mode="length")
        return sol.tip_mm

    def __call__(self, lengths: np.ndarray) -> np.ndarray:
        tips = self.true_tips(lengths)
        self.moves += len(tips)
        return tips + self.rng.normal(0.0, self.noise, tips.shape)


def real_samples(
    real: TendonRobot, n: int, spec: BabbleSpec, rng: np.random.Generator, noise_mm: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` babbling samples of the stand-in as a lab would record them: (lengths, tracked tips,
    true tips)."""
    pulls = walk_pulls(spec, real.tendons, n - 1, rng)
    lengths = real.rest_lengths_mm - pulls
    sol = real.solve_batch(lengths, mode="length")
    ok = sol.converged
    tracked = sol.tip_mm + rng.normal(0.0, noise_mm, sol.tip_mm.shape)
    return lengths[ok], tracked[ok], sol.tip_mm[ok]


def _stats(err: np.ndarray) -> dict[str, float]:
    return {
        "mean_mm": float(np.mean(err)),
        "p90_mm": float(np.percentile(err, 90)),
        "max_mm": float(np.max(err)),
    }


def run_benchmark(
    robot: TendonRobot,
    *,
    n_sim: int = 3_000,
    n_real: int = 100,
    n_calibration: int = 20,
    n_targets: int = 50,
    seed: int = 0,
    stand_in: StandIn = STAND_IN,
    dask_client: Any = None,
    progress: bool | Callable[[int, int], None] = False,
    max_iter: int = 200,
    log: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run item 4; returns the report (JSON-ready) plus, under ``"_objects"``, what the plots need.

    The defaults are the quick benchmark (3000 simulated samples, 200 epochs: a few minutes on
    two cores); :data:`FULL` is the full one (10 000 samples, 400 epochs). ``log`` is told the
    progress of every phase (calibration, babbling, training, evaluation)."""
    say = log or (lambda _msg: None)
    rng = np.random.default_rng(seed)
    spec = BabbleSpec()
    real = stand_in_robot(robot, stand_in)
    t0 = time.perf_counter()
    say(f"phase 1/4, calibration: {n_real} tracked samples of the stand-in, E fitted on {n_calibration}...")
    lengths, tracked, _true = real_samples(real, n_real, spec, rng, stand_in.noise_mm)
    factor, rms = calibrate_modulus(robot, lengths[:n_calibration], tracked[:n_calibration])
    say(f"phase 1/4, calibration: E x {factor:.3f} (rms {rms:.2f} mm) in {time.perf_counter() - t0:.1f} s")
    sim = with_modulus_factor(robot, factor)
    t1 = time.perf_counter()
    say(f"phase 2/4, babbling: {n_sim} simulated samples...")
    table = babble(sim, n_sim, seed=seed + 1, spec=spec, dask_client=dask_client, progress=progress)
    t2 = time.perf_counter()
    say(f"phase 2/4, babbling: {len(table)} samples in {t2 - t1:.1f} s")
    say("phase 3/4, training: four models")
    model = train(sim, table, lengths, tracked, modulus_factor=factor, seed=seed, max_iter=max_iter, log=say)
    t3 = time.perf_counter()
    say(f"phase 3/4, training: {t3 - t2:.1f} s")
    # held-out targets: where the stand-in goes under other random inputs
    pulls = rng.uniform(spec.pull_min, spec.pull_max, (n_targets * 2, robot.tendons))
    tsol = real.solve_batch(real.rest_lengths_mm - pulls, mode="length")
    targets = tsol.tip_mm[tsol.converged][:n_targets]
    home = real.solve_batch(real.rest_lengths_mm[None], mode="length").tip_mm
    plant = TrackedRobot(real, stand_in.noise_mm, rng)
    current = np.repeat(plant(real.rest_lengths_mm[None]), len(targets), 0)  # tracked home position
    results: dict[str, np.ndarray] = {}
    commands: dict[str, np.ndarray] = {}
    say(f"phase 4/4, evaluation: {len(targets)} held-out targets, 5 policies")
    runs: list[tuple[str, Callable[[], Any]]] = [
        ("inverse", lambda: model.policy_inverse(targets, current)),
        ("A_open", lambda: model.policy_a(targets, current)[0]),
        ("A", lambda: model.policy_a(targets, current, plant)),
        ("B", lambda: model.policy_b(targets, current)),
        ("C", lambda: model.policy_c(targets, current, plant, E_C_MM)),
    ]
    iters, switched = 0, np.zeros(0, bool)
    for k, (name, run) in enumerate(runs, start=1):
        t = time.perf_counter()
        out = run()
        if name == "A":
            out, iters = out
        elif name == "C":
            out, switched = out
        commands[name] = out
        results[name] = np.linalg.norm(plant.true_tips(out) - targets, axis=1)
        say(
            f"phase 4/4, evaluation {k}/5: policy {name}, mean {results[name].mean():.2f} mm, "
            f"in {time.perf_counter() - t:.1f} s"
        )
    forward_err = np.linalg.norm(
        model.predict_tip(
            table[[f"L{i}_mm" for i in range(1, robot.tendons + 1)]].to_numpy(float)[:500],
            table[["x0_mm", "y0_mm", "z0_mm"]].to_numpy(float)[:500],
        )
        - table[["x_mm", "y_mm", "z_mm"]].to_numpy(float)[:500],
        axis=1,
    )
    sim_gap = np.linalg.norm(sim.solve_batch(lengths, mode="length").tip_mm - tracked, axis=1)
    report: dict[str, Any] = {name: _stats(err) for name, err in results.items()}
    report["chapter_policy_A_mean_mm"] = 15.0
    report["setup"] = {
        "simulated_samples": int(len(table)),
        "real_samples": int(len(lengths)),
        "calibration_samples": n_calibration,
        "targets": int(len(targets)),
        "seed": seed,
        "stand_in": {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(stand_in).items()},
        "calibrated_modulus_factor": factor,
        "calibration_rms_mm": rms,
        "policy_c_threshold_mm": E_C_MM,
        "policy_c_switched": int(switched.sum()),
        "policy_a_iterations_max": int(iters),
        "sim_to_real_gap_mean_mm": float(np.mean(sim_gap)),
        "forward_network_train_error_mean_mm": float(np.mean(forward_err)),
        "home_tip_mm": home[0].tolist(),
        "timings_s": {
            "calibration": t1 - t0,
            "babbling": t2 - t1,
            "training": t3 - t2,
            "policies": time.perf_counter() - t3,
        },
    }
    report["_objects"] = {"model": model, "targets": targets, "errors": results, "real": real, "table": table}
    return report


def public(report: dict[str, Any]) -> dict[str, Any]:
    """The report without the objects (what benchmark.json holds)."""
    return {k: v for k, v in report.items() if not k.startswith("_")}


__all__ = [
    "FULL",
    "QUICK",
    "STAND_IN",
    "ControlModel",
    "StandIn",
    "TrackedRobot",
    "evaluate_policies",
    "public",
    "run_benchmark",
    "stand_in_robot",
]


def evaluate_policies(
    model: ControlModel, targets: np.ndarray, plant_robot: TendonRobot | None = None, seed: int = 0
) -> dict[str, dict[str, Any]]:
    """Run every policy on ``targets`` (N, 3) mm from the robot's home pose: name -> the commanded
    lengths (mm) and the model's predicted tip error (mm); with ``plant_robot``, on its stand-in
    (:func:`stand_in_robot`, tracked with noise) closed loop too (policies A and C) and the true
    errors (mm, their mean and 90th percentile)."""
    sim = model.sim
    home = sim.solve_batch(sim.rest_lengths_mm[None], mode="length").tip_mm
    current = np.repeat(home, len(targets), 0)
    plant = None
    if plant_robot is not None:
        plant = TrackedRobot(
            stand_in_robot(plant_robot, STAND_IN), STAND_IN.noise_mm, np.random.default_rng(seed)
        )
        current = np.repeat(plant(plant.robot.rest_lengths_mm[None]), len(targets), 0)
    commands = {
        "inverse": model.policy_inverse(targets, current),
        "A_open": model.policy_a(targets, current)[0],
        "B": model.policy_b(targets, current),
    }
    if plant is not None:
        commands["A"] = model.policy_a(targets, current, plant)[0]
        commands["C"] = model.policy_c(targets, current, plant)[0]
    out: dict[str, dict[str, Any]] = {}
    for name, cmd in commands.items():
        sol = sim.solve_batch(cmd, mode="length")
        predicted = sol.tip_mm - model.gp_error(cmd, sol.tip_mm)  # the model's idea of the real tip
        entry: dict[str, Any] = {
            "lengths_mm": np.round(cmd, 4).tolist(),
            "predicted_error_mm": np.round(np.linalg.norm(predicted - targets, axis=1), 4).tolist(),
        }
        if plant is not None:
            err = np.linalg.norm(plant.true_tips(cmd) - targets, axis=1)
            entry.update(
                error_mm=np.round(err, 4).tolist(),
                mean_mm=float(err.mean()),
                p90_mm=float(np.percentile(err, 90)),
            )
        out[name] = entry
    return out
