"""Pydantic shapes of the job API: what a client submits and what it gets back (docs/CONTRACTS.md)."""

from __future__ import annotations

from datetime import datetime
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator
from telasto.sim_contract.settings import MAX_END_TIME_S, MAX_SPEED_KMH

JobState = Literal["queued", "running", "succeeded", "failed", "diverged", "cancelled"]

# The thesis evaluates over 6..9 s after the start-up transient; shorter runs use their second half.
DEFAULT_WINDOW_S = (6.0, 9.0)


class JobCreate(BaseModel):
    """A run request: an assembly revision and the simulation settings (every number finite)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    assembly: str = Field(min_length=1, max_length=200)
    revision: int | None = Field(default=None, ge=1, le=2**31 - 1, description="latest revision when null")
    speed_kmh: float | None = Field(default=None, gt=0, le=MAX_SPEED_KMH)
    speed_schedule: list[tuple[float, float]] | None = Field(
        default=None, min_length=1, max_length=1000, description="[[t_s, v_kmh], ...], t increasing"
    )
    end_time_s: float = Field(gt=0, le=MAX_END_TIME_S)
    window_s: tuple[float, float] | None = Field(default=None, description="evaluation window [a, b] in s")
    solver: dict[str, Any] | None = Field(default=None, description="extra SimSettings fields (integrator, step)")
    priority: int = Field(default=0, ge=-100, le=100, description="higher runs first")
    reuse: bool = Field(default=True, description="reuse the result of an identical finished run")

    @model_validator(mode="after")
    def _check_consistency(self) -> JobCreate:
        if (self.speed_kmh is None) == (self.speed_schedule is None):
            raise ValueError("give exactly one of speed_kmh and speed_schedule")
        if self.speed_schedule is not None:
            _check_schedule(self.speed_schedule, self.end_time_s)
        a, b = self.effective_window()
        if not 0 <= a < b <= self.end_time_s:
            raise ValueError(f"window_s [{a}, {b}] must satisfy 0 <= a < b <= end_time_s ({self.end_time_s})")
        return self

    def effective_window(self) -> tuple[float, float]:
        if self.window_s is not None:
            return self.window_s
        if self.end_time_s >= DEFAULT_WINDOW_S[1]:
            return DEFAULT_WINDOW_S
        return (self.end_time_s / 2, self.end_time_s)

    def sim_settings(self) -> dict[str, Any]:
        """The SimSettings fields of this run, as a plain dict (stored in the job row, hashed for reuse)."""
        settings: dict[str, Any] = dict(self.solver or {})
        settings.update(end_time_s=self.end_time_s, window_s=list(self.effective_window()))
        if self.speed_kmh is not None:
            settings["speed_kmh"] = self.speed_kmh
        else:
            settings["speed_schedule"] = [list(point) for point in self.speed_schedule or []]
        return settings


def _check_schedule(schedule: list[tuple[float, float]], end_time_s: float) -> None:
    times = [t for t, _ in schedule]
    if any(t1 <= t0 for t0, t1 in zip(times, times[1:], strict=False)):
        raise ValueError("speed_schedule times must increase strictly")
    if times[0] < 0 or times[-1] > end_time_s:
        raise ValueError("speed_schedule times must lie within [0, end_time_s]")
    if any(not 0 <= v <= MAX_SPEED_KMH for _, v in schedule):
        raise ValueError(f"speed_schedule speeds must lie within [0, {MAX_SPEED_KMH}] km/h")


class JobPublic(BaseModel):
    """A job as clients see it."""

    id: int
    state: JobState
    progress: float
    sim_time_s: float
    eta_s: float | None
    assembly: str
    revision: int
    assembly_hash: str
    settings: dict[str, Any]
    priority: int
    summary: dict[str, Any] | None
    error: str | None
    submitted_by: str
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None
    telasto_version: str
    exudyn_version: str
    attempts: int
    cancel_requested: bool
    reused_from: int | None
    project_id: int = Field(description="the project the job belongs to")
    cancelled_by: str | None = Field(default=None, description="who asked for the cancel")
    cancelled_at: datetime | None = None


class JobList(BaseModel):
    items: list[JobPublic]
    total: int


class JobEventPublic(BaseModel):
    """One entry of a job's event stream."""

    seq: int
    kind: Literal["state", "progress", "samples", "poses"]
    data: dict[str, Any]
