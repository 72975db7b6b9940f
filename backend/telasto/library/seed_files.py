"""The seed library as files: YAML specs under ``library/seed/`` (packaged), no database needed.

Files in ``seed/calibrated/`` (owned by the simulation engineer) are loaded after the others; a spec there
with the name of an existing one becomes its next revision.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from telasto.library.canonical import content_hash
from telasto.library.resolve import MissingSpecError, StoredSpec
from telasto.library.specs import KIND_OF_TYPE, Spec, parse_spec
from telasto.safe_docs import PACKAGED_FILE_LIMITS, SAFE_LOADER, DocumentLimitError, load_yaml

SEED_DIR = Path(__file__).resolve().parent / "seed"
CALIBRATED_DIR = SEED_DIR / "calibrated"
# SAFE_LOADER lives in telasto.safe_docs; kept here for its importers
__all__ = ["SAFE_LOADER", "FileLibrary", "load_seed_library", "load_spec_file", "seed_files"]


def seed_files(seed_dir: Path = SEED_DIR) -> list[Path]:
    """Base seed files (sorted) followed by the calibrated ones (sorted)."""
    calibrated = seed_dir / "calibrated"
    base = sorted(p for p in seed_dir.rglob("*.yaml") if calibrated not in p.parents)
    return base + sorted(calibrated.rglob("*.yaml")) if calibrated.is_dir() else base


def load_spec_file(path: Path) -> Spec:
    """Parse one YAML file of the package's seed library (no time budget: ``PACKAGED_FILE_LIMITS``) holding one
    spec; raises ``ValueError`` naming the file."""
    try:
        data: Any = load_yaml(path.read_text(encoding="utf-8"), PACKAGED_FILE_LIMITS)
        return parse_spec(data)
    except (yaml.YAMLError, ValueError, DocumentLimitError) as exc:
        raise ValueError(f"{path.name}: {exc}") from exc


@dataclass
class FileLibrary:
    """An in-memory ``SpecSource``: each (kind, name) holds its revisions in order, identical content once."""

    revisions: dict[tuple[str, str], list[StoredSpec]] = field(default_factory=dict)

    def add(self, spec: Spec) -> StoredSpec:
        key = (KIND_OF_TYPE[spec.type], spec.name)
        history = self.revisions.setdefault(key, [])
        digest = content_hash(spec)
        if history and history[-1].content_hash == digest:
            return history[-1]
        stored = StoredSpec(spec=spec, revision=len(history) + 1, content_hash=digest)
        history.append(stored)
        return stored

    def get(self, kind: str, name: str, revision: int | None = None) -> StoredSpec:
        history = self.revisions.get((kind, name))
        if not history:
            raise MissingSpecError(kind, f"no {kind[:-1] if kind != 'assemblies' else 'assembly'} named '{name}'")
        if revision is None:
            return history[-1]
        if not 1 <= revision <= len(history):
            raise MissingSpecError(kind, f"'{name}' has no revision {revision}")
        return history[revision - 1]

    def all_specs(self) -> list[StoredSpec]:
        return [stored for history in self.revisions.values() for stored in history]


def load_seed_library(seed_dir: Path = SEED_DIR) -> FileLibrary:
    library = FileLibrary()
    for path in seed_files(seed_dir):
        library.add(load_spec_file(path))
    return library
