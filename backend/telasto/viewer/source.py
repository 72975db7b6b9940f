"""Where the view gets its data: the app's own REST API (docs/CONTRACTS.md), over HTTP.

Going through the public API (not the database) keeps the viewer a client like any other: it works the same
in embedded mode (viewer inside the app process) and when it runs next to a remote server. In team mode each
source carries the credential of the browser user it serves (``telasto.viewer.identity``), so the API's access
rules apply to the view exactly as to that user's own requests.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import httpx

from telasto.auth.constants import DEFAULT_PROJECT_ID
from telasto.config import Settings
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.vehicle_rig import VehicleRig
from telasto.viewer.identity import ClientIdentity


class SourceError(RuntimeError):
    """The API refused or could not be reached; the message is fit to show to the user."""


def api_base_url(settings: Settings) -> str:
    """The URL the viewer uses to reach the app: a wildcard bind address is reached through loopback."""
    host = settings.host if settings.host not in ("0.0.0.0", "::", "") else "127.0.0.1"
    if ":" in host and not host.startswith("["):
        host = f"[{host}]"
    return f"http://{host}:{settings.port}"


def parse_sse_lines(lines: Iterator[str]) -> Iterator[dict[str, Any]]:
    """Server-sent events -> the JSON of each event's ``data:`` lines (comments and other fields skipped)."""
    data: list[str] = []
    for line in lines:
        if line.startswith("data:"):
            data.append(line[5:].lstrip(" "))
        elif line == "" and data:
            yield json.loads("\n".join(data))
            data = []
    if data:
        yield json.loads("\n".join(data))


class ApiSource:
    """A small synchronous client of the telasto API for one viewer session, as the session's user."""

    def __init__(
        self,
        base_url: str,
        timeout_s: float = 10.0,
        transport: httpx.BaseTransport | None = None,
        identity: ClientIdentity | None = None,
    ) -> None:
        self.identity = identity or ClientIdentity()
        self.project: str | None = None  # the project design calls work in (``?project=``); None: the default
        self._client = httpx.Client(
            base_url=base_url, timeout=timeout_s, transport=transport, headers=self.identity.headers()
        )

    def close(self) -> None:
        self._client.close()

    def _get(self, path: str, **params: Any) -> Any:
        try:
            response = self._client.get(path, params={k: v for k, v in params.items() if v is not None})
        except httpx.HTTPError as exc:
            raise SourceError(f"cannot reach the API ({exc.__class__.__name__})") from exc
        return _json_or_raise(response)

    def rig(self, assembly: str, revision: int | None = None, project: str | None = None) -> Type1Rig:
        path = f"/api/assemblies/{assembly}/rig"
        return Type1Rig.model_validate(self._get(path, revision=revision, project=project or self.project))

    def vehicle_rig(self, assembly: str, revision: int | None = None, project: str | None = None) -> VehicleRig:
        """The full-vehicle rig of a type-2/-3 assembly (``GET /api/assemblies/{name}/vehicle-rig``)."""
        path = f"/api/assemblies/{assembly}/vehicle-rig"
        return VehicleRig.model_validate(self._get(path, revision=revision, project=project or self.project))

    def job_rig(self, job_id: str) -> Type1Rig | VehicleRig:
        """The rig stored with a job: a ``VehicleRig`` for a type-2/-3 run, else a ``Type1Rig``."""
        data = self._get(f"/api/jobs/{job_id}/rig")
        return VehicleRig.model_validate(data) if "track_system" in data else Type1Rig.model_validate(data)

    def item(self, kind: str, name: str, revision: int | None = None, project: str | None = None) -> dict[str, Any]:
        path = f"/api/{kind}/{name}" if revision is None else f"/api/{kind}/{name}/revisions/{revision}"
        return dict(self._get(path, project=project or self.project))

    def project_name(self, project_id: Any) -> str | None:
        """The name of the job project ``project_id``, for ``?project=`` (None: the default one, or not found).

        The job answer names its project by id only; each readable project's job list shows its id (the
        job's own project lists at least that job), so one short look-up per project finds it."""
        if not isinstance(project_id, int) or project_id == DEFAULT_PROJECT_ID:
            return None
        for project in self._get("/api/projects").get("items", []):
            name = str(project["name"])
            jobs = self._get("/api/jobs", project=name, limit=1).get("items", [])
            if jobs and jobs[0].get("project_id") == project_id:
                return name
        return None

    def names(self, kind: str, limit: int = 200) -> list[str]:
        items = self._get(f"/api/{kind}", limit=limit, project=self.project).get("items", [])
        return [str(item["name"]) for item in items]

    def job(self, job_id: str) -> dict[str, Any]:
        return dict(self._get(f"/api/jobs/{job_id}"))

    def recent_jobs(self, limit: int = 30) -> list[dict[str, Any]]:
        return list(self._get("/api/jobs", limit=limit).get("items", []))

    def put_item(self, kind: str, name: str, base_revision: int, spec: dict[str, Any]) -> dict[str, Any]:
        body = {"base_revision": base_revision, "spec": spec}
        try:
            response = self._client.put(f"/api/{kind}/{name}", json=body, params=self._project_params())
        except httpx.HTTPError as exc:
            raise SourceError(f"cannot reach the API ({exc.__class__.__name__})") from exc
        return dict(_json_or_raise(response))

    def submit_job(self, body: dict[str, Any]) -> dict[str, Any]:
        try:
            response = self._client.post("/api/jobs", json=body, params=self._project_params())
        except httpx.HTTPError as exc:
            raise SourceError(f"cannot reach the API ({exc.__class__.__name__})") from exc
        return dict(_json_or_raise(response))

    def _project_params(self) -> dict[str, str]:
        return {"project": self.project} if self.project else {}

    def events(self, job_id: str, after: int = 0) -> Iterator[dict[str, Any]]:
        """The job's events after ``after``; ends when the server closes the stream (final state)."""
        try:
            with self._client.stream(
                "GET",
                f"/api/jobs/{job_id}/events",
                params={"after": after},
                timeout=httpx.Timeout(10.0, read=60.0),
            ) as response:
                if response.status_code >= 400:
                    response.read()
                    _json_or_raise(response)
                yield from parse_sse_lines(response.iter_lines())
        except httpx.HTTPError as exc:
            raise SourceError(f"event stream broke off ({exc.__class__.__name__})") from exc


def _json_or_raise(response: httpx.Response) -> Any:
    if response.status_code >= 400:
        try:
            detail = response.json().get("detail", response.text)
        except ValueError:
            detail = response.text
        raise SourceError(f"{response.request.method} {response.request.url.path}: {response.status_code} {detail}")
    return response.json()
