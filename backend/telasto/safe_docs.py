"""Bounded reading of YAML and JSON documents from users: every reader of such text goes through here.

A 470-byte YAML document of nested aliases (each anchor a list of nine references to the previous one, ten levels
deep) expands to 9**10 nodes when anything walks it; before this module it pinned the server at 100 % CPU.

YAML is read in two passes. The first walks the parser's *events* (no tree is built) and counts, for every anchor,
how many nodes it stands for, so an alias adds the size of its whole expansion: the expanded node count and the
nesting depth are refused the moment they pass their limit, as is an alias to a collection that is still open (a
recursive document), and a plain scalar that would be read as a number longer than ``MAX_NUMBER_CHARS`` (Python
refuses to convert more than 4300 digits with a ValueError, which was a 500). Only a document that passed is then
loaded. JSON has no aliases, so its tree is at most as large as its text; it is loaded, then walked once with the
same limits (the walk stops at the first limit passed), and nesting past the interpreter's stack is the depth limit
too. Every pass checks a deadline (``time_budget_s``) and stops when it is passed.

Pure (no database, no web): the API, the library import and the CLI all call :func:`load_yaml` / :func:`load_json`
/ :func:`load_document`; the API turns :class:`DocumentLimitError` into 413 / 422.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from typing import Any

import yaml

SAFE_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
# Larger than any design document: the whole seed library as one bundle is ~3 000 nodes, 6 deep.
DEFAULT_MAX_NODES = 100_000
DEFAULT_MAX_DEPTH = 64
DEFAULT_TIME_BUDGET_S = 2.0
MAX_NUMBER_CHARS = 100  # a plain scalar read as an int or float: longer is not a design value
CHECK_EVERY = 512  # events / nodes between two looks at the clock
NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")
_RESOLVER = yaml.resolver.Resolver()  # the safe loader's implicit tags (stateless for scalars)


@dataclass(frozen=True)
class DocumentLimits:
    """How much a document may cost: expanded nodes, nesting depth, seconds of parsing and checking."""

    max_nodes: int = DEFAULT_MAX_NODES
    max_depth: int = DEFAULT_MAX_DEPTH
    time_budget_s: float = DEFAULT_TIME_BUDGET_S


DEFAULT_LIMITS = DocumentLimits()
# The package's own files (the seed library): the node and depth limits hold, the wall-clock budget does not.
# Why: the budget defends a server against a user's document; on the package's files it measured only the
# machine's load (CI, on a busy machine, once refused a seed file of the library after 2 s).
PACKAGED_FILE_LIMITS = DocumentLimits(time_budget_s=math.inf)


class DocumentLimitError(Exception):
    """A document refused before it was built. ``limit`` names the limit (``max_nodes``, ``max_depth``,
    ``aliases``, ``number_length``, ``time_budget_s``); ``status_code`` is 413 for size, 422 otherwise. Not a
    ValueError, so that no validator or ``except ValueError`` swallows it."""

    def __init__(self, limit: str, message: str, status_code: int = 422, field: str = "body") -> None:
        super().__init__(f"{field}: {message}")
        self.limit = limit
        self.message = message
        self.status_code = status_code
        self.field = field


class _Deadline:
    """Raises DocumentLimitError once ``budget_s`` seconds have passed since it was made."""

    def __init__(self, budget_s: float) -> None:
        self.budget_s = budget_s
        self.ends = time.monotonic() + budget_s

    def check(self) -> None:
        if time.monotonic() > self.ends:
            raise DocumentLimitError(
                "time_budget_s", f"reading the document took more than {self.budget_s:g} s (time_budget_s)"
            )


def too_many_nodes(limits: DocumentLimits) -> DocumentLimitError:
    return DocumentLimitError(
        "max_nodes", f"the document expands to more than {limits.max_nodes} nodes (max_nodes)", status_code=413
    )


def too_deep(limits: DocumentLimits) -> DocumentLimitError:
    return DocumentLimitError("max_depth", f"nested deeper than {limits.max_depth} levels (max_depth)")


class _ExpansionCounter:
    """Counts the expanded nodes of a YAML event stream; each open collection is a frame ``[nodes, anchor]``."""

    def __init__(self, limits: DocumentLimits) -> None:
        self.limits = limits
        self.total = 0
        self.frames: list[list[Any]] = []
        self.anchor_sizes: dict[str, int] = {}

    def feed(self, event: yaml.Event) -> None:
        if isinstance(event, yaml.ScalarEvent):
            self._check_number(event)
            self._add(1, event.anchor)
        elif isinstance(event, yaml.AliasEvent):
            self._add(self._alias_size(str(event.anchor)), None)
        elif isinstance(event, yaml.SequenceStartEvent | yaml.MappingStartEvent):
            self._grow(1)
            self.frames.append([1, event.anchor])
            if len(self.frames) > self.limits.max_depth:
                raise too_deep(self.limits)
        elif isinstance(event, yaml.SequenceEndEvent | yaml.MappingEndEvent):
            nodes, anchor = self.frames.pop()
            if anchor is not None:
                self.anchor_sizes[anchor] = nodes
            if self.frames:
                self.frames[-1][0] += nodes

    def _alias_size(self, anchor: str) -> int:
        if any(frame[1] == anchor for frame in self.frames):
            raise DocumentLimitError("aliases", f"the alias *{anchor} refers to a collection holding it (recursive)")
        return self.anchor_sizes.get(anchor, 1)  # an undefined alias: the loader names that error itself

    def _add(self, nodes: int, anchor: str | None) -> None:
        """A finished node of ``nodes`` expanded nodes (a scalar, or an alias's whole expansion)."""
        self._grow(nodes)
        if anchor is not None:
            self.anchor_sizes[anchor] = nodes
        if self.frames:
            self.frames[-1][0] += nodes

    def _grow(self, nodes: int) -> None:
        self.total += nodes
        if self.total > self.limits.max_nodes:
            raise too_many_nodes(self.limits)

    @staticmethod
    def _check_number(event: yaml.ScalarEvent) -> None:
        if len(event.value) <= MAX_NUMBER_CHARS or event.style or event.tag not in (None, "!"):
            return
        if _RESOLVER.resolve(yaml.ScalarNode, event.value, (True, False)) in NUMBER_TAGS:
            raise DocumentLimitError(
                "number_length", f"a number of {len(event.value)} characters (at most {MAX_NUMBER_CHARS})"
            )


def check_yaml(text: str | bytes, limits: DocumentLimits = DEFAULT_LIMITS, deadline: _Deadline | None = None) -> None:
    """DocumentLimitError when the YAML text would expand past ``limits``; a YAMLError when it is malformed."""
    deadline = deadline or _Deadline(limits.time_budget_s)
    counter = _ExpansionCounter(limits)
    try:
        for index, event in enumerate(yaml.parse(text, Loader=SAFE_LOADER)):
            counter.feed(event)
            if index % CHECK_EVERY == 0:
                deadline.check()
    except yaml.YAMLError as exc:
        # libyaml's scanner reads ahead and stops at 1000 flow levels itself, before our count sees level 65
        if "maximum nesting depth" in str(exc):
            raise too_deep(limits) from exc
        raise


def load_yaml(text: str | bytes, limits: DocumentLimits = DEFAULT_LIMITS, deadline: _Deadline | None = None) -> Any:
    """The YAML document (safe loader: no tags, no objects) once it passed :func:`check_yaml`."""
    deadline = deadline or _Deadline(limits.time_budget_s)
    check_yaml(text, limits, deadline)
    data = yaml.load(text, Loader=SAFE_LOADER)
    deadline.check()
    return data


def compose_yaml(text: str | bytes, limits: DocumentLimits = DEFAULT_LIMITS) -> yaml.Node | None:
    """The YAML node tree (for line numbers) once it passed :func:`check_yaml`."""
    check_yaml(text, limits)
    node: yaml.Node | None = yaml.compose(text, Loader=SAFE_LOADER)
    return node


def load_json(text: str | bytes, limits: DocumentLimits = DEFAULT_LIMITS, deadline: _Deadline | None = None) -> Any:
    """The JSON document, refused when it has more nodes or levels than ``limits``; ValueError when malformed."""
    deadline = deadline or _Deadline(limits.time_budget_s)
    try:
        data = json.loads(text)
    except RecursionError as exc:  # nested deeper than the interpreter's stack: far past any depth limit
        raise too_deep(limits) from exc
    except json.JSONDecodeError:
        raise
    except ValueError as exc:  # not a JSON error: an integer of more than 4300 digits (Python's own limit)
        if isinstance(text, bytes) and not _is_utf8(text):
            raise
        raise DocumentLimitError("number_length", f"a number longer than {MAX_NUMBER_CHARS} characters") from exc
    check_tree(data, limits, deadline)
    return data


def _is_utf8(data: bytes) -> bool:
    try:
        data.decode("utf-8")
    except UnicodeDecodeError:
        return False
    return True


def check_tree(data: Any, limits: DocumentLimits = DEFAULT_LIMITS, deadline: _Deadline | None = None) -> None:
    """Walk a parsed document level by level (no recursion) and stop at the first limit it passes.

    A level's node count is checked before the level is looked into, so a flat list of a million numbers is
    refused after one C-level ``extend``, not a million Python steps."""
    deadline = deadline or _Deadline(limits.time_budget_s)
    level: list[Any] = [data]
    seen, depth = 0, 1
    while level:
        seen += len(level)
        if seen > limits.max_nodes:
            raise too_many_nodes(limits)
        deadline.check()
        below: list[Any] = []
        for value in level:
            if isinstance(value, dict):
                below.extend(value.values())
            elif isinstance(value, list):
                below.extend(value)
        if depth >= limits.max_depth and any(isinstance(value, dict | list) for value in below):
            raise too_deep(limits)  # a collection below the deepest allowed level
        level, depth = below, depth + 1


def load_document(text: str | bytes, limits: DocumentLimits = DEFAULT_LIMITS) -> Any:
    """JSON when the text is JSON (read as JSON so a JSON export round-trips), else YAML; ValueError /
    YAMLError when it is neither, DocumentLimitError when it passes a limit."""
    deadline = _Deadline(limits.time_budget_s)  # one budget for both tries
    try:
        return load_json(text, limits, deadline)
    except DocumentLimitError:
        raise
    except ValueError:
        return load_yaml(text, limits, deadline)
