"""Settings of one type-1 simulation run (validated): target speed, duration, averaging window, integrator."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

MAX_SPEED_KMH = 150.0
MAX_END_TIME_S = 600.0


class WarmStartSpec(BaseModel):
    """Start from the end state of ``from_rig`` run from rest for ``from_end_time_s`` at the same speed and solver
    settings (computed once and kept, sim/warm_start.py); the run's clock continues from that time."""

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    from_rig: dict[str, Any] = Field(description="the Type1Rig (JSON) whose steady state starts the run")
    from_end_time_s: float = Field(gt=0, le=60)


class SimSettings(BaseModel):
    """What to simulate and how. Times in s, speeds in km/h (track speed the controller aims for)."""

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)  # every number finite

    speed_kmh: float | None = Field(default=None, ge=0, le=MAX_SPEED_KMH)
    speed_schedule: tuple[tuple[float, float], ...] | None = Field(
        default=None, description="(time_s, speed_kmh) points, linearly interpolated, held after the last one"
    )
    end_time_s: float = Field(default=9.0, gt=0, le=MAX_END_TIME_S)
    window_s: tuple[float, float] = (6.0, 9.0)
    integrator: Literal["VelocityVerlet", "RK44"] = "VelocityVerlet"
    step_s: float | None = Field(default=None, ge=1e-6, le=1e-3, description="None: chosen from the rig")
    sample_rate_hz: float = Field(default=200.0, ge=1, le=10_000)
    pose_rate_hz: float = Field(default=30.0, ge=1, le=240)
    progress_interval_s: float = Field(default=0.1, gt=0, le=600)
    controller_every_steps: int = Field(
        default=4, ge=1, le=100, description="controller update period in steps (4: ~2.3 kHz, 230x its cut-off)"
    )
    max_path_deviation_m: float = Field(default=0.12, gt=0, description="a joint farther off its path diverged")
    threads: int = Field(default=1, ge=1, le=64)
    track_element: Literal["compiled", "exudyn"] = Field(
        default="compiled",
        description="the track's joints and contacts as one compiled element (sim/track_element.py, fastest) or "
        "as Exudyn connectors and GeneralContact (the reference formulation of the same laws)",
    )
    bodies_per_pitch: int = Field(
        default=1,
        ge=1,
        le=8,
        description="rigid bodies per belt pitch (sim/refine.py): 1 is the thesis' polygon; more bend the belt "
        "more smoothly round the wheels (compiled track element, isotropic joints only)",
    )
    connection_law: Literal["isotropic", "linear", "polynomial"] = Field(
        default="isotropic",
        description="segment connection (sim/chain.py): isotropic joint spring at the Table 1 secant (fastest), "
        "linearised joint-frame connector, or the Table 1 polynomial (reference, about twice the cost)",
    )

    warm_start: WarmStartSpec | None = Field(
        default=None, description="continue from a stored steady state (ensembles: the variant's nominal run)"
    )

    @model_validator(mode="after")
    def _check(self) -> SimSettings:
        if (self.speed_kmh is None) == (self.speed_schedule is None):
            raise ValueError("give exactly one of speed_kmh or speed_schedule")
        if self.speed_schedule is not None:
            _check_schedule(self.speed_schedule)
        start, end = self.window_s
        if self.warm_start is not None and not self.warm_start.from_end_time_s < start:
            raise ValueError("window_s must start after warm_start.from_end_time_s (the run continues from there)")
        if not 0 <= start < end <= self.end_time_s + 1e-12:
            raise ValueError(
                f"window_s {self.window_s} must satisfy 0 <= start < end <= end_time_s ({self.end_time_s})"
            )
        if self.bodies_per_pitch > 1 and (self.track_element, self.connection_law) != ("compiled", "isotropic"):
            raise ValueError("bodies_per_pitch > 1 needs track_element 'compiled' and connection_law 'isotropic'")
        if self.step_s is not None and self.step_s * 10 > self.end_time_s:
            raise ValueError("step_s must be at most a tenth of end_time_s")
        return self

    def target_speed_kmh(self, time_s: float) -> float:
        """The target track speed at ``time_s`` (km/h): constant or interpolated from the schedule."""
        if self.speed_schedule is None:
            return float(self.speed_kmh or 0.0)
        points = self.speed_schedule
        if time_s <= points[0][0]:
            return points[0][1]
        for (t0, v0), (t1, v1) in zip(points, points[1:], strict=False):
            if time_s <= t1:
                return v0 + (v1 - v0) * (time_s - t0) / (t1 - t0)
        return points[-1][1]

    def max_speed_kmh(self) -> float:
        if self.speed_schedule is None:
            return float(self.speed_kmh or 0.0)
        return max(v for _, v in self.speed_schedule)


def _check_schedule(points: tuple[tuple[float, float], ...]) -> None:
    if len(points) < 1:
        raise ValueError("speed_schedule needs at least one (time_s, speed_kmh) point")
    times = [t for t, _ in points]
    if any(t < 0 for t in times) or any(b <= a for a, b in zip(times, times[1:], strict=False)):
        raise ValueError("speed_schedule times must be >= 0 and strictly increasing")
    if any(not 0 <= v <= MAX_SPEED_KMH for _, v in points):
        raise ValueError(f"speed_schedule speeds must be within 0..{MAX_SPEED_KMH} km/h")
