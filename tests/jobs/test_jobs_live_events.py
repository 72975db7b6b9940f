"""``LiveEvents``: streams of one job share one database read per poll interval, and access stays per stream."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import pytest
from sqlalchemy.orm import Session, sessionmaker
from telasto.api.live_events import LiveEvents
from telasto.auth.access import Principal, Scope, bind_scope
from telasto_jobs import interface
from telasto_jobs.errors import JobNotFoundError
from telasto_jobs.queue import JobQueue
from telasto_jobs.schemas import JobCreate
from telasto_jobs.worker import WorkerConfig, execute_job

from .fake_runner import run as fake_run
from .rigs import fake_resolver


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def finished_job(sessions: sessionmaker[Session], queue: JobQueue) -> int:
    with sessions() as session:
        request = JobCreate(assembly="sled", speed_kmh=20.0, end_time_s=0.3)
        job_id = interface.submit(session, request, "tester", queue=queue, resolver=fake_resolver).id
    execute_job(job_id, sessions, runner=fake_run, config=WorkerConfig(lease_s=5.0, publish_interval_s=0.0))
    return job_id


def test_streams_share_one_read_per_interval(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    job_id = finished_job(sessions, queue)
    clock = Clock()
    live = LiveEvents(max_age_s=0.2, clock=clock)
    with sessions() as session:
        expected = [(e.seq, e.kind) for e in interface.events_after(session, job_id, 0)]
        state, last, frames = live.batch(session, job_id, 0)
        assert (state, last, [(f["seq"], f["kind"]) for f in frames]) == ("succeeded", len(expected), expected)
        assert frames[0]["text"].startswith('id: 1\nevent: state\ndata: {"seq": 1, ')
        for seq in (0, 3, last):  # other streams, at or after the window's start, within the interval
            assert [f["seq"] for f in live.batch(session, job_id, seq)[2]] == list(range(seq + 1, last + 1))
        assert live.reads == 1
        clock.now += 0.2  # the window is old: the next poll reads again
        live.batch(session, job_id, last)
        assert live.reads == 2
        live.batch(session, job_id, 0)  # before the window's start: a late client reads the database
        assert live.reads == 3


def test_a_stream_that_cannot_read_the_project_gets_404_from_the_window(
    sessions: sessionmaker[Session], queue: JobQueue
) -> None:
    job_id = finished_job(sessions, queue)
    live = LiveEvents(max_age_s=60.0, clock=Clock())
    with sessions() as session:
        live.batch(session, job_id, 0)
    with sessions() as session:
        bind_scope(session, Scope(Principal("stranger", roles={}), None, "default"))
        with pytest.raises(JobNotFoundError):
            live.batch(session, job_id, 0)
    assert live.reads == 1  # refused from the window, not by a new read


def test_a_catch_up_read_is_not_shared(
    sessions: sessionmaker[Session], queue: JobQueue, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A read cut at the batch size did not reach the newest event: a stream at the tip must not be answered
    from it (it would see nothing new), so it is not kept."""
    import telasto.api.live_events as live_events

    job_id = finished_job(sessions, queue)
    monkeypatch.setattr(live_events, "BATCH_EVENTS", 3)
    live = LiveEvents(max_age_s=60.0, clock=Clock())
    with sessions() as session:
        assert [f["seq"] for f in live.batch(session, job_id, 0)[2]] == [1, 2, 3]
        last = live.batch(session, job_id, 6)[1]  # the tip (a short batch): kept as the window
        assert [f["seq"] for f in live.batch(session, job_id, 3)[2]] == [4, 5, 6]  # not from the tip window
    assert live.reads == 3 and last > 6


def test_streams_catching_up_together_share_each_full_batch(
    sessions: sessionmaker[Session], queue: JobQueue, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Twenty pages opened at once read the same history batches: a full batch is read once for all of them
    within CATCH_UP_AGE_S, then again; access is still checked per stream."""
    import telasto.api.live_events as live_events

    job_id = finished_job(sessions, queue)
    monkeypatch.setattr(live_events, "BATCH_EVENTS", 3)
    clock = Clock()
    live = LiveEvents(max_age_s=0.2, clock=clock)
    with sessions() as session:
        for _ in range(5):
            assert [f["seq"] for f in live.batch(session, job_id, 0)[2]] == [1, 2, 3]
        assert live.reads == 1
        bind_scope(session, Scope(Principal("stranger", roles={}), None, "default"))
        with pytest.raises(JobNotFoundError):
            live.batch(session, job_id, 0)
    clock.now += live_events.CATCH_UP_AGE_S
    with sessions() as session:
        live.batch(session, job_id, 0)
    assert live.reads == 2


def test_a_frame_spliced_from_the_stored_text_is_the_encoded_frame(
    sessions: sessionmaker[Session], queue: JobQueue
) -> None:
    """The streams send the data's stored JSON text as it is: the same JSON as decoding and encoding it again,
    for every event of a finished run (progress, samples, poses and the final state)."""
    import json

    from telasto.api.live_events import sse_frame, sse_frame_from_text
    from telasto_jobs import repository

    job_id = finished_job(sessions, queue)
    with sessions() as session:
        decoded = {e.seq: e for e in interface.events_after(session, job_id, 0)}
        texts = repository.event_texts_after(session, job_id, 0)
    assert [seq for seq, _, _ in texts] == sorted(decoded) and {k for _, k, _ in texts} >= {"state", "poses"}
    for seq, kind, text in texts:
        spliced, encoded = sse_frame_from_text(seq, kind, text), sse_frame(seq, kind, decoded[seq].data)
        head, _, body = spliced["text"].partition("data: ")
        assert head == f"id: {seq}\nevent: {kind}\n" and body.endswith("\n\n") and "\n" not in body[:-2]
        assert json.loads(body) == json.loads(encoded["text"].partition("data: ")[2])
        assert (spliced["data"] == decoded[seq].data) if kind == "state" else spliced["data"] is None


def test_a_stored_text_with_a_line_break_is_encoded_again() -> None:
    """SSE splits data at line breaks: such a text (pretty-printed JSON) is decoded and encoded on one line."""
    from telasto.api.live_events import sse_frame_from_text

    frame = sse_frame_from_text(7, "progress", '{\n  "progress": 0.5\n}')
    line = '{"seq": 7, "kind": "progress", "data": {"progress": 0.5}}'
    assert frame["text"] == f"id: 7\nevent: progress\ndata: {line}\n\n"


@pytest.mark.parametrize("limit", [1, 2, 3, 5, 500])
def test_a_thinned_batch_is_the_full_batch_without_its_older_poses(
    sessions: sessionmaker[Session], queue: JobQueue, limit: int
) -> None:
    """``poses=latest`` reads (seq, kind) first and the data of the kept events only: the same events as
    thinning the full batch (every event but the poses, of which the last; the batch's last event always), and
    the same batch size, for every cut of the history."""
    from telasto.api.routers.jobs import latest_poses_only
    from telasto_jobs import repository

    job_id = finished_job(sessions, queue)
    with sessions() as session:
        last = interface.stream_batch(session, job_id, 0)[1]
        for seq in range(last):
            full = repository.event_texts_after(session, job_id, seq, limit)
            size, thin = repository.event_texts_latest_poses(session, job_id, seq, limit)
            as_events = [{"seq": s, "kind": k, "text": t} for s, k, t in full]
            expected = [(e["seq"], e["kind"], e["text"]) for e in latest_poses_only(as_events)]
            assert not full or expected[-1] == full[-1]  # the batch's end, whatever its kind: the stream's seq
            assert (size, thin) == (len(full), expected)
        assert sum(kind == "poses" for _, kind, _ in repository.event_texts_after(session, job_id, 0)) > 1


def test_a_thinned_read_answers_only_streams_that_want_the_latest_poses(
    sessions: sessionmaker[Session], queue: JobQueue
) -> None:
    job_id = finished_job(sessions, queue)
    live = LiveEvents(max_age_s=60.0, clock=Clock())
    with sessions() as session:
        all_kinds = [f["kind"] for f in live.batch(session, job_id, 0)[2]]
        thin = live.batch(session, job_id, 0, latest_poses=True)[2]  # answered from the full window
        assert live.reads == 1 and [f["kind"] for f in thin] == all_kinds
    live = LiveEvents(max_age_s=60.0, clock=Clock())
    with sessions() as session:
        thin = live.batch(session, job_id, 0, latest_poses=True)[2]
        assert [f["kind"] for f in thin].count("poses") == 1 < all_kinds.count("poses")
        live.batch(session, job_id, 0, latest_poses=True)  # another page of the run: shared
        assert live.reads == 1
        assert [f["kind"] for f in live.batch(session, job_id, 0)[2]] == all_kinds  # a full stream reads again
        assert live.reads == 2


def test_a_poll_the_window_answers_takes_no_thread(
    sessions: sessionmaker[Session], queue: JobQueue, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Twenty streams poll five times a second: a poll the shared window answers stays on the event loop; a
    database read, or a token's look-up that is due, goes to a thread."""
    import asyncio

    import anyio.to_thread
    from telasto.api.routers import jobs as jobs_router
    from telasto.auth.access import SYSTEM_SCOPE

    job_id = finished_job(sessions, queue)
    live = LiveEvents(max_age_s=60.0, clock=Clock())
    with sessions() as session:
        expected = live.batch(session, job_id, 0)[2]
    hops: list[str] = []
    real = anyio.to_thread.run_sync

    async def counting(func: object, *args: object, **kwargs: object) -> object:
        hops.append(getattr(func, "__name__", "?"))
        return await real(func, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(anyio.to_thread, "run_sync", counting)
    events, exhausted = asyncio.run(
        jobs_router._poll(live, sessions, jobs_router.StreamAccess(SYSTEM_SCOPE), job_id, 0, False)
    )
    assert (events, exhausted, hops) == (expected, False, [])

    class DueAccess(jobs_router.StreamAccess):
        def due(self) -> bool:  # a token look-up is due (its own test: tests/auth, a revoked stream)
            return True

        def bind(self, session: Session) -> None:
            bind_scope(session, self.scope)

    assert asyncio.run(jobs_router._poll(live, sessions, DueAccess(SYSTEM_SCOPE), job_id, 0, False))[0] == expected
    assert hops == ["_fetch_events"]


def test_streams_asking_for_the_same_batch_at_once_make_one_read(
    sessions: sessionmaker[Session], queue: JobQueue, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Twenty pages opening together all ask for the run's history from seq 0 at the same moment: the first
    reads it, the others wait for its window instead of reading the same rows beside it."""
    job_id = finished_job(sessions, queue)
    live = LiveEvents(max_age_s=60.0, clock=Clock())
    real = interface.stream_batch
    together = threading.Barrier(4)

    def slow_read(*args: Any, **kwargs: Any) -> Any:
        time.sleep(0.3)  # long enough for the other three to arrive while it runs
        return real(*args, **kwargs)

    monkeypatch.setattr(interface, "stream_batch", slow_read)

    def stream() -> list[int]:
        with sessions() as session:
            bind_scope(session, Scope(Principal(name="admin", everywhere=True), None, "default", False))
            together.wait()
            return [frame["seq"] for frame in live.batch(session, job_id, 0)[2]]

    with ThreadPoolExecutor(4) as pool:
        answers = list(pool.map(lambda _: stream(), range(4)))
    assert live.reads == 1
    assert answers[0] and all(answer == answers[0] for answer in answers)
