"""Imported first by the build's worker server (multiprocessing's forkserver) as it starts, never
by a build itself: the server, and so each worker it forks, ends with the build that started it,
and a Ctrl-C (which a terminal sends to the whole process group, the server too, perhaps in the
middle of its cadquery import) is the build's to handle: the build then ends the server."""

import signal

from fabkit.bundle.lifetime import die_with_parent

# the build starts the server with SIGINT blocked (workers._blocked_for_the_new_process)
signal.signal(signal.SIGINT, signal.SIG_IGN)
signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
die_with_parent()
