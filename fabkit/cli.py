"""The `fabkit` command: parse arguments, call the API, print, and exit with a documented code.

Exit codes: 0 success; 1 design-rule errors; 2 invalid input or usage; 3 the output cannot be
written where asked (not a fabkit bundle, not writable); 4 an output could not be generated (a
design forced past its rule errors); 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time
from pathlib import Path

EXIT_OK, EXIT_RULES, EXIT_INPUT, EXIT_OUTPUT, EXIT_BUILD, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 130


class UsageError(Exception):
    pass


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
    if not dest or dest == "-":
        sys.stdout.write(text)
        return
    path = Path(dest)
    tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
    try:
        tmp.write_text(text, "utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OSError(f"{dest}: cannot write ({exc.strerror})") from None


def cmd_presets(args: argparse.Namespace) -> int:
    from fabkit.params import DEFAULT_PRESET, load_preset, preset_names

    for name in preset_names():
        mark = " (default)" if name == DEFAULT_PRESET else ""
        print(f"{name:<10} {load_preset(name).meta.description}{mark}")
    return EXIT_OK


def cmd_new(args: argparse.Namespace) -> int:
    from fabkit.params import DEFAULT_PRESET, load_preset
    from fabkit.params.document import parameter_file

    design = load_preset(args.preset or DEFAULT_PRESET)
    path = Path(args.file)
    if path.exists() and not args.force:
        raise UsageError(f"{path} exists; use --force to overwrite it")
    _write_text(parameter_file(design), str(path))
    print(f"wrote {path} (preset {design.meta.name}); check it with: fabkit check {path}",
          file=sys.stderr)
    return EXIT_OK


def cmd_check(args: argparse.Namespace) -> int:
    from fabkit.checks.formats import FORMATS
    from fabkit.checks.report import check_design

    design, source = _load(args)
    report = check_design(design)
    _write_text(FORMATS[args.format](report, source), args.output)
    return EXIT_OK if report.ok else EXIT_RULES


def cmd_schema(args: argparse.Namespace) -> int:
    from fabkit.params.document import json_schema

    _write_text(json.dumps(json_schema(), indent=2) + "\n", args.output)
    return EXIT_OK


def cmd_build(args: argparse.Namespace) -> int:
    from fabkit.bundle import GROUPS, build
    from fabkit.checks.formats import report_text
    from fabkit.checks.report import check_design

    design, source = _load(args)
    report = check_design(design)
    if not report.ok and not args.force:
        sys.stderr.write(report_text(report, source))
        print("fabkit: design-rule errors; nothing written (use --force to build anyway)",
              file=sys.stderr)
        return EXIT_RULES
    target = Path(args.output) if args.output else Path("output") / design.meta.name
    groups = args.only or GROUPS
    started = time.perf_counter()
    quiet = args.quiet

    def progress(step: str) -> None:
        if not quiet:
            print(f"  [{time.perf_counter() - started:6.1f} s] {step}", file=sys.stderr)

    if not quiet:
        print(f"fabkit: building {design.meta.name} into {target}", file=sys.stderr)
    written = build(design, source, target, groups=groups, progress=progress, report=report)
    width = max(len(p.path) for p in written)
    print(f"{'file':<{width}}  {'role':<22} {'bytes':>10}")
    for p in sorted(written, key=lambda p: p.path):
        print(f"{p.path:<{width}}  {p.role:<22} {len(p.data):>10}")
    print(f"{len(written)} files in {target} ({time.perf_counter() - started:.1f} s)")
    return EXIT_OK


def make_parser() -> argparse.ArgumentParser:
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
    p.add_argument("--force", action="store_true", help="build despite design-rule errors")
    p.add_argument("--only", action="append", choices=["core", "laser", "print", "docs"],
                   help="build only these groups (repeatable); the core files (drc.json, "
                        "parameters.toml, link-geometry.json, manifest.json) are always written")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress messages")
    p.set_defaults(func=cmd_build)

    from fabkit.robot_cli import add_robot_commands

    add_robot_commands(sub)
    from fabkit.reconfig_cli import add_reconfig_commands

    add_reconfig_commands(sub)
    from fabkit.control_cli import add_control_commands

    add_control_commands(sub)
    return parser


def _terminate(signum, frame):
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    from fabkit.errors import BuildError
    from fabkit.params.load import ParameterError

    signal.signal(signal.SIGTERM, _terminate)
    parser = make_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ParameterError as exc:
        for message in exc.messages:
            print(f"fabkit: error: {message}", file=sys.stderr)
        return EXIT_INPUT
    except BuildError as exc:
        print(f"fabkit: error: {exc}", file=sys.stderr)
        return EXIT_BUILD
    except (UsageError, ValueError) as exc:
        print(f"fabkit: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("fabkit: interrupted; nothing left behind", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:  # the bundle writer's refusals and file-system errors
        from fabkit.errors import BundleError

        if isinstance(exc, BundleError | OSError):
            print(f"fabkit: error: {exc}", file=sys.stderr)
            return EXIT_OUTPUT
        raise


if __name__ == "__main__":
    sys.exit(main())
