"""``OneHopRoute``: a sync endpoint and the validation of its answer run in one thread-pool hop, off the event
loop, and the route is declared exactly as a plain ``APIRoute`` declares it (parameters, OpenAPI, errors)."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from pathlib import Path
from typing import Any

import anyio.to_thread
import pytest
from fastapi import APIRouter, FastAPI, HTTPException
from fastapi.routing import APIRoute
from fastapi.testclient import TestClient
from pydantic import BaseModel, field_validator
from telasto.api.app import create_app
from telasto.api.one_hop import OneHopRoute
from telasto.config import Settings

ON_THE_LOOP: list[bool] = []  # where each validation of an Answer ran


def _on_the_loop() -> bool:
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        return False
    return True


class Answer(BaseModel):
    name: str
    twice: int

    @field_validator("name")
    @classmethod
    def _note_where(cls, value: str) -> str:
        ON_THE_LOOP.append(_on_the_loop())
        return value


def _app(route_class: type[APIRoute]) -> FastAPI:
    router = APIRouter(route_class=route_class)

    @router.get("/items/{number}", response_model=Answer, summary="one item")
    def read_item(number: int, name: str = "x") -> Any:
        """An item's answer (a dict the response model validates)."""
        if number < 0:
            raise HTTPException(404, detail="no such item")
        return {"name": name, "twice": 2 * number}

    @router.get("/broken", response_model=Answer)
    def broken() -> Any:
        return {"name": "x"}  # no 'twice': an invalid answer

    app = FastAPI()
    app.include_router(router)
    return app


@pytest.fixture
def hops(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The names of the functions sent to the thread pool (starlette's and ours go through anyio)."""
    sent: list[str] = []
    real: Callable[..., Any] = anyio.to_thread.run_sync

    async def counting(func: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        sent.append(getattr(func, "__name__", type(func).__name__))
        return await real(func, *args, **kwargs)

    monkeypatch.setattr(anyio.to_thread, "run_sync", counting)
    return sent


def test_a_sync_endpoint_and_its_validation_take_one_hop_off_the_loop(hops: list[str]) -> None:
    ON_THE_LOOP.clear()
    with TestClient(_app(OneHopRoute)) as client:
        hops.clear()
        answer = client.get("/items/21", params={"name": "a"})
    assert answer.status_code == 200 and answer.json() == {"name": "a", "twice": 42}
    assert len(hops) == 1, hops
    assert ON_THE_LOOP == [False], "validated once, in the worker thread (not again on the event loop)"


def test_a_plain_route_takes_two_hops(hops: list[str]) -> None:
    """The control: FastAPI's own sync path (the endpoint, then the validation, each in a hop)."""
    with TestClient(_app(APIRoute)) as client:
        hops.clear()
        assert client.get("/items/21").status_code == 200
    assert len(hops) == 2, hops


def test_the_route_is_declared_and_refuses_as_a_plain_one() -> None:
    plain, one_hop = TestClient(_app(APIRoute)), TestClient(_app(OneHopRoute))
    assert one_hop.app.openapi() == plain.app.openapi()  # type: ignore[attr-defined]
    for path in ("/items/-1", "/items/abc"):
        assert one_hop.get(path).status_code == plain.get(path).status_code
        assert one_hop.get(path).json() == plain.get(path).json()
    with pytest.raises(Exception, match="validation error") as one_hop_error:
        one_hop.get("/broken")
    with pytest.raises(Exception, match="validation error") as plain_error:
        plain.get("/broken")
    assert type(one_hop_error.value) is type(plain_error.value)


def _api_routes(routes: list[Any]) -> list[APIRoute]:
    """The app's API routes, through the routers it includes (FastAPI keeps an included router as one entry)."""
    found: list[APIRoute] = []
    for route in routes:
        included = getattr(route, "original_router", None)
        if included is not None:
            found += _api_routes(included.routes)
        elif isinstance(route, APIRoute):
            found.append(route)
    return found


def test_every_route_of_the_app_answers_in_one_hop(tmp_path: Path) -> None:
    """A router made without ``route_class=OneHopRoute`` would quietly take two hops per read again."""
    app = create_app(Settings(storage_dir=tmp_path, embedded_worker=False, viewer_enabled=False))
    routes = _api_routes(app.routes)
    assert len(routes) > 50
    assert [route.path for route in routes if not isinstance(route, OneHopRoute)] == []
