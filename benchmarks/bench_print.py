"""`fabkit build --only print` for the tutorial preset, with the time split between importing
cadquery, modelling (OCCT booleans), and tessellation plus export. In one process, then the whole
command as a fresh process for comparison.

Run: python benchmarks/bench_print.py
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> None:
    t0 = time.perf_counter()
    import cadquery  # noqa: F401

    t1 = time.perf_counter()
    from fabkit.derived import derive
    from fabkit.exporters import export
    from fabkit.generators.mesh import mesh_of
    from fabkit.generators.parts import printable_parts, spine_assembly
    from fabkit.generators.prints import bodies_project, part_project
    from fabkit.generators.solids import SolidModel
    from fabkit.params import load_preset

    design = load_preset("tutorial")
    derived = derive(design)
    t2 = time.perf_counter()
    parts = printable_parts(design, derived)
    assembly = spine_assembly(design)
    t3 = time.perf_counter()
    materials = {"rigid": "PETG", "flexible": "TPU"}
    for p in parts:
        m = mesh_of(p.solid)
        export(SolidModel.solid(p.name, p.solid), "step")
        export(m, "stl")
        export(part_project(p.name, p.material, m, materials, {}), "3mf")
    bodies = [(b.name, b.material, mesh_of(b.solid)) for b in assembly.bodies]
    export(bodies_project(bodies, [(b[0], 0.0, 0.0) for b in bodies], materials, {}), "3mf")
    export(SolidModel.of_parts(assembly.name, assembly.bodies), "step")
    t4 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        subprocess.run(
            [
                sys.executable,
                "-m",
                "fabkit",
                "build",
                "--preset",
                "tutorial",
                "-o",
                str(Path(tmp) / "b"),
                "--only",
                "print",
                "-q",
            ],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        whole = time.perf_counter() - start
    print(f"import cadquery (OCCT)          {t1 - t0:7.2f} s")
    print(f"modelling (parts + assembly)     {t3 - t2:7.2f} s")
    print(f"tessellation + STEP/3MF/STL      {t4 - t3:7.2f} s")
    print(f"fabkit build --only print        {whole:7.2f} s (fresh process, whole command)")
    print(f"ratio build / cadquery import    {whole / (t1 - t0):7.2f}")


if __name__ == "__main__":
    main()
