"""Property-based tests (hypothesis) of spec validation: design specs, study specs and simulation settings.

Valid documents are the seed files (one per spec type and template kind) with generated names, descriptions,
coordinates and extra hardpoints; they round-trip parse -> canonical JSON -> parse (and the YAML export) to the
same content hash. Mutated documents (a wrong type, a missing ``name``/``type``/``template``, a non-finite
number, a negative mass, an unknown field, a NUL or a lone surrogate in a text) are refused with the library's
validation error naming the field path, never with another exception.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError
from telasto.config import REPO_ROOT
from telasto.errors import loc_of
from telasto.library.bundle import dump_bundle, parse_text
from telasto.library.canonical import canonical_json, content_hash, spec_to_dict
from telasto.library.errors import InvalidSpecError
from telasto.library.seed_files import seed_files
from telasto.library.specs import parse_spec
from telasto.sim_contract.settings import SimSettings
from telasto.studies.spec import NAME_PATTERN, StudySpec
from telasto.studies.spec_text import SpecTextError, parse_model

Path_ = tuple[str | int, ...]
PROPERTY = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _one_per_kind() -> list[dict[str, Any]]:
    """The first seed document of each (type, template) pair: every template kind and spec type."""
    found: dict[tuple[str, str], dict[str, Any]] = {}
    for path in seed_files():
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
        found.setdefault((doc["type"], doc["template"]), doc)
    return [found[key] for key in sorted(found)]


SEED_DOCS = _one_per_kind()
NAME_KEYED = {"hardpoints", "parts", "joints", "force_elements", "contacts", "parameters", "mounts", "subsystems"}
IDENTITY = ("name", "type", "template")
names = st.from_regex(r"\A[A-Za-z0-9][A-Za-z0-9_.\-]{0,40}\Z")
finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e9, max_value=1e9)


def texts(max_size: int) -> st.SearchStrategy[str]:
    """Any text but NUL and lone surrogates (refused wherever documents are read: library/specs/text_checks.py)."""
    return st.text(st.characters(codec="utf-8", exclude_characters="\x00"), max_size=max_size)  # no surrogates


def dotted(path: Path_) -> str:
    """A field path as the library writes it: ``rows[0].p[2]``, ``hardpoints.hpl_x.x_mm``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text


def leaves(node: Any, path: Path_ = ()) -> list[tuple[Path_, Any]]:
    """Every scalar of a document with its path (dict values and list items, never dict keys)."""
    if isinstance(node, dict):
        return [leaf for key, value in node.items() for leaf in leaves(value, (*path, key))]
    if isinstance(node, list):
        return [leaf for i, value in enumerate(node) for leaf in leaves(value, (*path, i))]
    return [(path, node)]


def model_mappings(node: Any, path: Path_ = ()) -> list[Path_]:
    """Paths of the mappings that are models (closed to unknown fields), not the name-keyed collections."""
    found: list[Path_] = []
    if isinstance(node, dict):
        if not (len(path) == 1 and path[0] in NAME_KEYED):
            found.append(path)
        for key, value in node.items():
            found += model_mappings(value, (*path, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            found += model_mappings(value, (*path, i))
    return found


def get_at(doc: Any, path: Path_) -> Any:
    for part in path:
        doc = doc[part]
    return doc


def set_at(doc: Any, path: Path_, value: Any) -> None:
    get_at(doc, path[:-1])[path[-1]] = value


def is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


@st.composite
def valid_specs(draw: st.DrawFn) -> dict[str, Any]:
    """A seed document with a new name and description, moved points and maybe one more hardpoint."""
    doc = copy.deepcopy(draw(st.sampled_from(SEED_DOCS)))
    doc["name"] = draw(names)
    doc["description"] = draw(texts(80))
    for point in (doc.get("hardpoints") or {}).values():
        point["x_mm"] = draw(finite)
        point["z_mm"] = draw(finite)
    if doc["type"] in ("template", "subsystem") and draw(st.booleans()):
        extra = {"x_mm": draw(finite), "y_mm": draw(finite), "z_mm": draw(finite), "estimate": "generated"}
        doc.setdefault("hardpoints", {})["hps_generated_" + draw(st.from_regex(r"\A[a-z0-9]{1,12}\Z"))] = extra
    return doc


@PROPERTY
@given(valid_specs())
def test_valid_specs_round_trip_to_the_same_content_hash(doc: dict[str, Any]) -> None:
    spec = parse_spec(doc)
    text = canonical_json(spec_to_dict(spec))
    again = parse_spec(json.loads(text))
    assert content_hash(again) == content_hash(spec)
    assert canonical_json(spec_to_dict(again)) == text
    for fmt in ("yaml", "json"):  # the export / import path keeps the identity too
        (exported,) = parse_text(dump_bundle([spec_to_dict(spec)], fmt))
        assert content_hash(parse_spec(exported)) == content_hash(spec)


def _refused_at(doc: dict[str, Any], path: str) -> None:
    """Only pydantic's ValidationError, and the library's error names ``path`` (or a field inside it)."""
    with pytest.raises(ValidationError) as info:
        parse_spec(doc)
    locs = [problem["loc"] for problem in InvalidSpecError.from_validation(info.value).problems]
    target = loc_of(path)  # the API's loc of the dotted path: ``rows[0].p`` -> ["rows", 0, "p"]
    assert any(loc[: len(target)] == target for loc in locs), (path, locs)


@st.composite
def wrong_types(draw: st.DrawFn) -> tuple[dict[str, Any], str]:
    doc = copy.deepcopy(draw(st.sampled_from(SEED_DOCS)))
    # The discriminators have their own mutation (missing); a bool would be read from 0/1 or a list anyway.
    candidates = [(p, v) for p, v in leaves(doc) if p not in (("type",), ("template",)) and not isinstance(v, bool)]
    path, value = draw(st.sampled_from(candidates))
    # No number for a text: a seed may write a number as text ('1.0e6' is a string in YAML 1.1).
    wrong = draw(st.sampled_from([[], {}, [1, 2], *(["x-not-a-number"] if is_number(value) else [])]))
    set_at(doc, path, wrong)
    return doc, dotted(path)


@PROPERTY
@given(wrong_types())
def test_a_wrong_type_is_refused_naming_the_field(case: tuple[dict[str, Any], str]) -> None:
    _refused_at(*case)


@PROPERTY
@given(st.sampled_from(SEED_DOCS), st.sampled_from(IDENTITY))
def test_a_missing_identity_field_is_refused_naming_it(doc: dict[str, Any], key: str) -> None:
    broken = {k: v for k, v in doc.items() if k != key}
    _refused_at(broken, key)


@st.composite
def non_finite_numbers(draw: st.DrawFn) -> tuple[dict[str, Any], str]:
    doc = copy.deepcopy(draw(st.sampled_from(SEED_DOCS)))
    numbers = [p for p, v in leaves(doc) if is_number(v)]
    assume(numbers)
    path = draw(st.sampled_from(numbers))
    set_at(doc, path, draw(st.sampled_from([math.nan, math.inf, -math.inf])))
    return doc, dotted(path)


@PROPERTY
@given(non_finite_numbers())
def test_a_non_finite_number_is_refused_naming_the_field(case: tuple[dict[str, Any], str]) -> None:
    _refused_at(*case)


@PROPERTY
@given(
    st.sampled_from([d for d in SEED_DOCS if d.get("parts")]),
    st.floats(max_value=0, allow_nan=False, allow_infinity=False),
    st.data(),
)
def test_a_negative_or_zero_mass_is_refused_naming_the_part(doc: dict[str, Any], mass: float, data: Any) -> None:
    part = data.draw(st.sampled_from(sorted(doc["parts"])))
    broken = copy.deepcopy(doc)
    broken["parts"][part]["mass_kg"] = mass
    _refused_at(broken, f"parts.{part}.mass_kg")


@st.composite
def unknown_fields(draw: st.DrawFn) -> tuple[dict[str, Any], str]:
    doc = copy.deepcopy(draw(st.sampled_from(SEED_DOCS)))
    path = draw(st.sampled_from(model_mappings(doc)))
    key = "zz_unknown_" + draw(st.from_regex(r"\A[a-z]{1,10}\Z"))
    get_at(doc, path)[key] = draw(st.one_of(finite, st.text(max_size=5), st.none()))
    return doc, dotted((*path, key))


@PROPERTY
@given(unknown_fields())
def test_an_unknown_field_is_refused_naming_it(case: tuple[dict[str, Any], str]) -> None:
    _refused_at(*case)


@PROPERTY
@given(st.sampled_from(SEED_DOCS), st.sampled_from(["\x00", "\ud800", "\udfff"]), st.data())
def test_unstorable_text_is_refused_naming_the_field(doc: dict[str, Any], bad: str, data: Any) -> None:
    """A NUL (PostgreSQL) or a lone surrogate (any driver) in any text of an import: refused, naming the field."""
    texts_at = [p for p, v in leaves(doc) if isinstance(v, str)]
    path = data.draw(st.sampled_from(texts_at))
    broken = copy.deepcopy(doc)
    set_at(broken, path, get_at(doc, path) + bad)
    text = json.dumps({"telasto_bundle": 1, "specs": [broken]})  # JSON: YAML cannot even write a surrogate
    with pytest.raises(InvalidSpecError) as info:
        parse_text(text)
    assert info.value.path == f"specs[0].{dotted(path)}"


# --- study specs (backend/telasto/studies/spec.py) --------------------------------------------------------
STUDY_EXAMPLE = yaml.safe_load((REPO_ROOT / "examples" / "studies" / "thesis-sled.yaml").read_text(encoding="utf-8"))
speeds = st.lists(st.floats(min_value=0.5, max_value=200, allow_nan=False), min_size=1, max_size=5, unique=True)


@st.composite
def valid_studies(draw: st.DrawFn) -> dict[str, Any]:
    doc = copy.deepcopy(STUDY_EXAMPLE) if draw(st.booleans()) else {"base": {"assembly": draw(names)}}
    doc["name"] = draw(st.from_regex(f"\\A{NAME_PATTERN.strip('^$')}\\Z"))
    doc["description"] = draw(texts(60))
    doc["speeds_kmh"] = draw(speeds)
    end = draw(st.floats(min_value=1, max_value=600))
    start = draw(st.floats(min_value=0, max_value=end / 2))
    doc["settings"] = {"end_time_s": end, "window_s": [start, end], "priority": draw(st.integers(-100, 100))}
    return doc


@PROPERTY
@given(valid_studies())
def test_valid_studies_round_trip(doc: dict[str, Any]) -> None:
    study = StudySpec.model_validate(doc)
    dumped = study.model_dump(mode="json")
    again = parse_model(json.dumps(dumped, allow_nan=False), StudySpec, as_json=True)
    assert again == study and again.model_dump(mode="json") == dumped


@st.composite
def broken_studies(draw: st.DrawFn) -> tuple[dict[str, Any], str]:
    doc = draw(valid_studies())
    mutation = draw(st.sampled_from(["missing", "non_finite", "unknown", "wrong_type"]))
    if mutation == "missing":
        field = draw(st.sampled_from(["name", "base", "speeds_kmh"]))
        del doc[field]
    elif mutation == "non_finite":
        field = draw(st.sampled_from(["speeds_kmh", "settings"]))
        bad = draw(st.sampled_from([math.nan, math.inf, -math.inf]))
        if field == "speeds_kmh":
            doc["speeds_kmh"][0] = bad
        else:
            doc["settings"][draw(st.sampled_from(["end_time_s", "priority"]))] = bad
    elif mutation == "unknown":
        field = "zz_unknown_" + draw(st.from_regex(r"\A[a-z]{1,8}\Z"))
        doc[field] = 1
    else:
        field = draw(st.sampled_from(["name", "base", "speeds_kmh", "settings"]))
        doc[field] = draw(st.sampled_from([12345, [], {"x": 1}])) if field != "name" else 12345
    return doc, field


@PROPERTY
@given(broken_studies())
def test_broken_studies_are_refused_naming_the_field(case: tuple[dict[str, Any], str]) -> None:
    doc, field = case
    with pytest.raises(ValidationError) as info:
        StudySpec.model_validate(doc)
    assert any(error["loc"][:1] == (field,) for error in info.value.errors()), info.value.errors()
    with pytest.raises(SpecTextError, match=field):  # as text (the API's route): the message names it
        parse_model(json.dumps(doc, allow_nan=True), StudySpec, as_json=True)


# --- simulation settings (backend/telasto/sim/settings.py, read only) ------------------------------------
BOUNDED_NUMBERS = ("speed_kmh", "end_time_s", "step_s", "sample_rate_hz", "pose_rate_hz")


@st.composite
def valid_sim_settings(draw: st.DrawFn) -> dict[str, Any]:
    end = draw(st.floats(min_value=0.1, max_value=600))
    start = draw(st.floats(min_value=0, max_value=end / 2))
    data: dict[str, Any] = {"end_time_s": end, "window_s": (start, end)}
    if draw(st.booleans()):
        data["speed_kmh"] = draw(st.floats(min_value=0, max_value=150))
    else:
        times = sorted(draw(st.lists(st.floats(0, end), min_size=1, max_size=5, unique=True)))
        data["speed_schedule"] = tuple((t, draw(st.floats(0, 150))) for t in times)
    data["integrator"] = draw(st.sampled_from(["VelocityVerlet", "RK44"]))
    data["step_s"] = draw(st.none() | st.floats(min_value=1e-6, max_value=min(1e-3, end / 10)))
    data["sample_rate_hz"] = draw(st.floats(1, 10_000))
    return data


@PROPERTY
@given(valid_sim_settings())
def test_valid_sim_settings_round_trip(data: dict[str, Any]) -> None:
    sim = SimSettings(**data)
    assert SimSettings.model_validate_json(sim.model_dump_json()) == sim


@PROPERTY
@given(valid_sim_settings(), st.sampled_from(BOUNDED_NUMBERS), st.sampled_from([math.nan, math.inf, -math.inf]))
def test_non_finite_sim_settings_are_refused_naming_the_field(data: dict[str, Any], field: str, bad: float) -> None:
    if field == "speed_kmh":
        data.pop("speed_schedule", None)
    with pytest.raises(ValidationError) as info:
        SimSettings(**{**data, field: bad})
    assert any(error["loc"][:1] == (field,) for error in info.value.errors()), info.value.errors()


@pytest.mark.parametrize(
    "change",
    [
        {"max_path_deviation_m": math.inf},
        {"progress_interval_s": math.inf},
        {"speed_kmh": None, "speed_schedule": ((math.nan, 10.0),)},
    ],
)
def test_non_finite_sim_settings_outside_the_bounded_fields_are_refused(change: dict[str, Any]) -> None:
    """Every number of the settings is finite, schedule times included (also refused by api/schemas_jobs.py)."""
    with pytest.raises(ValidationError):
        SimSettings(**{"speed_kmh": 20.0, "end_time_s": 9.0, **change})


def test_the_seed_documents_cover_every_template_kind() -> None:
    """The strategies above start from one document of each kind; a new kind without a seed would go untested."""
    from typing import get_args

    from telasto.library.specs.templates import TemplateKind

    kinds = {doc["template"] for doc in SEED_DOCS if doc["type"] == "template"}
    assert kinds == set(get_args(TemplateKind))
    assert {doc["type"] for doc in SEED_DOCS} == {"template", "subsystem", "assembly", "material"}
    assert Path(REPO_ROOT / "examples" / "studies" / "thesis-sled.yaml").is_file()


# --- regressions found by the properties above (deeper runs) ----------------------------------------------
def test_json_export_with_a_yaml_line_break_character_round_trips() -> None:
    """U+0085 (NEL) is a line break to YAML: a JSON export must be read back as JSON (library/bundle.py)."""
    doc = {**SEED_DOCS[0], "description": "a\x85b\u2028c"}
    spec = parse_spec(doc)
    (exported,) = parse_text(dump_bundle([spec_to_dict(spec)], "json"))
    assert exported["description"] == "a\x85b\u2028c"
    assert content_hash(parse_spec(exported)) == content_hash(spec)


def test_an_assembly_test_rig_error_keeps_its_field_name() -> None:
    """'test_rig' is also a template kind; it was dropped from the path like a union tag (library/errors.py)."""
    assembly = next(doc for doc in SEED_DOCS if doc["type"] == "assembly")
    _refused_at({**assembly, "test_rig": {}}, "test_rig")
    _refused_at({**assembly, "test_rig": {"name": "x", "revision": 2**31}}, "test_rig.revision")
