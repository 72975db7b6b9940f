"""The CLI as a client of a real team-mode server (uvicorn on PostgreSQL, a Redis queue, a worker process).

Every client command answers the same through the server's API (``TELASTO_SERVER`` + ``TELASTO_TOKEN``, or
``telasto login``) as on the same database locally: the outputs are compared byte for byte. The worker runs
the fake runner (tests/jobs/fake_runner.py): the queue, the API and the CLI are real, the physics is not the
point here.
"""

from __future__ import annotations

import io
import json
import os
import stat
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from jobs.topology import REPO, Topology
from telasto.cli import main
from telasto.config import get_settings

pytestmark = [pytest.mark.postgres, pytest.mark.redis]

STUDY = {
    "name": "remote-small",
    "base": {"assembly": "thesis-sled-type1"},
    "speeds_kmh": [10, 25],
    "settings": {"end_time_s": 0.5, "window_s": [0.2, 0.5]},
    "grid": [{"axis": "teeth", "options": [{"name": "9T", "changes": {"sprocket.teeth": 9}}]}],
}
OWN_TREE = os.pathsep.join(str(REPO / part) for part in ("backend", "jobs", ""))


@pytest.fixture(scope="module")
def team(cli_postgres_url: str, cli_queue_url: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Topology]:
    topology = Topology(cli_postgres_url, cli_queue_url, tmp_path_factory.mktemp("team"))
    try:
        topology.start_api()
        topology.start_worker()
        yield topology
    finally:
        topology.close()


@pytest.fixture
def empty_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A working directory of no checkout, with no database, queue or storage settings."""
    folder = tmp_path / "laptop"
    folder.mkdir()
    monkeypatch.chdir(folder)
    for key in ("TELASTO_DATABASE_URL", "TELASTO_QUEUE_URL", "TELASTO_STORAGE_DIR"):
        monkeypatch.delenv(key, raising=False)
    get_settings.cache_clear()
    return folder


class Cli:
    """Runs ``telasto ...`` in this process, remotely (server in the environment) or locally (same database)."""

    def __init__(self, team: Topology, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]):
        self.team, self.monkeypatch, self.capsys = team, monkeypatch, capsys

    def remote(self, *argv: str, token: str | None = None) -> tuple[int, str, str]:
        self.monkeypatch.setenv("TELASTO_SERVER", self.team.base_url)
        self.monkeypatch.setenv("TELASTO_TOKEN", token or self.team.token or "")
        for key in ("TELASTO_DATABASE_URL", "TELASTO_QUEUE_URL"):
            self.monkeypatch.delenv(key, raising=False)
        return self._call(argv)

    def local(self, *argv: str) -> tuple[int, str, str]:
        self.monkeypatch.delenv("TELASTO_SERVER", raising=False)
        self.monkeypatch.delenv("TELASTO_TOKEN", raising=False)
        self.monkeypatch.setenv("TELASTO_DATABASE_URL", self.team.database_url)
        self.monkeypatch.setenv("TELASTO_QUEUE_URL", self.team.queue_url or "")
        self.monkeypatch.setenv("TELASTO_STORAGE_DIR", str(self.team.storage_dir))
        return self._call(argv)

    def _call(self, argv: tuple[str, ...]) -> tuple[int, str, str]:
        get_settings.cache_clear()
        self.capsys.readouterr()
        status = main(list(argv))
        captured = self.capsys.readouterr()
        get_settings.cache_clear()
        return status, captured.out, captured.err

    def same(self, *argv: str) -> str:
        """Run ``argv`` both ways; assert success and equal standard output; return it."""
        remote_status, remote_out, remote_err = self.remote(*argv)
        local_status, local_out, local_err = self.local(*argv)
        assert remote_status == 0, remote_err
        assert local_status == 0, local_err
        assert remote_out == local_out
        return remote_out


@pytest.fixture
def cli(team: Topology, empty_dir: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> Cli:
    return Cli(team, monkeypatch, capsys)


def test_run_then_jobs_and_library_are_the_same_remotely_and_locally(cli: Cli, empty_dir: Path) -> None:
    status, out, err = cli.remote("run", "--assembly", "sled", "--speed-kmh", "20", "--end-time", "0.3", "--json")
    job = json.loads(out)
    assert status == 0 and job["state"] == "succeeded", err
    assert job["submitted_by"].startswith("runner")  # the token's user, not the local "local"
    assert f"job {job['id']}: queued" in err  # the submission line goes to stderr when --json owns stdout
    assert list(empty_dir.iterdir()) == []  # nothing local: no database, no queue file, no storage
    listing = json.loads(cli.same("jobs", "--json"))
    assert job["id"] in [item["id"] for item in listing["items"]]
    assert f"{job['id']:>6}  succeeded" in cli.same("jobs")
    assemblies = json.loads(cli.same("list", "assemblies", "--json"))
    assert "thesis-sled-type1" in {item["name"] for item in assemblies["items"]}  # seeded by the server
    assert "thesis-sled-type1" in cli.same("list", "assemblies")
    assert "name: thesis-sled-type1" in cli.same("export", "thesis-sled-type1")
    assert json.loads(cli.same("export", "thesis-sled-type1", "--format", "json"))


def test_import_goes_to_the_server(cli: Cli) -> None:
    status, out, err = cli.remote("import", str(REPO / "examples" / "bigger-rear-idler.yaml"), "--json")
    assert status == 0, err
    outcome = {item["name"]: item["status"] for item in json.loads(out)["items"]}
    assert outcome["thesis-sled-type1-r100-idler"] == "created"
    assert "thesis-sled-type1-r100-idler" in cli.same("list", "assemblies", "--q", "r100")
    exported = cli.same("export", "thesis-sled-type1-r100-idler")
    assert "rear-suspension-r100-idler" in exported  # with what it references


def test_study_run_show_list_export_are_the_same_remotely_and_locally(cli: Cli, empty_dir: Path) -> None:
    study_file = empty_dir / "study.yaml"
    study_file.write_text(yaml.safe_dump(STUDY))
    status, out, err = cli.remote("study", "run", str(study_file), "--poll", "0.3", "--json")
    view = json.loads(out)
    assert status == 0, err
    assert view["progress"]["state"] == "finished" and view["progress"]["total"] == 4
    shown = json.loads(cli.same("study", "show", str(view["id"]), "--json"))
    assert shown["comparison"]["baseline"] == "baseline" and len(shown["comparison"]["rows"]) == 4
    assert "9T" in cli.same("study", "show", str(view["id"]))
    assert view["id"] in [s["id"] for s in json.loads(cli.same("study", "list", "--json"))["items"]]
    assert cli.same("study", "list").startswith(f"{view['id']:>5} remote-small")
    csv_text = cli.same("study", "export", str(view["id"]))
    assert csv_text.splitlines()[0].startswith("variant,") and len(csv_text.splitlines()) == 5
    assert json.loads(cli.same("study", "export", str(view["id"]), "--format", "json"))["rows"]


def test_refusals_name_the_reason(cli: Cli) -> None:
    status, _, err = cli.remote("cancel", "99999")
    assert status == 2 and "404" in err and "99999" in err
    status, _, err = cli.remote("run", "--assembly", "sled", "--speed-kmh", "20", "--end-time", "0.3", "--inline")
    assert status == 2 and "--inline: only without a server" in err
    status, _, err = cli.remote("jobs", token="not-a-token")
    assert status == 2 and "401" in err and "telasto login --server" in err
    status, _, err = cli.remote("run", "--assembly", "ghost-sled", "--speed-kmh", "20", "--end-time", "0.3")
    assert status == 2 and "ghost-sled" in err


def test_login_stores_the_token_per_server_for_its_owner_only(
    cli: Cli, team: Topology, monkeypatch: pytest.MonkeyPatch, _private_config_dir: Path
) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO("not-a-token\n"))
    assert cli.local("login", "--server", team.base_url, "--token-stdin")[0] == 2  # checked before it is stored
    assert not (_private_config_dir / "servers.json").exists()
    monkeypatch.setattr(sys, "stdin", io.StringIO(f"{team.token}\n"))
    status, out, err = cli.local("login", "--server", team.base_url + "/", "--token-stdin")
    assert status == 0, err
    stored = _private_config_dir / "servers.json"
    assert stat.S_IMODE(stored.stat().st_mode) == 0o600 and str(stored) in out
    assert json.loads(stored.read_text())["tokens"] == {team.base_url: team.token}
    monkeypatch.delenv("TELASTO_DATABASE_URL")  # from here on only the stored login says where to go
    status, out, _ = cli._call(("whoami", "--json"))
    assert json.loads(out)["server"] == team.base_url and json.loads(out)["me"]["name"].startswith("runner")
    status, out, _ = cli._call(("jobs", "--json"))
    assert status == 0 and json.loads(out)["total"] >= 1
    assert cli._call(("logout",))[1].strip() == f"logged out of {team.base_url}"
    assert json.loads(cli._call(("whoami", "--json"))[1])["server"] is None


def _plain_env(team: Topology, config_dir: Path) -> dict[str, Any]:
    """A shell on a laptop: the server and token, no database, queue or storage settings."""
    keep = ("PATH", "HOME", "LANG")
    env = {key: os.environ[key] for key in keep if key in os.environ}
    env.update(
        PYTHONPATH=OWN_TREE,
        TELASTO_SERVER=team.base_url,
        TELASTO_TOKEN=team.token or "",
        TELASTO_CONFIG_DIR=str(config_dir),
    )
    return env


def test_a_fresh_process_in_an_empty_folder_runs_through_the_server(
    team: Topology, empty_dir: Path, _private_config_dir: Path
) -> None:
    command = [
        sys.executable,
        "-m",
        "telasto.cli",
        "run",
        "--assembly",
        "sled",
        "--speed-kmh",
        "15,20",
        "--end-time",
        "0.2",
        "--json",
    ]
    done = subprocess.run(
        command, cwd=empty_dir, env=_plain_env(team, _private_config_dir), capture_output=True, text=True, timeout=180
    )
    assert done.returncode == 0, done.stderr
    jobs = json.loads(done.stdout)
    assert [job["settings"]["speed_kmh"] for job in jobs] == [15.0, 20.0]
    assert all(job["state"] == "succeeded" for job in jobs)
    assert "job " in done.stderr and "100 %" in done.stderr  # plain progress lines: stderr is no terminal
    assert list(empty_dir.iterdir()) == []
