"""Imported last by the build's worker server (multiprocessing's forkserver), after cadquery and
the steps: it tells the build that the server can fork workers now by creating the file the build
named in ``FABKIT_SERVER_READY``. Until then a request for a worker would wait, so the build runs
its light steps itself and asks for workers once the file is there."""

import os

_path = os.environ.get("FABKIT_SERVER_READY")
if _path:
    with open(_path, "w"):
        pass
