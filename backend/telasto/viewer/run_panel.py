"""The run panel of one client: playback controls, torque and speed plots, summary numbers.

The panel only draws; the client session feeds it a :class:`RunRecord` and ticks it.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
import viser
import viser.uplot

from telasto.viewer import plots
from telasto.viewer.runs import PlaybackClock, RunRecord

SPEEDS = ("0.1x", "0.25x", "0.5x", "1x", "2x")
PLOT_INTERVAL_S = 0.3  # plots and summary are redrawn at most this often (uPlot resends all data)


def _placeholder() -> tuple[np.ndarray, ...]:
    """Two points instead of none: viser's uPlot keeps x bounds relative to the data span, and the span of an
    empty series (inf - inf) would poison every later update."""
    return (np.array([0.0, 1.0]), np.zeros(2), np.zeros(2))


def _axes(y_label: str) -> tuple[viser.uplot.Axis, ...]:
    return (viser.uplot.Axis(label="time (s)"), viser.uplot.Axis(label=y_label))


class RunPanel:
    """Play/pause, scrub and speed of a run, its live progress, plots and summary, inside ``gui``."""

    def __init__(self, gui: viser.GuiApi, on_frame: Callable[[int], None]) -> None:
        self._on_frame = on_frame
        self.clock = PlaybackClock()
        self._syncing = False  # True while the panel itself moves the slider (not the user)
        self._last_plot = 0.0
        self._last_frame = -1
        self._plotted_version = -1
        self._pitch_radius_m: float | None = None
        self._status = gui.add_markdown("Waiting for the run…")
        self._progress = gui.add_progress_bar(0.0, animated=True)
        with gui.add_folder("Playback"):
            self._play = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY, hint="play / pause the run")
            self._time = gui.add_slider("Time (s)", min=0.0, max=1.0, step=0.01, initial_value=0.0)
            self._speed = gui.add_dropdown("Speed", SPEEDS, initial_value="1x")
            self._follow = gui.add_checkbox("Follow live", initial_value=True, hint="show the newest frame")
        with gui.add_folder("Sprocket"):
            self._summary = gui.add_markdown(plots.summary_markdown({}, (6.0, 9.0)))
            self._torque = gui.add_uplot(
                _placeholder(),
                (
                    viser.uplot.Series(label="time"),
                    viser.uplot.Series(label="window mean", stroke="#e0712c", width=1.5),
                    viser.uplot.Series(label="torque (N·m)", stroke="#2f6fde", width=1.5),
                ),
                title="Sprocket torque",
                scales={"x": {"time": False}},
                axes=_axes("N·m"),
                aspect=1.6,
            )
            self._speed_plot = gui.add_uplot(
                _placeholder(),
                (
                    viser.uplot.Series(label="time"),
                    viser.uplot.Series(label="sprocket (km/h)", stroke="#2f6fde", width=1.5),
                    viser.uplot.Series(label="track (km/h)", stroke="#2aa876", width=1.5),
                ),
                title="Speed",
                scales={"x": {"time": False}},
                axes=_axes("km/h"),
                aspect=1.6,
            )
        self._play.on_click(lambda _: self._toggle_play())
        self._time.on_update(lambda _: self._scrubbed())
        self._speed.on_update(lambda _: self._set_speed())

    def start_run(self, pitch_radius_m: float) -> None:
        """Forget the previous run's clock and frame: a new run starts at its newest frame (live) or at 0."""
        self._pitch_radius_m = pitch_radius_m
        self.clock = PlaybackClock()
        self._last_frame, self._plotted_version = -1, -1
        self._follow.value = True  # type: ignore[misc]  # viser's setter is hidden from mypy

    def _toggle_play(self) -> None:
        self.clock.playing = not self.clock.playing
        self._follow.value = False  # type: ignore[misc]  # viser's setter is hidden from mypy
        self._play.label = "Pause" if self.clock.playing else "Play"
        self._play.icon = viser.Icon.PLAYER_PAUSE if self.clock.playing else viser.Icon.PLAYER_PLAY

    def _scrubbed(self) -> None:
        if self._syncing:
            return
        self._follow.value = False  # type: ignore[misc]  # viser's setter is hidden from mypy
        self.clock.scrub(float(self._time.value), float(self._time.max))

    def _set_speed(self) -> None:
        self.clock.speed = float(str(self._speed.value).rstrip("x"))

    def tick(self, record: RunRecord, version: int, wall_dt_s: float) -> None:
        """Advance the clock, move the track to the frame at the clock, redraw plots when data changed."""
        follow = bool(self._follow.value) and not record.finished
        time_s = self.clock.advance(wall_dt_s, record.duration_s, follow_live=follow)
        index = record.frame_index_at(time_s)
        if record.frames and index != self._last_frame:
            self._last_frame = index
            self._on_frame(index)
        self._sync_slider(record, time_s)
        now = time.monotonic()
        if version != self._plotted_version and now - self._last_plot >= PLOT_INTERVAL_S:
            self._plotted_version, self._last_plot = version, now
            self._redraw(record)

    def _sync_slider(self, record: RunRecord, time_s: float) -> None:
        self._syncing = True
        try:
            duration = max(record.duration_s, 0.01)
            if abs(float(self._time.max) - duration) > 1e-9:
                self._time.max = duration
            if abs(float(self._time.value) - time_s) >= 0.01:
                self._time.value = round(min(time_s, duration), 2)  # type: ignore[misc]  # viser's setter is hidden from mypy
        finally:
            self._syncing = False

    def _redraw(self, record: RunRecord) -> None:
        self._torque.data = plots.torque_plot_data(record)
        self._speed_plot.data = plots.speed_plot_data(record)
        summary = plots.live_summary(record, self._pitch_radius_m)
        self._summary.content = plots.summary_markdown(summary, record.window_s)
        self._progress.value = round(100.0 * min(max(record.progress, 0.0), 1.0), 1)  # type: ignore[misc]  # viser's setter is hidden from mypy
        self._progress.animated = not record.finished
        self._status.content = _status_text(record)


def _status_text(record: RunRecord) -> str:
    simulated = record.series["time_s"][-1] if record.series["time_s"] else 0.0
    frames = len(record.frames)
    return f"**Run {record.job_id}** · {record.state} · {simulated:.2f} s simulated · {frames} frames"
