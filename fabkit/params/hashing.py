"""A stable hash of a design's parameters, for provenance."""

from __future__ import annotations

import hashlib
import json

from pydantic import BaseModel


def canonical_params(design: BaseModel) -> dict:
    """The parameters that decide the outputs (everything but [meta]), as plain JSON values: of a
    design of any kind (a link, a continuum robot)."""
    return design.model_dump(mode="json", exclude={"meta"})


def params_sha256(design: BaseModel) -> str:
    text = json.dumps(canonical_params(design), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()
