"""A parser for the TeimOrbit block format of Adams property files (``.spf`` soil, ``.rdf`` road, ...).

The format, as in thesis figures 32-33: ``[BLOCK]`` headers, ``(SUB_BLOCK)`` headers inside a block, ``$``
comment lines, ``KEY = value`` pairs (numbers, 'quoted strings' or bare words), and tables: a
``{ col1 col2 }`` header row followed by rows of whitespace-separated values. Keys and block names are
upper-cased. Errors name the line.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass, field

Value = float | int | str

_BLOCK = re.compile(r"^\[\s*([A-Za-z0-9_ ]+?)\s*\]$")
_SUB_BLOCK = re.compile(r"^\(\s*([A-Za-z0-9_ ]+?)\s*\)$")
_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class TeimOrbitError(ValueError):
    """A malformed TeimOrbit file; ``line`` is 1-based (0 when the problem is the file as a whole)."""

    def __init__(self, line: int, reason: str) -> None:
        super().__init__(f"line {line}: {reason}" if line else reason)
        self.line = line
        self.reason = reason


@dataclass
class TeimTable:
    """A ``{ columns }`` table; ``rows`` hold numbers or strings, one list per data row."""

    columns: list[str]
    line: int
    rows: list[list[Value]] = field(default_factory=list)


@dataclass
class TeimBlock:
    """A ``[BLOCK]`` or ``(SUB_BLOCK)`` with its key-value pairs, tables and sub-blocks."""

    name: str
    line: int
    values: dict[str, Value] = field(default_factory=dict)
    value_lines: dict[str, int] = field(default_factory=dict)
    tables: list[TeimTable] = field(default_factory=list)
    sub_blocks: dict[str, TeimBlock] = field(default_factory=dict)

    def to_json(self) -> dict[str, object]:
        return {
            "values": dict(self.values),
            "tables": [{"columns": t.columns, "rows": t.rows} for t in self.tables],
            "sub_blocks": {name: block.to_json() for name, block in self.sub_blocks.items()},
        }


@dataclass
class TeimFile:
    """A parsed file: its blocks by upper-case name, in file order."""

    blocks: dict[str, TeimBlock] = field(default_factory=dict)

    def block(self, name: str) -> TeimBlock:
        if name not in self.blocks:
            raise TeimOrbitError(0, f"no [{name}] block in the file")
        return self.blocks[name]

    def to_json(self) -> dict[str, object]:
        return {name: block.to_json() for name, block in self.blocks.items()}


def parse_value(token: str, line: int) -> Value:
    """A number (int or float) or a string (quotes removed)."""
    token = token.strip()
    if not token:
        raise TeimOrbitError(line, "a value is missing after '='")
    if token[0] in "'\"":
        if len(token) < 2 or token[-1] != token[0]:
            raise TeimOrbitError(line, f"unterminated quoted string {token}")
        return token[1:-1]
    try:
        return int(token)
    except ValueError:
        pass
    try:
        return float(token)
    except ValueError:
        return token


def _split_row(text: str, line: int) -> list[Value]:
    try:
        tokens = shlex.split(text, posix=True)
    except ValueError as exc:
        raise TeimOrbitError(line, f"cannot split the row: {exc}") from exc
    if text.lstrip()[:1] in "'\"":  # a row of one quoted string, such as a comment line
        return [" ".join(tokens)]
    return [parse_value(token, line) for token in tokens]


class _Parser:
    """Line-by-line state machine: the current block, sub-block and open table."""

    def __init__(self) -> None:
        self.file = TeimFile()
        self.block: TeimBlock | None = None
        self.target: TeimBlock | None = None  # the block or sub-block that receives values
        self.table: TeimTable | None = None

    def feed(self, raw: str, line: int) -> None:
        text = raw.strip()
        if not text or text.startswith("$"):
            return
        if match := _BLOCK.match(text):
            self._open_block(match.group(1), line)
        elif match := _SUB_BLOCK.match(text):
            self._open_sub_block(match.group(1), line)
        elif text.startswith("{"):
            self._open_table(text, line)
        elif "=" in text and text[0] not in "'\"":
            self._key_value(text, line)
        else:
            self._table_row(text, line)

    def _require_block(self, what: str, line: int) -> TeimBlock:
        if self.target is None:
            raise TeimOrbitError(line, f"{what} before the first [BLOCK] header")
        return self.target

    def _open_block(self, name: str, line: int) -> None:
        name = name.strip().upper().replace(" ", "_")
        if name in self.file.blocks:
            raise TeimOrbitError(line, f"block [{name}] repeated (first on line {self.file.blocks[name].line})")
        self.block = self.target = self.file.blocks[name] = TeimBlock(name, line)
        self.table = None

    def _open_sub_block(self, name: str, line: int) -> None:
        if self.block is None:
            raise TeimOrbitError(line, f"sub-block ({name}) before the first [BLOCK] header")
        name = name.strip().upper().replace(" ", "_")
        self.target = self.block.sub_blocks.setdefault(name, TeimBlock(name, line))
        self.table = None

    def _open_table(self, text: str, line: int) -> None:
        target = self._require_block("a table header", line)
        if not text.endswith("}"):
            raise TeimOrbitError(line, f"table header {text!r} must end with '}}'")
        columns = text[1:-1].split()
        if not columns:
            raise TeimOrbitError(line, "table header { } names no column")
        self.table = TeimTable([column.lower() for column in columns], line)
        target.tables.append(self.table)

    def _key_value(self, text: str, line: int) -> None:
        target = self._require_block("a key = value line", line)
        key_text, _, value_text = text.partition("=")
        key = key_text.strip().upper().replace(" ", "_")
        if not key:
            raise TeimOrbitError(line, f"{text!r} has no key before '='")
        if not _KEY.match(key):
            raise TeimOrbitError(line, f"{key_text.strip()!r} is not a valid key")
        if key in target.values:
            raise TeimOrbitError(line, f"{key} repeated in [{target.name}] (first on line {target.value_lines[key]})")
        target.values[key] = parse_value(value_text, line)
        target.value_lines[key] = line
        self.table = None

    def _table_row(self, text: str, line: int) -> None:
        if self.table is None:
            raise TeimOrbitError(line, f"{text!r} is neither a header, a key = value pair nor a row of a table")
        row = _split_row(text, line)
        if len(row) != len(self.table.columns):
            raise TeimOrbitError(
                line,
                f"row has {len(row)} values but the table header on line "
                f"{self.table.line} names {len(self.table.columns)} columns",
            )
        self.table.rows.append(row)


def parse_teim_orbit(text: str) -> TeimFile:
    """Parse TeimOrbit text into blocks; TeimOrbitError with the line number on malformed input."""
    parser = _Parser()
    for number, raw in enumerate(text.splitlines(), start=1):
        parser.feed(raw, number)
    if not parser.file.blocks:
        raise TeimOrbitError(0, "no [BLOCK] header found: not a TeimOrbit file")
    return parser.file
