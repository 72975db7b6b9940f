"""TeimOrbit parser and the typed .spf / .rdf readers on thesis figures 32-33 and on malformed input."""

from __future__ import annotations

from importlib import resources

import pytest
from telasto.terra.adams_files import import_adams_file, load_hard_soil, read_hard_soil, read_road
from telasto.terra.teim_orbit import TeimOrbitError, parse_teim_orbit


def example_text(name: str) -> str:
    return resources.files("telasto.terra").joinpath("examples", name).read_text(encoding="utf-8")


def test_figure33_hard_soil_values_in_si() -> None:
    soil = read_hard_soil(parse_teim_orbit(example_text("hard_soil.spf")))
    assert soil.stiffness_n_per_m == 200000.0
    assert soil.damping_n_s_per_m == 2000.0
    assert soil.exponent == 2.0
    assert soil.penetration_m == 0.001
    assert (soil.static_friction, soil.dynamic_friction) == (0.9, 0.7)
    assert soil.stiction_transition_velocity_m_s == 0.1
    assert soil.friction_transition_velocity_m_s == 0.5
    assert soil.stiffness_validated_length_unit == "mm"
    assert soil.comments[-1] == "would result in k = 2E+02 N/mm = 2E+05 N/m"


def test_load_hard_soil_from_disk(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "soil.spf"
    path.write_text(example_text("hard_soil.spf"), encoding="utf-8")
    assert load_hard_soil(path).stiffness_n_per_m == 200000.0


def test_figure32_flat_road() -> None:
    road = read_road(parse_teim_orbit(example_text("flat_road.rdf")))
    assert road.method == "3D"
    assert road.offset_m == (0.0, 0.0, -0.81)
    assert road.node_ids == [1, 2, 3, 4]
    assert road.nodes_m[3] == (100.0, 100.0, 0.0)
    assert road.elements == [(1, 2, 3), (2, 3, 4)]
    assert road.element_friction_scale == [1.0, 1.0]
    assert road.comments == ["ADAMS Tracked Vehicle Toolkit - Flat road"]


def test_units_block_converts_to_si() -> None:
    text = example_text("hard_soil.spf").replace("LENGTH = 'meter'", "LENGTH = 'mm'")
    text = text.replace("FORCE = 'newton'", "FORCE = 'kilo_newton'").replace("TIME = 'second'", "TIME = 'millisecond'")
    soil = read_hard_soil(parse_teim_orbit(text))
    assert soil.stiffness_n_per_m == pytest.approx(200000.0 * 1e3 / 1e-3)  # kN/mm -> N/m: x 1e6
    assert soil.damping_n_s_per_m == pytest.approx(2000.0 * 1e3 * 1e-3 / 1e-3)  # kN ms/mm -> N s/m: x 1e3
    assert soil.penetration_m == pytest.approx(1e-6)  # 0.001 mm
    assert soil.friction_transition_velocity_m_s == pytest.approx(0.5)  # mm/ms = m/s
    road_text = example_text("flat_road.rdf").replace("LENGTH = 'meter'", "LENGTH = 'mm'")
    assert read_road(parse_teim_orbit(road_text)).offset_m[2] == pytest.approx(-0.81e-3)


def test_import_returns_typed_and_raw_content() -> None:
    result = import_adams_file(example_text("flat_road.rdf"))
    assert result["file_type"] == "rdf"
    assert result["road"]["offset_m"] == (0.0, 0.0, -0.81)  # type: ignore[index]
    blocks = result["blocks"]
    assert blocks["NODES"]["tables"][0]["columns"] == ["node", "x_value", "y_value", "z_value"]  # type: ignore[index]


# The thesis figure 33 as its text extraction prints it: the damping value lost its key.
GARBLED_FIGURE_33 = """[MDI_HEADER]
FILE_TYPE = 'spf'
[UNITS]
LENGTH = 'meter'
[HARD_PARAMETERS]
STIFFNESS = 200000.0
           = 2000.0
"""


@pytest.mark.parametrize(
    ("text", "line", "reason"),
    [
        (GARBLED_FIGURE_33, 7, "has no key before '='"),
        ("[A]\nX = 1\nX = 2\n", 3, "X repeated in [A] (first on line 2)"),
        ("[A]\nX = 'open\n", 2, "unterminated quoted string"),
        ("X = 1\n", 1, "before the first [BLOCK] header"),
        ("[A]\n{ a b }\n1 2 3\n", 3, "row has 3 values but the table header on line 2 names 2 columns"),
        ("[A]\n1 2 3\n", 2, "neither a header, a key = value pair nor a row of a table"),
        ("[A]\nX =\n", 2, "a value is missing"),
        ("[A]\n{ a b\n", 2, "must end with '}'"),
        ("[A]\n[A]\n", 2, "block [A] repeated"),
    ],
)
def test_malformed_input_names_the_line(text: str, line: int, reason: str) -> None:
    with pytest.raises(TeimOrbitError) as info:
        parse_teim_orbit(text)
    assert info.value.line == line
    assert reason in str(info.value)
    assert str(info.value).startswith(f"line {line}: ")


def test_unknown_unit_names_its_line() -> None:
    text = example_text("hard_soil.spf").replace("LENGTH = 'meter'", "LENGTH = 'furlong'")
    line = text.splitlines().index("LENGTH = 'furlong'") + 1
    with pytest.raises(TeimOrbitError, match=f"^line {line}: unknown LENGTH unit 'furlong'"):
        read_hard_soil(parse_teim_orbit(text))


def test_road_counts_and_node_references_are_checked() -> None:
    wrong_count = example_text("flat_road.rdf").replace("NUMBER_OF_NODES = 4", "NUMBER_OF_NODES = 5")
    with pytest.raises(TeimOrbitError, match="NUMBER_OF_NODES = 5 but the table has 4 rows"):
        read_road(parse_teim_orbit(wrong_count))
    unknown_node = example_text("flat_road.rdf").replace("2 3 4 1.0", "2 3 9 1.0")
    with pytest.raises(TeimOrbitError, match=r"unknown nodes \[9\]"):
        read_road(parse_teim_orbit(unknown_node))


def test_missing_parameter_and_wrong_file_type() -> None:
    no_damping = "\n".join(
        line for line in example_text("hard_soil.spf").splitlines() if not line.startswith("DAMPING")
    )
    with pytest.raises(TeimOrbitError, match=r"\[HARD_PARAMETERS\] has no DAMPING"):
        read_hard_soil(parse_teim_orbit(no_damping))
    with pytest.raises(TeimOrbitError, match="FILE_TYPE 'tir' is neither"):
        import_adams_file(example_text("hard_soil.spf").replace("FILE_TYPE = 'spf'", "FILE_TYPE = 'tir'"))
    with pytest.raises(TeimOrbitError, match="not a TeimOrbit file"):
        parse_teim_orbit("$ only a comment\n\n")
