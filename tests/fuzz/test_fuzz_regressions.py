"""One regression test per server error the OpenAPI fuzz found (tests/fuzz/test_openapi_fuzz.py).

Each was a 500 or an answer outside the declared schema; each is now a 4xx naming the field, or a conforming
answer. Run on every database backend of ``seeded_client`` (PostgreSQL's INTEGER is 32 bits, so 2**31 already
overflowed there; SQLite overflowed at 2**63).
"""

from __future__ import annotations

from collections.abc import Iterator
from datetime import datetime
from typing import Any

import pytest
from telasto.errors import describe
from testkit.app import app_on

TOO_BIG = [2**31, 2**63]


@pytest.fixture
def sqlite_client(seeded_sqlite_engine: Any) -> Iterator[Any]:
    """An API client on the seeded SQLite database (for checks whose cause is not the database)."""
    from fastapi.testclient import TestClient

    yield TestClient(app_on(seeded_sqlite_engine))


def _refused(response: Any, location: str, field: str) -> None:
    """A 422 whose first problem names ``location`` / ``field`` (FastAPI's request validation)."""
    assert response.status_code == 422, response.text
    problem = response.json()["detail"][0]
    assert problem["loc"][:2] == [location, field], problem
    assert "less than or equal to 2147483647" in problem["msg"]


LIST_URLS = [
    "/api/templates",
    "/api/subsystems",
    "/api/assemblies",
    "/api/materials",
    "/api/jobs",
    "/api/studies",
    "/api/measurements",
]
ID_PATHS = [
    ("/api/jobs/{}", "job_id"),
    ("/api/jobs/{}/events", "job_id"),
    ("/api/jobs/{}/results.csv", "job_id"),
    ("/api/studies/{}", "study_id"),
    ("/api/studies/{}/comparison.csv", "study_id"),
    ("/api/measurements/{}", "measurement_id"),
    ("/api/assemblies/thesis-sled/revisions/{}", "revision"),
]
REVISION_QUERIES = [
    ("/api/assemblies/thesis-sled/rig", "revision", "revision"),
    ("/api/templates/thesis-chassis/export", "revision", "revision"),
    ("/api/templates/thesis-chassis/diff?to=1", "from", "from"),
    ("/api/jobs/1/events", "after", "after"),
]


# One test per family, looping (each test item seeds a database: a loop keeps the module quick).
def test_list_offset_beyond_an_integer_is_refused(seeded_client: Any) -> None:
    for url in LIST_URLS:
        for big in TOO_BIG:
            _refused(seeded_client.get(url, params={"offset": big}), "query", "offset")


def test_path_id_beyond_an_integer_is_refused(seeded_client: Any) -> None:
    for url, field in ID_PATHS:
        for big in TOO_BIG:
            _refused(seeded_client.get(url.format(big)), "path", field)


def test_query_revision_beyond_an_integer_is_refused(seeded_client: Any) -> None:
    for url, param, field in REVISION_QUERIES:
        for big in TOO_BIG:
            _refused(seeded_client.get(url, params={param: big}), "query", field)


def test_validation_request_with_huge_ids_is_refused(seeded_client: Any) -> None:
    response = seeded_client.post("/api/validation", json={"measurement_id": 2**63, "job_ids": [1]})
    _refused(response, "body", "measurement_id")


def test_spec_revision_pins_beyond_an_integer_name_the_spec_field(seeded_client: Any) -> None:
    spec = seeded_client.get("/api/subsystems/thesis-sled-chassis").json()["spec"]
    response = seeded_client.post(
        "/api/subsystems", json={**spec, "name": "pinned-too-far", "based_on_revision": 2**31}
    )
    assert response.status_code == 422, response.text
    assert response.json()["detail"][0]["loc"] == ["based_on_revision"]


def test_study_base_revision_beyond_an_integer_is_refused(seeded_client: Any) -> None:
    body = {"name": "too-far", "base": {"assembly": "thesis-sled", "revision": 2**63}, "speeds_kmh": [20]}
    response = seeded_client.post("/api/studies/check", json=body)
    assert response.status_code == 422, response.text
    assert "base.revision" in response.text


def test_times_in_answers_carry_their_offset(seeded_client: Any) -> None:
    """RFC 3339 (OpenAPI ``date-time``) needs the offset; SQLite returns stored UTC times without it."""
    listed = seeded_client.get("/api/templates", params={"limit": 1})
    assert listed.status_code == 200, listed.text
    item = listed.json()["items"][0]
    assert datetime.fromisoformat(item["created_at"]).utcoffset() is not None, item["created_at"]


def test_openapi_documents_the_one_error_shape(seeded_client: Any) -> None:
    """Every refusal is FastAPI's 422 shape, and that is what the document says."""
    components = seeded_client.get("/openapi.json").json()["components"]["schemas"]
    assert components["ErrorBody"]["properties"]["detail"]["items"] == {"$ref": "#/components/schemas/Problem"}
    assert components["Problem"]["required"] == ["loc", "msg", "type"]
    refused = seeded_client.get("/api/jobs", params={"state": "exploded"})
    assert refused.status_code == 422 and refused.json()["detail"][0]["loc"] == ["query", "state"]


def _post_text(client: Any, url: str, text: str, content_type: str = "application/json") -> Any:
    return client.post(url, content=text, headers={"content-type": content_type})


RUN = '"assembly": "thesis-sled-type1", "end_time_s": 1'


@pytest.mark.parametrize(
    ("body", "where"),
    [
        (f'{{{RUN}, "speed_kmh": NaN}}', "speed_kmh"),  # the 422 echoes the input: it used to fail to write NaN
        (f'{{{RUN}, "speed_schedule": [[NaN, 10]]}}', "speed_schedule"),  # passed every check, broke the hash
        (f'{{{RUN}, "speed_kmh": 10, "solver": {{"max_path_deviation_m": Infinity}}}}', "solver.max_path_deviation_m"),
        (f'{{{RUN}, "speed_kmh": 10, "window_s": [NaN, 1]}}', "window_s"),
    ],
)
def test_non_finite_numbers_in_a_run_request_are_refused(sqlite_client: Any, body: str, where: str) -> None:
    response = _post_text(sqlite_client, "/api/jobs", body)
    assert response.status_code == 422, response.text
    assert where.split(".")[0] in response.text
    assert sqlite_client.get("/api/jobs").json()["total"] == 0  # nothing queued


STUDY = '"name": "s", "base": {"assembly": "thesis-sled-type1"}, "speeds_kmh": [20]'


@pytest.mark.parametrize(
    ("body", "where"),
    [
        (f'{{{STUDY}, "settings": {{"priority": 1000}}}}', "settings.priority"),  # /check said yes, create said 422
        (f'{{{STUDY}, "settings": {{"solver": {{"step_s": Infinity}}}}}}', "solver.step_s"),
        (f'{{{STUDY}, "variants": [{{"name": "v", "changes": {{"track.pitch_mm": NaN}}}}]}}', "variants.0.changes"),
        (f'{{{STUDY}, "max_jobs": {2**63}}}', "max_jobs"),
        ("[" * 100_000 + "]" * 100_000, "max_depth"),
    ],  # a document limit (safe_docs): a list detail
)
def test_study_specs_refuse_what_jobs_would_refuse(sqlite_client: Any, body: str, where: str) -> None:
    for url in ("/api/studies/check", "/api/studies"):
        response = _post_text(sqlite_client, url, body)
        assert response.status_code == 422, response.text
        assert where in describe(response.json()["detail"])


def test_import_nested_deeper_than_the_stack_is_a_422(sqlite_client: Any) -> None:
    for content_type in ("application/json", "application/yaml"):
        response = _post_text(sqlite_client, "/api/import", "[" * 100_000 + "]" * 100_000, content_type)
        assert response.status_code == 422, response.text
        assert response.json()["detail"][0]["loc"] == ["body"]  # a document limit (safe_docs)


YAML = {"content-type": "application/yaml"}
MEASURED = "time_s,speed_kmh,torque_nm\n0,1,1\n"
NUL_CASES = [
    ("GET", "/api/templates/a%00b", {}, "path"),
    ("GET", "/api/jobs?assembly=a%00", {}, "query"),
    ("POST", "/api/jobs", {"json": {"assembly": "a\x00b", "speed_kmh": 10, "end_time_s": 1}}, "body.assembly"),
    ("POST", "/api/measurements", {"json": {"name": "a\x00", "csv": MEASURED}}, "body.name"),
    ("POST", "/api/import", {"content": 'name: n\ntype: material\ndescription: "a\\0b"\n'}, "description"),
    ("POST", "/api/studies/check", {"content": 'name: s\ndescription: "\\0"\n', "headers": YAML}, "description"),
]
JSON = {"content-type": "application/json"}
SURROGATE_CASES = [  # Python's JSON reader accepts a lone surrogate; no driver can encode it (500 on both databases)
    (
        "POST",
        "/api/materials",
        {"content": '{"name": "m", "description": "\\ud800"}', "headers": JSON},
        "body.description",
    ),
    ("POST", "/api/jobs", {"content": '{"assembly": "\\udfff", "end_time_s": 1}', "headers": JSON}, "body.assembly"),
    ("POST", "/api/import", {"content": '{"name": "\\ud800x"}', "headers": {"content-type": "text/plain"}}, "name"),
    ("POST", "/api/studies", {"content": '{"description": "\\udfff"}', "headers": JSON}, "description"),
    ("POST", "/api/terra/track", {"content": '{"soil": "\\ud800"}', "headers": JSON}, "body.soil"),
]


def test_nul_anywhere_is_a_422_naming_where(seeded_client: Any) -> None:
    """PostgreSQL refuses NUL in text and jsonb (a driver error, 500); SQLite stored it. Now 422 on both."""
    for method, url, kwargs, where in NUL_CASES:
        response = seeded_client.request(method, url, **kwargs)
        assert response.status_code == 422, (url, response.text)
        assert where in describe(response.json()["detail"]) and "NUL" in response.text, (url, response.text)


def test_lone_surrogates_are_a_422_naming_where(seeded_client: Any) -> None:
    for method, url, kwargs, where in SURROGATE_CASES:
        response = seeded_client.request(method, url, **kwargs)
        assert response.status_code == 422, (url, response.text)
        assert where in describe(response.json()["detail"]) and "surrogate" in response.text, (url, response.text)
