"""A run as the view sees it: the samples and poses (segments; a vehicle's bodies) so far, and a playback clock.

Both finished and running jobs fill a :class:`RunRecord` from the same job events
(``samples`` and ``poses``, docs/CONTRACTS.md); playback then reads frames from it by time.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Any

import numpy as np

SERIES = ("time_s", "sprocket_torque_nm", "sprocket_speed_kmh", "track_speed_kmh")
FINAL_STATES = frozenset({"succeeded", "failed", "diverged", "cancelled"})


@dataclass
class RunRecord:
    """Everything received of one run; appended to as events arrive (never rewritten)."""

    job_id: str
    state: str = "queued"
    progress: float = 0.0
    window_s: tuple[float, float] = (6.0, 9.0)
    summary: dict[str, Any] | None = None
    series: dict[str, list[float]] = field(default_factory=lambda: {name: [] for name in SERIES})
    pose_times_s: list[float] = field(default_factory=list)
    frames: list[np.ndarray] = field(default_factory=list)
    # a full-vehicle run: its bodies' names and, per frame, their poses (B, 3) (None: none came with it)
    body_names: list[str] = field(default_factory=list)
    body_frames: list[np.ndarray | None] = field(default_factory=list)
    last_seq: int = 0

    @property
    def finished(self) -> bool:
        return self.state in FINAL_STATES

    @property
    def duration_s(self) -> float:
        return self.pose_times_s[-1] if self.pose_times_s else 0.0

    def apply_event(self, event: dict[str, Any]) -> str:
        """Fold one job event in; returns its kind. Events already seen (by ``seq``) are ignored."""
        seq = int(event.get("seq", 0))
        if seq and seq <= self.last_seq:
            return "duplicate"
        self.last_seq = max(self.last_seq, seq)
        kind = str(event.get("kind", ""))
        data = event.get("data") or {}
        if kind == "samples":
            self._add_samples(data)
        elif kind == "poses":
            self._add_poses(data)
        elif kind in ("state", "progress"):
            self._apply_state(data)
        return kind

    def _add_samples(self, data: dict[str, Any]) -> None:
        times = list(data.get("time_s", []))
        for name in SERIES:
            values = list(data.get(name, []))
            # A missing series is padded with NaN so every column stays as long as time_s.
            self.series[name].extend(values if len(values) == len(times) else [float("nan")] * len(times))

    def _add_poses(self, data: dict[str, Any]) -> None:
        names, bodies = list(data.get("body_names") or []), list(data.get("bodies") or [])
        if names:
            self.body_names = [str(n) for n in names]
        for i, (time_s, frame) in enumerate(zip(data.get("times_s", []), data.get("frames", []), strict=False)):
            if self.pose_times_s and time_s <= self.pose_times_s[-1]:
                continue
            self.pose_times_s.append(float(time_s))
            self.frames.append(np.asarray(frame, dtype=float))
            body = np.asarray(bodies[i], dtype=float) if i < len(bodies) else None
            self.body_frames.append(body if body is not None and body.shape == (len(names), 3) else None)

    def bodies_at(self, index: int) -> dict[str, np.ndarray]:
        """The body poses (name -> x_m, z_m, angle_rad) of frame ``index``; empty for a type-1 run."""
        body = self.body_frames[index] if 0 <= index < len(self.body_frames) else None
        if body is None or len(body) != len(self.body_names):
            return {}
        return {name: body[k] for k, name in enumerate(self.body_names)}

    def _apply_state(self, data: dict[str, Any]) -> None:
        self.state = str(data.get("state", self.state))
        if "progress" in data:
            self.progress = float(data["progress"])
        elif "fraction" in data:
            self.progress = float(data["fraction"])
        if data.get("summary"):
            self.summary = dict(data["summary"])
        window = data.get("window_s") or (data.get("settings") or {}).get("window_s")
        if window and len(window) == 2:
            self.window_s = (float(window[0]), float(window[1]))

    def apply_job(self, job: dict[str, Any]) -> None:
        """Take state, progress, settings and summary from a public job (GET /api/jobs/{id})."""
        self._apply_state(job)

    def frame_index_at(self, time_s: float) -> int:
        """The last frame at or before ``time_s`` (0 before the first)."""
        if not self.pose_times_s:
            return 0
        return max(0, bisect.bisect_right(self.pose_times_s, time_s) - 1)

    def sprocket_angle_at(self, time_s: float, pitch_radius_m: float) -> float:
        """Sprocket angle (rad, side-view sense +x towards +z) at ``time_s``: the pitch-line speed integrated.

        A positive speed drives the lower run rearward (``telasto.frames``), i.e. turns the sprocket that way.
        """
        times = self.series_array("time_s")
        speeds = np.nan_to_num(self.series_array("sprocket_speed_kmh")) / 3.6 / pitch_radius_m
        count = int(np.searchsorted(times, time_s, side="right"))
        if count < 2:
            return 0.0
        t, w = times[:count], speeds[:count]
        return float(np.sum(0.5 * (w[1:] + w[:-1]) * np.diff(t)))

    def series_array(self, name: str) -> np.ndarray:
        return np.asarray(self.series[name], dtype=float)


@dataclass
class PlaybackClock:
    """Play, pause, scrub and speed of a recorded run; pure arithmetic driven by wall-clock steps."""

    time_s: float = 0.0
    playing: bool = False
    speed: float = 1.0
    loop: bool = True

    def advance(self, wall_dt_s: float, duration_s: float, follow_live: bool = False) -> float:
        """Move the clock on by ``wall_dt_s`` of wall time; a live run is followed at its newest frame."""
        if follow_live:
            self.time_s = duration_s
            return self.time_s
        if not self.playing or duration_s <= 0.0:
            return self.time_s
        self.time_s += wall_dt_s * self.speed
        if self.time_s > duration_s:
            if self.loop:
                self.time_s %= duration_s
            else:
                self.time_s, self.playing = duration_s, False
        return self.time_s

    def scrub(self, time_s: float, duration_s: float) -> float:
        self.time_s = min(max(0.0, time_s), max(duration_s, 0.0))
        return self.time_s
