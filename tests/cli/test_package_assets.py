"""What a wheel needs is committed: uPlot with its licence (pinned by frontend/package.json), the asset check
wired between uPlot and the page's module, the example studies where ``config.examples_dir`` looks."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

from telasto import config

REPO = Path(__file__).resolve().parents[2]
VENDOR = "frontend/static/vendor"


def test_uplot_and_its_licence_are_committed_at_the_pinned_version() -> None:
    tracked = subprocess.run(["git", "ls-files", VENDOR], cwd=REPO, capture_output=True, text=True, check=True)
    names = {Path(line).name for line in tracked.stdout.split()}
    assert names >= {"uPlot.iife.min.js", "uPlot.min.css", "uPlot.LICENSE"}
    pinned = json.loads((REPO / "frontend" / "package.json").read_text())["dependencies"]["uplot"]
    header = (REPO / VENDOR / "uPlot.iife.min.js").read_text(encoding="utf-8")[:200]
    assert f"(v{pinned})" in header
    assert "MIT License" in (REPO / VENDOR / "uPlot.LICENSE").read_text()


def test_the_asset_check_runs_after_uplot_and_before_the_page() -> None:
    layout = (REPO / "backend/telasto/api/templates/layout.html").read_text()
    scripts = re.findall(r'<script[^>]*src="([^"]+)"', layout)
    assert scripts.index("/static/vendor/uPlot.iife.min.js") + 1 == scripts.index("/static/js/assets_check.js")
    assert scripts.index("/static/js/assets_check.js") < scripts.index("/static/js/$page.js")
    assert 'src="/static/js/assets_check.js" defer' in layout  # deferred scripts run in document order


def test_the_browser_app_has_one_home_in_frontend() -> None:
    """The pages' JS and CSS and uPlot are served from frontend/static in a checkout; no second copy is tracked."""
    assert config.static_dir() == REPO / "frontend" / "static"
    tracked = subprocess.run(
        ["git", "ls-files", "*.js", "*.css"], cwd=REPO, capture_output=True, text=True, check=True
    ).stdout.split()
    assert tracked and all(name.startswith(("frontend/static/", "tests/")) for name in tracked), tracked
    layout = (REPO / "backend/telasto/api/templates/layout.html").read_text()
    for src in re.findall(r'(?:src|href)="/static/([^"$]+)"', layout):
        assert (config.static_dir() / src).is_file(), src


def test_example_studies_are_found_in_the_checkout() -> None:
    assert config.in_checkout()
    assert (config.examples_dir() / "thesis-sled.yaml").is_file()
    assert config.default_storage_dir() == REPO / "storage"
