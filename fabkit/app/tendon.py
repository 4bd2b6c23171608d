"""The Tendon robot page: one slider per tendon's tension moves the Cosserat model of the
continuum robot as it is dragged (each solve warm-started from the last); with a trained model
folder (`fabkit control train`), a target point, dragged in the scene or typed, gets the inverse
policy's tendon lengths and the shape the model predicts for them.

A target farther from the robot's base than the robot's length is refused with a message that
names ``target`` and that reach (no tip of the rod model gets there: the spine only shortens under
its tendons and its weight). A target within that sphere which the robot still cannot reach (below
its base, say) gets the policy's command all the same; the page says how far the model's tip stays
from it and turns red when that is more than policy C's e_c (:data:`fabkit.control.learn.E_C_MM`,
the error above which fabkit's own policies deem a command failed).

:class:`TendonState` is the page without a browser. Lengths mm, forces N.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fabkit.errors import FabkitError


@dataclass
class TendonState:
    """One tab's tendon robot: its tensions and the last solve."""

    robot: Any
    policy: Any = None
    tensions: np.ndarray = field(default_factory=lambda: np.zeros(0))
    last: Any = None
    warm: Any = None
    """The last tension solve, the next one's start (None after a length solve: the shooting
    unknowns of length control are not those of tension control)."""

    @classmethod
    def open(cls, path: str | None = None, model: str | None = None) -> TendonState:
        """The robot of a continuum parameter file (None: the chapter-continuum preset), and the
        policy of a trained model folder when given (its own robot then)."""
        from fabkit.control.robot import TendonRobot

        policy = None
        if model is not None:
            from fabkit.control.learn import ControlModel

            policy = ControlModel.load(model)
            robot = policy.sim
        else:
            robot = TendonRobot.from_file(path) if path else TendonRobot.from_preset()
        state = cls(robot, policy, np.zeros(robot.tendons))
        state.solve(state.tensions)
        return state

    @property
    def max_tension(self) -> float:
        return float(self.robot.design.tendons.max_tension)

    @property
    def reach_mm(self) -> float:
        """The farthest a tip can be from the base: the spine's length (mm)."""
        return float(self.robot.model.length_mm)

    def solve(self, tensions: Any) -> Any:
        """The shape for the tensions (N), warm-started from the last tension solve."""
        tau = self.robot.checked_tensions(tensions)
        result = self.robot.solve_tensions(tau, warm=self.warm)
        self.tensions, self.last, self.warm = tau, result, result
        return result

    def checked_target(self, target: Any) -> np.ndarray:
        """A target tip (3,) mm, refused (ControlInputError naming ``target``) unless three finite
        numbers within the robot's reach (:attr:`reach_mm`) of its base."""
        from fabkit.control.robot import ControlInputError

        point = np.asarray(target, float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise ControlInputError("target: give three finite numbers, x y z in mm")
        distance = float(np.linalg.norm(point - self.robot.model.base_offset))
        if distance > self.reach_mm:
            raise ControlInputError(
                f"target: {np.round(point, 1).tolist()} mm is {distance:.1f} mm from the robot's base, "
                f"beyond its reach (its length, {self.reach_mm:g} mm)"
            )
        return point

    def reach_for(self, target: Any) -> tuple[np.ndarray, Any]:
        """The policy's tendon lengths (T,) mm for a target tip (3,) mm from the current tip, and
        the model's shape for them (a solve from cold, as any other solve of those lengths)."""
        if self.policy is None:
            raise FabkitError("no trained model: start fabkit app with --model FOLDER")
        point = self.checked_target(target)
        current = self.last.tip_mm if self.last is not None else np.zeros(3)
        lengths = self.policy.policy_inverse(point[None, :], np.atleast_2d(current))[0]
        lengths = self.robot.checked_lengths(lengths, "policy lengths")
        result = self.robot.solve_lengths(lengths)
        self.last, self.warm = result, None
        self.tensions = np.asarray(result.tensions_n, float)
        return lengths, result


class TendonPage:
    """The Tendon robot page of one tab."""

    view = ((0.31, -0.22, 0.22), (0.045, 0.045, 0.09))
    """The camera when the page is chosen (position, look-at; m): the robot, 0.18-0.22 m tall."""

    def __init__(self, client: Any, config: Any) -> None:
        from fabkit.app.scene import MM
        from fabkit.app.ui import guarded, status_html

        self.client, self.status_html = client, status_html
        self.state = TendonState.open(config.continuum, config.model)
        gui = client.gui
        self.folder = gui.add_folder("Tendon robot", visible=False)
        self.root = client.scene.add_frame("/tendon", show_axes=False, visible=False)
        # a 20 mm grid (one pitch of the chapter's discs) under the base disc, 0.1 m sections
        bottom = -0.5 * self.state.robot.design.discs.thickness * MM
        client.scene.add_grid(
            "/tendon/grid", 0.4, 0.4, cell_size=0.02, section_size=0.1, position=(0.0, 0.0, bottom)
        )
        self.solves = 0
        self.syncing = False
        policy = self.state.policy is not None
        with self.folder:
            gui.add_markdown(
                "Pull the tendons: the Cosserat model's shape follows. "
                + (
                    "Drag the target (or type it, mm): the policy's tendon lengths and the shape they give."
                    if policy
                    else "(Start with `--model FOLDER` for a trained policy's target.)"
                )
            )
            self.sliders = [
                gui.add_slider(
                    f"tendon {i + 1} tension (N)",
                    min=0.0,
                    max=self.state.max_tension,
                    step=0.1,
                    initial_value=0.0,
                )
                for i in range(self.state.robot.tendons)
            ]
            if policy:
                tip = tuple(float(x) for x in np.round(self.state.last.tip_mm, 3))
                self.target_mm = gui.add_vector3("target (mm)", tip, step=1.0)
            self.readout = gui.add_html("")
        for slider in self.sliders:
            slider.on_update(guarded(self.say)(lambda event: self.pulled()))
        if policy:
            self.target = client.scene.add_transform_controls(
                "/tendon/target",
                scale=0.07,
                position=tuple(self.state.last.tip_mm * MM),
                disable_rotations=True,
            )
            self.target.on_update(guarded(self.say)(lambda event: self.dragged()))
            self.target_mm.on_update(guarded(self.say)(lambda event: self.typed()))
        self.show(self.state.last)

    def pulled(self) -> None:
        if self.syncing:
            return
        result = self.state.solve([s.value for s in self.sliders])
        self.show(result)

    def dragged(self) -> None:
        """The gizmo moved: its position is the target (and goes into the typed one)."""
        from fabkit.app.scene import MM

        if self.syncing:
            return
        target = np.asarray(self.target.position, float) / MM
        self._quietly(self.target_mm, tuple(float(x) for x in np.round(target, 3)))
        self.aimed(target)

    def typed(self) -> None:
        """The target typed in: the gizmo goes there (setting its position calls no callback)."""
        from fabkit.app.scene import MM

        if self.syncing:
            return
        target = np.asarray(self.target_mm.value, float)
        self.target.position = tuple(target * MM)
        self.aimed(target)

    def aimed(self, target: np.ndarray) -> None:
        """The policy's command for ``target`` mm, its shape, and the sliders at its tensions."""
        from fabkit.control.learn import E_C_MM

        lengths, result = self.state.reach_for(target)
        for slider, tension in zip(self.sliders, result.tensions_n, strict=True):
            self._quietly(slider, float(np.clip(round(float(tension), 2), 0.0, self.state.max_tension)))
        miss = float(np.linalg.norm(result.tip_mm - target))
        words = (
            f"target {np.round(target, 1).tolist()} mm: policy lengths {np.round(lengths, 2).tolist()} mm, "
            f"the tip {miss:.1f} mm from it"
        )
        if miss > E_C_MM:
            words += f" (more than e_c, {E_C_MM:g} mm: out of the policy's reach)"
        self.show(result, words, ok=bool(result.converged) and miss <= E_C_MM)

    def _quietly(self, handle: Any, value: Any) -> None:
        """Set a GUI value without its callback running the page again (viser calls a handle's
        callbacks when the server sets its value too)."""
        self.syncing = True
        try:
            handle.value = value
        finally:
            self.syncing = False

    def show(self, result: Any, extra: str = "", ok: bool | None = None) -> None:
        from fabkit.app.scene import MM, add_mesh

        self.solves += 1
        line = np.asarray(result.shape_mm, dtype=np.float32) * MM
        self.client.scene.add_spline_catmull_rom(
            "/tendon/spine", points=line, color=(220, 160, 40), thickness=6.0, thickness_units="screen"
        )
        add_mesh(self.client.scene, "/tendon/discs", self.discs(result.shape_mm), colour=(70, 120, 190))
        self.client.scene.add_icosphere(
            "/tendon/tip", radius=0.01, color=(200, 40, 40), position=tuple(line[-1])
        )
        tip = np.round(result.tip_mm, 1).tolist()
        words = f"tip {tip} mm; tensions {np.round(result.tensions_n, 2).tolist()} N"
        words += "" if result.converged else f"; the model did not converge ({result.reason})"
        self.readout.content = self.status_html(
            bool(result.converged) if ok is None else ok,
            words + (f"; {extra}" if extra else ""),
            "tendon-readout",
        )

    def discs(self, shape_mm: np.ndarray) -> Any:
        """The robot's discs (a Mesh, mm) on the model's centre line: one at each section's end
        (every ``steps_per_section`` points of the shape), square to the line there."""
        from fabkit.meshes import Mesh
        from fabkit.reconfig.scene import tube_mesh

        robot = self.state.robot
        line = np.asarray(shape_mm, float)
        step = robot.model.steps_per_section
        tangents = np.gradient(line, axis=0)[::step]
        tangents /= np.linalg.norm(tangents, axis=1)[:, None]
        half, radius = robot.design.discs.thickness / 2, robot.design.discs.diameter / 2
        vertices, faces, offset = [], [], 0
        for centre, t in zip(line[::step], tangents, strict=True):
            disc = tube_mesh(np.array([centre - half * t, centre + half * t]), radius, sections=24)
            vertices.append(disc.vertices)
            faces.append(disc.faces + offset)
            offset += len(disc.vertices)
        return Mesh(np.vstack(vertices), np.vstack(faces))

    def say(self, text: str) -> None:
        self.readout.content = self.status_html(False, text, "tendon-readout")

    def set_visible(self, visible: bool) -> None:
        self.folder.visible = visible
        self.root.visible = visible
        if self.state.policy is not None:
            self.target.visible = visible
