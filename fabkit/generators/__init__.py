"""Generators: a design and its derived quantities in, neutral artefacts out (drawings, solids,
meshes, scenes, documents, tables); nothing here writes a file or produces bytes."""
