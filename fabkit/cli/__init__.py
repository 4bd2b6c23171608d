"""The `fabkit` command: parse arguments, call the API, print, and exit with a documented code.

One module per command group (link: presets, new, check, schema, build; size: size, sweep,
build-many; robot; reconfig; control; app), what they share in :mod:`fabkit.cli.common`.

Exit codes: 0 success; 1 design-rule errors; 2 invalid input or usage; 3 the output cannot be
written where asked (not a fabkit bundle, not writable); 4 an output could not be generated (a
design forced past its rule errors: `build --force` then writes every output that can be made,
names the others and lists them in not-built.json); 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from fabkit.cli.common import INTERRUPTS, Parser

# command groups whose modules import numpy and more: registered only when the command line names
# them, so `fabkit check` costs little more than `import fabkit` (benchmarks/bench_check.py)
LAZY_COMMANDS = {
    "size": (
        "fabkit.cli.size",
        "add_sizing_commands",
        "choose a design's free parameters from requirements",
    ),
    "sweep": ("fabkit.cli.size", "add_sizing_commands", "evaluate a design space: a table and plots"),
    "build-many": (
        "fabkit.cli.size",
        "add_sizing_commands",
        "build many bundles at once on Dask (DIR/<name>/ each)",
    ),
    "robot": ("fabkit.cli.robot", "add_robot_commands", "kinematics of the 2-DOF malleable robot"),
    "reconfig": (
        "fabkit.cli.reconfig",
        "add_reconfig_commands",
        "reconfigurable workspace and topology synthesis",
    ),
    "control": (
        "fabkit.cli.control",
        "add_control_commands",
        "the tendon-driven continuum robot: model, learning, control",
    ),
    "app": ("fabkit.cli.app", "add_app_commands", "the live browser app: reconfigure, design, tendon robot"),
}


def _command_in(argv: list[str]) -> str | None:
    """The subcommand an argument list names (its first word that is not an option)."""
    return next((a for a in argv if not a.startswith("-")), None)


def make_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser; ``argv`` decides which lazily registered command group is built."""
    from fabkit import __version__

    parser = Parser(prog="fabkit", description=__doc__.split("\n")[0])
    parser.add_argument("--version", action="version", version=f"fabkit {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    from fabkit.cli.link import add_link_commands

    add_link_commands(sub)

    command = _command_in(sys.argv[1:] if argv is None else argv)
    asked = LAZY_COMMANDS.get(command or "", ("", "", ""))[:2]
    if asked[0]:  # one module may register several commands (sizing: size, sweep, build-many)
        getattr(importlib.import_module(asked[0]), asked[1])(sub)
    for name, (module, register, help_text) in LAZY_COMMANDS.items():
        if (module, register) != asked:
            # a placeholder for the help listing; the real parser is built when asked for
            sub.add_parser(name, help=help_text, add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one `fabkit` command; return its exit code (module docstring)."""
    from fabkit.errors import FabkitError, InputError

    with INTERRUPTS:
        try:
            args = make_parser(argv).parse_args(argv)
            code = args.func(args)
            if INTERRUPTS.seen:  # swallowed where it landed; the writes were refused from then on
                return INTERRUPTS.report()
            return code
        except SystemExit:
            if INTERRUPTS.seen:
                return INTERRUPTS.report()
            raise
        except BaseException as exc:
            if INTERRUPTS.seen or isinstance(exc, KeyboardInterrupt):
                return INTERRUPTS.report()
            if not isinstance(exc, FabkitError):  # a bug: shown as one, with its traceback
                raise
            for message in exc.messages if isinstance(exc, InputError) else [str(exc)]:
                print(f"fabkit: error: {message}", file=sys.stderr)
            return exc.exit_code


__all__ = ["INTERRUPTS", "main", "make_parser"]
