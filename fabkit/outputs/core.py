"""Outputs every bundle has: the resolved parameters."""

from __future__ import annotations

from fabkit.bundle import BuildContext, Product, output
from fabkit.params.document import parameter_file


@output("parameters", "core")
def parameters(ctx: BuildContext) -> list[Product]:
    return [Product("parameters", "parameters.toml", parameter_file(ctx.design).encode())]


@output("link-geometry", "core")
def link_geometry(ctx: BuildContext) -> list[Product]:
    from fabkit.kinematics.link import LinkGeometry

    geometry = LinkGeometry.from_design(ctx.design.meta.name, ctx.design.flaps.diameter,
                                        ctx.derived.as_dict())
    return [Product("link-geometry", "link-geometry.json", geometry.to_json().encode())]
