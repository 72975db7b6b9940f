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


def test_passwords_and_the_dummy_hash_use_the_production_scrypt_cost(sqlite_engine: Engine) -> None:
    """The cost every stored password gets by default (other tests may lower it for speed, never this one):
    n = 2**14, r = 8, p = 1, as the stored record says and as the check then runs it."""
    production = ["scrypt", str(2**14), "8", "1"]
    assert (credentials.SCRYPT_N, credentials.SCRYPT_R, credentials.SCRYPT_P) == (2**14, 8, 1)
    with Session(sqlite_engine) as session:
        user = service.add_user(session, "ada", "correct horse battery")
        assert user.password_hash is not None and user.password_hash.split("$")[:4] == production
    assert service._dummy_hash().split("$")[:4] == production
