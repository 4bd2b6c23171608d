"""Random valid link designs around the presets, for the vectorised-against-scalar tests."""

from __future__ import annotations

import numpy as np

from fabkit.errors import ParameterError
from fabkit.params import LinkDesign, design_from_dict, load_preset
from fabkit.params.document import iter_fields

_SKIP = ("materials.", "documents.", "meta.")


def _set(data: dict, dotted: str, value) -> None:
    *head, last = dotted.split(".")
    node = data
    for part in head:
        node = node.setdefault(part, {})
    node[last] = value


def random_designs(n: int, seed: int = 13, mild: float = 0.0) -> list[LinkDesign]:
    """``n`` valid designs: every number of a preset scaled by a random factor in [0.4, 1.8]
    (counts drawn around the preset's), the cone angle given either way; invalid draws redrawn.
    A fraction ``mild`` of them keeps the preset's counts and cone and scales its numbers by
    [0.97, 1.03] only, so that some designs pass every rule."""
    rng = np.random.default_rng(seed)
    bases = [load_preset("tutorial"), load_preset("chapter")]
    designs: list[LinkDesign] = []
    while len(designs) < n:
        base = bases[int(rng.integers(2))]
        if rng.random() < mild:
            data = base.model_dump(exclude_none=True)
            for dotted, _ in iter_fields():
                section, name = dotted.split(".", 1)
                value = getattr(getattr(base, section), name, None) if "." not in name else None
                if dotted.startswith(_SKIP) or not isinstance(value, float):
                    continue
                _set(data, dotted, float(value * rng.uniform(0.97, 1.03)))
            try:
                designs.append(design_from_dict(data))
            except ParameterError:
                pass
            continue
        data = base.model_dump(exclude_none=True)
        data["flaps"].pop("inclination", None)
        data["flaps"].pop("strip_curvature", None)
        for dotted, _info in iter_fields():
            if dotted.startswith(_SKIP) or dotted in ("flaps.inclination", "flaps.strip_curvature"):
                continue
            value = base
            for part in dotted.split("."):
                value = getattr(value, part)
            if value is None or isinstance(value, bool) or isinstance(value, str):
                continue
            if isinstance(value, int):
                new = int(rng.integers(max(1, value // 2), 2 * value + 2))
            else:
                new = float(value * rng.uniform(0.4, 1.8))
            _set(data, dotted, new)
        slots = int(rng.integers(1, 5))
        data["flaps"]["slots_per_turn"] = slots
        data["flaps"]["flaps_per_turn"] = slots * int(rng.integers(max(1, 3 // slots + 1), 30 // slots + 1))
        if rng.random() < 0.5:
            data["flaps"]["inclination"] = float(rng.uniform(0.5, 30.0))
        else:
            data["flaps"]["strip_curvature"] = float(rng.uniform(3.0, 180.0))
        req = data["requirements"]
        req["length_min"], req["length_max"] = sorted((req["length_min"], req["length_max"]))
        try:
            designs.append(design_from_dict(data))
        except ParameterError:
            continue
    return designs
