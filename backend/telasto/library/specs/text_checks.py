"""Checks on parsed documents before they reach the database: only text a database can store.

PostgreSQL refuses NUL in ``text`` and ``jsonb`` (SQLite stores it), and no database driver can encode a lone
UTF-16 surrogate (``"\\ud800"``, which Python's JSON reader accepts) as UTF-8. Neither is ever meaningful in a
name, a description or a filter, so both are refused where documents are read, naming the place, instead of
surfacing as a driver error (a 500).
"""

from __future__ import annotations

from typing import Any

NUL_REASON = "the NUL character (\\u0000) is not allowed in text"
SURROGATE_REASON = "a lone UTF-16 surrogate (\\ud800-\\udfff) is not text"


def text_problem(value: str) -> str | None:
    """Why ``value`` cannot be stored, or None."""
    if "\x00" in value:
        return NUL_REASON
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        return SURROGATE_REASON
    return None


def bad_text(data: Any, path: str = "") -> tuple[str, str] | None:
    """The dotted path (``specs[0].description``) and the reason of the first unstorable string or key."""
    if isinstance(data, str):
        reason = text_problem(data)
        return None if reason is None else (path or "body", reason)
    if isinstance(data, dict):
        for key, value in data.items():
            inner = f"{path}.{key}" if path else str(key)
            reason = text_problem(key) if isinstance(key, str) else None
            if reason is not None:
                return (path or "body", f"a key: {reason}")
            found = bad_text(value, inner)
            if found is not None:
                return found
    elif isinstance(data, list | tuple):
        for index, value in enumerate(data):
            found = bad_text(value, f"{path}[{index}]")
            if found is not None:
                return found
    return None
