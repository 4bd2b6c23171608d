"""The bundle: the build's steps (:mod:`~fabkit.bundle.steps`, a graph of named steps), the runner
that runs them side by side (:mod:`~fabkit.bundle.run`) and the one atomic writer
(:mod:`~fabkit.bundle.writer`).

The runner and the steps (which import the generators) are loaded on first use of ``build``,
``make_products``, ``make_artefacts`` or ``STEPS``, so that the writer alone (``fabkit check -o
FILE`` writes through it) costs no more than itself.
"""

from typing import Any

from fabkit.bundle.graph import GROUPS, Step, plan, step
from fabkit.bundle.writer import MANIFEST_SCHEMA, Product, Provenance, is_bundle, write_bundle
from fabkit.errors import BuildError, BundleError

__all__ = [
    "GROUPS",
    "MANIFEST_SCHEMA",
    "STEPS",
    "BuildError",
    "BundleError",
    "Product",
    "Provenance",
    "Step",
    "build",
    "is_bundle",
    "make_artefacts",
    "make_products",
    "plan",
    "step",
    "write_bundle",
]


def __getattr__(name: str) -> Any:
    if name in ("build", "make_artefacts", "make_products", "STEPS"):
        from fabkit.bundle import graph, run  # run declares every step

        return graph.STEPS if name == "STEPS" else getattr(run, name)
    raise AttributeError(f"module 'fabkit.bundle' has no attribute {name!r}")
