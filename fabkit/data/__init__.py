"""Data files shipped with fabkit: the PrusaSlicer profiles of the rigid, flexible and
pre-assembled prints (``prusaslicer/*.ini``)."""

from __future__ import annotations

from importlib import resources

PROFILES = ("rigid", "flexible", "assembly")

__all__ = ["PROFILES", "profile_settings", "profile_text"]


def profile_text(name: str) -> str:
    """The text of a shipped PrusaSlicer profile (rigid, flexible or assembly)."""
    if name not in PROFILES:
        raise ValueError(f"unknown PrusaSlicer profile {name!r}; use one of {', '.join(PROFILES)}")
    return (resources.files("fabkit.data") / "prusaslicer" / f"{name}.ini").read_text()


def profile_settings(name: str) -> dict[str, str]:
    """A shipped profile as key -> value (text, as PrusaSlicer reads it)."""
    out = {}
    for line in profile_text(name).splitlines():
        if line.strip() and not line.startswith("#") and " = " in line:
            key, value = line.split(" = ", 1)
            out[key.strip()] = value.strip()
    return out
