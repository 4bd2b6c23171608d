"""From requirements to a design (`fabkit size`), design-space sweeps (`fabkit sweep`) and batch
builds (`fabkit build-many`), all on the vectorised model of :mod:`fabkit.checks.batch`."""

from fabkit.sizing.solve import Infeasible, Request, Solution, size

__all__ = ["Infeasible", "Request", "Solution", "size"]
