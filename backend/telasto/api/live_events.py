"""The newest events of each running job, read from the database once per poll and shared by all its streams.

Twenty pages following the same run used to poll it twenty times every 0.2 s, each poll reading the events and
encoding the (large) pose events to JSON again. ``LiveEvents`` keeps, per job, what the last poll read: the
job's state, its last seq, its project and the events after the seq that poll started from, encoded once.
Only a read that reached the newest event is kept as the job's window. A stream asking for events after a seq
inside that window, less than ``max_age_s`` after it was read, is answered from it. A full catch-up batch (a
late client reading the history) is kept ``CATCH_UP_AGE_S`` for streams asking after the same seq; any other
read goes to the database, once for all the streams asking for the same batch at the same moment (the
others wait for it). A stream that shows only the newest pose (``?poses=latest``, the run page) reads
a catch-up without the data of the pose events it would drop; such a thinned read answers only such streams.
Access stays per stream: the caller's session scope must be able to read the job's project.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import telasto_jobs.interface as interface
from sqlalchemy.orm import Session
from telasto_jobs.interface import JobNotFoundError

from telasto.auth.access import READ, Scope, scope_of

EVICT_AFTER_S = 30.0
BATCH_EVENTS = 500
# Pages opened together (twenty at once in the load benchmark) each read a run's whole history from seq 0, in
# the same batches: a full batch (events that never change) is kept this long for the others, at most this many.
CATCH_UP_AGE_S = 5.0
CATCH_UP_BATCHES = 32
# Twenty streams opening at once asked for the same batch together: up to STREAM_THREADS of them read it from
# the database side by side before the first had kept it. Now one reads, the others wait this long at most.
SAME_READ_WAIT_S = 5.0


def sse_frame(seq: int, kind: str, data: dict[str, Any]) -> dict[str, Any]:
    """One event and its SSE text (``id``, ``event``, ``data`` lines)."""
    text = json.dumps({"seq": seq, "kind": kind, "data": data}, allow_nan=False)
    return {"seq": seq, "kind": kind, "data": data, "text": f"id: {seq}\nevent: {kind}\ndata: {text}\n\n"}


def sse_frame_from_text(seq: int, kind: str, data_text: str) -> dict[str, Any]:
    """The same frame from the data's stored JSON text, spliced in as it is (the stored text is strict JSON:
    the worker writes no NaN). Only a ``state`` event's data is parsed (the stream ends on a final state);
    a text with a line break (SSE would split it) is encoded again."""
    if kind == "state" or "\n" in data_text or "\r" in data_text:
        return sse_frame(seq, kind, json.loads(data_text))
    text = f'{{"seq": {seq}, "kind": {json.dumps(kind)}, "data": {data_text}}}'
    return {"seq": seq, "kind": kind, "data": None, "text": f"id: {seq}\nevent: {kind}\ndata: {text}\n\n"}


@dataclass(frozen=True)
class Window:
    read_at: float
    after: int  # the frames are every event with seq > after (up to what the read found)
    state: str
    last_seq: int
    project_id: int
    frames: tuple[dict[str, Any], ...]
    all_poses: bool = True  # False: read for ``latest_poses`` streams (only the last pose event kept)


class LiveEvents:
    """Per-job windows of recent events (one per app, on ``app.state``); thread-safe."""

    def __init__(self, max_age_s: float, clock: Callable[[], float] = time.monotonic) -> None:
        self.max_age_s = max_age_s
        self.clock = clock
        self.reads = 0  # database reads made (the benchmark and the tests look at it)
        self._windows: dict[int, Window] = {}
        self._catch_up: dict[tuple[int, int, bool], Window] = {}  # full batches by (job, after, latest poses)
        self._reading: dict[tuple[int, int, bool], threading.Event] = {}  # reads under way, by the same key
        self._lock = threading.Lock()

    def batch(
        self, session: Session, job_id: int, seq: int, latest_poses: bool = False
    ) -> tuple[str, int, list[dict[str, Any]]]:
        """(state, last seq, frames after ``seq``) for a session whose scope may read the job (404 else).

        ``latest_poses``: the stream shows only the newest pose (``?poses=latest``); a catch-up read then
        skips the data of the batch's other pose events (the newest events' window is shared as it is)."""
        scope = scope_of(session)
        answer = self.cached(scope, job_id, seq, latest_poses)
        if answer is not None:
            return answer
        key = (job_id, seq, latest_poses)
        with self._lock:
            reading = self._reading.get(key)
            mine = reading is None
            if reading is None:
                reading = self._reading[key] = threading.Event()
        if not mine:  # the same read is under way for another stream: wait for it, then share its window
            reading.wait(SAME_READ_WAIT_S)
            answer = self.cached(scope, job_id, seq, latest_poses)
            if answer is not None:
                return answer
        try:
            window = self._read(session, job_id, seq, self.clock(), latest_poses)
        finally:
            if mine:
                with self._lock:
                    del self._reading[key]
                reading.set()
        return window.state, window.last_seq, [frame for frame in window.frames if frame["seq"] > seq]

    def cached(
        self, scope: Scope, job_id: int, seq: int, latest_poses: bool = False
    ) -> tuple[str, int, list[dict[str, Any]]] | None:
        """``batch``'s answer from a kept window, or None when it takes a database read. No I/O: an event
        stream asks this on the event loop and goes to a worker thread only for a read (most polls of twenty
        streams are answered here, and each thread-pool hop is a wait for a thread and the GIL)."""
        now = self.clock()
        with self._lock:
            window = self._windows.get(job_id)
            if window is not None and not (window.all_poses or latest_poses):
                window = None  # a stream that shows every pose cannot be answered from a thinned read
            if window is None or now - window.read_at >= self.max_age_s or seq < window.after:
                window = self._catch_up.get((job_id, seq, latest_poses))
                window = window if window is not None and now - window.read_at < CATCH_UP_AGE_S else None
        if window is None:
            return None
        if not scope.can(READ, window.project_id):
            raise JobNotFoundError(f"job {job_id} does not exist")
        return window.state, window.last_seq, [frame for frame in window.frames if frame["seq"] > seq]

    def _read(self, session: Session, job_id: int, seq: int, now: float, latest_poses: bool) -> Window:
        state, last_seq, project_id, size, rows = interface.stream_batch(
            session, job_id, seq, BATCH_EVENTS, latest_poses=latest_poses
        )
        frames = tuple(sse_frame_from_text(event_seq, kind, text) for event_seq, kind, text in rows)
        window = Window(now, seq, state, last_seq, project_id, frames, all_poses=not latest_poses)
        with self._lock:
            self.reads += 1
            if size < BATCH_EVENTS:  # the tip: the newest events (a catch-up read, more to come, is not)
                self._windows[job_id] = window
            elif len(self._catch_up) < CATCH_UP_BATCHES:  # but it is the same for every stream asking after seq
                self._catch_up[(job_id, seq, latest_poses)] = window
            for old in [key for key, item in self._windows.items() if now - item.read_at > EVICT_AFTER_S]:
                del self._windows[old]
            for stale in [key for key, item in self._catch_up.items() if now - item.read_at >= CATCH_UP_AGE_S]:
                del self._catch_up[stale]
        return window
