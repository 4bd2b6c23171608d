"""fabkit's own errors, under one base class.

Every exception class fabkit defines derives from :class:`FabkitError` (tests/test_errors.py finds
them all); where callers expect a builtin, it derives from that too (``class UnitError(InputError,
ValueError)``, as ezdxf's errors do). Only these map to the command line's exit codes, each class
carrying its own (``exit_code``: 1 a requirement or rule not met, 2 invalid input, 3 output not
writable, 4 an output could not be generated); anything else that escapes, a bare ``ValueError`` or
``OSError`` included, is a bug and shows as one.
"""

from __future__ import annotations


class FabkitError(Exception):
    """Base of every error fabkit raises on purpose."""

    exit_code = 1
    """The command line's exit code for this error."""


class InputError(FabkitError):
    """Input that cannot be used: a parameter file, a robot file, a command-line value (exit 2)."""

    exit_code = 2

    def __init__(self, messages: list[str] | str, source: str = "") -> None:
        self.messages = [messages] if isinstance(messages, str) else list(messages)
        self.source = source
        super().__init__("; ".join(self.messages))


class UsageError(InputError):
    """A command line that cannot be carried out as given (exit 2)."""


class ParameterError(InputError):
    """A parameter file that cannot be turned into a valid design."""


class BundleError(FabkitError):
    """An output cannot be written where it was asked to go (exit 3)."""

    exit_code = 3


class BuildError(FabkitError):
    """An output could not be generated for this design (exit 4)."""

    exit_code = 4


class PartialBuildError(BuildError):
    """A forced build (``--force``) wrote every output it could make but not all (exit 4);
    ``written`` holds the files written, ``not-built.json`` in the bundle names the others."""

    def __init__(self, message: str, written: list) -> None:
        super().__init__(message)
        self.written = written


class Interrupted(FabkitError):
    """The process is stopping (Ctrl-C): a build or write still running in another thread (a page of
    `fabkit app`) ends at its next step and writes nothing (exit 130, as the interrupt)."""

    exit_code = 130
