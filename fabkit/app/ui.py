"""What the pages share: the coloured status boxes the browser tests read, the words of a failure,
and the guard that keeps a failing callback from stopping the server."""

from __future__ import annotations

import html
import sys
import traceback
from collections.abc import Callable
from typing import Any

from fabkit.errors import FabkitError, InputError, Interrupted


def message_of(exc: BaseException) -> str:
    """The words a page shows for a failure: fabkit's own message, or the bug's type and text."""
    if isinstance(exc, InputError):
        return "; ".join(exc.messages)
    if isinstance(exc, FabkitError):
        return str(exc)
    return f"internal error ({type(exc).__name__}: {exc}); the app goes on"


def status_html(ok: bool | None, text: str, testid: str) -> str:
    """A coloured box with ``text`` (green ok, red not ok, grey neutral), its ``data-testid`` and
    ``data-colour`` for the browser tests."""
    colour, word = {True: ("#2e9e44", "green"), False: ("#c82828", "red"), None: ("#666666", "grey")}[ok]
    return (
        f'<div data-testid="{testid}" data-colour="{word}" style="background:{colour};color:white;'
        f'padding:6px 8px;border-radius:4px;font-size:0.85em">{html.escape(text)}</div>'
    )


def guarded(status: Callable[[str], None]) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """A GUI callback that never stops the server: a failure is shown by ``status``."""

    def wrap(fn: Callable[..., None]) -> Callable[..., None]:
        def run(*args: Any) -> None:
            try:
                fn(*args)
            except Exception as exc:
                if isinstance(exc, Interrupted):  # Ctrl-C: the server is stopping; nothing to show
                    return
                if not isinstance(exc, FabkitError):
                    traceback.print_exc(file=sys.stderr)
                status(message_of(exc))

        return run

    return wrap
