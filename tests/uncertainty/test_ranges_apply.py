"""The uncertain values of the seeded type-1 sled and a sample of them applied to its rig."""

from __future__ import annotations

import json

import pytest
from telasto.calibrate import CALIBRATED_DIR
from telasto.library.resolve import resolve_assembly
from telasto.library.seed_files import load_seed_library
from telasto.library.to_rig import rig_from_resolved
from telasto.uncertainty.ranges import apply_values, ensemble_dimensions, ranged_values

RAIL = "materials.steel-clip-on-uhmwpe.mu_dynamic"
SEGMENT = "subsystems.track.parts.segment.mass_kg"
TENSION = "subsystems.rear_suspension.parameters.track_tension_n"


@pytest.fixture(scope="module")
def sled():  # type: ignore[no-untyped-def]
    library = load_seed_library()
    return library, resolve_assembly(library, "thesis-sled-type1")


def test_ensemble_samples_only_values_that_reach_the_rig_and_are_not_choices(sled) -> None:  # type: ignore[no-untyped-def]
    library, resolved = sled
    names = {dim.name for dim in ensemble_dimensions(library, resolved, rig_from_resolved)}
    assert {RAIL, SEGMENT, TENSION} <= names
    assert "subsystems.rear_suspension.parameters.f_spring_stiffness_n_per_m" not in names  # not in a type-1 rig
    assert "subsystems.track.parameters.pitch_mm" not in names  # ensemble: false (belt length)
    assert "subsystems.motor.parameters.p_gain_nm_per_rad_s" not in names  # a controller choice
    everything = {dim.name for dim in ranged_values(library, resolved)}
    assert "subsystems.track.parameters.pitch_mm" in everything


def test_the_calibrated_revision_supplies_the_tension_and_its_range(sled) -> None:  # type: ignore[no-untyped-def]
    library, resolved = sled
    (tension,) = [d for d in ranged_values(library, resolved) if d.name == TENSION]
    fitted = json.loads((CALIBRATED_DIR / "fit-record.json").read_text())["value"]  # sim/calibrate.py's record
    assert tension.nominal == pytest.approx(fitted, abs=0.05)
    assert tension.span.low < tension.nominal < tension.span.high  # the span written by the calibration


def test_applied_values_reach_the_rig_and_the_hash(sled) -> None:  # type: ignore[no-untyped-def]
    _, resolved = sled
    nominal = rig_from_resolved(resolved)
    sample = rig_from_resolved(apply_values(resolved, {RAIL: 0.12, SEGMENT: 0.34, TENSION: 150.0}))
    assert sample.rail.contact.mu_dynamic == 0.12 and nominal.rail.contact.mu_dynamic == 0.15
    assert sample.track.segment_mass_kg == 0.34
    assert sample.track.segment_inertia_kgm2 == pytest.approx(nominal.track.segment_inertia_kgm2 * 0.34 / 0.32)
    assert sample.tensioner.target_tension_n == 150.0
    assert sample.assembly_hash != nominal.assembly_hash
    assert rig_from_resolved(apply_values(resolved, {})).assembly_hash == nominal.assembly_hash


def test_a_bad_path_names_itself(sled) -> None:  # type: ignore[no-untyped-def]
    _, resolved = sled
    with pytest.raises(KeyError, match="subsystems.track.parameters.nope"):
        apply_values(resolved, {"subsystems.track.parameters.nope": 1.0})
