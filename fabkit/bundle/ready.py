"""Imported last by the build's worker server (multiprocessing's forkserver), after cadquery and
the steps: it tells the build that the server can fork workers now by creating the file the build
named in ``FABKIT_SERVER_READY``. Until then a request for a worker would wait, so the build runs
its light steps itself and asks for workers once the file is there.

Before that, everything the server imported is moved out of the garbage collector's sight
(``gc.freeze``, as Python's documentation advises before forking): a worker's full collections
no longer walk cadquery's and the steps' objects (about 0.15 s each), and the pages that hold
them stay shared with the server."""

import contextlib
import gc
import os

gc.freeze()
_path = os.environ.get("FABKIT_SERVER_READY")
if _path:
    # a build interrupted while its server imported has gone, and its temporary folder with it:
    # nobody waits for the file (and the server ends with the build)
    with contextlib.suppress(OSError), open(_path, "w"):
        pass
