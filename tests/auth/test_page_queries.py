"""A page about one run, study or ensemble checks that its principal may read it with the item's own query
alone: the item is found by its id, and whether it may be read depends on the principal's roles (``Scope.can``),
not on a project a scope names, so the look-up of the default project that ``can_see`` made is gone."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, event

from .world import World


def _statements_of(client: TestClient, engine: Engine, path: str) -> tuple[int, str, list[str]]:
    seen: list[str] = []

    def count(_conn: object, _cursor: object, statement: str, *_args: object) -> None:
        seen.append(statement)

    event.listen(engine, "before_cursor_execute", count)
    try:
        answer = client.get(path)
    finally:
        event.remove(engine, "before_cursor_execute", count)
    return answer.status_code, answer.text, seen


@pytest.mark.parametrize("kind", ["runs", "studies"])
def test_a_page_checks_its_item_with_its_own_query_and_the_tokens(world: World, kind: str) -> None:
    item_id = world.job_id if kind == "runs" else world.study_id
    table = "jobs" if kind == "runs" else "studies"
    viewer = world.client("viewer")
    viewer.get(f"/{kind}/{item_id}").raise_for_status()  # first use: compiled statements, imports
    status, text, seen = _statements_of(viewer, world.engine, f"/{kind}/{item_id}")
    assert status == 200 and "There is no" not in text
    # The token's look-up (the cache is off without the app's listener), then the item: nothing else.
    assert len(seen) == 2, seen
    assert sum(f"FROM {table}" in statement for statement in seen) == 1, seen


def test_a_run_page_of_a_project_one_cannot_read_is_still_the_friendly_404(world: World) -> None:
    status, text, _seen = _statements_of(world.client("outsider"), world.engine, f"/runs/{world.job_id}")
    assert status == 404 and f"There is no run {world.job_id}." in text
