"""Property tests: junk in, a clear validation error out; never a traceback, never a file."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fabkit.checks.report import check_design
from fabkit.cli import main
from fabkit.params import LinkDesign, ParameterError, design_from_dict

SECTIONS = {name: list(info.annotation.model_fields) for name, info in LinkDesign.model_fields.items()}

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**12), 10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["4.5 cm", "0.8 bar", "12 deg", "3 kg", "nan mm", "1e400 mm", "-0 in", ""]),
    st.lists(st.integers(), max_size=3),
)
sections = st.sampled_from(sorted(SECTIONS) + ["bogus"])


@st.composite
def designs(draw):
    data = {}
    for section in draw(st.lists(sections, max_size=4, unique=True)):
        keys = SECTIONS.get(section, []) + ["diamter", "x"]
        table = {k: draw(scalars) for k in draw(st.lists(st.sampled_from(keys), max_size=5, unique=True))}
        data[section] = table if draw(st.integers(0, 9)) else draw(scalars)
    return data


@settings(max_examples=400, deadline=None)
@given(designs())
def test_junk_dicts_give_a_design_or_a_parameter_error(data):
    try:
        design = design_from_dict(data)
    except ParameterError as exc:
        assert exc.messages and all(isinstance(m, str) and m for m in exc.messages)
        return
    report = check_design(design)  # a valid design never makes a rule raise
    for f in report.findings:
        assert f.value is None or math.isfinite(f.value)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(max_size=300))
def test_junk_files_exit_cleanly(tmp_path_factory, text):
    folder = tmp_path_factory.mktemp("junk")
    path = folder / "junk.toml"
    path.write_text(text, "utf-8")
    out = folder / "bundle"
    try:
        code = main(["build", str(path), "-o", str(out), "-q", "--only", "core"])
    except SystemExit as exc:  # pragma: no cover - argparse
        code = exc.code
    assert code in (0, 1, 2)
    if code != 0:
        assert not out.exists()
