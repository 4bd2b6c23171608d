"""Imported by the build's worker server (multiprocessing's forkserver) as it starts, never by a
build itself: the server, and so each worker it forks, ends with the build that started it."""

from fabkit.bundle.lifetime import die_with_parent

die_with_parent()
