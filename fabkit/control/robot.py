"""`TendonRobot`: the continuum robot of a design file, solved by the Cosserat model.

    >>> robot = TendonRobot.from_preset("chapter-continuum")
    >>> result = robot.solve_lengths(robot.rest_lengths_mm - [5, 0, 0, 0])
    >>> result.tip_mm, result.tensions_n, result.converged

Frame: origin at the base disc's centre, z along the unloaded spine, tendon 1 at +x, tendons numbered
counter-clockwise seen from the tip. Tendon lengths are the chapter's l_i: the conduit from the base
plate to the motor (tendons.conduit_length, l^q) plus the path through the spine (l^B).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fabkit.control.rod import Mode, RodModel, Solution, shoot
from fabkit.errors import InputError
from fabkit.params.continuum import ContinuumDesign
from fabkit.params.load import load_design, load_preset


@dataclass(frozen=True)
class SolveResult:
    """One solve. Lengths mm, forces N, in the world frame (the base frame unless the model carries a
    mounting offset)."""

    tip_mm: np.ndarray
    """(3,) centre of the tip disc."""
    tensions_n: np.ndarray
    """(T,) tendon tensions (0 for a slack tendon)."""
    shape_mm: np.ndarray
    """(k, 3) centre line from the base disc to the tip disc, k = sections * steps_per_section + 1."""
    converged: bool
    slack_mm: np.ndarray
    """(T,) slack of each tendon (length control; zeros for tension control)."""
    path_mm: np.ndarray
    """(T,) tendon path lengths through the spine, l^B."""
    lengths_mm: np.ndarray
    """(T,) tendon lengths l^q + l^B + slack, as they would be measured at the motors (the
    unstretched length; equal to the input in length control)."""
    tip_rotation: np.ndarray
    """(3, 3) orientation of the tip disc."""
    iterations: int
    residual: float
    reason: str
    unknowns: np.ndarray
    """Scaled shooting unknowns: pass as ``warm=`` to start a nearby solve from here."""

    def as_dict(self) -> dict[str, Any]:
        return {
            "tip_mm": self.tip_mm.tolist(),
            "tensions_n": self.tensions_n.tolist(),
            "slack_mm": self.slack_mm.tolist(),
            "lengths_mm": self.lengths_mm.tolist(),
            "converged": self.converged,
            "iterations": self.iterations,
            "residual": self.residual,
            "reason": self.reason,
            "shape_mm": self.shape_mm.tolist(),
        }


def _row(sol: Solution, i: int, model: RodModel) -> SolveResult:
    tau = sol.tensions_n[i]
    stretch = 1.0 + tau / model.tendon_ea
    lengths = (sol.path_mm[i] + model.conduit_mm + sol.slack_mm[i]) / stretch
    shape = sol.shape_mm[i] if sol.shape_mm is not None else np.empty((0, 3))
    return SolveResult(
        tip_mm=sol.tip_mm[i],
        tensions_n=tau,
        shape_mm=shape,
        converged=bool(sol.converged[i]),
        slack_mm=sol.slack_mm[i],
        path_mm=sol.path_mm[i],
        lengths_mm=lengths,
        tip_rotation=sol.tip_rotation[i],
        iterations=int(sol.iterations[i]),
        residual=float(sol.residual[i]),
        reason=sol.reason[i],
        unknowns=sol.unknowns[i],
    )


class ControlInputError(InputError, ValueError):
    """A command the robot cannot take: the wrong number of values, values that are not finite or
    outside the range the robot can be driven in (names the input and the limit; exit 2)."""


class TendonRobot:
    """A tendon-driven continuum robot: a design and its Cosserat model.

    Parameters
    ----------
    design : ContinuumDesign
        The validated design.
    model : RodModel, optional
        The numbers of the model; default :meth:`RodModel.from_design` (a perturbed copy stands in
        for a real robot in the sim-to-real benchmark).
    """

    def __init__(self, design: ContinuumDesign, model: RodModel | None = None, source: str = "") -> None:
        self.design = design
        self.model = model if model is not None else RodModel.from_design(design)
        self.source = source
        self._rest: np.ndarray | None = None
        self._warm: dict[str, np.ndarray] = {}

    @classmethod
    def from_preset(cls, name: str = "chapter-continuum") -> TendonRobot:
        return cls(load_preset(name, ContinuumDesign), source=f"preset:{name}")

    @classmethod
    def from_file(cls, path: str | Path) -> TendonRobot:
        return cls(load_design(path, ContinuumDesign), source=str(path))

    def with_model(self, **changes: Any) -> TendonRobot:
        """A copy whose model has ``changes`` (fields of :class:`RodModel`)."""
        return TendonRobot(self.design, self.model.replace(**changes), self.source)

    @property
    def tendons(self) -> int:
        return self.model.tendons

    @property
    def rest_lengths_mm(self) -> np.ndarray:
        """(T,) tendon lengths of the unloaded robot: every tendon just taut at zero tension, under
        the robot's own weight (l^q plus the path through the spine)."""
        if self._rest is None:
            sol = shoot("tension", np.zeros((1, self.tendons)), self.model, shape=False)
            self._rest = sol.path_mm[0] + self.model.conduit_mm
        return self._rest.copy()

    def _inputs(self, values: Any, name: str) -> np.ndarray:
        arr = np.asarray(values, float)
        if arr.shape[-1:] != (self.tendons,):
            raise ControlInputError(
                f"{name}: {arr.shape[-1] if arr.ndim else 1} values given; this robot has "
                f"{self.tendons} tendons"
            )
        if not np.all(np.isfinite(arr)):
            raise ControlInputError(f"{name}: every value must be a finite number")
        return arr

    def checked_tensions(self, tensions_n: Any, name: str = "tensions_n") -> np.ndarray:
        """(T,) tensions, N, refused (:class:`ControlInputError` naming ``name``) unless one per
        tendon, each within 0 and the tendons' largest tension ``tendons.max_tension``."""
        tau = self._inputs(tensions_n, name)
        limit = self.model.max_tension
        for v in tau.ravel():
            if v < 0 or v > limit:
                raise ControlInputError(
                    f"{name}: {v:g} N must be within 0 and tendons.max_tension ({limit:g} N)"
                )
        return tau

    def checked_lengths(self, lengths_mm: Any, name: str = "lengths_mm", *, pull: bool = False) -> np.ndarray:
        """(T,) tendon lengths, mm (with ``pull``: pulls from :attr:`rest_lengths_mm`), refused
        (:class:`ControlInputError` naming ``name``) unless one per tendon, each within half the
        robot's length shorter and its length longer than the rest lengths."""
        values = self._inputs(lengths_mm, name)
        rest = self.rest_lengths_mm
        lengths = rest - values if pull else values
        low, high = rest - self.model.length_mm * 0.5, rest + self.model.length_mm
        if np.any(lengths < low) or np.any(lengths > high):
            raise ControlInputError(
                f"{name}: {np.round(lengths, 3).tolist()} mm outside {low[0]:g}..{high[0]:g} mm "
                f"(rest lengths {rest[0]:.3f} mm)"
            )
        return lengths

    def _solve(
        self, mode: Mode, values: np.ndarray, warm: Any, tip_force_n: Any, shape: bool = True
    ) -> Solution:
        rows = np.atleast_2d(values)
        x0 = None
        if isinstance(warm, SolveResult):
            x0 = warm.unknowns
        elif warm is True:
            x0 = self._warm.get(mode)
        elif warm is not None and warm is not False:
            x0 = np.asarray(warm, float)
        f_tip = None if tip_force_n is None else np.asarray(tip_force_n, float)
        sol = shoot(
            mode,
            rows,
            self.model,
            x0=x0,
            f_tip=f_tip,
            rest_lengths=self.rest_lengths_mm if mode == "length" else None,
            shape=shape,
        )
        if x0 is not None and not sol.converged.all():  # a bad warm start: try cold
            cold = shoot(
                mode,
                rows,
                self.model,
                f_tip=f_tip,
                rest_lengths=self.rest_lengths_mm if mode == "length" else None,
                shape=shape,
            )
            if cold.converged.sum() > sol.converged.sum():
                sol = cold
        if rows.shape[0] == 1 and sol.converged[0]:
            self._warm[mode] = sol.unknowns[0]
        return sol

    def solve_tensions(self, tensions_n: Any, *, warm: Any = None, tip_force_n: Any = None) -> SolveResult:
        """Tension control: tensions (T,) N -> shape and tip.

        ``warm``: a previous :class:`SolveResult` (or True: this robot's last solve) to start from;
        ``tip_force_n``: an external force (3,) N on the tip disc, base frame.
        """
        tau = self._inputs(tensions_n, "tensions_n")
        if np.any(tau < 0):
            raise ControlInputError(
                f"tensions_n: {tau.min():g} N is negative; a tendon can only pull "
                "(use solve_lengths for slack)"
            )
        return _row(self._solve("tension", tau, warm, tip_force_n), 0, self.model)

    def solve_lengths(self, lengths_mm: Any, *, warm: Any = None, tip_force_n: Any = None) -> SolveResult:
        """Tendon-length control: tendon lengths l_i (T,) mm (l^q + the path through the spine, as
        :attr:`rest_lengths_mm`) -> tensions, slack, shape and tip."""
        lengths = self._inputs(lengths_mm, "lengths_mm")
        if np.any(lengths <= 0):
            raise ControlInputError(f"lengths_mm: {lengths.min():g} mm must be positive")
        return _row(self._solve("length", lengths, warm, tip_force_n), 0, self.model)

    def solve_batch(
        self,
        values: Any,
        *,
        mode: Mode = "length",
        warm: Any = None,
        tip_force_n: Any = None,
        shape: bool = False,
        chunk: int = 256,
    ) -> Solution:
        """Many configurations at once: ``values (B, T)`` tensions (mode "tension", N) or lengths
        (mode "length", mm) -> a :class:`~fabkit.control.rod.Solution` with (B, ...) arrays.

        ``warm``: scaled unknowns (B, nx) or (nx,) to start from. Rows are solved ``chunk`` at a time.
        """
        name = "tensions_n" if mode == "tension" else "lengths_mm"
        arr = np.atleast_2d(self._inputs(values, name))
        parts = []
        for start in range(0, arr.shape[0], chunk):
            w = warm
            if isinstance(warm, np.ndarray) and warm.ndim == 2:
                w = warm[start : start + chunk]
            parts.append(self._solve(mode, arr[start : start + chunk], w, tip_force_n, shape=shape))
        return concat_solutions(parts)


def concat_solutions(parts: list[Solution]) -> Solution:
    """One Solution from several (row-wise)."""
    if len(parts) == 1:
        return parts[0]

    def cat(name: str) -> Any:
        vals = [getattr(p, name) for p in parts]
        return None if any(v is None for v in vals) else np.concatenate(vals)

    return Solution(
        tip_mm=cat("tip_mm"),
        tensions_n=cat("tensions_n"),
        shape_mm=cat("shape_mm"),
        converged=cat("converged"),
        iterations=cat("iterations"),
        residual=cat("residual"),
        unknowns=cat("unknowns"),
        path_mm=cat("path_mm"),
        slack_mm=cat("slack_mm"),
        tip_rotation=cat("tip_rotation"),
        reason=[r for p in parts for r in p.reason],
    )
