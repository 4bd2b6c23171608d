"""Outputs every bundle has: the resolved parameters."""

from __future__ import annotations

from fabkit.bundle import BuildContext, Product, output
from fabkit.params.document import parameter_file


@output("parameters", "core")
def parameters(ctx: BuildContext) -> list[Product]:
    return [Product("parameters", "parameters.toml", parameter_file(ctx.design).encode())]
