"""Differences between two spec dicts as a flat list of changes with dotted paths (``a.b[0]``)."""

from __future__ import annotations

from typing import Any

MISSING = None  # an added or removed value shows as None on the other side


def diff_specs(old: Any, new: Any, path: str = "") -> list[dict[str, Any]]:
    """Every leaf that differs between ``old`` and ``new``: ``{"path", "from", "to"}``, in a stable order."""
    if isinstance(old, dict) and isinstance(new, dict):
        changes: list[dict[str, Any]] = []
        for key in sorted(set(old) | set(new), key=str):
            child = f"{path}.{key}" if path else str(key)
            if key not in old:
                changes.append({"path": child, "from": MISSING, "to": new[key]})
            elif key not in new:
                changes.append({"path": child, "from": old[key], "to": MISSING})
            else:
                changes.extend(diff_specs(old[key], new[key], child))
        return changes
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        return [
            change for i, (a, b) in enumerate(zip(old, new, strict=True)) for change in diff_specs(a, b, f"{path}[{i}]")
        ]
    if old != new or type(old) is not type(new):
        return [{"path": path, "from": old, "to": new}]
    return []
