"""Where a command's work happens: on the local database and queue, or on a telasto server through its API.

A ``Backend`` answers in the JSON shapes of the REST API (``docs/CONTRACTS.md``), whichever way it works, so
every command formats one kind of data and prints the same locally and remotely. ``select_backend`` is the one
place that picks: a configured server (``TELASTO_SERVER`` or ``telasto login``) means remote.
"""

from __future__ import annotations

from typing import Any, Protocol

from telasto.cli.errors import CliError
from telasto.client.credentials import configured_server


class Backend(Protocol):
    """The operations of the client commands; every result is JSON-shaped as the API serves it."""

    where: str  # "local" or the server's URL, for messages

    def submit_job(self, request: dict[str, Any]) -> dict[str, Any]: ...
    def get_job(self, job_id: int) -> dict[str, Any]: ...
    def list_jobs(self, state: str | None, assembly: str | None, user: str | None, limit: int) -> dict[str, Any]: ...
    def cancel_job(self, job_id: int) -> dict[str, Any]: ...
    def run_inline(self, job_id: int) -> None: ...

    def list_specs(self, kind: str, q: str | None, template: str | None, project: str | None) -> dict[str, Any]: ...
    def export_spec(self, kind: str | None, name: str, fmt: str, revision: int | None, project: str | None) -> str: ...
    def import_specs(self, data: bytes, user: str, project: str | None) -> dict[str, Any]: ...

    def create_study(self, spec: Any, text: bytes, user: str) -> dict[str, Any]: ...
    def get_study(self, study_id: int, k: float = 1.0) -> dict[str, Any]: ...
    def list_studies(self, limit: int) -> dict[str, Any]: ...
    def cancel_study(self, study_id: int, user: str) -> dict[str, Any]: ...
    def comparison_text(self, study_id: int, fmt: str) -> str: ...


def select_backend() -> Backend:
    """The remote backend when a server is configured, else the local one."""

    try:
        server = configured_server()
    except ValueError as exc:  # a bad TELASTO_SERVER or an unreadable credentials file
        raise CliError(f"server: {exc}") from exc
    if server is None:
        from telasto.cli.local_backend import LocalBackend

        return LocalBackend()
    from telasto.cli.remote_backend import RemoteBackend

    return RemoteBackend(server)


def only_local(backend: Backend, option: str) -> None:
    """Refuse an option that needs this machine's database or processes while a server is configured."""

    if backend.where != "local":
        raise CliError(f"{option}: only without a server (unset TELASTO_SERVER or `telasto logout`)")
