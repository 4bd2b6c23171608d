"""Data files shipped with fabkit (PrusaSlicer profiles)."""
