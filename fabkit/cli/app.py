"""`fabkit app [ROBOT]`: the live browser app (viser) with its three pages, Reconfigure, Design
and Tendon robot (docs/app.md). It binds to 127.0.0.1 unless ``--host`` says otherwise, writes
only into its output folder (``-o``, through :mod:`fabkit.bundle.writer`) and runs until Ctrl-C:
then it stops the builds and writes the pages are running (at their next step; a bundle is either
complete or absent, and it names those it stopped), stops the server, removes what an unfinished
write had begun and exits 130.

Exit codes as `fabkit` (:mod:`fabkit.cli.common`): 2 invalid input (a bad robot, design or model
file, a port in use), 130 interrupted.
"""

from __future__ import annotations

import argparse
import errno
import os
import socket
import sys
import time
import warnings
from pathlib import Path
from typing import Any

from fabkit.cli.common import INTERRUPTS, whole
from fabkit.errors import InputError, UsageError


def check_port(host: str, port: int) -> None:
    """Refuse a port that cannot be bound (viser itself would quietly take the next free one, and
    the printed URL would not be the one asked for). The probe binds as the server will: asyncio's
    server (viser's) sets SO_REUSEADDR on POSIX, so a port whose only sockets are connections in
    TIME_WAIT (a browser tab's, for 60 s after a Ctrl-C) is free for it, and one that something
    listens on is refused all the same."""
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as exc:
        raise UsageError(f"--host: {host!r} is not an address of this machine ({exc.strerror})") from None
    family, kind, proto, _, address = infos[0]
    with socket.socket(family, kind, proto) as probe:
        if os.name == "posix":  # as asyncio's create_server (on Windows it would mean "share")
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(address)
        except OSError as exc:
            if exc.errno == errno.EADDRINUSE:
                raise UsageError(f"--port: {port} on {host} is in use; choose another with --port") from None
            raise UsageError(f"--host/--port: cannot listen on {host}:{port} ({exc.strerror})") from None


def _shown(path: str) -> str:
    """``path`` as the user named it: relative to the working folder when it is inside it."""
    relative = os.path.relpath(path)
    return path if relative.startswith("..") else relative


def cmd_app(args: argparse.Namespace) -> int:
    from fabkit.app.design import DesignState
    from fabkit.app.reconfigure import ReconfigureState
    from fabkit.app.server import AppConfig, serve
    from fabkit.app.tendon import TendonState
    from fabkit.bundle.writer import remove_partials, stop_writing

    if args.model is not None and args.continuum is not None:
        raise UsageError(
            "--continuum: a model folder brings the robot it was trained on; give --model or --continuum"
        )
    check_port(args.host, args.port)
    config = AppConfig(
        robot=args.robot,
        output=Path(args.output),
        design=args.design,
        preset=args.preset,
        continuum=args.continuum,
        model=args.model,
    )
    # bad input is refused here, before the server starts (exit 2), not in every page
    ReconfigureState.open(config.robot)
    DesignState.open(config.design, config.preset)
    try:
        TendonState.open(config.continuum, config.model)
    except InputError as exc:
        if config.model is None:
            raise
        raise UsageError([f"--model: {m}" for m in exc.messages]) from None

    def cleanup() -> None:
        # a page's build (a callback thread of the server) ends at its next step and writes
        # nothing from now on: a bundle is either complete (done before the Ctrl-C) or absent
        stopped = stop_writing()
        # a page's thread still ending (its build's last status, a preview) may update its page
        # after this: nothing reaches a browser any more, which viser would warn of on stderr
        warnings.filterwarnings("ignore", r"Queued a \w+ on a closed connection", UserWarning)
        server.stop()
        for target in list(config.targets):
            remove_partials(target)
        for what in stopped:
            print(f"fabkit app: stopped before it was written: {_shown(what)}", file=sys.stderr)

    def ready(url: str) -> None:
        print(f"fabkit app: {url} (Ctrl-C stops it)", flush=True)

    server, _ = serve(config, args.host, args.port, ready)
    INTERRUPTS.cleanups.append(cleanup)
    while True:
        time.sleep(3600)


def add_app_commands(sub: Any) -> None:
    """Register `fabkit app` on the top-level subparsers."""
    p = sub.add_parser("app", help="the live browser app: reconfigure, design, tendon robot")
    p.add_argument("robot", nargs="?", help="robot file (TOML); default: the chapter's robot")
    p.add_argument("--port", type=whole(1, 65535), default=8080, help="port to serve on (default 8080)")
    p.add_argument(
        "--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)"
    )
    p.add_argument("-o", "--output", default="output/app", help="the folder the app writes to")
    p.add_argument("--design", help="link parameter file of the Design page (default: --preset)")
    p.add_argument("--preset", default="tutorial", help="link preset of the Design page (default tutorial)")
    p.add_argument("--continuum", help="continuum robot parameter file (default: chapter-continuum)")
    p.add_argument(
        "--model",
        help="trained model folder (fabkit control train -o FOLDER) for the tendon robot's target; "
        "its robot is the one it was trained on",
    )
    p.set_defaults(func=cmd_app)
