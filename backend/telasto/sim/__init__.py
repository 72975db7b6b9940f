"""Simulation core: a resolved rig (``rig.Type1Rig``) -> Exudyn model -> results.

No HTTP, database or queue here. Importing this package selects Exudyn's compiled module before anything
imports Exudyn: ``exudynCPPfast`` (no range checks, AVX2; the type-1 step costs ~9 % less, results equal to
1e-9) unless ``TELASTO_EXUDYN_FAST=0`` or the CPU lacks AVX2. Exudyn announces the choice on stdout; that
line is swallowed so that ``telasto simulate --json`` keeps a clean stdout.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys


def _select_exudyn_module() -> None:
    if "exudyn" in sys.modules:  # imported before telasto.sim: keep what was chosen then
        return
    sys.exudynFast = os.environ.get("TELASTO_EXUDYN_FAST", "1") != "0"  # type: ignore[attr-defined]
    with contextlib.redirect_stdout(io.StringIO()):
        import exudyn  # noqa: F401


def exudyn_module() -> str:
    """Name of the loaded Exudyn compiled module (``exudynCPPfast`` or ``exudynCPP``)."""
    import exudyn

    return str(getattr(exudyn, "_compiledModuleName", "exudynCPP"))


_select_exudyn_module()
