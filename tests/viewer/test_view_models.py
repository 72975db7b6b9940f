"""The viewer's python-side view models: run records, playback clock, plots, selection, SSE, design edits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.viewer import plots
from telasto.viewer.design_edits import Editable, editables, edited_subsystem, edited_template, preview_rig
from telasto.viewer.runs import PlaybackClock, RunRecord
from telasto.viewer.selection import Selection, parse_selection
from telasto.viewer.source import api_base_url, parse_sse_lines
from viewer_rigs import make_rig


def _record_with_samples(n: int = 100, end: float = 10.0) -> RunRecord:
    record = RunRecord(job_id="1", window_s=(6.0, 9.0))
    t = np.linspace(0.0, end, n)
    record.apply_event(
        {
            "seq": 1,
            "kind": "samples",
            "data": {
                "time_s": t.tolist(),
                "sprocket_torque_nm": (10 + t).tolist(),
                "sprocket_speed_kmh": [36.0] * n,
                "track_speed_kmh": [35.0] * n,
            },
        }
    )
    return record


def test_run_record_ignores_duplicate_events_and_pads_missing_series() -> None:
    record = RunRecord(job_id="1")
    event = {"seq": 3, "kind": "samples", "data": {"time_s": [0.0, 0.1], "sprocket_torque_nm": [1.0, 2.0]}}
    assert record.apply_event(event) == "samples"
    assert record.apply_event(event) == "duplicate"
    assert record.series["time_s"] == [0.0, 0.1]
    assert all(math.isnan(v) for v in record.series["track_speed_kmh"])


def test_run_record_frames_and_state() -> None:
    record = RunRecord(job_id="1")
    frame = [[0.0, 0.0, 0.0]] * 4
    record.apply_event({"seq": 1, "kind": "poses", "data": {"times_s": [0.0, 0.5, 1.0], "frames": [frame] * 3}})
    record.apply_event({"seq": 2, "kind": "poses", "data": {"times_s": [1.0, 1.5], "frames": [frame] * 2}})
    assert record.pose_times_s == [0.0, 0.5, 1.0, 1.5]  # the repeated 1.0 s frame is not added twice
    assert record.frame_index_at(0.74) == 1 and record.frame_index_at(99) == 3 and record.frame_index_at(-1) == 0
    record.apply_event({"seq": 3, "kind": "state", "data": {"state": "succeeded", "summary": {"power_w": 5.0}}})
    assert record.finished and record.summary == {"power_w": 5.0}


def test_playback_clock_plays_loops_scrubs_and_follows() -> None:
    clock = PlaybackClock(speed=2.0)
    assert clock.advance(1.0, 10.0) == 0.0  # paused
    clock.playing = True
    assert clock.advance(1.0, 10.0) == 2.0
    assert clock.advance(5.0, 10.0) == pytest.approx(2.0)  # 12 s wraps round a 10 s run
    clock.loop = False
    assert clock.advance(100.0, 10.0) == 10.0 and not clock.playing
    assert clock.scrub(-3.0, 10.0) == 0.0 and clock.scrub(4.2, 10.0) == 4.2
    assert clock.advance(0.1, 7.5, follow_live=True) == 7.5


def test_window_mean_and_torque_plot_mean_line() -> None:
    record = _record_with_samples()
    times, mean_line, torque = plots.torque_plot_data(record)
    inside = (times >= 6.0) & (times <= 9.0)
    expected = float(np.mean(torque[inside]))
    assert np.allclose(mean_line[inside], expected)
    assert np.allclose(mean_line[~inside], torque[~inside])  # hidden under the torque line
    assert np.isfinite(mean_line).all()  # no NaN: viser's uPlot would lose its autoscale


def test_sliding_window_keeps_the_newest_and_bounds_points() -> None:
    t = np.linspace(0, 100, 10001)
    times, values = plots.sliding_window(t, t * 2, window_s=10.0, max_points=500)
    assert len(times) <= 500 and times[-1] == 100.0 and times[0] >= 90.0
    assert np.allclose(values, times * 2)


def test_live_summary_from_samples_and_from_the_job() -> None:
    record = _record_with_samples()
    summary = plots.live_summary(record, pitch_radius_m=0.1)
    torque = summary["mean_torque_nm"]
    assert torque is not None and 16.0 < torque < 19.0
    assert summary["power_w"] == pytest.approx(torque * 10.0 / 0.1)  # 36 km/h = 10 m/s at the pitch line
    record.summary = {"mean_torque_nm": 1.0, "power_w": 2.0, "mean_speed_kmh": 3.0}
    assert plots.live_summary(record)["mean_torque_nm"] == 1.0
    text = plots.summary_markdown(plots.live_summary(record), (6.0, 9.0))
    assert "| Mean torque | 1.0 | N·m |" in text and "0.00" in text


@pytest.mark.parametrize(
    ("path", "expected"),
    [
        ("/job/12", Selection("job", "12")),
        ("/viewer/assembly/thesis_sled/3", Selection("assembly", "thesis_sled", 3)),
        ("/?assembly=thesis_sled&revision=2", Selection("assembly", "thesis_sled", 2)),
        ("/?job=abc-1", Selection("job", "abc-1")),
        ("/", Selection()),
        ("/job/..%2f", Selection()),
        ("/assembly/x/notanumber", Selection()),
        ("/viewer/assembly/x?project=p1", Selection("assembly", "x", None, "p1")),
        ("/assembly/x/2?project=..%2Fetc", Selection("assembly", "x", 2, None)),
    ],
)
def test_parse_selection(path: str, expected: Selection) -> None:
    assert parse_selection(path) == expected


def test_parse_sse_lines_joins_data_and_skips_comments() -> None:
    lines = [
        ": keep-alive",
        "event: message",
        'data: {"seq": 1,',
        'data: "kind": "state"}',
        "",
        'data: {"seq": 2}',
    ]
    assert list(parse_sse_lines(iter(lines))) == [{"seq": 1, "kind": "state"}, {"seq": 2}]


def test_api_base_url_reaches_a_wildcard_bind_through_loopback() -> None:
    from telasto.config import Settings

    assert api_base_url(Settings(host="0.0.0.0", port=9000)) == "http://127.0.0.1:9000"
    assert api_base_url(Settings(host="::1", port=9000)) == "http://[::1]:9000"


TEMPLATE = {
    "name": "rs_t",
    "parameters": {"r_wheel_radius_mm": {"value": 90.0, "unit": "mm", "source": "t", "min": 20.0}},
    "hardpoints": {"hpl_r_wheel": {"x_mm": 1431.0, "y_mm": -166.0, "z_mm": -211.3, "source": "t"}},
    "contacts": {"rail_track": {"part_i": "rails", "part_j": "track", "material": "uhmw"}},
}


def test_editables_use_subsystem_values_over_template_defaults() -> None:
    subsystem = {"name": "rs", "parameters": {"r_wheel_radius_mm": {"value": 95.0, "estimate": "x"}}}
    found = {e.label: e for e in editables(TEMPLATE, subsystem)}
    assert found["r_wheel_radius_mm"].value == 95.0 and found["r_wheel_radius_mm"].minimum == 20.0
    assert found["hpl_r_wheel (hardpoint)"].value == (1431.0, -166.0, -211.3)
    assert found["rail_track (material)"].value == "uhmw"


def test_edited_subsystem_records_provenance_and_leaves_the_original() -> None:
    subsystem = {"name": "rs", "parameters": {}}
    edit = Editable("parameter", "teeth", 8, integer=True)
    changed = edited_subsystem(subsystem, edit, 9.4)
    assert changed["parameters"]["teeth"] == {"value": 9, "estimate": "changed interactively in the 3D view"}
    assert subsystem == {"name": "rs", "parameters": {}}
    moved = edited_subsystem(subsystem, Editable("hardpoint", "hpl_r_wheel", (0, 0, 0)), (1.0, -2.0, 3.0))
    assert moved["hardpoints"]["hpl_r_wheel"]["y_mm"] == -2.0
    assert edited_template(TEMPLATE, "rail_track", "steel")["contacts"]["rail_track"]["material"] == "steel"
    assert TEMPLATE["contacts"]["rail_track"]["material"] == "uhmw"


def test_preview_rig_applies_key_values() -> None:
    rig = make_rig()
    radius = preview_rig(rig, "rear_suspension", Editable("parameter", "r_wheel_radius_mm", 90.0), 120.0)
    assert [w.radius_m for w in radius.wheels if w.role == "rear_idler"] == [0.12]
    assert [w.radius_m for w in radius.wheels if w.role != "rear_idler"] == [w.radius_m for w in rig.wheels[:-1]]
    teeth = preview_rig(rig, "drive_sprocket", Editable("parameter", "teeth", 8, integer=True), 10)
    assert teeth.sprocket.teeth == 10
    tension = preview_rig(rig, "rear_suspension", Editable("parameter", "track_tension_n", 500.0), 800.0)
    assert tension.tensioner.target_tension_n == 800.0
    moved = preview_rig(rig, "rear_suspension", Editable("hardpoint", "hpl_r_wheel", (0, 0, 0)), (1500.0, -166, -200))
    assert [w.center for w in moved.wheels if w.role == "rear_idler"] == [(1.5, -0.2)]
    rail = preview_rig(rig, "rear_suspension", Editable("material", "rail_track", "uhmw"), "steel")
    assert rail.rail.material == "steel"


def test_sprocket_angle_integrates_the_pitch_line_speed() -> None:
    record = _record_with_samples(n=101, end=10.0)  # 36 km/h = 10 m/s at the pitch line throughout
    assert record.sprocket_angle_at(5.0, pitch_radius_m=0.1) == pytest.approx(500.0)
    assert record.sprocket_angle_at(-1.0, pitch_radius_m=0.1) == 0.0
