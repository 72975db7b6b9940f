"""The command line is consistent: every option has help, reporting commands take ``--json``, windows and
speed lists have one syntax, and argument errors name the option."""

from __future__ import annotations

import argparse
from collections.abc import Iterator

import pytest
from telasto.cli import CliError, build_parser
from telasto.cli.options import parse_speeds, parse_window

# Commands that list or report something; each must offer --json.
REPORTING = {
    ("jobs",),
    ("cancel",),
    ("run",),
    ("list",),
    ("import",),
    ("simulate",),
    ("study", "run"),
    ("study", "list"),
    ("study", "show"),
    ("study", "cancel"),
    ("measured", "list"),
    ("whoami",),
    ("terra", "track"),
}


Command = tuple[tuple[str, ...], argparse.ArgumentParser]


def commands(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()) -> Iterator[Command]:
    """Every (sub-)command's parser with its path, walking the argparse tree."""
    subparsers = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subparsers:
        yield path, parser
    for action in subparsers:
        for name, child in action.choices.items():
            yield from commands(child, (*path, name))


def test_every_option_and_argument_has_help() -> None:
    missing = [
        f"telasto {' '.join(path)} {action.option_strings or action.dest}"
        for path, parser in commands(build_parser())
        for action in parser._actions
        if not isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)) and not action.help
    ]
    assert missing == []


def test_the_walk_sees_the_whole_tree() -> None:
    paths = {path for path, _ in commands(build_parser())}
    assert {("study", "run"), ("users", "add"), ("db", "upgrade"), ("login",), ("worker",)} <= paths


def test_reporting_commands_take_json() -> None:
    tree = dict(commands(build_parser()))
    without = [" ".join(path) for path in REPORTING if "--json" not in tree[path]._option_string_actions]
    assert without == []


def test_one_window_and_speed_syntax() -> None:
    tree = dict(commands(build_parser()))
    for path in (("simulate",), ("run",), ("measured", "import")):
        window = tree[path]._option_string_actions["--window"]
        assert window.nargs is None and window.type is None, path  # one string A,B, parsed by parse_window
    for path in (("simulate",), ("run",)):
        assert tree[path]._option_string_actions["--speed-kmh"].type is None, path  # parse_speeds
    assert parse_window("6,9") == (6.0, 9.0) and parse_window(None) is None
    assert parse_speeds("10, 25,50") == [10.0, 25.0, 50.0]


@pytest.mark.parametrize("text", ["6", "6,9,12", "a,b", "nan,9", "6 9"])
def test_a_bad_window_names_the_option(text: str) -> None:
    with pytest.raises(CliError, match="--window"):
        parse_window(text)


@pytest.mark.parametrize("text", ["", "fast", "10,inf", ","])
def test_a_bad_speed_list_names_the_option(text: str) -> None:
    with pytest.raises(CliError, match="--speed-kmh"):
        parse_speeds(text)
