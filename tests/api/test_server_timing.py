"""Every answer says how long the app took (``Server-Timing: app;dur=<ms>``, api/server_timing.py), the
refusals of the outer middlewares included (the timing middleware is the outermost)."""

from __future__ import annotations

import re
import time
from collections.abc import Mapping

from fastapi.testclient import TestClient
from sqlalchemy import Engine
from testkit.app import app_on

TIMING = re.compile(r"^app;dur=(\d+\.\d)$")


def app_ms(headers: Mapping[str, str], bound_ms: float) -> float:
    value = headers["server-timing"]
    match = TIMING.match(value)
    assert match, value
    ms = float(match.group(1))
    assert 0.0 <= ms <= bound_ms, "within the client's own measure of the request"
    return ms


def test_answers_carry_the_apps_time_and_it_is_within_the_clients_measure(sqlite_engine: Engine) -> None:
    client = TestClient(app_on(sqlite_engine))
    for path, status in (("/api/materials", 200), ("/api/no-such-route", 404)):
        started = time.perf_counter()
        answer = client.get(path)
        bound_ms = (time.perf_counter() - started) * 1e3
        assert answer.status_code == status
        app_ms(answer.headers, bound_ms)
    started = time.perf_counter()
    refused = client.post("/api/assemblies", content=b"x" * 3_000_000, headers={"content-type": "application/json"})
    assert refused.status_code == 413, "the body-size middleware refused it, inside the timing"
    app_ms(refused.headers, (time.perf_counter() - started) * 1e3)
