"""The library's read routes cost a fixed number of queries: none per listed item (no N+1), and a revision's
item is not loaded again (the session's identity map holds objects weakly: an item only the route's helper
held was gone when the answer read ``row.item``). Counted on both backends, in embedded mode (no token)."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

from fastapi.testclient import TestClient
from sqlalchemy import Engine, event


@contextmanager
def statements(engine: Engine) -> Iterator[list[str]]:
    seen: list[str] = []

    def count(_conn: object, _cursor: object, statement: str, *_args: object) -> None:
        seen.append(statement)

    event.listen(engine, "before_cursor_execute", count)
    try:
        yield seen
    finally:
        event.remove(engine, "before_cursor_execute", count)


def test_listing_costs_the_same_queries_for_one_item_as_for_all(
    seeded_client: TestClient, seeded_engine: Engine
) -> None:
    with statements(seeded_engine) as one:
        assert len(seeded_client.get("/api/assemblies", params={"limit": 1}).json()["items"]) == 1
    with statements(seeded_engine) as every:
        listed = seeded_client.get("/api/assemblies", params={"limit": 200}).json()["items"]
    assert len(listed) >= 3, "the seed library holds several assemblies"
    assert len(every) == len(one) == 2, every  # the count and the page (items joined)


def test_a_revision_and_the_revisions_read_their_item_once(seeded_client: TestClient, seeded_engine: Engine) -> None:
    name = seeded_client.get("/api/assemblies").json()["items"][0]["name"]
    for path in (f"/api/assemblies/{name}", f"/api/assemblies/{name}/revisions"):
        with statements(seeded_engine) as seen:
            assert seeded_client.get(path).status_code == 200
        assert len(seen) == 2, (path, seen)  # the item, then its revision(s)
        assert sum("FROM design_items" in s for s in seen) == 1, seen


def test_a_request_makes_no_session_class(seeded_client: TestClient) -> None:
    """Each sessionmaker is a new Session subclass (SQLAlchemy builds its event dispatch again, ~5 % of a read's
    CPU, and only a full collection frees it): the per-request paths open plain sessions (``open_session``)."""
    from sqlalchemy.orm import Session

    seeded_client.get("/api/assemblies").raise_for_status()  # imports and first-use caches
    gc.disable()  # a collection in between would hide classes made and dropped
    try:
        before = len(Session.__subclasses__())
        for _ in range(5):
            seeded_client.get("/api/assemblies").raise_for_status()
            seeded_client.get("/api/jobs").raise_for_status()
        made = len(Session.__subclasses__()) - before
    finally:
        gc.enable()
    assert made == 0
