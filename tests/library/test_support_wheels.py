"""Support (bogie) wheels as a design variable: count and positions from the rear-suspension template."""

from __future__ import annotations

import copy
from dataclasses import replace
from typing import Any

import pytest
from pydantic import ValidationError
from telasto.library.resolve import ResolutionError, resolve_assembly
from telasto.library.seed_files import load_seed_library
from telasto.library.specs.templates import RearSuspensionTemplate
from telasto.library.to_rig import rig_from_resolved
from telasto.library.to_vehicle import vehicle_from_resolved
from telasto.sim.wrapper import WrapError, wrap_track
from telasto.sim_contract.rig import Type1Rig
from telasto.studies import bridge
from telasto.studies.spec import GridAxis
from telasto.studies.variants import Variant, VariantError, expand, validate

BASE = "thesis-sled-type1"


@pytest.fixture(scope="module")
def store() -> bridge.FileSpecStore:
    return bridge.FileSpecStore(load_seed_library())


def _variant_rig(store: bridge.FileSpecStore, changes: dict[str, Any], base: str = BASE) -> Any:
    """The resolved assembly of a study variant of ``base`` with ``changes`` (validated as a study would)."""
    design = bridge.load_base(store, base, None)
    variant = Variant("v", changes)
    validate([variant], bridge.catalogue(store, design))
    name, revision = bridge.store_variant(store, design, bridge.draft_variant(store, design, variant))
    return resolve_assembly(store, name, revision)


def _support(rig: Type1Rig) -> list[str]:
    return [w.name for w in rig.wheels if w.role == "support_wheel"]


def test_a_study_axis_over_two_three_and_four_wheels(store: bridge.FileSpecStore) -> None:
    axis = GridAxis(axis="wheels", parameter="rear_suspension.support_wheel_count", values=[2, 3, 4])
    variants = expand([], [axis])
    design = bridge.load_base(store, BASE, None)
    validate(variants, bridge.catalogue(store, design))
    names = {}
    for variant in variants[1:]:
        name, revision = bridge.store_variant(store, design, bridge.draft_variant(store, design, variant))
        rig = rig_from_resolved(resolve_assembly(store, name, revision))
        names[variant.changes["rear_suspension.support_wheel_count"]] = _support(rig)
        wrap_track(rig)  # every layout fits and wraps
    assert names[2] == ["f_supportwheel", "r_supportwheel"]
    assert names[3] == ["f_supportwheel", "m_supportwheel", "r_supportwheel"]  # the thesis sled (Attachment 2)
    assert names[4] == ["f_supportwheel", "s1_supportwheel", "s2_supportwheel", "r_supportwheel"]


def test_four_wheels_are_mirrored_pairs_on_the_rail(store: bridge.FileSpecStore) -> None:
    rig = rig_from_resolved(_variant_rig(store, {"rear_suspension.support_wheel_count": 4}))
    (x0, z0), (x1, z1) = rig.rail.front, rig.rail.rear
    wheels = [w for w in rig.wheels if w.role == "support_wheel"]
    assert [w.count for w in wheels] == [2, 2, 2, 2]  # mirrored: a left/right pair at each position
    assert wheels[1].mass_kg == pytest.approx(2 * 0.25)  # the one support-wheel part, copied per side
    for wheel in wheels:
        x, z = wheel.center
        assert z - wheel.radius_m == pytest.approx(z0 + (z1 - z0) * (x - x0) / (x1 - x0), abs=1e-3)
    xs = [w.center[0] for w in wheels]
    assert xs == sorted(xs) and xs[2] - xs[1] == pytest.approx(xs[1] - xs[0], abs=1e-6)


def test_a_count_without_a_layout_is_refused_before_anything_is_built(store: bridge.FileSpecStore) -> None:
    with pytest.raises(VariantError, match="rear_suspension.support_wheel_count: 5 is above the maximum 4"):
        _variant_rig(store, {"rear_suspension.support_wheel_count": 5})
    with pytest.raises(VariantError, match="support_wheel_count: must be a whole number"):
        _variant_rig(store, {"rear_suspension.support_wheel_count": 2.5})


def _template() -> dict[str, Any]:
    spec = load_seed_library().get("templates", "thesis-rear-suspension").spec
    return copy.deepcopy(spec.model_dump(mode="json", exclude_none=True))


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: t["parameters"]["support_wheel_count"].update(max=5), "allows 5 wheels, but support_wheels has"),
        (lambda t: t["support_wheels"].update(mirrored=False), "is not a hps_ point"),
        (lambda t: t["support_wheels"]["layouts"].append(["hpl_f_wheel", "hpl_r_wheel"]), "the same number"),
        (lambda t: t["support_wheels"].update(part="tensioner_wheel"), "support_wheels.part: unknown part"),
        (lambda t: t["support_wheels"]["layouts"][0].append("hpl_nowhere"), "unknown hardpoint 'hpl_nowhere'"),
    ],
)
def test_an_inconsistent_layout_is_refused_naming_the_field(edit: Any, message: str) -> None:
    spec = _template()
    edit(spec)
    with pytest.raises(ValidationError, match=message):
        RearSuspensionTemplate.model_validate(spec)


def test_the_wrap_check_refuses_wheels_that_do_not_fit(store: bridge.FileSpecStore) -> None:
    four = {"rear_suspension.support_wheel_count": 4}
    ahead = {**four, "rear_suspension.hardpoints.hpl_s1_supportwheel": [240.0, -166.0, -253.0]}
    with pytest.raises(WrapError, match="support wheel s1_supportwheel lies beyond the rail's straight span"):
        wrap_track(rig_from_resolved(_variant_rig(store, ahead)))
    low = {**four, "rear_suspension.hardpoints.hpl_s1_supportwheel": [710.0, -166.0, -275.0]}
    with pytest.raises(WrapError, match="s1_supportwheel presses the belt below the rail by more than"):
        wrap_track(rig_from_resolved(_variant_rig(store, low)))
    crowded = {**four, "rear_suspension.hardpoints.hpl_s1_supportwheel": [480.0, -166.0, -254.0]}
    with pytest.raises(WrapError, match="holders f_supportwheel and s1_supportwheel overlap"):
        wrap_track(rig_from_resolved(_variant_rig(store, crowded)))


def test_the_full_vehicle_carries_every_support_wheel_on_the_rails(store: bridge.FileSpecStore) -> None:
    resolved = _variant_rig(store, {"rear_suspension.support_wheel_count": 2}, base="thesis-sled")
    rig = vehicle_from_resolved(resolved)
    support = [(w, b) for w, b in rig.wheel_bodies if "supportwheel" in w]
    assert support == [("f_supportwheel", "rails"), ("r_supportwheel", "rails")]


def test_a_resolved_count_without_a_layout_names_the_parameter(store: bridge.FileSpecStore) -> None:
    resolved = resolve_assembly(store, BASE, None)
    sub = resolved.subsystems["rear_suspension"]
    broken = replace(sub, parameters={**sub.parameters, "support_wheel_count": 7.0})
    with pytest.raises(ResolutionError, match="parameters.support_wheel_count: no layout of 7 support wheels"):
        rig_from_resolved(replace(resolved, subsystems={**resolved.subsystems, "rear_suspension": broken}))
