"""The `fabkit` command: parse arguments, call the API, print, and exit with a documented code.

Exit codes: 0 success; 1 design-rule errors; 2 invalid input or usage; 3 the output cannot be
written where asked (not a fabkit bundle, not writable); 4 an output could not be generated (a
design forced past its rule errors: `build --force` then writes every output that can be made,
names the others and lists them in not-built.json); 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import shutil
import signal
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

EXIT_OK, EXIT_RULES, EXIT_INPUT, EXIT_OUTPUT, EXIT_BUILD, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 130


from fabkit.errors import UsageError  # noqa: E402


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own exit code is 2 as well
        self.print_usage(sys.stderr)
        print(f"fabkit: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_INPUT)


def _design_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", nargs="?", help="parameter file (TOML); default: the tutorial preset")
    p.add_argument("--preset", help="use a built-in preset instead of a file (see `fabkit presets`)")


def _load(args: argparse.Namespace):
    from fabkit.params import DEFAULT_PRESET, load_design, load_preset

    if args.file and args.preset:
        raise UsageError("give a parameter file or --preset, not both")
    if args.file:
        return load_design(args.file), args.file
    name = args.preset or DEFAULT_PRESET
    return load_preset(name), f"preset:{name}"


def _write_text(text: str, dest: str | None) -> None:
    from fabkit.bundle.writer import write_text

    write_text(text, dest)


def cmd_presets(args: argparse.Namespace) -> int:
    from fabkit.params import DEFAULT_PRESET, load_preset, preset_names

    for name in preset_names():
        mark = " (default)" if name == DEFAULT_PRESET else ""
        print(f"{name:<10} {load_preset(name).meta.description}{mark}")
    return EXIT_OK


def cmd_new(args: argparse.Namespace) -> int:
    from fabkit.params import DEFAULT_PRESET, load_preset
    from fabkit.params.document import design_name, parameter_file

    preset = load_preset(args.preset or DEFAULT_PRESET)
    path = Path(args.file)
    # named after the file, so that `fabkit new a.toml` and `fabkit new b.toml` build into
    # output/a and output/b instead of one replacing the other
    meta = preset.meta.model_copy(update={"name": design_name(path.stem, preset.meta.name)})
    design = preset.model_copy(update={"meta": meta})
    if path.exists() and not args.force:
        raise UsageError(f"{path} exists; use --force to overwrite it")
    _write_text(parameter_file(design), str(path))
    print(
        f"wrote {path} (design {design.meta.name}, from preset {preset.meta.name}); "
        f"check it with: fabkit check {path}",
        file=sys.stderr,
    )
    return EXIT_OK


def cmd_check(args: argparse.Namespace) -> int:
    from fabkit.checks.formats import FORMATS
    from fabkit.checks.report import check_design
    from fabkit.sizing.hints import with_numbers

    design, source = _load(args)
    report = with_numbers(check_design(design))
    _write_text(FORMATS[args.format](report, source), args.output)
    return EXIT_OK if report.ok else EXIT_RULES


def cmd_schema(args: argparse.Namespace) -> int:
    from fabkit.params.document import json_schema

    _write_text(json.dumps(json_schema(), indent=2) + "\n", args.output)
    return EXIT_OK


def _builds_cad(args: argparse.Namespace) -> bool:
    """Whether ``fabkit build`` will make CAD parts: the print files, and the pictures of the
    docs (a failing rule check or bad input stops it first: the server then ends with it)."""
    return not args.only or bool({"print", "docs"} & set(args.only))


def cmd_build(args: argparse.Namespace) -> int:
    from fabkit.bundle.workers import cad_available, default_workers, start_server

    if _builds_cad(args) and cad_available() and default_workers() > 1:
        # cadquery's import in the workers' server runs while this process loads and checks
        start_server(cad=True)
    from fabkit.bundle import GROUPS, build
    from fabkit.checks.formats import report_text
    from fabkit.checks.report import check_design
    from fabkit.errors import BuildError, PartialBuildError
    from fabkit.generators.bom import CAD_INSTALL

    design, source = _load(args)
    if args.slice:
        from fabkit.slicing import EXECUTABLE, executable

        if executable() is None:
            raise UsageError(
                f"--slice: {EXECUTABLE} is not on the PATH; install PrusaSlicer 2.5 or later "
                "(Debian/Ubuntu: apt install prusa-slicer; or prusa3d.com) or build without "
                "--slice; nothing written"
            )
        if not _builds_cad(args):
            raise UsageError("--slice slices the print plates: add --only print (or docs)")
        if not cad_available():
            raise UsageError(
                "--slice slices the print plates, which need the CAD stack (cadquery, lib3mf): "
                f"{CAD_INSTALL}; nothing written"
            )
    report = check_design(design)
    if not report.ok and not args.force:
        sys.stderr.write(report_text(report, source))
        print("fabkit: design-rule errors; nothing written (use --force to build anyway)", file=sys.stderr)
        return EXIT_RULES
    target = Path(args.output) if args.output else Path("output") / design.meta.name
    groups = args.only or GROUPS
    if args.only and "print" in args.only and not cad_available():
        raise BuildError(
            "--only print: the printed parts need the CAD stack (cadquery, lib3mf): "
            f"{CAD_INSTALL}; nothing written"
        )
    started = time.perf_counter()
    quiet = args.quiet

    def progress(step: str) -> None:
        if not quiet:
            print(f"  [{time.perf_counter() - started:6.1f} s] {step}", file=sys.stderr)

    INTERRUPTS.cleanups.append(lambda: _remove_own_partials(Path(os.path.abspath(target))))
    if not quiet:
        print(f"fabkit: building {design.meta.name} into {target}", file=sys.stderr)
    partial: PartialBuildError | None = None
    try:
        written = build(
            design,
            source,
            target,
            groups=groups,
            progress=progress,
            report=report,
            clean=args.clean,
            replace=args.replace,
            notice=lambda message: print(message, file=sys.stderr),
            options={"slice": args.slice},
            keep_going=args.force,
        )
    except PartialBuildError as exc:  # --force: the bundle holds everything that could be made
        partial, written = exc, exc.written
    width = max(len(p.path) for p in written)
    print(f"{'file':<{width}}  {'role':<22} {'bytes':>10}")
    for p in sorted(written, key=lambda p: p.path):
        print(f"{p.path:<{width}}  {p.role:<22} {len(p.data):>10}")
    print(f"{len(written)} files in {target} ({time.perf_counter() - started:.1f} s)")
    if partial is not None:
        return _fail(str(partial), EXIT_BUILD)
    return EXIT_OK


# command groups whose modules import numpy and more: registered only when the command line names
# them, so `fabkit check` costs little more than `import fabkit` (benchmarks/bench_check.py)
LAZY_COMMANDS = {
    "size": (
        "fabkit.sizing_cli",
        "add_sizing_commands",
        "choose a design's free parameters from requirements",
    ),
    "sweep": ("fabkit.sizing_cli", "add_sizing_commands", "evaluate a design space: a table and plots"),
    "build-many": (
        "fabkit.sizing_cli",
        "add_sizing_commands",
        "build many bundles at once on Dask (DIR/<name>/ each)",
    ),
    "robot": ("fabkit.robot_cli", "add_robot_commands", "kinematics of the 2-DOF malleable robot"),
    "reconfig": (
        "fabkit.reconfig_cli",
        "add_reconfig_commands",
        "reconfigurable workspace and topology synthesis",
    ),
    "control": (
        "fabkit.control_cli",
        "add_control_commands",
        "the tendon-driven continuum robot: model, learning, control",
    ),
}


def _command_in(argv: list[str]) -> str | None:
    """The subcommand an argument list names (its first word that is not an option)."""
    return next((a for a in argv if not a.startswith("-")), None)


def make_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser; ``argv`` decides which lazily registered command group is built."""
    from fabkit import __version__

    parser = _Parser(prog="fabkit", description=__doc__.split("\n")[0])
    parser.add_argument("--version", action="version", version=f"fabkit {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("presets", help="list the built-in presets")
    p.set_defaults(func=cmd_presets)

    p = sub.add_parser("new", help="write a complete, commented parameter file")
    p.add_argument("file")
    p.add_argument("--preset", help="preset to start from (default: tutorial)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(func=cmd_new)

    p = sub.add_parser("check", help="run the design rules")
    _design_arg(p)
    p.add_argument("--format", choices=["text", "json", "junit"], default="text")
    p.add_argument("-o", "--output", help="write the report to this file instead of stdout")
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("schema", help="print the JSON schema of the parameter file")
    p.add_argument("-o", "--output")
    p.set_defaults(func=cmd_schema)

    p = sub.add_parser("build", help="build the fabrication bundle (default: output/<design>/)")
    _design_arg(p)
    p.add_argument("-o", "--output", help="bundle folder (default: output/<design name>)")
    p.add_argument(
        "--force",
        action="store_true",
        help="build despite design-rule errors: write every output that can be made and name "
        "the others (stderr, not-built.json; exit 4 when an output is missing)",
    )
    p.add_argument(
        "--slice",
        action="store_true",
        help="slice the print plates with PrusaSlicer (prusa-slicer on the PATH) and report its "
        "filament and time per plate (print/print-report.json, the guide)",
    )
    p.add_argument(
        "--only",
        action="append",
        choices=["core", "laser", "print", "docs"],
        help="build only these groups (repeatable) inside the existing bundle, keeping the "
        "others; the core files (drc.json, parameters.toml, link-geometry.json, manifest.json) "
        "are always written",
    )
    p.add_argument(
        "--clean",
        action="store_true",
        help="remove the files you added to the bundle and overwrite those you changed "
        "(by default they are kept, or the build refuses)",
    )
    p.add_argument(
        "--replace",
        action="store_true",
        help="replace a bundle of another design (another meta.name) in the output folder",
    )
    p.add_argument("-q", "--quiet", action="store_true", help="no progress messages")
    p.set_defaults(func=cmd_build)

    command = _command_in(sys.argv[1:] if argv is None else argv)
    asked = LAZY_COMMANDS.get(command or "", ("", "", ""))[:2]
    if asked[0]:  # one module may register several commands (sizing: size, sweep, build-many)
        getattr(importlib.import_module(asked[0]), asked[1])(sub)
    for name, (module, register, help_text) in LAZY_COMMANDS.items():
        if (module, register) != asked:
            # a placeholder for the help listing; the real parser is built when asked for
            sub.add_parser(name, help=help_text, add_help=False)
    return parser


class _Interrupts:
    """SIGINT and SIGTERM at any moment: remembered, raised as KeyboardInterrupt, and reported as
    an interrupt whatever the code that was running turned them into (an extension module's
    import, for one, reports a KeyboardInterrupt in its initialisation as an ImportError)."""

    def __init__(self) -> None:
        self.seen = False
        self.cleanups: list[Callable[[], None]] = []
        self._previous: dict[int, Any] = {}

    def _raise(self, signum: int, frame: object) -> None:
        self.seen = True
        raise KeyboardInterrupt

    def __enter__(self) -> _Interrupts:
        self.seen = False
        self.cleanups.clear()
        for sig in (signal.SIGINT, signal.SIGTERM):
            if signal.getsignal(sig) is signal.SIG_IGN:  # ignored by whoever started us
                continue
            try:
                self._previous[sig] = signal.signal(sig, self._raise)
            except ValueError:  # not the main thread: leave the signals to the caller
                pass
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()

    def report(self) -> int:
        """Undo what the interrupted command had started, then say so; 130."""
        for sig in self._previous:
            signal.signal(sig, signal.SIG_IGN)  # a second Ctrl-C must not stop the cleanup
        for cleanup in reversed(self.cleanups):
            cleanup()
        print("fabkit: interrupted; nothing left behind", file=sys.stderr)
        return EXIT_INTERRUPTED


INTERRUPTS = _Interrupts()


def _remove_own_partials(target: Path) -> None:
    """Remove the temporary folders this process made beside ``target`` and put back a bundle
    that an interrupted swap had moved aside."""
    parent, name, pid = target.parent, target.name, os.getpid()
    for old in parent.glob(f".{name}.old-{pid}-*"):
        if (old / "bundle").is_dir() and not target.exists():
            os.rename(old / "bundle", target)
        shutil.rmtree(old, ignore_errors=True)
    for partial in parent.glob(f".{name}.partial-{pid}*"):
        if partial.is_dir():
            shutil.rmtree(partial, ignore_errors=True)
        else:
            partial.unlink(missing_ok=True)


def _fail(message: str, code: int) -> int:
    print(f"fabkit: error: {message}", file=sys.stderr)
    return code


def main(argv: list[str] | None = None) -> int:
    """Run one `fabkit` command; return its exit code (module docstring)."""
    from fabkit.errors import BuildError, BundleError, InputError

    with INTERRUPTS:
        try:
            args = make_parser(argv).parse_args(argv)
            return args.func(args)
        except SystemExit:
            if INTERRUPTS.seen:
                return INTERRUPTS.report()
            raise
        except BaseException as exc:
            if INTERRUPTS.seen or isinstance(exc, KeyboardInterrupt):
                return INTERRUPTS.report()
            if isinstance(exc, InputError):
                for message in exc.messages:
                    print(f"fabkit: error: {message}", file=sys.stderr)
                return EXIT_INPUT
            if isinstance(exc, BuildError):
                return _fail(str(exc), EXIT_BUILD)
            if isinstance(exc, UsageError | ValueError):
                return _fail(str(exc), EXIT_INPUT)
            if isinstance(exc, BundleError | OSError):
                return _fail(str(exc), EXIT_OUTPUT)
            raise


if __name__ == "__main__":
    sys.exit(main())
