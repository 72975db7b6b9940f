"""``telasto.safe_docs``: the limits are counted on the expanded document, before anything is built."""

from __future__ import annotations

import itertools
import time
from types import SimpleNamespace

import pytest
import yaml
from telasto import safe_docs
from telasto.library.seed_files import load_seed_library, seed_files
from telasto.safe_docs import DocumentLimitError, DocumentLimits, load_document, load_json, load_yaml

from .hostile import BOMB, HOSTILE, LIMIT_OF, alias_bomb


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_hostile_documents_are_refused_naming_the_limit_at_once(name: str) -> None:
    started = time.monotonic()
    with pytest.raises(DocumentLimitError) as refused:
        load_document(HOSTILE[name])
    assert refused.value.limit == LIMIT_OF[name]
    assert LIMIT_OF[name] in refused.value.message
    assert refused.value.status_code == (413 if LIMIT_OF[name] == "max_nodes" else 422)
    assert time.monotonic() - started < 5.0  # generous (shared machine): milliseconds, never 9**10 steps


def test_an_alias_counts_as_its_whole_expansion() -> None:
    """Levels of 3 aliases to the previous one: level k expands to 1 + 3 * size(k-1) nodes (a [lol] = 2), and the
    mapping holding them adds its own node and its keys; the limit is exact."""
    text = alias_bomb(levels=4, width=3)
    sizes = [2]
    for _ in range(4):
        sizes.append(1 + 3 * sizes[-1])
    expanded = 1 + 5 + sum(sizes)  # the top mapping, five keys, five values
    assert load_yaml(text, DocumentLimits(max_nodes=expanded))["a4"][0][0][0][0] == ["lol"]
    with pytest.raises(DocumentLimitError, match="max_nodes"):
        load_yaml(text, DocumentLimits(max_nodes=expanded - 1))


def test_the_issue_bomb_is_small_and_would_expand_past_three_billion_nodes() -> None:
    assert len(BOMB) < 500
    with pytest.raises(DocumentLimitError, match="max_nodes"):
        load_yaml(BOMB, DocumentLimits(max_nodes=9**10))  # still more: 1 + 9 + ... + 9**10 nested lists


def test_a_recursive_alias_is_refused() -> None:
    with pytest.raises(DocumentLimitError) as refused:
        load_yaml("a: &a [1, *a]\n")
    assert refused.value.limit == "aliases"


@pytest.mark.parametrize("inner", ["", "1", '{"a": 1}'])
@pytest.mark.parametrize("lists", [7, 8, 9])
def test_depth_is_counted_in_yaml_and_json_alike(lists: int, inner: str) -> None:
    """Collections nested 8 deep pass a depth limit of 8, 9 do not; a scalar adds no level."""
    text = "[" * lists + inner + "]" * lists
    collections = lists + inner.startswith("{")
    for loader in (load_yaml, load_json):
        if collections <= 8:
            loader(text, DocumentLimits(max_depth=8))
        else:
            with pytest.raises(DocumentLimitError, match="max_depth"):
                loader(text, DocumentLimits(max_depth=8))


def test_a_long_number_is_refused_but_a_long_text_is_not() -> None:
    with pytest.raises(DocumentLimitError, match="characters"):
        load_yaml("x: " + "1" * 5000)  # Python refuses to convert it with a ValueError (was a 500)
    with pytest.raises(DocumentLimitError, match="characters"):
        load_json('{"x": ' + "1" * 5000 + "}")
    assert load_yaml("x: '" + "1" * 5000 + "'")["x"] == "1" * 5000
    assert load_yaml("x: " + "a" * 5000)["x"] == "a" * 5000


def test_the_time_budget_stops_a_long_parse() -> None:
    text = "[" + ",".join(["0"] * 90_000) + "]"  # within the node limit
    with pytest.raises(DocumentLimitError, match="time_budget_s"):
        load_yaml(text, DocumentLimits(time_budget_s=0.001))


def test_the_packages_seed_library_has_no_time_budget(monkeypatch: pytest.MonkeyPatch) -> None:
    """A busy machine must not refuse the package's own files (CI once saw a seed file refused after 2 s):
    with a clock that jumps 10 s at every look, a user's document is refused and the seed library loads."""
    clock = itertools.count(0.0, 10.0)
    monkeypatch.setattr(safe_docs, "time", SimpleNamespace(monotonic=lambda: next(clock)))
    with pytest.raises(DocumentLimitError, match="time_budget_s"):
        load_yaml(seed_files()[0].read_text())
    assert len(load_seed_library().all_specs()) == len(seed_files())


def test_ordinary_documents_still_read_the_same() -> None:
    """Every seed spec reads as the plain safe loader reads it; merge keys and aliases within limits work."""
    for path in seed_files():
        text = path.read_text(encoding="utf-8")
        assert load_yaml(text) == yaml.safe_load(text), path.name
    merged = load_yaml("base: &b {pitch_mm: 60, lugs: 2}\nbig: {<<: *b, lugs: 3}\n")
    assert merged["big"] == {"pitch_mm": 60, "lugs": 3}
    assert load_document('{"a": [1, 2.5, "\\u0085"]}') == {"a": [1, 2.5, "\x85"]}  # JSON read as JSON
