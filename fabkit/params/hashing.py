"""A stable hash of a design's parameters, for provenance."""

from __future__ import annotations

import hashlib
import json

from fabkit.params.model import LinkDesign


def canonical_params(design: LinkDesign) -> dict:
    """The parameters that decide the outputs (everything but [meta]), as plain JSON values."""
    return design.model_dump(mode="json", exclude={"meta"})


def params_sha256(design: LinkDesign) -> str:
    text = json.dumps(canonical_params(design), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()
