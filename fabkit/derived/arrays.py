"""Many designs at once: :class:`DesignArrays` has the attribute paths of a
:class:`~fabkit.params.model.LinkDesign` (``designs.flaps.diameter``), each a float64 array.

:func:`fabkit.derived.derive` and every design rule evaluate on it with numpy, the same code that
evaluates one design (a :class:`LinkDesign` is turned into a view of shape ``()``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from pydantic import BaseModel

from fabkit.params.model import LinkDesign

#: sections that carry no number a formula reads
_SKIP = ("meta", "materials", "documents")


class _Section:
    """One section's fields as attributes (arrays, or the base design's strings)."""

    def __init__(self, values: dict[str, Any]) -> None:
        self.__dict__.update(values)

    def __repr__(self) -> str:
        return f"_Section({', '.join(self.__dict__)})"


def numeric_fields(base: LinkDesign | None = None) -> list[str]:
    """The dotted names of every number a formula may read (``flaps.turns``, ...)."""
    base = base or LinkDesign()
    names = []
    for section in type(base).model_fields:
        if section in _SKIP:
            continue
        model = getattr(base, section)
        for name in type(model).model_fields:
            value = getattr(model, name)
            if value is None or (isinstance(value, int | float) and not isinstance(value, bool)):
                names.append(f"{section}.{name}")
    return names


class DesignArrays:
    """A batch of designs as arrays, broadcast to one ``shape``.

    Parameters
    ----------
    columns : mapping of dotted name to array_like
        The parameters that vary (``{"flaps.turns": [16, 20, 24]}``); any shape that broadcasts.
        An optional parameter that is not set (``flaps.inclination``) is NaN.
    base : LinkDesign, optional
        The values of every parameter not in ``columns`` (default: the model's defaults).
    """

    def __init__(self, columns: Mapping[str, Any] | None = None, base: LinkDesign | None = None) -> None:
        columns = dict(columns or {})
        self.base = base or LinkDesign()
        known = set(numeric_fields(self.base))
        unknown = sorted(set(columns) - known)
        if unknown:
            raise KeyError(f"not a numeric parameter: {', '.join(unknown)}")
        arrays = {k: np.asarray(v, dtype=float) for k, v in columns.items()}
        self.shape: tuple[int, ...] = np.broadcast_shapes(*(a.shape for a in arrays.values()))
        for section in type(self.base).model_fields:
            if section in _SKIP:
                continue
            model = getattr(self.base, section)
            values: dict[str, Any] = {}
            for name in type(model).model_fields:
                dotted = f"{section}.{name}"
                if dotted in arrays:
                    values[name] = arrays[dotted]
                elif dotted in known:
                    value = getattr(model, name)
                    values[name] = np.asarray(np.nan if value is None else value, dtype=float)
                else:
                    values[name] = getattr(model, name)
            setattr(self, section, _Section(values))

    def __getattr__(self, name: str) -> Any:  # the sections, set in __init__ (for type checkers)
        raise AttributeError(name)

    @classmethod
    def of(cls, design: LinkDesign) -> DesignArrays:
        """One design as a view of shape ``()``."""
        return cls({}, base=design)

    @classmethod
    def from_designs(cls, designs: Sequence[LinkDesign]) -> DesignArrays:
        """Designs as a batch of shape ``(len(designs),)``; non-numeric fields (the vacuum end,
        materials) are the first design's."""
        if not designs:
            raise ValueError("no designs")
        names = numeric_fields(designs[0])
        columns = {k: np.array([_get(d, k) for d in designs], dtype=float) for k in names}
        return cls(columns, base=designs[0])

    def column(self, dotted: str) -> np.ndarray:
        """One parameter broadcast to :attr:`shape` (float64)."""
        section, name = dotted.split(".", 1)
        return np.broadcast_to(getattr(getattr(self, section), name), self.shape)

    def columns(self) -> dict[str, np.ndarray]:
        """Every numeric parameter by dotted name, broadcast to :attr:`shape`."""
        return {k: self.column(k) for k in numeric_fields(self.base)}

    def within_bounds(self) -> np.ndarray:
        """Where every parameter lies within its field's bounds (what validation would refuse
        otherwise), and every count is a whole number; bool array of :attr:`shape`."""
        import operator

        from fabkit.params.model import field_metadata

        ops = {"gt": operator.gt, "ge": operator.ge, "lt": operator.lt, "le": operator.le}
        ok = np.ones(self.shape, dtype=bool)
        for dotted in numeric_fields(self.base):
            section, name = dotted.split(".", 1)
            info = type(getattr(self.base, section)).model_fields[name]
            col = self.column(dotted)
            present = ~np.isnan(col)
            for meta in field_metadata(info)[1:]:
                for attr, op in ops.items():
                    bound = getattr(meta, attr, None)
                    if bound is not None:
                        with np.errstate(invalid="ignore"):
                            ok &= ~present | op(col, bound)
            if info.annotation is int:
                ok &= ~present | (col == np.round(col))
        return ok

    def __len__(self) -> int:
        return int(np.prod(self.shape))

    def design(self, index: int | tuple[int, ...], overrides: Mapping[str, Any] | None = None) -> LinkDesign:
        """The design at ``index`` as a validated :class:`LinkDesign` (integers rounded), with
        ``overrides`` (dotted name -> value) applied before validation."""
        from fabkit.params.load import design_from_dict

        data = self.base.model_dump(exclude_none=True)
        for dotted in numeric_fields(self.base):
            value = float(self.column(dotted)[index])
            section, name = dotted.split(".", 1)
            info = type(getattr(self.base, section)).model_fields[name]
            if np.isnan(value):
                data[section].pop(name, None)
                continue
            data[section][name] = int(round(value)) if info.annotation is int else value
        for dotted, value in (overrides or {}).items():
            section, name = dotted.split(".", 1)
            data[section][name] = value
        flaps = data["flaps"]
        if "inclination" in flaps and "strip_curvature" in flaps:
            flaps.pop("strip_curvature")
        return design_from_dict(data)


def _get(design: BaseModel, dotted: str) -> float:
    value: Any = design
    for part in dotted.split("."):
        value = getattr(value, part)
    return np.nan if value is None else float(value)
