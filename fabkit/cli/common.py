"""What every command of `fabkit` shares: the exit codes, the argument parser, the interrupts, the
argument types (finite numbers, points, whole numbers in a range, quantities with units read as
parameter files read them) and the JSON output. Files are written by :mod:`fabkit.bundle.writer` only.

Light on purpose: `fabkit check` imports this module, so it imports neither numpy nor any command
group's library.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
from collections.abc import Callable
from typing import Any

from fabkit.bundle.writer import refuse_writes

#: exit codes: 0 success; 1 design-rule errors, requirements that cannot be met, an unreachable
#: target, a solve that did not converge; 2 invalid input or usage (nothing written); 3 an output
#: that cannot be written; 4 an output that could not be generated; 130 interrupted
EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_OUTPUT, EXIT_BUILD, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 130
#: the largest magnitude a coordinate, a length or an angle on the command line may have
FINITE_LIMIT = 1e7


class Parser(argparse.ArgumentParser):
    """argparse with fabkit's error line; its exit code is 2 (invalid input) as argparse's own."""

    def error(self, message: str):  # argparse exits 2 as well
        self.print_usage(sys.stderr)
        print(f"fabkit: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_INPUT)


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
        refuse_writes()  # should the code it lands in swallow the KeyboardInterrupt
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


def fail(message: str, code: int) -> int:
    """Say ``message`` on stderr as fabkit's error line; return ``code``."""
    print(f"fabkit: error: {message}", file=sys.stderr)
    return code


def emit(data: dict[str, Any]) -> None:
    """``data`` as indented JSON on stdout: the output of the robot, reconfig and control commands."""
    sys.stdout.write(json.dumps(data, indent=2) + "\n")


def rounded(values: Any, digits: int = 6) -> Any:
    """Numbers (a scalar or an array of any shape) rounded for the JSON output, as lists."""
    import numpy as np

    return np.round(np.asarray(values, float), digits).tolist()


def _shown(limit: float) -> str:
    return f"{limit:g}".replace("e+0", "e").replace("e+", "e")


def _finite_value(text: str, limit: float) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value) or abs(value) > limit:
        raise argparse.ArgumentTypeError(f"{text} is not a finite value within +-{_shown(limit)}")
    return value


def finite(text: str) -> float:
    """Argument type: a finite number within +-:data:`FINITE_LIMIT` (a point's coordinate with
    ``nargs=3``, an angle, a length)."""
    return _finite_value(text, FINITE_LIMIT)


def point(metavar: tuple[str, str, str] = ("X", "Y", "Z")) -> dict[str, Any]:
    """The keyword arguments of ``add_argument`` for a point: three finite numbers, mm."""
    return {"type": finite, "nargs": 3, "metavar": metavar}


def numbers(limit: float = 1e6) -> Callable[[str], list[float]]:
    """Argument type: a list of finite numbers within +-``limit``, separated by commas or spaces
    (``"2,0,0,0"``)."""

    def read(text: str) -> list[float]:
        parts = text.replace(",", " ").split()
        if not parts:
            raise argparse.ArgumentTypeError(f"{text!r} is not a list of numbers")
        values = []
        for part in parts:
            try:
                values.append(_finite_value(part, limit))
            except argparse.ArgumentTypeError:
                raise argparse.ArgumentTypeError(
                    f"{text!r} is not a list of finite numbers within +-{_shown(limit)}"
                ) from None
        return values

    read.__name__ = "list of numbers"
    return read


def whole(low: int, high: int) -> Callable[[str], int]:
    """Argument type: a whole number within ``low`` and ``high``."""

    def read(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} must be within {low} and {high}")
        return value

    read.__name__ = "whole number"
    return read


def quantity(unit: str) -> Callable[[str], float]:
    """Argument type: a number in ``unit``, or a quantity with its own unit of the same dimension
    (``"4.5 cm"`` for mm), read by :func:`fabkit.params.units.parse_quantity` as a parameter file's
    value is; finite."""

    def read(text: str) -> float:
        from fabkit.params.units import UnitError, parse_quantity

        try:
            value = float(parse_quantity(text, unit))
        except UnitError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text} is not a finite number")
        return value

    read.__name__ = f"quantity in {unit}"
    return read
