"""``GET /api/studies/examples[/{name}]``: the study files shipped in ``examples/studies`` (read-only).

A name is looked up among that folder's own files (``thesis-sled`` or ``thesis-sled.yaml``), never joined
onto a path, so nothing outside the folder can be read. Included before the studies router: its
``/api/studies/{study_id}`` would otherwise take ``examples`` for an id.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import yaml
from fastapi import APIRouter, Depends
from fastapi.responses import Response

from telasto import config
from telasto.api.one_hop import OneHopRoute
from telasto.api.schemas_errors import ITEM
from telasto.errors import DomainError
from telasto.safe_docs import DocumentLimitError, load_yaml

router = APIRouter(tags=["studies"], route_class=OneHopRoute)

SUFFIXES = {".yaml": "application/yaml", ".yml": "application/yaml", ".json": "application/json"}
MAX_EXAMPLE_BYTES = 1_000_000
EXAMPLE_FILE: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "the study file as shipped",
        "content": {
            "application/yaml": {"schema": {"type": "object"}},
            "application/json": {"schema": {"type": "object"}},
        },
    }
}


def get_examples_dir() -> Path:
    """The folder of shipped study files (tests override this dependency)."""
    return config.examples_dir()


ExamplesDir = Annotated[Path, Depends(get_examples_dir)]


def example_files(folder: Path) -> dict[str, Path]:
    """Study files of the folder by name (the file name without its suffix); none when it is missing."""
    if not folder.is_dir():
        return {}
    files = sorted(p for p in folder.iterdir() if p.is_file() and p.suffix in SUFFIXES)
    return {p.stem: p for p in files if p.stat().st_size <= MAX_EXAMPLE_BYTES}


def _description(path: Path) -> str:
    try:
        data = load_yaml(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError, DocumentLimitError):
        return ""
    return str(data.get("description") or "") if isinstance(data, dict) else ""


@router.get("/api/studies/examples")
def list_examples(folder: ExamplesDir) -> dict[str, Any]:
    items = [
        {"name": name, "file": path.name, "description": _description(path), "url": f"/api/studies/examples/{name}"}
        for name, path in example_files(folder).items()
    ]
    return {"items": items, "total": len(items)}


@router.get("/api/studies/examples/{name}", response_class=Response, responses={**EXAMPLE_FILE, **ITEM})
def read_example(name: str, folder: ExamplesDir) -> Response:
    """The file's text as shipped (comments kept): paste it into ``POST /api/studies`` as YAML."""
    files = example_files(folder)
    path = files.get(name) or next((p for p in files.values() if p.name == name), None)
    if path is None:
        known = ", ".join(files) or "none"
        raise DomainError(404, f"no example study '{name[:80]}' (there are: {known})", loc=["path", "name"])
    return Response(path.read_text(encoding="utf-8"), media_type=SUFFIXES[path.suffix])
