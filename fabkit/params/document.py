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
from fabkit.params.model import design_name as design_name  # its old home (fabkit new)
from fabkit.params.units import unit_names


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


_HEADERS = {
    "link": (
        "fabkit link design '{name}'. Lengths in mm, angles in degrees, pressure in kPa, force in N, "
        "density in g/cm3;",
        'a value may also be written with its unit, e.g. "4.5 cm" or "0.8 bar". Check with: fabkit '
        "check FILE",
        ("name", "description"),
    ),
    "continuum": (
        "fabkit continuum design '{name}'. Lengths in mm, angles in degrees, forces in N, moduli in "
        "MPa, densities in g/cm3;",
        'a value may also be written with its unit, e.g. "4.5 cm" or "26 MPa". Check with: fabkit '
        "control check FILE",
        ("name", "description", "kind"),
    ),
}
"""By kind of design: the file's two header lines and the keys of its [meta] section (a link file
leaves out ``kind``, "link" by default)."""


def parameter_file(design: BaseModel) -> str:
    """A complete, commented parameter file for ``design`` (a link or a continuum robot) that
    :func:`fabkit.params.load.load_design` reads back to the same design, ``[meta]`` included
    (``[meta.provenance]`` too); each value is preceded by its description, unit and bounds, and
    its source from ``[meta.provenance]``."""
    meta_of: Meta = getattr(design, "meta")  # noqa: B009  (every design model has [meta])
    first, second, meta_keys = _HEADERS[meta_of.kind]
    doc = tomlkit.document()
    doc.add(tomlkit.comment(first.format(name=meta_of.name)))
    doc.add(tomlkit.comment(second))
    meta = tomlkit.table()
    for key in meta_keys:
        meta.add(tomlkit.comment(field_help(Meta.model_fields[key])))
        meta.add(key, getattr(meta_of, key))
    provenance = meta_of.provenance
    if provenance:  # as data, so that the file reads back to the same [meta] (the comments are for people)
        table = tomlkit.table()
        table.add(tomlkit.comment(field_help(Meta.model_fields["provenance"])))
        for dotted, where in provenance.items():
            table.add(dotted, where)
        meta.add("provenance", table)
    doc.add("meta", meta)
    for name in type(design).model_fields:
        if name == "meta":
            continue
        section = tomlkit.table()
        section.add(tomlkit.comment(" ".join((type(getattr(design, name)).__doc__ or "").split())))
        if name in provenance:
            section.add(tomlkit.comment(f"source: {provenance[name]}"))
        _add_section(section, getattr(design, name), provenance, f"{name}.")
        doc.add(tomlkit.nl())
        doc.add(name, section)
    return tomlkit.dumps(doc)


# pydantic writes the bounds of a field whose validator wraps it under its own names; JSON Schema
# (and every editor and validator) knows only these
_JSON_SCHEMA_BOUNDS = {"gt": "exclusiveMinimum", "ge": "minimum", "lt": "exclusiveMaximum", "le": "maximum"}


def _quantity_pattern(unit: str, signed: bool, integer: bool) -> str:
    """A string with a number (a whole one for a count) and, optionally, one of the units ``unit``
    may be written in; no minus sign where the bounds refuse negative values."""
    units = "|".join(re.escape(u) for u in sorted(unit_names(unit), key=len, reverse=True))
    sign = "[-+]?" if signed else "[+]?"
    number = "[0-9]+" if integer else r"(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"
    return rf"^\s*{sign}{number}\s*(?:{units})?\s*$"


def _standard_keywords(node: Any) -> None:
    """Rename pydantic's bounds to JSON Schema's, and let every quantity (a number or integer with
    a unit) also be written as a string with its unit."""
    if isinstance(node, list):
        for value in node:
            _standard_keywords(value)
        return
    if not isinstance(node, dict):
        return
    for ours, standard in _JSON_SCHEMA_BOUNDS.items():
        if ours in node:
            node[standard] = node.pop(ours)
    if node.get("type") in ("number", "integer") and "unit" in node:
        unit = node["unit"]
        number = {k: v for k, v in node.items() if k not in ("title", "description", "default")}
        keep = {k: node[k] for k in ("title", "description", "default", "unit") if k in node}
        lower = number.get("minimum", number.get("exclusiveMinimum"))
        integer = node["type"] == "integer"
        example = ("29" if integer else "1.5") + (f" {unit}" if unit != "1" else "")
        node.clear()
        node.update(keep)
        node["anyOf"] = [
            number,
            {
                "type": "string",
                "pattern": _quantity_pattern(unit, lower is None or lower < 0, integer),
                "description": f"a number with a unit, e.g. '{example}'",
            },
        ]
        return
    for value in node.values():
        _standard_keywords(value)


def json_schema(kind: str = "link") -> dict:
    """JSON schema (draft 2020-12) of a parameter file of ``kind`` ("link", "continuum"), in
    standard keywords only (``minimum``, ``exclusiveMinimum``, ``maximum``, ``exclusiveMaximum``,
    ``enum``); a quantity accepts a number or a string with one of its units. Rules between fields
    (one of two cone angles, ordered lengths) are the validator's and the design rules' business,
    not the schema's."""
    from fabkit.params.load import MODELS

    schema = MODELS[kind].model_json_schema()
    _standard_keywords(schema)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = f"fabkit {kind} design"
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
