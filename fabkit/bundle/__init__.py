"""The bundle: the build's steps (:mod:`~fabkit.bundle.steps`, a graph of named steps), the runner
that runs them side by side (:mod:`~fabkit.bundle.run`) and the one atomic writer
(:mod:`~fabkit.bundle.writer`)."""

from fabkit.bundle.graph import GROUPS, STEPS, Step, plan, step
from fabkit.bundle.run import build, make_products
from fabkit.bundle.writer import MANIFEST_SCHEMA, Product, Provenance, is_bundle, write_bundle
from fabkit.errors import BuildError, BundleError

__all__ = ["GROUPS", "MANIFEST_SCHEMA", "STEPS", "BuildError", "BundleError", "Product",
           "Provenance", "Step", "build", "is_bundle", "make_products", "plan", "step",
           "write_bundle"]
