"""The design panel's follow-up of a run: progress lines, then torque and power beside the previous revision's."""

from __future__ import annotations

from typing import Any

from telasto.viewer.run_follow import comparison_line, follow, previous_run, progress_line


def _job(
    job_id: int,
    revision: int,
    state: str = "succeeded",
    torque: float = 10.0,
    power: float = 120.0,
    speed: float = 25.0,
    assembly: str = "demo",
    progress: float = 1.0,
) -> dict[str, Any]:
    summary = {"mean_torque_nm": torque, "power_w": power} if state == "succeeded" else None
    settings = {"speed_kmh": speed, "end_time_s": 5.0}
    return {
        "id": job_id,
        "revision": revision,
        "state": state,
        "assembly": assembly,
        "progress": progress,
        "sim_time_s": 5.0 * progress,
        "settings": settings,
        "summary": summary,
    }


class SteppingSource:
    """A job that is queued, then running, then succeeded; the list holds earlier runs."""

    def __init__(self, states: list[dict[str, Any]], others: list[dict[str, Any]]) -> None:
        self.states, self.others = states, others

    def job(self, job_id: str) -> dict[str, Any]:
        return self.states.pop(0) if len(self.states) > 1 else self.states[0]

    def recent_jobs(self, limit: int = 30) -> list[dict[str, Any]]:
        return [*self.others, self.states[0]]


def test_the_previous_run_is_the_latest_earlier_revision_at_the_same_speed() -> None:
    new = _job(9, 3)
    jobs = [_job(1, 1), _job(5, 2), _job(6, 2, speed=50.0), _job(7, 2, state="failed"), _job(8, 2, assembly="x"), new]
    assert previous_run(jobs, new)["id"] == 5
    assert previous_run([new], new) is None


def test_follow_shows_progress_then_the_comparison() -> None:
    shown: list[str] = []
    states = [
        _job(9, 2, state="queued", progress=0.0),
        _job(9, 2, state="running", progress=0.4),
        _job(9, 2, torque=9.0, power=108.0),
    ]
    follow(SteppingSource(states, [_job(4, 1, torque=10.0, power=120.0)]), "9", shown.append, poll_s=0.0)
    assert shown[0] == "Run **9** (r2) · queued 0 % (0.0 of 5.0 s simulated)"
    assert shown[1] == "Run **9** (r2) · running 40 % (2.0 of 5.0 s simulated)"
    assert shown[-1] == (
        "Run **9** (r2, 25.0 km/h): **9.00 N·m**, **108 W** · r1 (run 4): 10.00 N·m, 120 W "
        "(-10.0 % torque) · [open its page](/runs/9)"
    )


def test_a_failed_or_first_run_says_so() -> None:
    failed = {**_job(3, 1, state="failed"), "error": "diverged at 1.2 s"}
    assert comparison_line(failed, None).startswith("Run **3** (r1, 25.0 km/h): failed diverged at 1.2 s")
    assert "no earlier revision's run" in comparison_line(_job(3, 1), None)
    assert progress_line(_job(3, 1, state="running", progress=0.5)).endswith("running 50 % (2.5 of 5.0 s simulated)")
