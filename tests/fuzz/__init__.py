"""Fuzz and hostile-input tests of the HTTP surface and the CLI (issue 9, part B)."""
