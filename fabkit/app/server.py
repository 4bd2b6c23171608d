"""`fabkit app`'s pages in viser: every browser tab gets its own state (``on_client_connect``), its
own GUI and its own scene; a failing computation shows its message in the page and the app goes
on. The state logic is in :mod:`fabkit.app.reconfigure`, :mod:`fabkit.app.design` and
:mod:`fabkit.app.tendon` (tested without a browser); this module only wires it to the GUI.

The scene is in metres with +Z up (fabkit's frame, mm, scaled by :data:`fabkit.app.scene.MM`).
"""

from __future__ import annotations

import contextlib
import io
import re
import sys
import threading
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fabkit.app.reconfigure import ReconfigureState, workspace_of
from fabkit.app.scene import MM, add_mesh, add_scene
from fabkit.app.ui import guarded, message_of, status_html
from fabkit.errors import FabkitError

PAGES = ("Reconfigure", "Design", "Tendon robot")
VIEW = ((1.6, -1.6, 1.2), (0.3, 0.0, 0.5))
"""The camera (position, look-at; m) of a page without a ``view`` of its own: the table and the
robot on it."""
REGION_SEGMENTS = 48
REGION_TOLERANCE_MM = 2.0
"""The reachable regions as the page shows them: 48 segments round the axis, the profile within
2 mm of its boundary (a browser without a GPU draws the 70 000 triangles of the GLB's surfaces,
translucent, at one frame a second; these at tens)."""


@dataclass
class AppConfig:
    """What `fabkit app` was started with."""

    robot: str | None = None
    """Robot file (None: the chapter's robot)."""
    output: Path = Path("output/app")
    """The only folder the app writes to."""
    design: str | None = None
    """Parameter file of the Design page (None: ``preset``)."""
    preset: str = "tutorial"
    continuum: str | None = None
    """Parameter file of the tendon robot (None: the chapter-continuum preset)."""
    model: str | None = None
    """A trained model folder (`fabkit control train`) for the tendon robot's target."""
    targets: list[Path] = field(default_factory=list)
    """What the pages have begun to write (for the clean-up after Ctrl-C)."""
    _numbering: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def next_folder(self, under: Path, stem: str, suffix: str = "") -> Path:
        """A folder ``under``/``stem``-NNN``suffix`` that no tab of this server and no earlier
        session has written: NNN one more than the highest of ``under``/``stem``-NNN* there or
        taken. Every tab's builds and saves are numbered here, so none replaces another's."""
        with self._numbering:
            pattern = re.compile(rf"{re.escape(stem)}-(\d{{3,}})")
            names = [p.name for p in under.iterdir()] if under.is_dir() else []
            names += [p.name for p in self.targets if p.parent == under]
            taken = [int(m.group(1)) for m in map(pattern.match, names) if m]
            folder = under / f"{stem}-{max(taken, default=0) + 1:03d}{suffix}"
            self.targets.append(folder)
            return folder


class Shared:
    """What every tab shares (read only): the robot's reconfigurable workspace with its lookup
    tables and region meshes built once, at start."""

    def __init__(self, config: AppConfig) -> None:
        from fabkit.api import load_robot
        from fabkit.reconfig.scene import synthesis_scene

        self.config = config
        robot, spec, geometry = load_robot(config.robot)
        self.workspace = workspace_of(spec, geometry)
        for which in ("joint", "p5", "p5_free"):
            self.workspace.contains(np.zeros(3), which)  # its lookup table, once
        start = ReconfigureState.open(config.robot, self.workspace)
        # the static part of the synthesis scene: table, frame, base, reachable regions
        self.static = synthesis_scene(
            self.workspace,
            robot,
            [],
            start.p5,
            start.p6,
            segments=REGION_SEGMENTS,
            tolerance=REGION_TOLERANCE_MM,
        )


@dataclass
class ReconfigurePage:
    """The Reconfigure page of one tab."""

    client: Any
    shared: Shared
    state: ReconfigureState = field(init=False)
    handles: dict[str, Any] = field(default_factory=dict)
    syncing: bool = False
    candidate_handles: dict[int, list[Any]] = field(default_factory=dict)
    """The scene nodes of the candidates shown so far, by rank."""
    last_update_s: float = 0.0
    """Seconds from the last target event reaching the server to its update being sent."""

    def __post_init__(self) -> None:
        self.state = ReconfigureState.open(self.shared.config.robot, self.shared.workspace)
        gui, scene = self.client.gui, self.client.scene
        h = self.handles
        h["root"] = scene.add_frame("/reconfigure", show_axes=False)
        self._static_scene()
        h["folder"] = gui.add_folder("Reconfigure")
        with h["folder"]:
            gui.add_markdown(
                "Drag the end effector (or type P5 and P6, mm): green inside the reachable space, "
                "red outside, with the reason. **Synthesize** lists the link shapes that put it "
                "there, best first."
            )
            h["p5"] = gui.add_vector3("P5 (mm)", tuple(self.state.p5), step=1.0)
            h["p6"] = gui.add_vector3("P6 (mm)", tuple(self.state.p6), step=1.0)
            h["verdict"] = gui.add_html("")
            h["show_joint"] = gui.add_checkbox("Reachable: distal joint", True)
            h["show_p5"] = gui.add_checkbox("Reachable: end effector", True)
            h["synth"] = gui.add_button("Synthesize")
            h["candidates"] = gui.add_markdown("")
            h["prev"] = gui.add_button("Previous candidate")
            h["next"] = gui.add_button("Next candidate")
            h["chosen"] = gui.add_html("")
            h["save"] = gui.add_button("Save robot file + GLB")
            h["status"] = gui.add_html("")
        self.say(None, "")
        h["gizmo"] = scene.add_transform_controls(
            "/reconfigure/target",
            scale=0.25,
            position=tuple(self.state.p5 * MM),
            translation_limits=((-5.0, 5.0), (-5.0, 5.0), (-5.0, 5.0)),
        )
        self.direction0 = (self.state.p6 - self.state.p5) / np.linalg.norm(self.state.p6 - self.state.p5)
        self.distance = float(np.linalg.norm(self.state.p6 - self.state.p5))
        say = self.say_error
        h["gizmo"].on_update(guarded(say)(lambda event: self.dragged()))
        h["p5"].on_update(guarded(say)(lambda event: self.typed()))
        h["p6"].on_update(guarded(say)(lambda event: self.typed()))
        h["show_joint"].on_update(lambda event: self._toggle("joint"))
        h["show_p5"].on_update(lambda event: self._toggle("p5"))
        h["synth"].on_click(guarded(say)(lambda event: self.synthesize()))
        h["prev"].on_click(guarded(say)(lambda event: self.show(-1)))
        h["next"].on_click(guarded(say)(lambda event: self.show(1)))
        h["save"].on_click(guarded(say)(lambda event: self.save()))
        self.update_target()

    # the scene ---------------------------------------------------------------------------

    def _static_scene(self) -> None:
        from fabkit.reconfig.scene import distal_link_mesh, tube_mesh

        self.regions = add_scene(self.client.scene, "/reconfigure/static", self.shared.static)
        robot, shape = self.state.robot, self.state.current_shape
        from fabkit.meshes import Material

        line = np.vstack([shape.centre_line(120), shape.joint_point])
        grey = Material("current", (0.55, 0.55, 0.60, 1.0))
        add_mesh(self.client.scene, "/reconfigure/current/link", tube_mesh(line, 8.0), grey)
        from fabkit.reconfig.synthesis import distal_link_pose

        pose = distal_link_pose(robot.points)
        distal = distal_link_mesh(robot)
        v = distal.vertices @ pose[:3, :3].T + pose[:3, 3]
        from fabkit.meshes import Mesh

        add_mesh(self.client.scene, "/reconfigure/current/distal_link", Mesh(v, distal.faces), grey)
        self.distal_local = distal

    def _toggle(self, which: str) -> None:
        handle = self.regions.get(f"reachable_{which}")
        if handle is not None:
            handle.visible = bool(self.handles[f"show_{which}"].value)

    # the target ----------------------------------------------------------------------------

    def dragged(self) -> None:
        """The gizmo moved: P5 is its position, P6 its rotation of the distal link's direction."""
        if self.syncing:
            return
        started = time.perf_counter()
        g = self.handles["gizmo"]
        p5 = np.asarray(g.position, dtype=float) / MM
        p6 = p5 + self.distance * (_rotation(np.asarray(g.wxyz, dtype=float)) @ self.direction0)
        self.syncing = True
        try:
            self.handles["p5"].value = tuple(float(x) for x in np.round(p5, 3))
            self.handles["p6"].value = tuple(float(x) for x in np.round(p6, 3))
        finally:
            self.syncing = False
        self.state.p5, self.state.p6 = p5, p6
        self.update_target()
        self.last_update_s = time.perf_counter() - started

    def typed(self) -> None:
        """P5 or P6 typed in: move the gizmo (P6's direction becomes its rotation)."""
        if self.syncing:
            return
        started = time.perf_counter()
        p5 = np.asarray(self.handles["p5"].value, dtype=float)
        p6 = np.asarray(self.handles["p6"].value, dtype=float)
        self.state.p5, self.state.p6 = p5, p6
        gap = float(np.linalg.norm(p6 - p5))
        self.syncing = True
        try:
            g = self.handles["gizmo"]
            g.position = tuple(p5 * MM)
            if gap > 0:
                self.distance = gap
                g.wxyz = tuple(_quaternion_between(self.direction0, (p6 - p5) / gap))
        finally:
            self.syncing = False
        self.update_target()
        self.last_update_s = time.perf_counter() - started

    def update_target(self) -> None:
        """The verdict in words and colour, the target's balls and the certificate's link shape."""
        from fabkit.reconfig.scene import tube_mesh

        state, scene = self.state, self.client.scene
        if state.moved:  # the candidates were for another target
            self._clear_candidates()
            self.handles["candidates"].content = "The target moved: **Synthesize** again."
        verdict = state.verdict()
        self.verdict = verdict
        self.handles["verdict"].content = status_html(
            verdict.reachable, f"{verdict.word}: {verdict.reason}", "verdict"
        )
        with self.client.atomic():
            scene.add_icosphere(
                "/reconfigure/target_p5", radius=0.02, color=verdict.colour, position=tuple(state.p5 * MM)
            )
            scene.add_icosphere(
                "/reconfigure/target_p6", radius=0.012, color=(240, 150, 30), position=tuple(state.p6 * MM)
            )
            if np.linalg.norm(state.p6 - state.p5) >= 1.0:
                joint = state.joint_for(state.p5, state.p6)
                scene.add_line_segments(
                    "/reconfigure/target_line",
                    points=np.array([[state.p5, joint]], dtype=np.float32) * MM,
                    colors=verdict.colour,
                    thickness=3.0,
                    thickness_units="screen",
                )
            if verdict.shape is not None:
                line = np.vstack([verdict.shape.centre_line(60), verdict.shape.joint_point])
                add_mesh(
                    scene,
                    "/reconfigure/certificate",
                    tube_mesh(line, 6.0),
                    colour=verdict.colour,
                    opacity=0.45,
                )
            else:  # an empty node in its place
                scene.add_frame("/reconfigure/certificate", show_axes=False)

    # synthesis -----------------------------------------------------------------------------

    def synthesize(self) -> None:
        """The candidates for the target, best first: the table of them all, and the chosen one in
        the scene (its link, the distal link at its pose, its workspace surface and the guidance).
        A candidate's meshes are sent when it is first shown: stepping to it costs milliseconds,
        and the synthesis sends one candidate's meshes, not 72 (4 MB)."""
        from fabkit.meshes import Material
        from fabkit.reconfig.scene import COLOURS

        started = time.perf_counter()
        self._clear_candidates()  # a synthesis that fails leaves no candidate of an older target
        cands = self.state.synthesize()
        with self.client.atomic():
            scene = self.client.scene
            # the distal link is one rigid body whatever the link's shape: one mesh, put at the
            # chosen candidate's pose (_chosen_changed)
            distal = Material("distal_link", COLOURS["distal_link"])
            self.distal_handle = add_mesh(
                scene, "/reconfigure/candidates/distal_link", self.distal_local, distal
            )
            rows = [
                "| # | cand. | score | D13 | D14 | D23 | D24 | chir. | phi1 | phi2 |",
                "|---|---|---|---|---|---|---|---|---|---|",
            ]
            for rank, cand in enumerate(cands):
                d = self.state.describe(cand)
                rows.append(
                    f"| {rank + 1} | {d['candidate']} | {d['score']:.3f} | {d['d13']:.0f} | {d['d14']:.0f} | "
                    f"{d['d23']:.0f} | {d['d24']:.0f} | {d['chirality']:+d} | {d['phi1_deg']:.1f} | "
                    f"{d['phi2_deg']:.1f} |"
                )
            self.handles["candidates"].content = (
                f"**{len(cands)} candidates**, best first (mm, deg):\n\n" + "\n".join(rows)
            )
            self._chosen_changed()
        self.last_synthesis_s = time.perf_counter() - started

    def _candidate_meshes(self, rank: int) -> list[Any]:
        """The scene nodes of the candidate ``rank``: its link and its workspace surface (made on
        first showing)."""
        if rank not in self.candidate_handles:
            from fabkit.meshes import Material, Mesh
            from fabkit.reconfig.scene import COLOURS, candidate_node, tube_mesh

            cand, scene = self.state.candidates[rank], self.client.scene
            name = f"/reconfigure/candidates/{candidate_node(cand)}"
            handles = []
            if cand.link_shape is not None:
                line = np.vstack([cand.link_shape.centre_line(60), cand.link_shape.joint_point])
                link = Material("link", COLOURS["link"])
                handles.append(add_mesh(scene, f"{name}/link", tube_mesh(line, 8.0), link))
            surface = Material("workspace", COLOURS["workspace"])
            workspace = Mesh(cand.workspace_vertices, cand.workspace_faces)
            handles.append(add_mesh(scene, f"{name}/workspace", workspace, surface))
            self.candidate_handles[rank] = handles
        return self.candidate_handles[rank]

    def _clear_candidates(self) -> None:
        """No candidate in the scene, the table or the state."""
        self.state.forget()
        self.candidate_handles = {}
        with self.client.atomic():
            self.client.scene.add_frame("/reconfigure/candidates", show_axes=False)  # replaces them
            self.client.scene.add_frame("/reconfigure/guidance", show_axes=False)
        self.handles["candidates"].content = ""
        self.handles["chosen"].content = ""

    def show(self, by: int) -> None:
        before = self.state.chosen
        self.state.step(by)
        for handle in self.candidate_handles.get(before, []):
            handle.visible = False
        self._chosen_changed()

    def _chosen_changed(self) -> None:
        state = self.state
        cand = state.candidate
        if cand is None:
            return
        for handle in self._candidate_meshes(state.chosen):
            handle.visible = True
        pose = cand.distal_pose()
        self.distal_handle.wxyz = _quaternion(pose[:3, :3])
        self.distal_handle.position = tuple(pose[:3, 3] * MM)
        d = state.describe(cand)
        text = (
            f"candidate {d['rank']} of {d['of']} (sample {d['candidate']}): score {d['score']:.3f}, "
            f"D13 {d['d13']:.1f}, D14 {d['d14']:.1f}, D23 {d['d23']:.1f}, D24 {d['d24']:.1f} mm, "
            f"chirality {d['chirality']:+d}, phi1 {d['phi1_deg']:.4f} deg, phi2 {d['phi2_deg']:.4f} deg"
        )
        self.handles["chosen"].content = status_html(None, text, "chosen")
        starts, ends = state.guidance()
        self.client.scene.add_arrows(
            "/reconfigure/guidance",
            points=np.stack([starts, ends], 1).astype(np.float32) * MM,
            colors=(30, 120, 230),
            shaft_radius=0.004,
            head_radius=0.012,
            head_length=0.03,
        )

    def save(self) -> None:
        from fabkit.bundle.writer import make_folder, write_folder

        files = self.state.save_files()
        cand = self.state.candidate
        assert cand is not None
        folder = self.shared.config.next_folder(
            self.shared.config.output, "reconfig", f"-candidate-{cand.index:02d}"
        )
        make_folder(self.shared.config.output)
        write_folder(folder, files)
        for name, data in files.items():
            self.client.send_file_download(name, data, save_immediately=True)
        self.say(True, f"saved {folder}/robot.toml and scene.glb")

    # messages ------------------------------------------------------------------------------

    def set_visible(self, visible: bool) -> None:
        """Show or hide the page: its GUI folder and its scene (children of one frame)."""
        self.handles["folder"].visible = visible
        self.handles["root"].visible = visible
        self.handles["gizmo"].visible = visible

    def say(self, ok: bool | None, text: str) -> None:
        self.handles["status"].content = status_html(ok, text, "reconfigure-status") if text else ""

    def say_error(self, text: str) -> None:
        self.say(False, text)


def _quaternion(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """The unit quaternion (w, x, y, z) of a rotation matrix."""
    import trimesh

    matrix = np.eye(4)
    matrix[:3, :3] = rotation
    w, x, y, z = trimesh.transformations.quaternion_from_matrix(matrix)
    return (float(w), float(x), float(y), float(z))


def _rotation(wxyz: np.ndarray) -> np.ndarray:
    """The rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = wxyz / np.linalg.norm(wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _quaternion_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The shortest rotation (w, x, y, z) taking unit vector ``a`` to unit vector ``b``."""
    c = float(a @ b)
    axis = np.cross(a, b)
    if c < -1 + 1e-12:  # opposite: any perpendicular axis
        perp = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(perp) < 1e-6:
            perp = np.cross(a, [0.0, 1.0, 0.0])
        return np.array([0.0, *(perp / np.linalg.norm(perp))])
    q = np.array([1.0 + c, *axis])
    return q / np.linalg.norm(q)


class App:
    """The server's pages: one set per browser tab, the page chosen by a dropdown."""

    def __init__(self, config: AppConfig) -> None:
        self.config = config
        self.shared = Shared(config)
        self.tabs: dict[int, dict[str, Any]] = {}

    def attach(self, server: Any) -> None:
        server.scene.set_up_direction("+z")
        server.on_client_connect(self.connect)
        server.on_client_disconnect(self.disconnect)

    def disconnect(self, client: Any) -> None:
        """A tab closed: its pages and their threads go."""
        for page in self.tabs.pop(client.client_id, {}).values():
            close = getattr(page, "close", None)
            if close is not None:
                close()

    def connect(self, client: Any) -> None:
        from fabkit.app.design import DesignPage
        from fabkit.app.tendon import TendonPage

        client.scene.set_up_direction("+z")
        page = client.gui.add_dropdown("Page", PAGES, initial_value=PAGES[0])
        pages: dict[str, Any] = {"Reconfigure": ReconfigurePage(client, self.shared)}
        for name, kind in (("Design", DesignPage), ("Tendon robot", TendonPage)):
            try:
                pages[name] = kind(client, self.config)
            except Exception as exc:  # the page says why; the others go on
                if not isinstance(exc, FabkitError):
                    traceback.print_exc(file=sys.stderr)
                with client.gui.add_folder(name, visible=False) as folder:
                    client.gui.add_html(status_html(False, message_of(exc), f"{name.lower()}-status"))
                pages[name] = _Failed(folder)
        self.tabs[client.client_id] = pages

        def choose(_: Any) -> None:
            for name, p in pages.items():
                p.set_visible(name == page.value)
            # each page's own view of its scene (the tendon robot is a fifth of the table's size)
            client.camera.position, client.camera.look_at = getattr(pages[page.value], "view", None) or VIEW

        page.on_update(choose)
        choose(None)


@dataclass
class _Failed:
    folder: Any

    def set_visible(self, visible: bool) -> None:
        self.folder.visible = visible


def serve(config: AppConfig, host: str, port: int, ready: Callable[[str], None]) -> Any:
    """Start the server (its pages are built per tab); ``ready`` is told the URL."""
    import viser

    app = App(config)
    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner, printed whatever `verbose`
        server = viser.ViserServer(host=host, port=port, verbose=False)
    app.attach(server)
    ready(f"http://{host if ':' not in host else f'[{host}]'}:{server.get_port()}")
    return server, app


__all__ = ["PAGES", "App", "AppConfig", "serve", "status_html"]
