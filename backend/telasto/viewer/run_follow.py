"""After "Save and run" in the design panel: the new run's progress, then its torque and power beside the
previous revision's run of the same assembly at the same speed (markdown lines for the panel)."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, Protocol

FINAL_STATES = ("succeeded", "failed", "diverged", "cancelled")


class JobSource(Protocol):
    def job(self, job_id: str) -> dict[str, Any]: ...

    def recent_jobs(self, limit: int = 30) -> list[dict[str, Any]]: ...


def progress_line(job: dict[str, Any]) -> str:
    """``Run **9** (r2) · running 40 % (2.0 of 5.0 s simulated)``."""
    end_s = float(job.get("settings", {}).get("end_time_s") or 0.0)
    done = f" ({float(job.get('sim_time_s') or 0.0):.1f} of {end_s:.1f} s simulated)" if end_s else ""
    percent = round(100 * float(job.get("progress") or 0.0))
    return f"Run **{job['id']}** (r{job.get('revision')}) · {job.get('state', 'queued')} {percent} %{done}"


def _speed(job: dict[str, Any]) -> Any:
    return job.get("settings", {}).get("speed_kmh")


def previous_run(jobs: list[dict[str, Any]], job: dict[str, Any]) -> dict[str, Any] | None:
    """The latest succeeded run of the same assembly at the same speed on an earlier revision."""
    earlier = [
        other
        for other in jobs
        if other.get("assembly") == job.get("assembly")
        and other.get("state") == "succeeded"
        and _speed(other) == _speed(job)
        and (other.get("revision") or 0) < (job.get("revision") or 0)
        and other.get("summary")
    ]
    return max(earlier, key=lambda other: (other["revision"], other["id"]), default=None)


def _figures(job: dict[str, Any]) -> tuple[float, float]:
    summary = job["summary"]
    return float(summary["mean_torque_nm"]), float(summary["power_w"])


def comparison_line(job: dict[str, Any], previous: dict[str, Any] | None) -> str:
    """The finished run's mean sprocket torque and power, and the previous revision's beside them."""
    head = f"Run **{job['id']}** (r{job.get('revision')}, {_speed(job)} km/h)"
    link = f" · [open its page](/runs/{job['id']})"
    if job.get("state") != "succeeded" or not job.get("summary"):
        return f"{head}: {job.get('state')} {job.get('error') or ''}".rstrip() + link
    torque, power = _figures(job)
    line = f"{head}: **{torque:.2f} N·m**, **{power:.0f} W**"
    if previous is None:
        return f"{line} · no earlier revision's run at this speed to compare with{link}"
    old_torque, old_power = _figures(previous)
    change = f" ({100 * (torque - old_torque) / old_torque:+.1f} % torque)" if old_torque else ""
    return (
        f"{line} · r{previous['revision']} (run {previous['id']}): {old_torque:.2f} N·m, {old_power:.0f} W"
        f"{change}{link}"
    )


def follow(
    source: JobSource, job_id: str, show: Callable[[str], None], poll_s: float = 0.5, timeout_s: float = 3600.0
) -> None:
    """Show the run's progress until it ends, then the comparison with the previous revision's run."""
    deadline = time.monotonic() + timeout_s
    while True:
        job = source.job(job_id)
        if job.get("state") in FINAL_STATES or time.monotonic() > deadline:
            break
        show(progress_line(job))
        time.sleep(poll_s)
    show(comparison_line(job, previous_run(source.recent_jobs(limit=200), job)))
