"""`python -m fabkit` and the `fabkit` command.

Ctrl-C (or SIGTERM) is taken from the command's first moment, before anything else is imported: an
interrupt while the command line itself loads exits 130 with the same one line as one during a
build. A Ctrl-C that the shell ignores (a background job) stays ignored.

`datetime` alone is imported first: pydantic-core imports its C API the first time it needs it
(while the parameter models load), and a KeyboardInterrupt in the middle of that import makes it
panic (a Rust backtrace on stderr before fabkit's line). Imported here it is only looked up.
"""

from __future__ import annotations

import datetime  # noqa: F401  (before the handler: see below)
import gc
import signal
import sys

INTERRUPTED = 130
_seen: list[int] = []


def _early(signum: int, frame: object) -> None:
    _seen.append(signum)
    raise KeyboardInterrupt


def run() -> None:
    """The console entry point: install the interrupt handler, then load and run the CLI."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not signal.SIG_IGN:  # a background job's ignored Ctrl-C stays so
            signal.signal(sig, _early)
    try:
        from fabkit.cli import main

        if _seen:  # swallowed by an import's `except ImportError` (an extension module's reports it so)
            raise KeyboardInterrupt
        code = main()
    except BaseException:
        if not _seen:
            raise
        print("fabkit: interrupted; nothing left behind", file=sys.stderr)
        code = INTERRUPTED
    if code == INTERRUPTED:
        # A KeyboardInterrupt that passed through code run from a string (a dataclass's generated
        # __init__, a namedtuple) sets CPython's "unhandled interrupt" flag even when it was
        # handled, and the interpreter then ends by killing itself with SIGINT instead of exiting
        # 130. Running a string resets that flag.
        exec("")
    # what the command made is written and goes with the process: the garbage collector's last
    # pass at exit need not walk it (a full build's objects: 0.1 s)
    gc.freeze()
    sys.exit(code)


if __name__ == "__main__":
    run()
