"""Exporters: one artefact in, bytes out. Heavy libraries are imported inside each exporter."""
