"""The CLI on a new local database: every command sees the seed designs; Ctrl-C ends with exit status 130."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from telasto.cli import main
from telasto.config import get_settings

REPO = Path(__file__).resolve().parents[2]
OWN_TREE = os.pathsep.join(str(REPO / part) for part in ("backend", "jobs"))


@pytest.mark.parametrize("first", [["db", "upgrade"], ["jobs"], ["study", "list"], ["users", "add", "mia"]])
def test_any_first_command_leaves_the_seed_designs_for_run(
    first: list[str], embedded_url: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Issue 18: `telasto db upgrade` then `telasto run --assembly thesis-sled-type1` on a new database."""
    assert main(first) == 0
    capsys.readouterr()
    argv = ["run", "--assembly", "thesis-sled-type1", "--speed-kmh", "25", "--end-time", "0.3", "--detach", "--json"]
    status = main(argv)
    captured = capsys.readouterr()
    assert status == 0, captured.err
    job = json.loads(captured.out)
    assert job["state"] == "queued" and job["assembly"] == "thesis-sled-type1" and job["revision"] == 1


def test_a_local_listing_prints_the_api_shape(embedded_url: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list", "assemblies", "--json"]) == 0
    page = json.loads(capsys.readouterr().out)
    assert page["total"] == len(page["items"]) >= 3
    assert {"name", "kind", "template", "revision", "content_hash", "created_at", "created_by", "spec"} <= set(
        page["items"][0]
    )


def _spawn(argv: list[str], tmp_path: Path) -> subprocess.Popen[str]:
    env = {key: os.environ[key] for key in ("PATH", "HOME", "LANG") if key in os.environ}
    env.update(PYTHONPATH=OWN_TREE, TELASTO_STORAGE_DIR=str(tmp_path), TELASTO_CONFIG_DIR=str(tmp_path / "config"))
    return subprocess.Popen(
        [sys.executable, "-m", "telasto.cli", *argv],
        cwd=tmp_path,
        env=env,
        text=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )


def _interrupt_after(process: subprocess.Popen[str], marker: str, stream_name: str) -> tuple[str, str]:
    """Wait for ``marker`` on the process's stream, send SIGINT, return (stdout, stderr)."""
    stream = process.stderr if stream_name == "stderr" else process.stdout
    assert stream is not None
    seen = ""
    deadline = time.monotonic() + 120
    while marker not in seen:
        line = stream.readline()
        assert line or process.poll() is None, f"ended before {marker!r}: {seen}"
        seen += line
        assert time.monotonic() < deadline, seen
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    return (out if stream_name == "stderr" else seen + out), (seen + err if stream_name == "stderr" else err)


def test_ctrl_c_while_following_a_run_exits_130(tmp_path: Path) -> None:
    # No worker runs: the job stays queued and `run` follows it until interrupted.
    process = _spawn(["run", "--assembly", "thesis-sled-type1", "--speed-kmh", "25", "--end-time", "0.3"], tmp_path)
    out, err = _interrupt_after(process, "0 %  queued", "stderr")  # a progress line: it follows the job
    assert process.returncode == 130, err
    assert "stopped following; the job(s) go on (telasto cancel 1)" in err and "Traceback" not in err


def test_ctrl_c_during_a_simulation_exits_130(tmp_path: Path) -> None:
    process = _spawn(["simulate", "--assembly", "thesis-sled-type1", "--speed-kmh", "25", "--end-time", "30"], tmp_path)
    _, err = _interrupt_after(process, "simulate 25 km/h:", "stderr")
    assert process.returncode == 130, err
    assert "telasto: interrupted" in err and "Traceback" not in err


def test_settings_cache_is_left_clean() -> None:
    get_settings.cache_clear()  # the embedded_url fixture clears it too; nothing here depends on order
    assert get_settings().database_url is None
