"""Request and response shapes of ``/api/jobs`` (defined with the queue in ``telasto_jobs.schemas``).

The API's ``JobCreate`` narrows the queue's: Python's JSON reader accepts ``NaN`` and ``Infinity``, which the
queue's model lets through in a speed schedule's times and in ``solver`` values (the simulation settings accept
an infinite ``max_path_deviation_m``); the job row's settings hash then fails to write them (a 500). Here
every number of a run request must be finite, and a pinned revision must fit the database's INTEGER.
"""

from __future__ import annotations

from typing import Any

from pydantic import Field, FiniteFloat, field_validator
from telasto_jobs.interface import JobCreate as QueueJobCreate
from telasto_jobs.interface import JobEventPublic, JobList, JobPublic, JobState

from telasto.library.specs.common import RevisionNumber, require_finite_values

__all__ = ["JobCreate", "JobEventPublic", "JobList", "JobPublic", "JobState"]


class JobCreate(QueueJobCreate):
    """A run request as the API accepts it: the queue's fields, every number finite."""

    revision: RevisionNumber | None = Field(default=None, description="latest revision when null")
    speed_schedule: list[tuple[FiniteFloat, FiniteFloat]] | None = Field(
        default=None, min_length=1, max_length=1000, description="[[t_s, v_kmh], ...], t increasing"
    )
    window_s: tuple[FiniteFloat, FiniteFloat] | None = Field(default=None, description="evaluation window [a, b] s")

    @field_validator("solver")
    @classmethod
    def _finite_solver_values(cls, solver: dict[str, Any] | None) -> dict[str, Any] | None:
        if solver is not None and "warm_start" in solver:
            # a warm start's source rig is the robust study's own variant (uncertainty/queued.py submits it
            # through the queue's interface); a job request naming any rig there would run a design that is
            # not in the library under an assembly's name
            raise ValueError("solver.warm_start is set by robust studies, not by a job request")
        return require_finite_values(solver, "solver")
