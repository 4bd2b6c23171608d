"""The parameter model as documents: a commented TOML file, the JSON schema, a Markdown reference.

All three are generated from the field declarations in :mod:`fabkit.params.model`.
"""

from __future__ import annotations

import re
import typing
from collections.abc import Iterator
from typing import Any, Literal

import tomlkit
from pydantic import BaseModel
from pydantic.fields import FieldInfo

from fabkit.params.model import LinkDesign, Meta, field_metadata, field_unit


def _unit(info: FieldInfo) -> str:
    return field_unit(info)


def _bounds(info: FieldInfo) -> str:
    words = []
    for meta in field_metadata(info)[1:]:
        for attr, sign in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
            value = getattr(meta, attr, None)
            if value is not None:
                words.append(f"{sign} {value:g}")
    return ", ".join(words)


def _submodel(info: FieldInfo) -> type[BaseModel] | None:
    ann = info.annotation
    return ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None


def iter_fields(model: type[BaseModel] = LinkDesign, prefix: str = "") -> Iterator[tuple[str, FieldInfo]]:
    """Every leaf field as (dotted name, info), sections in declaration order."""
    for name, info in model.model_fields.items():
        sub = _submodel(info)
        if sub is Meta:
            continue
        if sub is not None:
            yield from iter_fields(sub, f"{prefix}{name}.")
        else:
            yield f"{prefix}{name}", info


def choices(info: FieldInfo) -> tuple[Any, ...]:
    """The values an enum (``Literal``) field accepts; empty for any other field."""
    if typing.get_origin(info.annotation) is Literal:
        return typing.get_args(info.annotation)
    return ()


def field_help(info: FieldInfo) -> str:
    """``description [unit; bounds]`` (or ``[one of "a", "b"]``), as in `fabkit new` comments."""
    unit, bounds = _unit(info), _bounds(info)
    options = choices(info)
    if options:
        bounds = "one of " + ", ".join(f'"{c}"' for c in options)
    tail = "; ".join(x for x in (unit if unit not in ("", "1") else "", bounds) if x)
    text = " ".join((info.description or "").split())
    return f"{text} [{tail}]" if tail else text


def _add_section(table: Any, model: BaseModel, provenance: dict[str, str], prefix: str) -> None:
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        dotted = f"{prefix}{name}"
        if isinstance(value, BaseModel):
            sub = tomlkit.table()
            doc = " ".join((info.description or type(value).__doc__ or "").split())
            if doc:
                sub.add(tomlkit.comment(doc))
            if dotted in provenance:
                sub.add(tomlkit.comment(f"source: {provenance[dotted]}"))
            _add_section(sub, value, provenance, f"{dotted}.")
            table.add(name, sub)
            continue
        table.add(tomlkit.comment(field_help(info)))
        if dotted in provenance:
            table.add(tomlkit.comment(f"source: {provenance[dotted]}"))
        if value is None:
            set_instead = [
                other
                for other, other_info in type(model).model_fields.items()
                if other != name
                and getattr(model, other) is not None
                and type(None) in typing.get_args(other_info.annotation)
            ]
            if set_instead:
                given = " and ".join(set_instead)
                table.add(
                    tomlkit.comment(
                        f"{name} = (derived from {given}, which is set in this section; to give "
                        f"{name} instead, also delete {given}: only one of them may be set)"
                    )
                )
            else:
                table.add(tomlkit.comment(f"{name} = (derived; give a value to set it)"))
        else:
            table.add(name, value)


def design_name(stem: str, fallback: str = "custom") -> str:
    """A design name (``meta.name``'s pattern, at most 80 characters) made from a file's stem:
    ``"my link (v2)"`` -> ``"my-link-v2"``; ``fallback`` when nothing usable is left."""
    name = re.sub(r"[^A-Za-z0-9_.-]+", "-", stem).strip("-._")[:80].rstrip("-._")
    return name or fallback


def parameter_file(design: LinkDesign) -> str:
    """A complete, commented parameter file for ``design``."""
    doc = tomlkit.document()
    doc.add(
        tomlkit.comment(
            f"fabkit link design '{design.meta.name}'. Lengths in mm, angles in "
            "degrees, pressure in kPa, force in N, density in g/cm3;"
        )
    )
    doc.add(
        tomlkit.comment(
            'a value may also be written with its unit, e.g. "4.5 cm" or '
            '"0.8 bar". Check with: fabkit check FILE'
        )
    )
    meta = tomlkit.table()
    for key in ("name", "description"):
        meta.add(tomlkit.comment(field_help(Meta.model_fields[key])))
        meta.add(key, getattr(design.meta, key))
    doc.add("meta", meta)
    provenance = design.meta.provenance
    for name in LinkDesign.model_fields:
        if name == "meta":
            continue
        section = tomlkit.table()
        section.add(tomlkit.comment(" ".join((type(getattr(design, name)).__doc__ or "").split())))
        _add_section(section, getattr(design, name), provenance, f"{name}.")
        doc.add(tomlkit.nl())
        doc.add(name, section)
    return tomlkit.dumps(doc)


def _accept_unit_strings(node: Any) -> None:
    if isinstance(node, dict):
        if node.get("type") == "number" and "unit" in node:
            unit = node["unit"]
            number = {k: v for k, v in node.items() if k not in ("title", "description", "default")}
            keep = {k: node[k] for k in ("title", "description", "default", "unit") if k in node}
            node.clear()
            node.update(keep)
            node["anyOf"] = [
                number,
                {
                    "type": "string",
                    "pattern": r"^\s*[-+]?[0-9.eE+-]+\s*\S*\s*$",
                    "description": f"a number with a unit, e.g. '1.5 {unit}'",
                },
            ]
            return
        for value in node.values():
            _accept_unit_strings(value)
    elif isinstance(node, list):
        for value in node:
            _accept_unit_strings(value)


def json_schema() -> dict:
    """JSON schema of a parameter file; quantities accept a number or a string with a unit."""
    schema = LinkDesign.model_json_schema()
    _accept_unit_strings(schema)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "fabkit link design"
    return schema


def reference_markdown() -> str:
    """The parameter reference table for the README."""
    lines = ["| parameter | default (tutorial) | unit | bounds | meaning |", "|---|---|---|---|---|"]
    defaults = LinkDesign()
    for dotted, info in iter_fields():
        value: Any = defaults
        for part in dotted.split("."):
            value = getattr(value, part)
        unit = _unit(info)
        lines.append(
            f"| `{dotted}` | {'(derived)' if value is None else value} | "
            f"{'' if unit in ('1',) else unit} | {_bounds(info)} | "
            f"{' '.join((info.description or '').split())} |"
        )
    return "\n".join(lines) + "\n"
