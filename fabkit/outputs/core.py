"""Outputs every bundle has: the resolved parameters."""

from __future__ import annotations

from fabkit.bundle import BuildContext, Product, output
from fabkit.params.document import parameter_file


@output("parameters", "core")
def parameters(ctx: BuildContext) -> list[Product]:
    return [Product("parameters", "parameters.toml", parameter_file(ctx.design).encode())]


@output("link-geometry", "core")
def link_geometry(ctx: BuildContext) -> list[Product]:
    from fabkit.params.robot import link_geometry_from_design

    geometry = link_geometry_from_design(ctx.design, ctx.derived)
    return [Product("link-geometry", "link-geometry.json", geometry.to_json().encode())]
