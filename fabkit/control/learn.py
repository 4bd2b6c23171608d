"""Learned control, data-efficient (chapter, "Neural Network and Gaussian Process" and "Data efficient
Control Policies").

- :func:`calibrate_modulus`: the model's Young's modulus fitted to a few real samples (the chapter's
  fminsearch: scipy's Nelder-Mead);
- :func:`train`: feed-forward networks for the forward map (u_i, p_i) -> p_{i+1} and the inverse map
  (p_i, p_target) -> u_i (scikit-learn's MLPRegressor, Adam, mean squared error, early stopping, as
  the chapter's Keras model), and the Gaussian-process error model e = p_sim - p_exp of (L1..LT,
  p_sim), squared-exponential kernel with one length scale per input (the chapter's lambda), trained
  on the real samples;
- :class:`ControlModel` with policies A (Algorithm 2, open and closed loop), B (the inverse network
  retrained on GPR-corrected data) and C (A, switching to B where the tracked error exceeds e_c).

Why scikit-learn: at these sizes (10 000 samples of 7 numbers, two hidden layers of 64; 100 samples
for the GP) an MLP trains in seconds on one core and a GP on 100 points is exact and cheap; a deep
learning framework would add hundreds of MB and GPU-oriented machinery for no measured gain.

Real data (CSV, one row per sample; lengths mm, positions mm in the tracking frame):
``L1_mm .. LT_mm`` the tendon lengths applied, ``x_mm y_mm z_mm`` the tracked tip after the move, and
optionally ``x0_mm y0_mm z0_mm`` the tracked tip before it (default: the previous row's tip).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fabkit.control.robot import TendonRobot
from fabkit.errors import InputError

Plant = Callable[[np.ndarray], np.ndarray]
"""A robot to control: tendon lengths (B, T) mm -> tracked tips (B, 3) mm."""
E_C_MM = 15.0
"""Policy C's switching threshold: the chapter's mean goal error of policy A, 0.015 m."""
MODEL_FORMAT = "fabkit-control-model/1"
"""The format of a model folder's model.json (:meth:`ControlModel.files`)."""
A_TOLERANCE_MM = 1.0
"""Algorithm 2 stops when the simulated target moves by less than this (chapter: 0.001 m)."""


class DataError(InputError, ValueError):
    """A real-data or training table that cannot be used (names the column and the problem)."""


# ---------------------------------------------------------------------------------------------
# real data


def read_real_csv(path: str | Path, tendons: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lengths (n, T), tips (n, 3), tips before (n, 3)) from a real-data CSV (module docstring)."""
    import pandas as pd

    try:
        frame = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise DataError(f"{path}: cannot read the CSV ({exc})") from None
    need = [f"L{i}_mm" for i in range(1, tendons + 1)] + ["x_mm", "y_mm", "z_mm"]
    missing = [c for c in need if c not in frame.columns]
    if missing:
        raise DataError(
            f"{path}: missing column(s) {', '.join(missing)} (have: {', '.join(map(str, frame.columns))})"
        )
    if len(frame) < 3:
        raise DataError(f"{path}: {len(frame)} rows; at least 3 samples are needed")
    values = frame[need].to_numpy(float)
    bad = ~np.isfinite(values)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise DataError(f"{path}: row {row + 1}, column {need[col]}: not a finite number")
    lengths, tips = values[:, :tendons], values[:, tendons:]
    if {"x0_mm", "y0_mm", "z0_mm"} <= set(frame.columns):
        before = frame[["x0_mm", "y0_mm", "z0_mm"]].to_numpy(float)
    else:
        before = np.vstack([tips[:1], tips[:-1]])
    return lengths, tips, before


def real_csv_bytes(lengths: np.ndarray, tips: np.ndarray, before: np.ndarray | None = None) -> bytes:
    """Real (or stand-in) samples in the documented CSV layout (:func:`read_real_csv`), as bytes."""
    import pandas as pd

    data: dict[str, Any] = {"sample": np.arange(len(lengths))}
    for i in range(lengths.shape[1]):
        data[f"L{i + 1}_mm"] = lengths[:, i]
    for j, a in enumerate("xyz"):
        data[f"{a}_mm"] = tips[:, j]
    if before is not None:
        for j, a in enumerate("xyz"):
            data[f"{a}0_mm"] = before[:, j]
    return pd.DataFrame(data).to_csv(index=False, float_format="%.6f").encode("utf-8")


def read_targets(path: str | Path) -> np.ndarray:
    """(N, 3) targets, mm, from a CSV with the columns x_mm, y_mm, z_mm; a DataError naming the
    file and the problem."""
    import pandas as pd

    try:
        frame = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise DataError(f"{path}: cannot read the CSV ({exc})") from None
    missing = [c for c in ("x_mm", "y_mm", "z_mm") if c not in frame.columns]
    if missing:
        raise DataError(f"{path}: missing column(s) {', '.join(missing)}")
    try:
        targets = frame[["x_mm", "y_mm", "z_mm"]].to_numpy(float)
    except (TypeError, ValueError):
        raise DataError(f"{path}: the targets must be numbers") from None
    if not np.all(np.isfinite(targets)):
        raise DataError(f"{path}: the targets must be finite numbers")
    return targets


# ---------------------------------------------------------------------------------------------
# calibration


def with_modulus_factor(robot: TendonRobot, factor: float) -> TendonRobot:
    """The robot with its spine modulus E scaled by ``factor`` (EI, GJ, GA and EA with it, and the
    printed section's compressibility by its inverse)."""
    m = robot.model
    return robot.with_model(
        ei=m.ei * factor,
        gj=m.gj * factor,
        ga=m.ga * factor,
        ea=m.ea * factor,
        compressibility=m.compressibility / factor,
    )


def calibrate_modulus(robot: TendonRobot, lengths: np.ndarray, tips: np.ndarray) -> tuple[float, float]:
    """Scale factor on E that minimises the mean squared tip error over the samples, by Nelder-Mead
    on log(factor) (the chapter's fminsearch). Returns (factor, rms error mm after)."""
    from scipy.optimize import minimize

    def cost(x: np.ndarray) -> float:
        sol = with_modulus_factor(robot, math.exp(float(x[0]))).solve_batch(lengths, mode="length")
        err = np.sum((sol.tip_mm - tips) ** 2, axis=1)
        return float(np.mean(np.where(sol.converged, err, 1e6)))

    res = minimize(
        cost,
        x0=np.zeros(1),
        method="Nelder-Mead",
        options={"xatol": 1e-3, "fatol": 1e-4, "initial_simplex": [[0.0], [0.2]]},
    )
    return math.exp(float(res.x[0])), math.sqrt(float(res.fun))


# ---------------------------------------------------------------------------------------------
# networks and the error model


def mlp(seed: int = 0, hidden: tuple[int, ...] = (64, 64), max_iter: int = 400) -> Any:
    """A standardised feed-forward regressor: Adam, squared error, early stopping."""
    from sklearn.compose import TransformedTargetRegressor
    from sklearn.neural_network import MLPRegressor
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    net = MLPRegressor(
        hidden_layer_sizes=hidden,
        activation="tanh",
        solver="adam",
        learning_rate_init=2e-3,
        batch_size=128,
        max_iter=max_iter,
        early_stopping=True,
        validation_fraction=0.1,
        n_iter_no_change=25,
        tol=1e-7,
        random_state=seed,
    )
    return TransformedTargetRegressor(
        regressor=make_pipeline(StandardScaler(), net), transformer=StandardScaler()
    )


def gaussian_process(inputs: int, seed: int = 0) -> Any:
    """A GP with a squared-exponential kernel (one length scale per input) and white noise."""
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    kernel = ConstantKernel(1.0, (1e-3, 1e3)) * RBF(np.ones(inputs), (1e-2, 1e3)) + WhiteKernel(
        0.1, (1e-5, 1e1)
    )
    gp = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=2, random_state=seed)
    return make_pipeline(StandardScaler(), gp)


def _cols(frame: Any, names: list[str]) -> np.ndarray:
    missing = [c for c in names if c not in frame.columns]
    if missing:
        raise DataError(f"training table: missing column(s) {', '.join(missing)}")
    return frame[names].to_numpy(float)


@dataclass
class ControlModel:
    """The learned maps and the error model of one robot."""

    sim: TendonRobot
    """The (calibrated) model the networks were trained on."""
    forward: Any
    inverse: Any
    error_models: list[Any]
    """One GP per tip coordinate: e_j(L, p_sim)."""
    inverse_b: Any | None = None
    modulus_factor: float = 1.0
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def tendons(self) -> int:
        return self.sim.tendons

    # maps -------------------------------------------------------------------------------------
    def predict_tip(self, lengths: np.ndarray, before: np.ndarray) -> np.ndarray:
        """Forward network: (L (B, T), p_i (B, 3)) -> p_{i+1} (B, 3) mm."""
        return np.asarray(self.forward.predict(np.hstack([lengths, before])))

    def inverse_lengths(self, current: np.ndarray, target: np.ndarray, which: str = "sim") -> np.ndarray:
        """Inverse network: (p_i, p_target) (B, 3) -> tendon lengths (B, T) mm. ``which``: "sim" (the
        simulation-trained network) or "b" (policy B's, retrained on GPR-corrected data)."""
        net = self.inverse if which == "sim" else self.inverse_b
        if net is None:
            raise ValueError("policy B's network was not trained")
        return np.asarray(net.predict(np.hstack([current, target])))

    def gp_error(self, lengths: np.ndarray, p_sim: np.ndarray) -> np.ndarray:
        """GP mean of e = p_sim - p_exp (B, 3) mm at (L, p_sim)."""
        x = np.hstack([lengths, p_sim])
        return np.column_stack([gp.predict(x) for gp in self.error_models])

    # policies ---------------------------------------------------------------------------------
    def policy_inverse(self, target: np.ndarray, current: np.ndarray) -> np.ndarray:
        """The simulation-trained inverse network alone."""
        return self.inverse_lengths(current, target)

    def policy_a(
        self,
        target: np.ndarray,
        current: np.ndarray,
        plant: Plant | None = None,
        max_iterations: int = 10,
        tolerance_mm: float = A_TOLERANCE_MM,
    ) -> tuple[np.ndarray, int]:
        """Algorithm 2: iterative target compensation. Open loop when ``plant`` is None (the current
        position stays as given), closed loop otherwise (the tracked tip, moved into the simulated
        workspace by the GP error, becomes the current position). Returns (lengths (B, T), iterations).
        """
        p_s = np.array(target, float)
        cur = np.array(current, float)
        active = np.ones(len(p_s), bool)
        it = 0
        for it in range(1, max_iterations + 1):  # noqa: B007
            lengths = self.inverse_lengths(cur, p_s)
            e = self.gp_error(lengths, p_s)
            if plant is not None:
                cur = np.where(active[:, None], plant(lengths) + e, cur)
            new = target + e
            moved = np.linalg.norm(new - p_s, axis=1)
            p_s = np.where(active[:, None], new, p_s)
            active &= moved > tolerance_mm
            if not active.any():
                break
        return self.inverse_lengths(cur, p_s), it

    def policy_b(self, target: np.ndarray, current: np.ndarray) -> np.ndarray:
        """The inverse network retrained on GPR-corrected data, fed the real positions."""
        return self.inverse_lengths(current, target, which="b")

    def policy_c(
        self, target: np.ndarray, current: np.ndarray, plant: Plant, e_c: float = E_C_MM
    ) -> tuple[np.ndarray, np.ndarray]:
        """A in closed loop; where the tracked error exceeds ``e_c`` mm, B's output instead, kept only
        if its tracked error is smaller (the check on L_A and L_B that prevents a cycle).
        Returns (lengths (B, T), switched (B,) bool)."""
        la, _ = self.policy_a(target, current, plant)
        err_a = np.linalg.norm(plant(la) - target, axis=1)
        switch = err_a > e_c
        out = la.copy()
        if switch.any():
            lb = self.policy_b(target[switch], current[switch])
            err_b = np.linalg.norm(plant(lb) - target[switch], axis=1)
            better = err_b < err_a[switch]
            idx = np.flatnonzero(switch)[better]
            out[idx] = lb[better]
            switch[np.flatnonzero(switch)[~better]] = False
        return out, switch

    # files ------------------------------------------------------------------------------------
    def files(self) -> dict[str, bytes]:
        """The model as files: model.joblib and model.json (what it was trained on); the command
        line writes them as one folder (:func:`fabkit.bundle.writer.write_folder`), which
        :meth:`load` reads."""
        import io

        import joblib

        buf = io.BytesIO()
        joblib.dump(
            {
                "forward": self.forward,
                "inverse": self.inverse,
                "inverse_b": self.inverse_b,
                "error_models": self.error_models,
            },
            buf,
            compress=3,
        )
        meta = {
            "format": MODEL_FORMAT,
            "modulus_factor": self.modulus_factor,
            "design": self.sim.design.model_dump(mode="json"),
            "source": self.sim.source,
            **self.info,
        }
        return {"model.joblib": buf.getvalue(), "model.json": (json.dumps(meta, indent=2) + "\n").encode()}

    @classmethod
    def load(cls, folder: str | Path) -> ControlModel:
        import joblib

        from fabkit.params.continuum import ContinuumDesign
        from fabkit.params.load import design_from_dict

        folder = Path(folder)
        try:
            meta = json.loads((folder / "model.json").read_text("utf-8"))
        except (OSError, ValueError) as exc:
            raise DataError(f"{folder}: not a fabkit control model ({exc})") from None
        if not isinstance(meta, dict) or meta.get("format") != MODEL_FORMAT:
            found = meta.get("format") if isinstance(meta, dict) else type(meta).__name__
            raise DataError(f"{folder}/model.json: unknown format {found!r} (expected {MODEL_FORMAT!r})")
        missing = [k for k in ("design", "modulus_factor") if k not in meta]
        if missing:
            raise DataError(f"{folder}/model.json: missing {', '.join(missing)}")
        try:
            parts = joblib.load(folder / "model.joblib")
        except Exception as exc:  # a damaged pickle raises whatever its bytes lead the unpickler to
            raise DataError(
                f"{folder}/model.joblib: cannot be read ({type(exc).__name__}: {exc}); train the model again"
            ) from None
        networks = ("forward", "inverse", "inverse_b", "error_models")
        if not isinstance(parts, dict) or not all(k in parts for k in networks):
            raise DataError(f"{folder}/model.joblib: not the networks of a fabkit control model")
        design = design_from_dict(meta.pop("design"), str(folder / "model.json"), ContinuumDesign)
        factor = float(meta.pop("modulus_factor"))
        sim = with_modulus_factor(TendonRobot(design, source=str(meta.pop("source", ""))), factor)
        meta.pop("format")
        return cls(
            sim=sim,
            forward=parts["forward"],
            inverse=parts["inverse"],
            error_models=parts["error_models"],
            inverse_b=parts["inverse_b"],
            modulus_factor=factor,
            info=meta,
        )


def train(
    sim: TendonRobot,
    table: Any,
    real_lengths: np.ndarray,
    real_tips: np.ndarray,
    *,
    modulus_factor: float = 1.0,
    seed: int = 0,
    max_iter: int = 400,
    log: Callable[[str], None] | None = None,
) -> ControlModel:
    """See :func:`_train`. scikit-learn's ConvergenceWarnings are silenced: a GP length scale at its
    upper bound means that input does not matter (the fitted kernels are kept in ``info``), and an
    MLP stopped at ``max_iter`` is reported there by its epoch count. ``log``: told as each network
    starts and ends.

    The BLAS runs single-threaded here: the networks' matrices are 128 x 64, far too small to share
    between threads, and a threaded BLAS spends its time synchronising (measured on the 2-core
    machine: 233 s against 11 s for one 200-epoch network on 4000 samples, issue 24, item 6)."""
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    from threadpoolctl import threadpool_limits

    with warnings.catch_warnings(), threadpool_limits(1):
        warnings.simplefilter("ignore", ConvergenceWarning)
        return _train(
            sim,
            table,
            real_lengths,
            real_tips,
            modulus_factor=modulus_factor,
            seed=seed,
            max_iter=max_iter,
            log=log or (lambda _m: None),
        )


def _train(
    sim: TendonRobot,
    table: Any,
    real_lengths: np.ndarray,
    real_tips: np.ndarray,
    *,
    modulus_factor: float = 1.0,
    seed: int = 0,
    max_iter: int = 400,
    log: Callable[[str], None] = lambda _m: None,
) -> ControlModel:
    """Train the forward and inverse networks on the babbling ``table`` (a DataFrame of
    :mod:`fabkit.control.babble`), the GP error model on the real samples, and policy B's network.

    ``sim``: the model the table came from (already calibrated); ``real_lengths (n, T)`` and
    ``real_tips (n, 3)``: the real samples (tracked tips)."""
    nt = sim.tendons
    table = table[table["converged"].astype(bool)]
    if len(table) < 20:
        raise DataError(f"training table: {len(table)} converged samples; at least 20 are needed")
    lengths = _cols(table, [f"L{i}_mm" for i in range(1, nt + 1)])
    canon = _cols(table, [f"C{i}_mm" for i in range(1, nt + 1)])
    before = _cols(table, ["x0_mm", "y0_mm", "z0_mm"])
    after = _cols(table, ["x_mm", "y_mm", "z_mm"])

    def fit(step: str, net: Any, x: np.ndarray, y: np.ndarray) -> Any:
        log(f"training {step} on {len(x)} samples (at most {max_iter} epochs)...")
        t = time.perf_counter()
        net.fit(x, y)
        log(f"training {step}: {_net(net).n_iter_} epochs in {time.perf_counter() - t:.1f} s")
        return net

    forward = fit(
        "1/4, the forward network", mlp(seed, max_iter=max_iter), np.hstack([lengths, before]), after
    )
    inverse = fit(
        "2/4, the inverse network", mlp(seed + 1, max_iter=max_iter), np.hstack([before, after]), canon
    )
    # the error model, on the real samples: e = p_sim - p_exp as a function of (L, p_sim)
    log(f"training 3/4, the error model (3 Gaussian processes on {len(real_lengths)} real samples)...")
    t_gp = time.perf_counter()
    sol = sim.solve_batch(real_lengths, mode="length")
    ok = sol.converged
    x = np.hstack([real_lengths[ok], sol.tip_mm[ok]])
    e = sol.tip_mm[ok] - real_tips[ok]
    gps = [gaussian_process(x.shape[1], seed).fit(x, e[:, j]) for j in range(3)]
    log(f"training 3/4, the error model: {time.perf_counter() - t_gp:.1f} s")
    model = ControlModel(
        sim=sim, forward=forward, inverse=inverse, error_models=gps, modulus_factor=modulus_factor
    )
    # policy B: the simulated data moved into the real workspace by the GP, then the inverse again
    corr_after = after - model.gp_error(lengths, after)
    corr_before = before - model.gp_error(lengths, before)
    model.inverse_b = fit(
        "4/4, policy B's inverse network",
        mlp(seed + 2, max_iter=max_iter),
        np.hstack([corr_before, corr_after]),
        canon,
    )
    model.info = {
        "samples": int(len(table)),
        "real_samples": int(ok.sum()),
        "forward_epochs": int(_net(forward).n_iter_),
        "inverse_epochs": int(_net(inverse).n_iter_),
        "gp_kernels": [str(g[-1].kernel_) for g in gps],
    }
    return model


def _net(regressor: Any) -> Any:
    return regressor.regressor_[-1]
