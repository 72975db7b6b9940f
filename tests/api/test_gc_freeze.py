"""The served app keeps its start-up heap out of the garbage collector's full collections (``api/app.py``).

Under the load benchmark each full collection walked the whole start-up heap (~270 000 objects) with the GIL
held: 190-390 ms pauses of every request, every ~10 s. What is checked here is the count of objects a full
collection walks, not a time."""

from __future__ import annotations

import gc
from pathlib import Path

from fastapi.testclient import TestClient
from telasto.api.app import create_app
from telasto.config import Settings


def test_the_start_up_heap_is_frozen_while_serving_and_given_back_at_the_stop(tmp_path: Path) -> None:
    settings = Settings(storage_dir=tmp_path, embedded_worker=False, viewer_enabled=False, prepare_database=False)
    app = create_app(settings)
    with TestClient(app) as client:
        frozen = gc.get_freeze_count()
        walked = len(gc.get_objects())  # the generations a collection visits; the frozen heap is not among them
        assert client.get("/api/health").status_code in (200, 503)
        assert frozen > 50_000, "the modules, functions and models of the app are frozen"
        assert walked < frozen / 4, "a full collection walks the served objects only"
    assert gc.get_freeze_count() == 0, "the heap is given back when the app stops"
