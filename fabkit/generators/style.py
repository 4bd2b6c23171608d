"""Colours of the printed materials, in one place for the pictures and the 3MF files."""

MATERIAL_RGBA = {"rigid": (30, 110, 200, 255), "flexible": (240, 140, 20, 255)}
MATERIAL_HEX = {kind: "#{:02x}{:02x}{:02x}".format(*rgba[:3]) for kind, rgba in MATERIAL_RGBA.items()}
LAYER_GREY = "#9aa4ad"
MEMBRANE = "#3c3c3c"
