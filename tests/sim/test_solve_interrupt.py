"""Ctrl-C during a solve is an interruption, never a divergence (``sim.run.solve``).

A SIGINT that reaches Python while Exudyn calls the pre-step user function comes back out of
``exu.SolveDynamic`` as a solver error ("returned a result with an exception set"); ``solve`` reported it as
a divergence and ``telasto simulate`` exited 1 with "diverged" for about one Ctrl-C in eight (CI caught it in
tests/cli/test_cli_local.py). Here a stand-in for the solver does what Exudyn does."""

from __future__ import annotations

import os
import signal
import time
from typing import Any

import pytest
from telasto.sim import run


def exudyn_like(*_args: Any, **_kwargs: Any) -> None:
    """Ctrl-C arrives during the pre-step; the C++ caller turns the pending exception into its own error."""
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1.0)  # the handler runs here
    except KeyboardInterrupt as exc:
        raise SystemError("<function Recorder.pre_step> returned a result with an exception set") from exc


def blown_up(*_args: Any, **_kwargs: Any) -> None:
    raise RuntimeError("solver: state is not finite")


def test_a_ctrl_c_inside_the_solver_raises_keyboard_interrupt(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(run.exu, "SolveDynamic", exudyn_like)
    with pytest.raises(KeyboardInterrupt):
        run.solve(None, None, "VelocityVerlet")
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler, "the handler is put back"


def test_a_solver_error_without_an_interrupt_is_a_divergence(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(run.exu, "SolveDynamic", blown_up)
    assert run.solve(None, None, "VelocityVerlet") == "solver stopped: solver: state is not finite"
