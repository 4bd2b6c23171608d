"""The Design page: the link's parameter form from the parameter model (sections, units, bounds
and help text from :mod:`fabkit.params`), the design rules re-run on every edit with their
findings beside the fields they name, the laser sheets and the assembled link of the design being
edited, and "Build": the bundle `fabkit build` writes, as a zip.

:class:`DesignState` is the page without a browser. "Build" builds exactly as `fabkit build` does
(the same loader, the same source string, the same writer), into a bundle folder of its own, and
the zip holds that folder's files, byte for byte: unedited, the file or preset the page was opened
on (`fabkit build FILE`, `fabkit build --preset NAME`); edited, the parameters written as a
parameter file into the app's output folder (`fabkit build OUT/designs/NAME-HASH.toml`).
"""

from __future__ import annotations

import contextlib
import shlex
import sys
import threading
import traceback
import typing
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel
from pydantic.fields import FieldInfo

from fabkit.errors import FabkitError, Interrupted, ParameterError, UsageError
from fabkit.generators.bom import CAD_INSTALL

BUILD_CHOICES = ("all", "core", "laser", "print", "docs")
"""What "Build" builds: every group, or one (as `fabkit build --only GROUP`)."""


@dataclass(frozen=True)
class FormField:
    """One field of the form: its dotted name, section, widget kind and help."""

    name: str
    section: str
    label: str
    kind: str
    """"number", "integer", "choice", "flag", "text" or "optional" (a number that may be left
    empty: derived from another field)."""
    help: str
    choices: tuple[Any, ...] = ()


def _leaf_kind(info: FieldInfo) -> str | None:
    from fabkit.params.document import choices

    if choices(info):
        return "choice"
    ann = info.annotation
    args = typing.get_args(ann)
    if ann is bool:
        return "flag"
    if ann is int:
        return "integer"
    if ann is float:
        return "number"
    if ann is str:
        return "text"
    bare = [typing.get_args(a)[0] if typing.get_origin(a) is typing.Annotated else a for a in args]
    if type(None) in bare and any(a in (float, int) for a in bare):
        return "optional"
    return None  # tables and lists: kept as the design has them


def form_fields(model: type[BaseModel]) -> list[FormField]:
    """The form of a design model: its leaf fields in declaration order that a form can edit."""
    from fabkit.params.document import choices, field_help, iter_fields
    from fabkit.params.model import field_unit

    out = []
    for name, info in iter_fields(model):
        kind = _leaf_kind(info)
        if kind is None:
            continue
        section, _, rest = name.partition(".")
        unit = field_unit(info)
        label = rest + (f" ({unit})" if unit not in ("", "1") else "")
        out.append(FormField(name, section, label, kind, field_help(info), choices(info)))
    return out


def _get(data: dict, dotted: str) -> Any:
    for part in dotted.split("."):
        if not isinstance(data, dict):
            return None
        data = data.get(part)  # type: ignore[assignment]
    return data


def _set(data: dict, dotted: str, value: Any) -> None:
    *parents, last = dotted.split(".")
    for part in parents:
        data = data.setdefault(part, {})
    if value is None:
        data.pop(last, None)
    else:
        data[last] = value


def _without_none(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _without_none(v) for k, v in data.items() if v is not None}
    return data


@dataclass
class Evaluation:
    """What an edit gives: the design (None when a value is invalid), the input errors (the
    command line's messages), the rule findings that did not pass, each by the field it names."""

    design: Any
    errors: list[str]
    findings: list[Any]
    by_field: dict[str, list[str]] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.design is not None and not any(f.severity.name == "ERROR" for f in self.findings)

    def summary(self) -> str:
        if self.design is None:
            return "invalid input: " + "; ".join(self.errors)
        errors = sum(f.severity.name == "ERROR" for f in self.findings)
        warnings = len(self.findings) - errors
        if not self.findings:
            return "every design rule passes"
        return f"{errors} design-rule error(s), {warnings} warning(s) or note(s)"


class Built(typing.NamedTuple):
    """What "Build" gives."""

    zip: bytes
    """The zip of the bundle folder's files."""
    command: str
    """What follows `fabkit build` in the command that writes the same bytes (before any
    ``--only``): the file or ``--preset NAME`` the page was opened on when nothing was edited,
    else the parameter file the build wrote."""
    target: Path
    """The bundle folder."""


@dataclass
class DesignState:
    """One tab's Design page: the values of the form over the design it started from."""

    base: dict
    """The design it started from, as plain data (meta included)."""
    fields: list[FormField]
    values: dict[str, Any]
    path: str | None = None
    """The parameter file it was opened on, as given (None: the preset)."""
    preset: str = "tutorial"
    """The preset it was opened on when ``path`` is None."""

    @classmethod
    def open(cls, path: str | None = None, preset: str = "tutorial") -> DesignState:
        """The page for a link parameter file (or a preset)."""
        from fabkit.params import LinkDesign, load_preset
        from fabkit.params.load import load_any_design

        design = load_any_design(path) if path else load_preset(preset)
        if not isinstance(design, LinkDesign):
            raise UsageError(
                f"--design: {path} is a {design.KIND} robot's file; the Design page edits a link"
            )
        data = design.model_dump(mode="json")
        fields = form_fields(type(design))
        return cls(
            data, fields, {f.name: _get(data, f.name) for f in fields}, str(path) if path else None, preset
        )

    @property
    def name(self) -> str:
        return str(self.base["meta"]["name"])

    def data(self) -> dict:
        """The parameters as a parameter file's contents (empty optional values left out; an
        edited value loses its ``[meta.provenance]`` note, which was the opened value's)."""
        import copy

        data = copy.deepcopy(self.base)
        provenance = data["meta"].get("provenance", {})
        for f in self.fields:
            _set(data, f.name, self.values[f.name])
            if self.values[f.name] != _get(self.base, f.name):
                provenance.pop(f.name, None)
        return _without_none(data)

    def set(self, name: str, value: Any) -> None:
        """One field's new value (a text for a number is read as the parameter file reads it:
        "4.5 cm"; an empty text of an optional field is no value)."""
        if name not in self.values:
            raise UsageError(f"{name}: not a field of the form")
        if isinstance(value, str) and not value.strip():
            value = None
        self.values[name] = value

    def evaluate(self) -> Evaluation:
        """Validate the values and run the design rules."""
        from fabkit.checks import check_design
        from fabkit.params.load import design_from_dict

        try:
            design = design_from_dict(self.data(), "form")
        except ParameterError as exc:
            ev = Evaluation(None, list(exc.messages), [])
            for message in exc.messages:
                ev.by_field.setdefault(_field_named(message, self.values), []).append(message)
            return ev
        report = check_design(design)
        failed = [f for f in report.findings if not f.passed]
        ev = Evaluation(design, [], failed)
        for f in failed:
            text = f"{f.code} {f.severity.name.lower()}: {f.message}" + (
                f" (hint: {f.hint})" if f.hint else ""
            )
            ev.by_field.setdefault(f.where if f.where in self.values else "", []).append(text)
        return ev

    def opened(self) -> tuple[Any, str, str]:
        """What the page was opened on, read again as `fabkit build` reads it: (design, the
        source string `fabkit build` gives it, the command's arguments)."""
        from fabkit.params import load_preset
        from fabkit.params.load import load_any_design

        if self.path is None:
            return load_preset(self.preset), f"preset:{self.preset}", f"--preset {shlex.quote(self.preset)}"
        return load_any_design(self.path), self.path, shlex.quote(self.path)

    def build(
        self, output: Path, only: str = "all", number: int = 1, targets: list[Path] | None = None
    ) -> Built:
        """Build as `fabkit build` does, into ``output``/bundles/NAME-NNN: when the form's design
        is the one the page was opened on (and its file still reads so), that file or preset, as
        `fabkit build FILE` or `fabkit build --preset NAME`; else the form's parameters written
        as a parameter file into ``output``/designs/NAME-HASH.toml (HASH: the parameters' SHA-256,
        its first 8 digits), built as `fabkit build` that file."""
        from fabkit.api import build_bundle
        from fabkit.bundle.writer import write_file
        from fabkit.errors import BuildError, InputError
        from fabkit.exporters import export
        from fabkit.generators.archive import FileSet
        from fabkit.params import LinkDesign
        from fabkit.params.document import parameter_file
        from fabkit.params.hashing import params_sha256
        from fabkit.params.load import load_any_design

        if only not in BUILD_CHOICES:
            raise UsageError(f"build: {only!r} is not one of {', '.join(BUILD_CHOICES)}")
        ev = self.evaluate()
        if ev.design is None:
            raise ParameterError(ev.errors, "form")
        if not ev.ok:
            codes = ", ".join(sorted({f.code for f in ev.findings if f.severity.name == "ERROR"}))
            raise BuildError(f"{self.name}: the design fails {codes}; nothing built (as `fabkit build`)")
        target = output / "bundles" / f"{self.name}-{number:03d}"
        try:
            design, source, command = self.opened()
        except InputError:  # the opened file is gone or no longer reads: the form's values are built
            design = None
        if design != ev.design:  # edited (or its file changed since): the form's parameters
            # named by its parameters: two tabs' edits never share a file, the same edits do
            # (and so build the same bytes)
            path = output / "designs" / f"{self.name}-{params_sha256(ev.design)[:8]}.toml"
            if targets is not None:  # for the clean-up after Ctrl-C
                targets.append(path)
            write_file(path, parameter_file(ev.design).encode(), parents=True)
            design, source = load_any_design(path), str(path)  # as `fabkit build FILE` reads it
            command = shlex.quote(source)
        assert isinstance(design, LinkDesign)  # the form's model: a link
        if targets is not None:
            targets.append(target)
        groups = None if only == "all" else (only,)
        build_bundle(design, target, source=source, groups=groups)
        files = {
            p.relative_to(target).as_posix(): p.read_bytes() for p in sorted(target.rglob("*")) if p.is_file()
        }
        return Built(export(FileSet(files), "zip"), command, target)


PREVIEWS = ("sheet_previews", "link_glb")
"""What the page shows of the design being edited, in this order: the build's artefacts of the laser
sheets' pictures (the PNGs of ``previews/``, under a second) and of the assembled link (the GLB of
``print/link-assembly.glb``, seconds: the CAD stack)."""

_CAD = threading.Lock()
"""One CAD computation at a time in the server: the tabs' previews share OCCT."""


def preview(design: Any, which: str, cad: bool | None = None) -> Any:
    """One of :data:`PREVIEWS` of ``design``: made by the steps `fabkit build` makes it with, so
    the same bytes as the bundle's file."""
    from fabkit.bundle import make_artefacts

    if which not in PREVIEWS:
        raise UsageError(f"preview: {which!r} is not one of {', '.join(PREVIEWS)}")
    with _CAD if which == "link_glb" else contextlib.nullcontext():
        return make_artefacts(design, (which,), cad=cad)[which]


class LivePreview:
    """The pictures of the design being edited, made in a thread of their own so that the form
    stays live: the newest design only (an edit while they are made supersedes them), each
    :data:`PREVIEWS` artefact handed to ``show(which, value)`` as it is made, a failure to
    ``failed(which, exception)``."""

    def __init__(
        self,
        show: Callable[[str, Any], None],
        failed: Callable[[str, BaseException], None],
        cad: bool | None = None,
    ) -> None:
        from fabkit.bundle.workers import cad_available

        self.cad = cad if cad is not None else cad_available()
        self.previews = PREVIEWS if self.cad else PREVIEWS[:1]
        """What it makes: the assembled link only with the CAD stack."""
        self._show, self._failed = show, failed
        self._wake = threading.Condition()
        self._design: Any = None
        self._edits = 0
        self._closed = False
        self.shown = 0
        """How many edits' pictures have been shown in full (for the tests)."""
        self._thread = threading.Thread(target=self._loop, name="design-preview", daemon=True)
        self._thread.start()

    def request(self, design: Any) -> None:
        """Make the pictures of ``design`` (those of any earlier request not yet made are dropped)."""
        with self._wake:
            self._design, self._edits = design, self._edits + 1
            self._wake.notify()

    def close(self) -> None:
        with self._wake:
            self._closed = True
            self._wake.notify()

    def _current(self, edit: int) -> bool:
        with self._wake:
            return edit == self._edits and not self._closed

    def _loop(self) -> None:
        from fabkit.bundle.writer import stopping

        done = 0
        while True:
            with self._wake:
                while not self._closed and self._edits == done:
                    self._wake.wait()
                if self._closed:
                    return
                design, edit = self._design, self._edits
            done = edit
            for which in self.previews:
                if not self._current(edit):
                    break
                try:
                    value = preview(design, which, self.cad)
                    if not self._current(edit):
                        break
                    if stopping():  # Ctrl-C: the server is going; nothing more to show
                        return
                    self._show(which, value)
                except Exception as exc:  # shown in the page; the next edit tries again
                    if isinstance(exc, Interrupted) or stopping():  # Ctrl-C: quietly
                        return
                    if not isinstance(exc, FabkitError):
                        traceback.print_exc(file=sys.stderr)
                    if self._current(edit):
                        self._failed(which, exc)
                    break
            else:
                self.shown = edit


def _field_named(message: str, fields: dict[str, Any]) -> str:
    """The field an input error names (its text starts with the dotted name), or ""."""
    head = message.split(":", 1)[0].strip()
    return head if head in fields else ""


class DesignPage:
    """The Design page of one tab."""

    def __init__(self, client: Any, config: Any) -> None:
        from fabkit.app.ui import guarded, status_html

        self.client, self.config = client, config
        self.state = DesignState.open(config.design, config.preset)
        gui = client.gui
        self.status_html = status_html
        self.inputs: dict[str, Any] = {}
        self.notes: dict[str, Any] = {}
        self.folder = gui.add_folder("Design", visible=False)
        self.scene_root = client.scene.add_frame("/design", show_axes=False, visible=False)
        self.images: dict[str, Any] = {}
        with self.folder:
            gui.add_markdown(
                f"The link **{self.state.name}**: every edit re-runs the design rules; their findings "
                "show beside the fields they name. **Build** gives the bundle `fabkit build` writes, "
                "as a zip."
            )
            self.summary = gui.add_html("")
            self.general = gui.add_html("")
            self.only = gui.add_dropdown("Build files", BUILD_CHOICES, initial_value="all")
            self.build_button = gui.add_button("Build zip")
            self.build_status = gui.add_html("")
            self.preview_status = gui.add_html("")
            self.pictures = gui.add_folder("Laser sheets", expand_by_default=False)
            sections: dict[str, Any] = {}
            for f in self.state.fields:
                if f.section not in sections:
                    sections[f.section] = gui.add_folder(f.section, expand_by_default=False)
                with sections[f.section]:
                    self.inputs[f.name] = self._input(gui, f)
                    self.notes[f.name] = gui.add_html("")
        say = self._say_build
        for name, handle in self.inputs.items():
            handle.on_update(guarded(say)(self._edited(name)))
        self.build_button.on_click(guarded(say)(lambda event: self.build()))
        self.live = LivePreview(self._show_preview, self._preview_failed)
        self.visible = False
        self.to_draw: Any = None
        self.view: tuple[tuple[float, ...], tuple[float, ...]] | None = None
        """The camera (position, look-at; m) framing the link, once it is drawn."""
        self.refresh()

    def _input(self, gui: Any, f: FormField) -> Any:
        value = self.state.values[f.name]
        if f.kind == "choice":
            return gui.add_dropdown(
                f.label, tuple(str(c) for c in f.choices), initial_value=str(value), hint=f.help
            )
        if f.kind == "flag":
            return gui.add_checkbox(f.label, bool(value), hint=f.help)
        if f.kind == "integer":
            return gui.add_number(f.label, int(value), step=1, hint=f.help)
        if f.kind == "number":
            return gui.add_number(f.label, float(value), step=0.001, hint=f.help)
        return gui.add_text(f.label, "" if value is None else str(value), hint=f.help)

    def _edited(self, name: str) -> Callable[[Any], None]:
        def edited(event: Any) -> None:
            value = self.inputs[name].value
            kind = next(f.kind for f in self.state.fields if f.name == name)
            if kind == "choice":
                choices = next(f.choices for f in self.state.fields if f.name == name)
                value = next((c for c in choices if str(c) == value), value)
            self.state.set(name, value)
            self.refresh()

        return edited

    def refresh(self) -> Evaluation:
        ev = self.state.evaluate()
        self.evaluation = ev
        self.summary.content = self.status_html(
            ev.design is not None and ev.ok if ev.design is not None else False,
            ev.summary(),
            "design-summary",
        )
        for name, note in self.notes.items():
            lines = ev.by_field.get(name, [])
            note.content = self.status_html(False, " | ".join(lines), f"finding-{name}") if lines else ""
        general = ev.by_field.get("", [])
        self.general.content = (
            self.status_html(False, " | ".join(general), "finding-general") if general else ""
        )
        if ev.design is not None:
            self.to_draw = ev.design
            if self.visible:
                self._draw()
        return ev

    def _draw(self) -> None:
        """Draw the newest valid design's pictures (only while the page is shown: a tab that
        never opens it costs no CAD)."""
        if self.to_draw is not None:
            self.preview_status.content = self.status_html(
                None, "drawing the laser sheets ...", "preview-status"
            )
            self.live.request(self.to_draw)
            self.to_draw = None

    def build(self) -> None:
        self._say_build_neutral("building ...")
        # numbered across the server's tabs and earlier sessions: no build replaces another's
        folder = self.config.next_folder(self.config.output / "bundles", self.state.name)
        number = int(folder.name.rsplit("-", 1)[1])
        data, path, target = self.state.build(
            self.config.output, str(self.only.value), number, self.config.targets
        )
        self.client.send_file_download(f"{self.state.name}.zip", data, save_immediately=True)
        only = "" if self.only.value == "all" else f" --only {self.only.value}"
        self.build_status.content = self.status_html(
            True,
            f"built {target} ({len(data)} bytes zipped): the files of `fabkit build {path}{only}`",
            "build-status",
        )

    def _show_preview(self, which: str, value: Any) -> None:
        if which == "sheet_previews":
            self._show_sheets(value)
            then = (
                "drawing the assembled link ..."
                if self.live.cad
                else f"the assembled link needs the CAD stack: {CAD_INSTALL}"
            )
            self.preview_status.content = self.status_html(
                None if self.live.cad else True,
                f"{len(value)} laser sheet picture(s); {then}",
                "preview-status",
            )
            return
        # glTF is +Y up, the page +Z up: a quarter turn about x
        half = 0.5**0.5
        self.client.scene.add_glb("/design/link", value, wxyz=(half, half, 0.0, 0.0))
        if self.view is None:  # the first link drawn is framed: the page's view
            self._frame(value)
        self.preview_status.content = self.status_html(
            True,
            f"{len(self.images)} laser sheet picture(s) and the assembled link of {self.state.name} "
            "as edited",
            "preview-status",
        )

    def _frame(self, glb: bytes) -> None:
        import numpy as np
        import trimesh

        low, high = trimesh.load(trimesh.util.wrap_as_stream(glb), file_type="glb").bounds
        low, high = (np.array([p[0], -p[2], p[1]]) for p in (low, high))  # +Y up -> +Z up
        centre, size = 0.5 * (low + high), float(np.linalg.norm(high - low))
        self.view = (tuple(centre + size * np.array([1.2, -1.2, 0.6])), tuple(centre))
        if self.visible:
            self.client.camera.position, self.client.camera.look_at = self.view

    def _show_sheets(self, pictures: dict[str, bytes]) -> None:
        import io

        import numpy as np
        from PIL import Image

        for stem in [s for s in self.images if s not in pictures]:
            self.images.pop(stem).remove()
        for stem, png in pictures.items():
            image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
            if stem in self.images:
                self.images[stem].image = image
            else:
                with self.pictures:
                    self.images[stem] = self.client.gui.add_image(image, label=stem)

    def _preview_failed(self, which: str, exc: BaseException) -> None:
        from fabkit.app.ui import message_of

        what = "laser sheets" if which == "sheet_previews" else "assembled link"
        errors = sorted({f.code for f in self.evaluation.findings if f.severity.name == "ERROR"})
        why = f" (the design fails {', '.join(errors)})" if errors else ""
        self.preview_status.content = self.status_html(
            False, f"the {what} could not be drawn{why}: {message_of(exc)}", "preview-status"
        )

    def close(self) -> None:
        self.live.close()

    def _say_build(self, text: str) -> None:
        self.build_status.content = self.status_html(False, text, "build-status")

    def _say_build_neutral(self, text: str) -> None:
        self.build_status.content = self.status_html(None, text, "build-status")

    def set_visible(self, visible: bool) -> None:
        self.folder.visible = visible
        self.scene_root.visible = visible
        self.visible = visible
        if visible:
            self._draw()


__all__ = [
    "BUILD_CHOICES",
    "DesignPage",
    "DesignState",
    "Evaluation",
    "FabkitError",
    "FormField",
    "LivePreview",
    "PREVIEWS",
    "form_fields",
    "preview",
]
