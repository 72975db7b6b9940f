"""Log-in throttling for real (team-mode app, a real client per address), with the throttle's clock in hand:
429 with a growing ``Retry-After``; no lock-out of the real user from another address; decay; the audit log."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path

import httpx
import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from sqlalchemy import Engine, select
from telasto.auth import credentials, service, throttle
from telasto.db.models_security import AuthEvent
from telasto.db.session import session_factory

from .world import team_app

RIGHT, WRONG = "correct horse", "wrong horse"
ATTACKER, HOME = "203.0.113.7", "198.51.100.20"


@dataclass
class Clock:
    now: datetime

    def advance(self, seconds: float) -> None:
        self.now += timedelta(seconds=seconds)


@pytest.fixture
def clock(monkeypatch: pytest.MonkeyPatch) -> Clock:
    fake = Clock(datetime(2026, 12, 17, 12, 0, tzinfo=UTC))
    monkeypatch.setattr(throttle, "utc_now", lambda: fake.now)
    return fake


@pytest.fixture
def cheap_scrypt(monkeypatch: pytest.MonkeyPatch) -> None:
    """The throttle is tested here, not scrypt's cost: the accounts' passwords are hashed at a small cost (the
    check reads the cost from the stored hash), so the hundreds of log-ins below are not hundreds of 16 MiB
    scrypts. The unknown accounts' dummy hash keeps the production cost (made before the cost is lowered);
    test_login_timing pins the production cost that every real hash and the dummy one use."""
    service._dummy_hash()
    monkeypatch.setattr(credentials, "SCRYPT_N", 2**8)


@pytest.fixture
def team(engine: Engine, tmp_path: Path, cheap_scrypt: None) -> Iterator[FastAPI]:
    app = team_app(engine, tmp_path)
    with session_factory(engine)() as session:
        for name in ("mia", "ann"):
            service.add_user(session, name, RIGHT)
    yield app


def login(app: FastAPI, address: str, password: str, user: str = "mia") -> httpx.Response:
    client = TestClient(app, client=(address, 40000))
    return client.post("/api/auth/login", json={"username": user, "password": password})


def events(engine: Engine, kind: str) -> list[AuthEvent]:
    with session_factory(engine)() as session:
        return list(session.scalars(select(AuthEvent).where(AuthEvent.event == kind).order_by(AuthEvent.id)))


def test_failures_past_five_are_answered_429_with_a_growing_delay(team: FastAPI, clock: Clock, engine: Engine) -> None:
    assert [login(team, ATTACKER, WRONG).status_code for _ in range(5)] == [401] * 5  # the free failures
    waits = []
    for _ in range(4):
        assert login(team, ATTACKER, WRONG).status_code == 401  # counted: blocks the key
        refused = login(team, ATTACKER, RIGHT)  # even the right password: the block is checked first
        assert refused.status_code == 429 and "too many failed attempts" in str(refused.json()["detail"])
        waits.append(int(refused.headers["Retry-After"]))
        clock.advance(waits[-1])
    assert waits == [1, 2, 4, 8]
    assert login(team, ATTACKER, RIGHT).status_code == 200  # the block ended: the right password is heard
    assert len(events(engine, "login_failed")) == 9 and len(events(engine, "login_throttled")) == 4
    assert [e.client for e in events(engine, "login_ok")] == [ATTACKER]


def test_the_issue_attack_no_longer_works_and_does_not_lock_out_the_user(team: FastAPI, clock: Clock) -> None:
    """The issue: 60 wrong passwords in a row were all 401 and the right one was accepted after."""
    answers = [login(team, ATTACKER, WRONG).status_code for _ in range(60)]
    assert answers.count(401) == 6 and answers.count(429) == 54
    assert login(team, ATTACKER, RIGHT).status_code == 429  # the attacker's address learns nothing
    assert login(team, HOME, RIGHT).status_code == 200  # the real user, elsewhere, logs in


# The throttle's storage is checked on both databases by the other tests; the day's long loop (~250 scrypt
# log-ins) runs on the team database only, to keep the suite short.
@pytest.mark.parametrize("engine", [pytest.param("postgres", marks=pytest.mark.postgres)], indirect=True)
def test_a_day_of_hammering_from_one_address_never_blocks_the_account(team: FastAPI, clock: Clock) -> None:
    """The attacker waits out every block and tries again (every counted failure there is) for 24 h: the
    account-wide key stays under its free failures, so the user logs in from home at every hour."""
    started = clock.now
    hour, guesses = 0, 0
    while clock.now - started < timedelta(hours=24):
        answer = login(team, ATTACKER, WRONG)
        assert answer.status_code in (401, 429)
        guesses += answer.status_code == 401
        clock.advance(int(answer.headers.get("Retry-After", "0")) or 1)
        if (clock.now - started) >= timedelta(hours=hour):
            assert login(team, HOME, RIGHT).status_code == 200, f"locked out after {hour} h"
            hour += 1
    assert hour == 25  # hours 0 to 24
    assert guesses < 24 * 20, guesses  # the pair's delays let ~10 guesses an hour through (docs/security.md)


def test_the_blocks_decay_when_the_failures_stop(team: FastAPI, clock: Clock) -> None:
    for _ in range(40):
        login(team, ATTACKER, WRONG)
        clock.advance(0.1)
    assert login(team, ATTACKER, RIGHT).status_code == 429
    clock.advance(throttle.PAIR.max_delay_s)  # no block outlives the longest delay after the last failure
    assert login(team, ATTACKER, RIGHT).status_code == 200


def test_one_address_trying_many_accounts_is_throttled_by_address(team: FastAPI, clock: Clock) -> None:
    names = [f"guess{i}" for i in range(throttle.ADDRESS.free_failures + 1)]
    assert {login(team, ATTACKER, WRONG, user=name).status_code for name in names} == {401}
    assert login(team, ATTACKER, RIGHT, user="ann").status_code == 429  # the address, not the account
    assert login(team, HOME, RIGHT, user="ann").status_code == 200


def test_token_guessing_is_throttled_by_address(team: FastAPI, clock: Clock) -> None:
    client = TestClient(team, client=(ATTACKER, 40000))
    statuses = [client.post("/api/auth/login", json={"token": f"guess-{i}"}).status_code for i in range(25)]
    assert statuses[: throttle.ADDRESS.free_failures + 1] == [401] * (throttle.ADDRESS.free_failures + 1)
    assert statuses[-1] == 429


def test_the_throttle_is_kept_in_the_database(team: FastAPI, clock: Clock, engine: Engine, tmp_path: Path) -> None:
    """A second API process on the same database (team mode) sees the same block."""
    for _ in range(6):
        login(team, ATTACKER, WRONG)
    other_process = team_app(engine, tmp_path / "other")
    assert login(other_process, ATTACKER, RIGHT).status_code == 429
