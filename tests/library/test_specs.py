"""Spec validation, provenance, hashing, mounts and the seed loader, without a database."""

from __future__ import annotations

import copy
import math
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from pydantic import ValidationError
from telasto.library.canonical import canonical_json, content_hash
from telasto.library.connection import longitudinal_poly_n
from telasto.library.diff import diff_specs
from telasto.library.resolve import ResolutionError, resolve_assembly
from telasto.library.seed_files import SEED_DIR, load_seed_library, seed_files
from telasto.library.specs import parse_spec
from telasto.library.specs.templates import TrackTemplate
from telasto.library.to_rig import rig_from_resolved

TEMPLATES = SEED_DIR / "templates"


def _load(name: str) -> dict[str, Any]:
    return yaml.safe_load((TEMPLATES / name).read_text())


def _error_locations(data: dict[str, Any]) -> list[tuple[Any, ...]]:
    with pytest.raises(ValidationError) as info:
        parse_spec(data)
    return [error["loc"] for error in info.value.errors()]


def test_every_seed_number_has_provenance() -> None:
    """Walk every seed file: each mapping holding a number (other than table rows) has source or estimate."""

    def walk(node: Any, path: str) -> None:
        if isinstance(node, dict):
            numbers = [k for k, v in node.items() if isinstance(v, int | float) and not isinstance(v, bool)]
            in_table = ".rows[" in path or path.endswith((".units", ".range")) or ".inertia" in path
            if numbers and not in_table:
                assert ("source" in node) != ("estimate" in node), f"{path}: {numbers} without provenance"
            for key, value in node.items():
                walk(value, f"{path}.{key}")
        elif isinstance(node, list):
            for i, value in enumerate(node):
                walk(value, f"{path}[{i}]")

    for path in seed_files():
        walk(yaml.safe_load(path.read_text()), path.name)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_hardpoint_rejected_with_path(bad: float) -> None:
    data = _load("rear_suspension.yaml")
    data["hardpoints"]["hpl_r_wheel"]["z_mm"] = bad
    assert ("template", "rear_suspension", "hardpoints", "hpl_r_wheel", "z_mm") in _error_locations(data)


def test_provenance_is_exactly_one_of_source_and_estimate() -> None:
    data = _load("drive_sprocket.yaml")
    data["parameters"]["teeth"]["source"] = "also measured?"
    assert _error_locations(data)[0][-2:] == ("parameters", "teeth")


def test_left_hardpoint_on_the_right_rejected() -> None:
    data = _load("drive_sprocket.yaml")
    data["hardpoints"]["hpl_axle_end"]["y_mm"] = 250.0
    with pytest.raises(ValidationError, match=r"hardpoints.hpl_axle_end.y_mm"):
        parse_spec(data)


def test_parameter_default_outside_bounds_rejected() -> None:
    data = _load("drive_sprocket.yaml")
    data["parameters"]["teeth"]["value"] = 8.5
    with pytest.raises(ValidationError, match="whole number"):
        parse_spec(data)
    data["parameters"]["teeth"]["value"] = 2
    with pytest.raises(ValidationError, match="below the minimum"):
        parse_spec(data)


def test_template_kind_requires_its_hardpoints() -> None:
    data = _load("drive_sprocket.yaml")
    del data["hardpoints"]["hps_sprocket_loc_single"]
    with pytest.raises(ValidationError, match="hps_sprocket_loc_single"):
        parse_spec(data)


def test_hash_ignores_key_order_and_sees_values() -> None:
    data = _load("motor.yaml")
    shuffled = copy.deepcopy(dict(reversed(list(data.items()))))
    assert content_hash(parse_spec(data)) == content_hash(parse_spec(shuffled))
    data["parameters"]["max_power_w"]["value"] = 60001.0
    assert content_hash(parse_spec(data)) != content_hash(parse_spec(shuffled))


def test_diff_paths() -> None:
    old = {"a": {"b": [1, 2], "c": 1}, "d": "x"}
    new = {"a": {"b": [1, 3], "c": 1}, "e": "y"}
    assert diff_specs(old, new) == [
        {"path": "a.b[1]", "from": 2, "to": 3},
        {"path": "d", "from": "x", "to": None},
        {"path": "e", "from": None, "to": "y"},
    ]
    assert diff_specs(old, old) == []


def test_connection_units_are_applied_in_one_place() -> None:
    """Reading the table as N vs m instead of kN vs mm scales k_i by 1e-3 * 1e-3^-i."""
    track = parse_spec(_load("track.yaml"))
    assert isinstance(track, TrackTemplate)
    kn_mm = longitudinal_poly_n(track.segment_connection)
    units = track.segment_connection.units.model_copy(update={"force": "N", "deformation": "m"})
    n_m = longitudinal_poly_n(track.segment_connection.model_copy(update={"units": units}))
    for i, (a, b) in enumerate(zip(kn_mm, n_m, strict=True), start=1):
        assert a == pytest.approx(b * 1000.0 * 1000.0**i)


def _copy_seed(tmp_path: Path) -> Path:
    target = tmp_path / "seed"
    shutil.copytree(SEED_DIR, target, ignore=shutil.ignore_patterns("calibrated"))
    return target


def test_calibrated_files_become_new_revisions(tmp_path: Path) -> None:
    seed = _copy_seed(tmp_path)
    (seed / "calibrated").mkdir()
    calibrated = yaml.safe_load((seed / "subsystems" / "thesis-sled-motor.yaml").read_text())
    calibrated["parameters"] = {"p_gain_nm_per_rad_s": {"value": 6.0, "source": "calibrated at 25 km/h"}}
    (seed / "calibrated" / "motor.yaml").write_text(yaml.safe_dump(calibrated))
    library = load_seed_library(seed)
    stored = library.get("subsystems", "thesis-sled-motor")
    assert stored.revision == 2
    rig = rig_from_resolved(resolve_assembly(library, "thesis-sled-type1"))
    assert rig.controller.p_gain_nm_per_rad_s == 6.0


def test_duplicate_and_missing_mounts(tmp_path: Path) -> None:
    seed = _copy_seed(tmp_path)
    assembly_path = seed / "assemblies" / "thesis-sled-type1.yaml"
    assembly = yaml.safe_load(assembly_path.read_text())
    assembly["subsystems"]["chassis"] = "thesis-sled-chassis"  # a chassis output besides the type1 rig's
    assembly_path.write_text(yaml.safe_dump(assembly))
    with pytest.raises(ResolutionError, match="mounts.chassis: output given twice"):
        resolve_assembly(load_seed_library(seed), "thesis-sled-type1")
    del assembly["subsystems"]["chassis"]
    del assembly["subsystems"]["rear_suspension"]
    assembly_path.write_text(yaml.safe_dump(assembly))
    with pytest.raises(ResolutionError, match="mounts.track_holders: input mount of subsystem .track."):
        resolve_assembly(load_seed_library(seed), "thesis-sled-type1")


def test_left_points_mirror_to_the_right() -> None:
    resolved = resolve_assembly(load_seed_library(), "thesis-sled-type1")
    suspension = resolved.of_kind("rear_suspension")
    left, right = suspension.points_mm("hpl_r_wheel")
    assert left == (1431.048, -165.999, -211.31) and right == (1431.048, 165.999, -211.31)
    assert suspension.points_mm("hps_rails") == ((691.583, 0.0, -266.605),)


json_leaf = st.none() | st.booleans() | st.integers() | st.text(max_size=5)
json_values = st.recursive(
    json_leaf,
    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=3), children, max_size=3),
    max_leaves=12,
)


@given(json_values, json_values)
def test_diff_is_empty_exactly_when_equal(old: Any, new: Any) -> None:
    changes = diff_specs(old, new)
    # equal canonical JSON (which tells True from 1) is exactly "no change"
    assert (changes == []) == (canonical_json(old) == canonical_json(new))
    reverse = diff_specs(new, old)
    assert [c["path"] for c in changes] == [c["path"] for c in reverse]
