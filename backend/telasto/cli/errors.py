"""The command line's one user error (a leaf: every command module raises it, ``telasto.cli.main`` prints it)."""

from __future__ import annotations


class CliError(Exception):
    """A user error: printed as ``telasto: error: ...`` with exit status 2, never as a traceback."""
