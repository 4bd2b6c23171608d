"""Batch builds on Dask: many bundles at once (`fabkit build-many`)."""

from fabkit.batch.many import BuildResult, build_many, build_one

__all__ = ["BuildResult", "build_many", "build_one"]
