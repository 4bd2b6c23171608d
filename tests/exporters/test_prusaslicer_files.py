"""3MF files as PrusaSlicer reads them: lib3mf (strict) for the core and the project metadata,
PrusaSlicer's own CLI where it is installed (object count, parts, height, extruders used)."""

from __future__ import annotations

import io
import math
import zipfile

import lib3mf
import pytest
from lxml import etree

from fabkit.derived import derive
from fabkit.exporters import export
from fabkit.exporters.threemf import PRUSA_MODEL_CONFIG
from fabkit.generators.prints import spine_assembly_project
from fabkit.params.load import load_preset
from fabkit.slicing import info, slice_3mf
from tests.slicer import needs_slicer


@pytest.fixture(scope="module")
def assembly_file():
    from fabkit.generators.parts import spine_assembly

    design = load_preset("tutorial")
    assembly = spine_assembly(design)
    materials = {"rigid": "PETG", "flexible": "TPU 95A"}
    data = export(spine_assembly_project(assembly, materials, {"title": "spine assembly"}), "3mf")
    return design, assembly, data


def read_strict(data: bytes, tmp_path):
    path = tmp_path / "model.3mf"
    path.write_bytes(data)
    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    reader = model.QueryReader("3mf")
    reader.SetStrictModeActive(True)
    reader.ReadFromFile(str(path))
    assert reader.GetWarningCount() == 0
    return model


def test_assembly_is_one_object_of_parts_with_extruders(assembly_file, tmp_path):
    design, assembly, data = assembly_file
    model = read_strict(data, tmp_path)
    objects = model.GetMeshObjects()
    meshes = []
    while objects.MoveNext():
        meshes.append(objects.GetCurrentMeshObject())
    assert len(meshes) == 1 and meshes[0].IsManifoldAndOriented()
    items = model.GetBuildItems()
    assert items.Count() == 1
    # per-triangle materials: both base materials are used
    group_iter = model.GetBaseMaterialGroups()
    assert group_iter.MoveNext()
    group = group_iter.GetCurrentBaseMaterialGroup()
    names = {meshes[0].GetTriangleProperties(i).PropertyIDs[0] for i in (0, meshes[0].GetTriangleCount() - 1)}
    assert {group.GetName(p) for p in names} == {"PETG", "TPU 95A"}
    # PrusaSlicer's project metadata: one volume per body, rigid on 1, flexible on 2
    config = etree.fromstring(zipfile.ZipFile(io.BytesIO(data)).read(PRUSA_MODEL_CONFIG))
    volumes = config.findall("object/volume")
    assert len(config.findall("object")) == 1 and len(volumes) == len(assembly.bodies)
    extruder = {
        v.find("metadata[@key='name']").get("value"): v.find("metadata[@key='extruder']").get("value")
        for v in volumes
    }
    s = design.spine
    assert sum(e == "1" for e in extruder.values()) == s.segment_count + 2
    assert sum(e == "2" for e in extruder.values()) == (s.segment_count + 1) * s.ligaments_per_gap
    # the triangle ranges tile the mesh without gaps
    ranges = [(int(v.get("firstid")), int(v.get("lastid"))) for v in volumes]
    assert ranges[0][0] == 0 and ranges[-1][1] == meshes[0].GetTriangleCount() - 1
    assert all(b[0] == a[1] + 1 for a, b in zip(ranges, ranges[1:], strict=False))
    model_xml = zipfile.ZipFile(io.BytesIO(data)).read("3D/3dmodel.model").decode()
    assert 'name="slic3rpe:Version3mf"' in model_xml


@needs_slicer
def test_prusaslicer_loads_the_assembly_as_one_object_at_full_height(assembly_file):
    design, assembly, data = assembly_file
    objects = info(data)
    expected_height = derive(design).spine_length_neutral_mm
    assert len(objects) == 1
    assert int(objects[0]["number_of_parts"]) == len(assembly.bodies)
    assert float(objects[0]["size_z"]) == pytest.approx(expected_height, abs=0.5)


@pytest.fixture(scope="module")
def sliced_assembly(assembly_file):
    return slice_3mf(assembly_file[2], "assembly")


@needs_slicer
def test_prusaslicer_slices_the_assembly_with_two_filaments(assembly_file, sliced_assembly):
    design, _, data = assembly_file
    result = sliced_assembly
    height = derive(design).spine_length_neutral_mm
    assert result.extruders_used == (1, 2)
    assert result.top_z_mm == pytest.approx(height, abs=0.3)
    # the object's layers, plus the support's own layers under each disc (the 3MF turns the
    # support on for the standing pre-assembled spine: every disc overhangs its gap)
    assert result.layers >= height / 0.2 - 2
    assert all(v > 0 for v in result.filament_mm3)
    assert not math.isnan(result.time_s) and result.time_s > 0


@needs_slicer
def test_the_standing_spine_support_agrees_with_prusaslicer(assembly_file, sliced_assembly):
    """The 3MF turns support on for the standing spine: PrusaSlicer's extra filament against the
    same object with it off is fabkit's estimate of the support (within 25 %: the slicer adds
    interface layers and a margin, and fills the rest sparsely)."""
    import dataclasses

    from fabkit.generators.parts import assembly_meshes
    from fabkit.generators.print_report import assembly_support
    from fabkit.generators.prints import PrintProject, assembly_object

    _, assembly, _ = assembly_file
    off = dataclasses.replace(assembly_object(assembly), settings=(("support_material", "0"),))
    data = export(
        PrintProject.of([off], {"rigid": "PETG", "flexible": "TPU 95A"}, {"title": "no support"}), "3mf"
    )
    without = slice_3mf(data, "assembly")
    extra = sum(sliced_assembly.filament_mm3) - sum(without.filament_mm3)
    estimate = assembly_support(assembly, assembly_meshes(assembly)).volume_mm3
    assert extra == pytest.approx(estimate, rel=0.25)
