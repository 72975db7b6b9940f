"""Worker side of live streaming: buffer the simulation's progress and write ``job_events`` rows.

The simulation calls back about every 0.1 simulated s; rows are written at most every ``interval_s`` wall
seconds (samples and poses accumulate in between) so a fast run does not flood the database. Poses are thinned
to at most ``POSE_FPS`` frames per simulated second; a full-vehicle run's body poses travel with their frames.
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any, Protocol

from sqlalchemy.exc import DBAPIError, DisconnectionError
from telasto.db.session import database_unavailable, write_refused

from telasto_jobs import repository
from telasto_jobs.db import SessionFactory
from telasto_jobs.repository import EventSpec, Progress

POSE_FPS = 30.0
LOG = logging.getLogger("telasto.jobs.streaming")


class StopSignal(Protocol):
    def should_stop(self) -> bool: ...


class ProgressPublisher:
    """The ``on_progress`` callback handed to the simulation."""

    def __init__(self, sessions: SessionFactory, job_id: int, owner: str, interval_s: float, stop: StopSignal) -> None:
        self.sessions = sessions
        self.job_id = job_id
        self.owner = owner
        self.interval_s = interval_s
        self.stop = stop
        self.lost = False
        self._samples: dict[str, list[float | None]] = {}
        self._pose_times: list[float] = []
        self._pose_frames: list[Any] = []
        self._body_names: list[str] = []  # a full-vehicle run's bodies (type 1: none)
        self._body_frames: list[Any] = []
        self._last_pose_time = -float("inf")
        self._progress: Progress | None = None
        self._last_flush = time.monotonic()

    def on_progress(self, event: Any) -> bool:
        """Collect one simulation event; False stops the simulation (cancel requested or lease lost)."""
        self._collect(event)
        if time.monotonic() - self._last_flush >= self.interval_s:
            self.flush()
        return not (self.lost or self.stop.should_stop())

    def _collect(self, event: Any) -> None:
        fraction = float(min(max(event.fraction, 0.0), 1.0))
        wall = float(event.wall_time_s)
        eta = wall * (1.0 - fraction) / fraction if fraction > 0 else None
        self._progress = Progress(fraction=fraction, sim_time_s=float(event.sim_time_s), eta_s=eta)
        for name, values in (getattr(event, "samples", None) or {}).items():
            self._samples.setdefault(name, []).extend(_finite(v) for v in values)
        self._collect_poses(getattr(event, "poses", None) or {})

    def _collect_poses(self, poses: dict[str, Any]) -> None:
        """Thin the frames to ``POSE_FPS``; the bodies of a vehicle frame stay with it."""
        names, bodies = list(poses.get("body_names") or []), list(poses.get("bodies") or [])
        if names and len(bodies) == len(poses.get("times_s", [])):
            self._body_names = [str(n) for n in names]
        else:
            bodies = []
        for i, (t, frame) in enumerate(zip(poses.get("times_s", []), poses.get("frames", []), strict=False)):
            if t >= self._last_pose_time + 1.0 / POSE_FPS - 1e-9:
                self._pose_times.append(float(t))
                self._pose_frames.append(_as_lists(frame))
                if bodies:
                    self._body_frames.append(_as_lists(bodies[i]))
                self._last_pose_time = float(t)

    def pending_events(self) -> list[EventSpec]:
        if self._progress is None:
            return []
        progress = self._progress
        events: list[EventSpec] = [
            (
                "progress",
                {"progress": progress.fraction, "sim_time_s": progress.sim_time_s, "eta_s": progress.eta_s},
            )
        ]
        if any(self._samples.values()):
            events.append(("samples", self._samples))
        if self._pose_times:
            data: dict[str, Any] = {"times_s": self._pose_times, "frames": self._pose_frames}
            if self._body_names and len(self._body_frames) == len(self._pose_times):
                data.update(body_names=self._body_names, bodies=self._body_frames)
            events.append(("poses", data))
        return events

    def has_pending(self) -> bool:
        return self._progress is not None and not self.lost

    def flush(self, strict: bool = False) -> None:
        """Write what was collected since the last flush (one transaction).

        While the database is away the buffer is kept and written by a later flush (``strict``: raise instead,
        for the final write that must land); a write the database refuses for good (disk full) is dropped, the
        run goes on and its result decides the job."""
        events = self.pending_events()
        self._last_flush = time.monotonic()
        if not events or self._progress is None or self.lost:
            return
        try:
            with self.sessions() as session:
                owned = repository.record_progress(session, self.job_id, self.owner, self._progress, events)
        except (DBAPIError, DisconnectionError) as exc:
            if database_unavailable(exc):
                LOG.warning("job %s: progress kept for later, database unavailable: %s", self.job_id, exc.args[:1])
                if strict:
                    raise
                return
            if not write_refused(exc):
                raise
            LOG.error("job %s: progress dropped, the database refused it: %s", self.job_id, exc.args[:1])
            owned = True
        self.lost = not owned
        self._samples, self._pose_times, self._pose_frames, self._progress = {}, [], [], None
        self._body_frames = []


def _finite(value: Any) -> float | None:
    """Strict JSON (PostgreSQL's json type, SSE clients) has no NaN or infinity: they travel as null."""
    number = float(value)
    return number if math.isfinite(number) else None


def _as_lists(frame: Any) -> list[list[float | None]]:
    return [[_finite(v) for v in row] for row in frame]
