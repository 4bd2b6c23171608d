"""Registered build outputs: each composes a generator with an exporter and returns Products."""
