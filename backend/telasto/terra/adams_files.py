"""Typed readers of Adams tracked-vehicle property files: soil property ``.spf`` and road data ``.rdf``.

Values are converted from the file's ``[UNITS]`` block to SI. Road coordinates are in the road file's
own frame (Adams: x, y on the road plane, z up), unshifted: the ``[OFFSET]`` is returned separately, in m.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict

from telasto.terra.teim_orbit import TeimBlock, TeimFile, TeimOrbitError, parse_teim_orbit

_LENGTH_M = {
    "meter": 1.0,
    "m": 1.0,
    "millimeter": 1e-3,
    "mm": 1e-3,
    "centimeter": 1e-2,
    "cm": 1e-2,
    "kilometer": 1e3,
    "km": 1e3,
    "inch": 0.0254,
    "in": 0.0254,
    "foot": 0.3048,
    "ft": 0.3048,
    "mile": 1609.344,
}
_FORCE_N = {
    "newton": 1.0,
    "n": 1.0,
    "kilo_newton": 1e3,
    "knewton": 1e3,
    "kn": 1e3,
    "millinewton": 1e-3,
    "pound_force": 4.4482216152605,
    "lbf": 4.4482216152605,
    "kilogram_force": 9.80665,
    "kg_force": 9.80665,
    "ounce_force": 0.27801385095378,
    "dyne": 1e-5,
}
_MASS_KG = {
    "kg": 1.0,
    "kilogram": 1.0,
    "gram": 1e-3,
    "g": 1e-3,
    "tonne": 1e3,
    "megagram": 1e3,
    "pound_mass": 0.45359237,
    "lbm": 0.45359237,
    "slug": 14.593902937,
    "ounce_mass": 0.028349523125,
}
_TIME_S = {
    "second": 1.0,
    "sec": 1.0,
    "s": 1.0,
    "millisecond": 1e-3,
    "ms": 1e-3,
    "minute": 60.0,
    "min": 60.0,
    "hour": 3600.0,
}
_ANGLE_RAD = {
    "radians": 1.0,
    "radian": 1.0,
    "rad": 1.0,
    "degrees": 0.017453292519943295,
    "degree": 0.017453292519943295,
    "deg": 0.017453292519943295,
}


class UnitSystem(BaseModel):
    """SI factors of a file's ``[UNITS]``: a value in file units times the factor is SI."""

    model_config = ConfigDict(frozen=True)

    length_m: float
    force_n: float
    mass_kg: float
    time_s: float
    angle_rad: float


def _unit_factor(block: TeimBlock, key: str, table: dict[str, float]) -> float:
    if key not in block.values:
        raise TeimOrbitError(block.line, f"[UNITS] has no {key}")
    name = str(block.values[key]).strip().lower()
    if name not in table:
        raise TeimOrbitError(block.value_lines[key], f"unknown {key} unit {name!r}; known: {', '.join(table)}")
    return table[name]


def read_units(parsed: TeimFile) -> UnitSystem:
    """The ``[UNITS]`` block as SI factors; TeimOrbitError naming the line of an unknown unit."""
    block = parsed.block("UNITS")
    return UnitSystem(
        length_m=_unit_factor(block, "LENGTH", _LENGTH_M),
        force_n=_unit_factor(block, "FORCE", _FORCE_N),
        mass_kg=_unit_factor(block, "MASS", _MASS_KG),
        time_s=_unit_factor(block, "TIME", _TIME_S),
        angle_rad=_unit_factor(block, "ANGLE", _ANGLE_RAD),
    )


def _number(block: TeimBlock, key: str) -> float:
    if key not in block.values:
        raise TeimOrbitError(block.line, f"[{block.name}] has no {key}")
    value = block.values[key]
    if isinstance(value, str):
        raise TeimOrbitError(block.value_lines[key], f"{key} = {value!r} is not a number")
    return float(value)


def _comments(parsed: TeimFile) -> list[str]:
    header = parsed.blocks.get("MDI_HEADER")
    comments = header.sub_blocks.get("COMMENTS") if header else None
    if comments is None:
        return []
    return [str(row[0]) for table in comments.tables for row in table.rows]


def file_type(parsed: TeimFile) -> str:
    """``FILE_TYPE`` of ``[MDI_HEADER]``, lower case (``spf``, ``rdf``, ...)."""
    header = parsed.block("MDI_HEADER")
    if "FILE_TYPE" not in header.values:
        raise TeimOrbitError(header.line, "[MDI_HEADER] has no FILE_TYPE")
    return str(header.values["FILE_TYPE"]).strip().lower()


class HardSoilProperties(BaseModel):
    """Hard-road contact parameters of an ``.spf`` file, SI (thesis figure 33; Adams IMPACT, thesis eq. 20).

    ``stiffness_n_per_m`` is converted as force/length, as the file's own comment does (k = 2E+02 N/mm =
    2E+05 N/m); with an exponent e != 1 Adams reads it as force/length^e, which differs unless length is m.
    """

    model_config = ConfigDict(frozen=True)

    stiffness_n_per_m: float
    damping_n_s_per_m: float
    exponent: float
    penetration_m: float
    static_friction: float
    dynamic_friction: float
    stiction_transition_velocity_m_s: float
    friction_transition_velocity_m_s: float
    stiffness_validated_length_unit: str | None = None
    comments: list[str] = []


def read_hard_soil(parsed: TeimFile) -> HardSoilProperties:
    """``[HARD_PARAMETERS]`` of a parsed ``.spf`` in SI."""
    units = read_units(parsed)
    block = parsed.block("HARD_PARAMETERS")
    speed = units.length_m / units.time_s
    validated = block.values.get("STIFFNESS_VALIDATED_LENGTH_UNIT")
    return HardSoilProperties(
        stiffness_n_per_m=_number(block, "STIFFNESS") * units.force_n / units.length_m,
        damping_n_s_per_m=_number(block, "DAMPING") * units.force_n * units.time_s / units.length_m,
        exponent=_number(block, "EXPONENT"),
        penetration_m=_number(block, "PENETRATION") * units.length_m,
        static_friction=_number(block, "STATIC_FRICTION"),
        dynamic_friction=_number(block, "DYNAMIC_FRICTION"),
        stiction_transition_velocity_m_s=_number(block, "STICTION_TRANSITION_VELOCITY") * speed,
        friction_transition_velocity_m_s=_number(block, "FRICTION_TRANSITION_VELOCITY") * speed,
        stiffness_validated_length_unit=None if validated is None else str(validated),
        comments=_comments(parsed),
    )


class RoadData(BaseModel):
    """A triangulated road of an ``.rdf`` file, SI: node coordinates in m, elements as node ids plus mu."""

    model_config = ConfigDict(frozen=True)

    method: str | None
    offset_m: tuple[float, float, float]
    node_ids: list[int]
    nodes_m: list[tuple[float, float, float]]
    elements: list[tuple[int, int, int]]
    element_friction_scale: list[float]
    comments: list[str] = []


def _single_table(block: TeimBlock, columns: int) -> list[list[float | int | str]]:
    if len(block.tables) != 1 or len(block.tables[0].columns) != columns:
        raise TeimOrbitError(block.line, f"[{block.name}] needs one table of {columns} columns")
    for row in block.tables[0].rows:
        if any(isinstance(value, str) for value in row):
            raise TeimOrbitError(block.tables[0].line, f"[{block.name}] table holds a non-number: {row}")
    return block.tables[0].rows


def _check_count(block: TeimBlock, key: str, count: int) -> None:
    if key in block.values and int(_number(block, key)) != count:
        raise TeimOrbitError(block.value_lines[key], f"{key} = {block.values[key]} but the table has {count} rows")


def read_road(parsed: TeimFile) -> RoadData:
    """``[NODES]``, ``[ELEMENTS]`` and ``[OFFSET]`` of a parsed ``.rdf`` in SI; checks counts and node ids."""
    units = read_units(parsed)
    nodes_block, elements_block = parsed.block("NODES"), parsed.block("ELEMENTS")
    node_rows, element_rows = _single_table(nodes_block, 4), _single_table(elements_block, 4)
    _check_count(nodes_block, "NUMBER_OF_NODES", len(node_rows))
    _check_count(elements_block, "NUMBER_OF_ELEMENTS", len(element_rows))
    node_ids = [int(row[0]) for row in node_rows]
    elements = [(int(row[0]), int(row[1]), int(row[2])) for row in element_rows]
    unknown = sorted({node for element in elements for node in element} - set(node_ids))
    if unknown:
        raise TeimOrbitError(elements_block.tables[0].line, f"elements refer to unknown nodes {unknown}")
    offset = parsed.blocks.get("OFFSET")
    x_m, y_m, z_m = (
        (float(offset.values.get(axis, 0.0)) * units.length_m if offset else 0.0) for axis in ("X", "Y", "Z")
    )
    offset_m = (x_m, y_m, z_m)
    model = parsed.blocks.get("MODEL")
    method = None if model is None or "METHOD" not in model.values else str(model.values["METHOD"])
    return RoadData(
        method=method,
        offset_m=offset_m,
        node_ids=node_ids,
        nodes_m=[
            (float(r[1]) * units.length_m, float(r[2]) * units.length_m, float(r[3]) * units.length_m)
            for r in node_rows
        ],
        elements=elements,
        element_friction_scale=[float(row[3]) for row in element_rows],
        comments=_comments(parsed),
    )


def import_adams_file(text: str) -> dict[str, object]:
    """Parse an ``.spf`` or ``.rdf`` text: its file type, units, the typed SI content and the raw blocks."""
    parsed = parse_teim_orbit(text)
    kind = file_type(parsed)
    result: dict[str, object] = {
        "file_type": kind,
        "units": read_units(parsed).model_dump(),
        "blocks": parsed.to_json(),
    }
    if kind == "spf":
        if "HARD_PARAMETERS" in parsed.blocks:
            result["hard_soil"] = read_hard_soil(parsed).model_dump()
    elif kind == "rdf":
        result["road"] = read_road(parsed).model_dump()
    else:
        raise TeimOrbitError(
            parsed.block("MDI_HEADER").value_lines["FILE_TYPE"],
            f"FILE_TYPE {kind!r} is neither 'spf' nor 'rdf'",
        )
    return result


def load_hard_soil(path: str | Path) -> HardSoilProperties:
    """Hard-road contact parameters (SI) of an ``.spf`` file on disk, for the full-vehicle simulation."""
    return read_hard_soil(parse_teim_orbit(Path(path).read_text(encoding="utf-8")))


def load_road(path: str | Path) -> RoadData:
    """The triangulated road (SI) of an ``.rdf`` file on disk."""
    return read_road(parse_teim_orbit(Path(path).read_text(encoding="utf-8")))
