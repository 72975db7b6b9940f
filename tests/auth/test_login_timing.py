"""A log-in costs the same work whether the account exists or not (``auth/service.check_password``).

Counted by the scrypt calls, not by a clock: a known account with a wrong password, an unknown account and an
account without a password each run exactly one scrypt of the same cost parameters, so the answer's time (and
its ``Server-Timing``) does not tell which account names exist."""

from __future__ import annotations

import hashlib
from typing import Any

import pytest
from sqlalchemy import Engine
from sqlalchemy.orm import Session
from telasto.auth import credentials, service


def test_known_unknown_and_passwordless_accounts_cost_one_scrypt_each(
    sqlite_engine: Engine, monkeypatch: pytest.MonkeyPatch
) -> None:
    with Session(sqlite_engine) as session:
        service.add_user(session, "ada", "correct horse battery")
        service.add_user(session, "bot")  # tokens only: no password
        service.check_password(session, "nobody", "warm up")  # the dummy hash is made once per process
        calls: list[dict[str, Any]] = []
        real = hashlib.scrypt

        def counted(password: bytes, **kwargs: Any) -> bytes:
            calls.append({k: kwargs[k] for k in ("n", "r", "p", "dklen")})
            return real(password, **kwargs)

        monkeypatch.setattr(credentials.hashlib, "scrypt", counted)
        assert service.check_password(session, "ada", "correct horse battery") is not None
        for name in ("ada", "nobody", "bot"):
            assert service.check_password(session, name, "wrong password") is None
    assert len(calls) == 4, "one scrypt per log-in, whoever it names"
    assert all(call == calls[0] for call in calls), "of the same cost"
