"""Warm starts (sim/warm_start.py, issue 17.7): a run continued from a stored state is the uninterrupted run,
and a state of another topology or speed is refused (or, through the settings, replaced by a run from rest)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from telasto.cli.predict_cmds import resolve_design
from telasto.library.to_rig import rig_from_resolved
from telasto.sim.run import simulate
from telasto.sim.warm_start import WarmStartError, load_stored, state_key
from telasto.sim_contract.results import SimResult
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings, WarmStartSpec

SPEED_KMH = 25.0


@pytest.fixture(scope="module")
def rig() -> Type1Rig:
    _, resolved = resolve_design("thesis-sled-type1", None)
    return rig_from_resolved(resolved)


@pytest.fixture(scope="module")
def first_second(rig: Type1Rig) -> SimResult:
    return simulate(rig, SimSettings(speed_kmh=SPEED_KMH, end_time_s=1.0, window_s=(0.5, 1.0)))


def _window_torque(result: SimResult, window: tuple[float, float]) -> float:
    t = np.asarray(result.series["time_s"])
    inside = (t >= window[0]) & (t <= window[1])
    return float(np.mean(np.asarray(result.series["sprocket_torque_nm"])[inside]))


def test_a_continued_run_is_the_uninterrupted_run(rig: Type1Rig, first_second: SimResult) -> None:
    # mid-ramp (the target still rises until 3 s): a restart from rest, a lost controller integral or a
    # clock starting at 0 would each show in the torque of the next half second
    settings = SimSettings(speed_kmh=SPEED_KMH, end_time_s=1.5, window_s=(1.1, 1.5))
    whole = simulate(rig, settings)
    assert first_second.end_state is not None
    continued = simulate(rig, settings, warm=first_second.end_state)
    assert continued.status == whole.status == "succeeded"
    assert continued.summary["warm_start_s"] == pytest.approx(1.0, abs=1e-3)
    assert float(np.min(continued.series["time_s"])) >= 1.0  # the clock continues; nothing before the state
    reference = _window_torque(whole, (1.1, 1.5))
    assert _window_torque(continued, (1.1, 1.5)) == pytest.approx(reference, rel=5e-3)
    assert continued.summary["mean_speed_kmh"] == pytest.approx(whole.summary["mean_speed_kmh"], rel=2e-3)
    assert continued.summary["cpu_time_s"] < whole.summary["cpu_time_s"]


def test_a_state_of_another_topology_or_speed_is_refused(rig: Type1Rig, first_second: SimResult) -> None:
    state = first_second.end_state
    assert state is not None
    settings = SimSettings(speed_kmh=SPEED_KMH, end_time_s=1.5, window_s=(1.1, 1.5))
    longer = rig.model_copy(update={"track": rig.track.model_copy(update={"n_segments": 49})})
    with pytest.raises(WarmStartError, match="another topology"):
        simulate(longer, settings, warm=state)  # one segment more: the state's numbers mean something else
    with pytest.raises(WarmStartError, match="at 25.0 km/h"):
        simulate(rig, SimSettings(speed_kmh=50.0, end_time_s=1.5, window_s=(1.1, 1.5)), warm=state)


def test_settings_warm_start_keeps_the_source_state_and_falls_back_from_rest(
    rig: Type1Rig, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("TELASTO_STORAGE_DIR", str(tmp_path))
    source = WarmStartSpec(from_rig=rig.model_dump(mode="json"), from_end_time_s=1.0)
    settings = SimSettings(speed_kmh=SPEED_KMH, end_time_s=1.5, window_s=(1.1, 1.5), warm_start=source)
    first = simulate(rig, settings)
    assert first.summary["warm_start_s"] == pytest.approx(1.0, abs=1e-3) and first.summary["warm_source_cpu_s"] > 0
    assert load_stored(state_key(settings)) is not None  # kept: the next sample does not run the source again
    again = simulate(rig, settings)
    assert again.summary["warm_source_cpu_s"] < 0.5 * first.summary["warm_source_cpu_s"]
    assert again.summary["mean_torque_nm"] == pytest.approx(first.summary["mean_torque_nm"], rel=1e-9)
    # a source of another structure (one wheel fewer): refused, and the run goes from rest over the same window
    fewer = rig.model_copy(update={"wheels": tuple(w for w in rig.wheels if w.name != "m_supportwheel")})
    other = settings.model_copy(
        update={"warm_start": WarmStartSpec(from_rig=fewer.model_dump(mode="json"), from_end_time_s=1.0)}
    )
    fallback = simulate(rig, other)
    assert "another topology" in fallback.summary["warm_start_refused"]
    cold = simulate(rig, settings.model_copy(update={"warm_start": None}))
    assert fallback.summary["mean_torque_nm"] == pytest.approx(cold.summary["mean_torque_nm"], rel=1e-9)
    assert "warm_start_s" not in fallback.summary
