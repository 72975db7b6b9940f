"""The package as a newcomer gets it: a wheel built from a clean clone, installed into a fresh virtual environment
outside the repository, ``telasto serve`` started in an empty folder. A run succeeds, its page draws a plot in
Chromium, the example studies are listed, storage lands in the folder, and a missing uPlot is a visible error.

Slow: the first run fills a wheelhouse of the dependencies from the index (about 6 minutes here); later runs
install the fresh venv from it with ``--no-index``.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from telasto import config
from testkit.browser_tools import VIEWPORT, chromium, free_port, screenshot

pytestmark = [pytest.mark.slow, pytest.mark.e2e]

REPO = Path(__file__).resolve().parents[2]
# Dependency wheels, reused between runs: the venv is new each time, installed with --no-index from here.
WHEELHOUSE = Path(os.environ.get("TELASTO_TEST_WHEELHOUSE", Path(tempfile.gettempdir()) / "telasto-wheelhouse"))
RUN = {"assembly": "thesis-sled-type1", "speed_kmh": 25.0, "end_time_s": 0.4, "window_s": [0.2, 0.4]}


def _run(command: list[str], cwd: Path, timeout_s: float, env: dict[str, str] | None = None) -> None:
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout_s)
    assert done.returncode == 0, f"{' '.join(command)}\n{done.stdout[-2000:]}\n{done.stderr[-4000:]}"


def _fill_wheelhouse(wheel: Path, root: Path) -> None:
    """Wheels of every dependency in WHEELHOUSE (kept between runs; the first fills it from the index, later
    runs ask the index only when the wheelhouse cannot satisfy the wheel's requirements by itself)."""
    WHEELHOUSE.mkdir(parents=True, exist_ok=True)
    fill = [sys.executable, "-m", "pip", "wheel", "--quiet", "--find-links", str(WHEELHOUSE), "-w", str(WHEELHOUSE)]
    offline = subprocess.run([*fill, "--no-index", str(wheel)], cwd=root, capture_output=True, text=True, timeout=600)
    if offline.returncode != 0:  # a requirement the wheelhouse lacks (or the first run): fill it from the index
        _run([*fill, str(wheel)], root, 1800)
    for stale in WHEELHOUSE.glob("telasto-*.whl"):
        stale.unlink()  # only the wheel just built may be installed


def _outside_env(home: Path) -> dict[str, str]:
    """No PYTHONPATH, no TELASTO_* settings: only what an installed package has."""
    env = {key: value for key, value in os.environ.items() if not key.startswith(("TELASTO_", "PYTHON", "VIRTUAL_ENV"))}
    env.update(HOME=str(home), TELASTO_VIEWER_ENABLED="false")  # the 3D view is tested elsewhere; no port clash
    return env


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A fresh venv (outside the repository) holding the wheel built from a clean clone of HEAD."""
    root = tmp_path_factory.mktemp("wheel")
    started = time.monotonic()
    # The fresh venv is made while the wheel builds (two independent processes on a 2-core machine).
    base_python = getattr(sys, "_base_executable", sys.executable)
    venv = subprocess.Popen([base_python, "-m", "venv", str(root / "venv")], cwd=root, stderr=subprocess.PIPE)
    _run(["git", "clone", "--quiet", "--no-local", str(REPO), str(root / "src")], root, 120)
    _run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "-w", str(root / "dist"), str(root / "src")],
        root,
        600,
    )
    built = time.monotonic()
    wheel = next((root / "dist").glob("telasto-*.whl"))
    _fill_wheelhouse(wheel, root)
    assert venv.wait(120) == 0, venv.stderr.read() if venv.stderr else ""
    # --no-compile: pip would byte-compile every module of every dependency (scipy, numba, pyarrow, ...) up
    # front, half of the install's time; Python compiles the modules the tests import when they import them.
    install = [str(root / "venv" / "bin" / "pip"), "install", "--quiet", "--no-compile", "--no-index"]
    _run([*install, "--find-links", str(WHEELHOUSE), str(wheel)], root, 1800, _outside_env(root))
    print(f"\nwheel built in {built - started:.0f} s, venv installed in {time.monotonic() - built:.0f} s")
    yield root / "venv"


@pytest.fixture(scope="module")
def served(installed: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, Path]]:
    """``telasto serve`` of the installed package in an empty folder; its URL and the folder."""
    folder = tmp_path_factory.mktemp("empty")
    port = free_port()
    log = open(folder.parent / f"serve-{port}.log", "wb")  # noqa: SIM115 - closed below
    server = subprocess.Popen(
        [str(installed / "bin" / "telasto"), "serve", "--port", str(port)],
        cwd=folder,
        env=_outside_env(folder.parent),
        stdout=log,
        stderr=log,
    )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and server.poll() is None:
            try:
                if httpx.get(f"{url}/api/health", timeout=2).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.5)
        assert server.poll() is None, (folder.parent / f"serve-{port}.log").read_text()[-3000:]
        yield url, folder
    finally:
        server.terminate()
        try:
            server.wait(30)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
        log.close()


def test_the_installed_package_runs_outside_the_checkout(installed: Path) -> None:
    probe = (
        "import telasto, telasto.config as c; "
        "print(telasto.__file__, c.in_checkout(), c.examples_dir(), c.static_dir())"
    )
    done = subprocess.run(
        [str(installed / "bin" / "python"), "-c", probe],
        cwd=installed.parent,
        env=_outside_env(installed.parent),
        capture_output=True,
        text=True,
        timeout=120,
    )
    module, in_checkout, examples, static = done.stdout.split()
    assert str(installed) in module and str(REPO) not in module and in_checkout == "False"
    assert (Path(examples) / "thesis-sled.yaml").is_file()
    # frontend/static, packaged as telasto/frontend/static: every asset the checkout has, and not its npm files
    assert str(installed) in static and Path(static).parent.name == "frontend"
    shipped = {p.relative_to(static).as_posix() for p in Path(static).rglob("*") if p.is_file()}
    assert shipped == {
        p.relative_to(config.static_dir()).as_posix() for p in config.static_dir().rglob("*") if p.is_file()
    }
    assert not list(Path(static).parent.glob("package*.json")) and not (Path(static).parent / "build.sh").exists()


def test_a_run_succeeds_and_its_page_draws_a_plot(served: tuple[str, Path], installed: Path) -> None:
    url, folder = served
    job = httpx.post(f"{url}/api/jobs", json=RUN, timeout=30).json()
    deadline = time.monotonic() + 300
    while job["state"] not in ("succeeded", "failed", "diverged", "cancelled") and time.monotonic() < deadline:
        time.sleep(0.5)
        job = httpx.get(f"{url}/api/jobs/{job['id']}", timeout=10).json()
    assert job["state"] == "succeeded", job
    assert (folder / "storage" / "telasto.db").is_file()  # storage in the working folder, not site-packages
    examples = httpx.get(f"{url}/api/studies/examples", timeout=10).json()
    assert "thesis-sled" in str(examples)
    for asset in ("js/run.js", "css/app.css", "vendor/uPlot.LICENSE"):  # the URLs of a checkout
        assert httpx.get(f"{url}/static/{asset}", timeout=10).status_code == 200, asset
    with chromium() as browser:
        page = browser.new_page(viewport=VIEWPORT)  # type: ignore[attr-defined]
        page.goto(f"{url}/runs/{job['id']}")
        page.locator("#plot-torque .uplot canvas").first.wait_for(timeout=60000)
        assert page.locator(".asset-error").count() == 0
        page.locator("#plot-torque").scroll_into_view_if_needed()  # the plot itself in the picture, not the 3D box
        screenshot(page, "wheel-run-page")
        vendor = next(installed.glob("lib/python*/site-packages/telasto/frontend/static/vendor/uPlot.iife.min.js"))
        vendor.rename(vendor.with_suffix(".gone"))  # a broken install: the page must say so
        try:
            page.reload()
            page.locator(".asset-error").wait_for(timeout=30000)
            assert "uPlot" in page.locator(".asset-error").inner_text()
        finally:
            vendor.with_suffix(".gone").rename(vendor)
