"""The one door to Exudyn: every module of ``telasto.sim`` that makes Exudyn items imports it from here.

Importing ``telasto.sim`` or the contract (``telasto.sim_contract``) loads no Exudyn; the first module that
builds a model imports this one, which selects Exudyn's compiled module before anything else imports Exudyn:
``exudynCPPfast`` (no range checks, AVX2; the type-1 step costs ~9 % less, results equal to 1e-9) unless
``TELASTO_EXUDYN_FAST=0`` or the CPU lacks AVX2. Exudyn announces the choice on stdout; that line is swallowed
so that ``telasto simulate --json`` keeps a clean stdout.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys

if "exudyn" not in sys.modules:  # imported before telasto.sim.engine: keep what was chosen then
    sys.exudynFast = os.environ.get("TELASTO_EXUDYN_FAST", "1") != "0"  # type: ignore[attr-defined]
with contextlib.redirect_stdout(io.StringIO()):
    import exudyn as exu
    import exudyn.itemInterface as eii  # noqa: N813 (the name Exudyn's examples use)

__all__ = ["eii", "exu", "exudyn_module"]


def exudyn_module() -> str:
    """Name of the loaded Exudyn compiled module (``exudynCPPfast`` or ``exudynCPP``)."""
    return str(getattr(exu, "_compiledModuleName", "exudynCPP"))
