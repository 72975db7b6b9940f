"""An event stream sends a large batch (a page's catch-up) in slices, handing the event loop back in between.

Sending does not wait unless the socket pushes back: before, a catch-up batch of megabytes went out in one go
and twenty pages opening at once held every other request behind theirs. Checked by what runs in between, not
by a time."""

from __future__ import annotations

import asyncio
from typing import Any, cast

from sqlalchemy.orm import Session, sessionmaker
from telasto.api.live_events import LiveEvents, sse_frame
from telasto.api.routers import jobs as jobs_router
from telasto.auth.access import SYSTEM_SCOPE

FRAME_CHARS = 100_000  # a pose event of a few hundred frames


class CatchUpBatch:
    """Stands in for ``LiveEvents``: ten large events, then the final state (read in a thread: no window)."""

    def cached(self, *_args: Any) -> None:
        return None

    def batch(
        self, session: Session, job_id: int, seq: int, latest_poses: bool = False
    ) -> tuple[str, int, list[dict[str, Any]]]:
        frames = [
            {"seq": i, "kind": "poses", "data": None, "text": f"id: {i}\nevent: poses\ndata: {'0' * FRAME_CHARS}\n\n"}
            for i in range(1, 11)
        ]
        frames.append(sse_frame(11, "state", {"state": "succeeded"}))
        return "succeeded", 11, [frame for frame in frames if frame["seq"] > seq]


async def sent_kinds(latest_poses: bool) -> list[tuple[int, str]]:
    live = cast(LiveEvents, CatchUpBatch())
    access = jobs_router.StreamAccess(SYSTEM_SCOPE)
    stream = jobs_router._event_stream(live, sessionmaker(), access, 1, 0, latest_poses=latest_poses)
    return [(int(text.split()[1]), text.split()[3]) async for text in stream]


async def ticks_at_each_event() -> list[int]:
    """How often another task (another request) got the loop before each event of the stream was sent."""
    ticks = 0

    async def other_request() -> None:
        nonlocal ticks
        while True:
            ticks += 1
            await asyncio.sleep(0)

    other = asyncio.create_task(other_request())
    live = cast(LiveEvents, CatchUpBatch())
    access = jobs_router.StreamAccess(SYSTEM_SCOPE)
    seen = []
    try:
        async for _text in jobs_router._event_stream(live, sessionmaker(), access, job_id=1, after=0):
            seen.append(ticks)
    finally:
        other.cancel()
    return seen


def test_a_catch_up_batch_lets_other_requests_run_between_its_large_events() -> None:
    assert FRAME_CHARS >= jobs_router.SEND_SLICE_CHARS
    seen = asyncio.run(ticks_at_each_event())
    assert len(seen) == 11, "every event was sent, the final state last"
    assert all(later > earlier for earlier, later in zip(seen[:10], seen[1:10], strict=False)), seen


def test_a_stream_asking_for_the_latest_poses_skips_the_older_ones_of_a_batch() -> None:
    assert asyncio.run(sent_kinds(latest_poses=False)) == [(i, "poses") for i in range(1, 11)] + [(11, "state")]
    assert asyncio.run(sent_kinds(latest_poses=True)) == [(10, "poses"), (11, "state")]


def test_small_events_go_out_joined_in_one_send_and_nothing_after_the_final_state() -> None:
    """A catch-up of hundreds of small events (progress, samples) is a few sends, not one per event; the
    texts arrive whole and in order, and a final state ends the stream even mid-batch."""
    small = [sse_frame(i, "progress", {"progress": i / 1000}) for i in range(1, 301)]
    final = sse_frame(301, "state", {"state": "succeeded"})
    after = sse_frame(302, "progress", {"progress": 1.0})
    slices = list(jobs_router.sse_slices([*small, final, after]))
    assert "".join(text for text, _, _ in slices) == "".join(e["text"] for e in [*small, final])
    assert len(slices) == 1 and slices[0][1:] == (301, True)
    big = [sse_frame(i, "poses", {"frames": "0" * FRAME_CHARS}) for i in range(1, 4)]
    tail = [sse_frame(i, "progress", {"progress": 0.5}) for i in (4, 5)]
    assert [(seq, final) for _, seq, final in jobs_router.sse_slices(big + tail)] == [
        (1, False),
        (2, False),
        (3, False),
        (5, False),  # the small tail in one send, the stream's seq at its end
    ]
