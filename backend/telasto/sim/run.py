"""Run a type-1 simulation: ``simulate(rig, settings, on_progress) -> SimResult`` (docs/CONTRACTS.md).

The velocity controller, the sampler, the divergence watch and the progress callback run once per step in a
pre-step user function (cheap Python; the inner loop stays in C++). Series are sampled at
``sample_rate_hz``, poses decimated to ``pose_rate_hz``. Units: torque Nm, speeds km/h (track speed along
the path), tension N."""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, cast

import numpy as np

from telasto.sim import warm_start
from telasto.sim.engine import exu, exudyn_module
from telasto.sim.model import BuiltModel, build_model, stable_step_s
from telasto.sim.recorder import Recorder, summarize
from telasto.sim_contract.results import ProgressCallback, SimResult, Status, WarmState
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from telasto.uncertainty.steady import window_steadiness


def simulation_settings(built: BuiltModel, start_time_s: float = 0.0) -> Any:
    """Exudyn solver settings: explicit, fixed step, no files, sensors stored internally; a warm start
    (``sim/warm_start.py``) runs from ``start_time_s`` with the same step."""
    s = built.settings
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.startTime = start_time_s
    ti.endTime = s.end_time_s
    ti.numberOfSteps = max(1, round((s.end_time_s - start_time_s) / stable_step_s(built.rig, s)))
    ti.verboseMode = 0
    ti.explicit.computeEndOfStepAccelerations = False
    ti.explicit.computeMassMatrixInversePerBody = per_body_mass_inverse(built.mbs)
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 1.0 / s.sample_rate_hz
    ss.parallel.numberOfThreads = s.threads
    return ss


def per_body_mass_inverse(mbs: Any) -> bool:
    """Invert the mass matrix body by body (about twice as fast as the global solve), except where the loaded
    Exudyn module refuses it: the checked ``exudynCPP`` refuses it for the massless ``ObjectGenericODE2`` of the
    compiled track element, which only adds forces (the unchecked ``exudynCPPfast`` skips it; results equal)."""
    if exudyn_module() == "exudynCPPfast":
        return True
    return not any(mbs.GetObject(i)["objectType"] == "GenericODE2" for i in range(mbs.systemData.NumberOfObjects()))


def _solver_type(name: str) -> Any:
    return {"VelocityVerlet": exu.DynamicSolverType.VelocityVerlet, "RK44": exu.DynamicSolverType.RK44}[name]


def solve(mbs: Any, simulation: Any, integrator: str) -> str | None:
    """Run Exudyn's dynamic solver; returns None, or the solver's error (a blown-up state: a divergence).

    While it runs, numpy's BLAS is held to one thread: the pre-step's small numpy calls otherwise wake
    OpenBLAS workers that spin on the other core (perf, a 2 s road run: 3.7 % of the samples in
    ``blas_thread_server``, 1.7 % with this, the rest outside the solve). Stdout stays clean for the CLI."""
    from threadpoolctl import threadpool_limits

    exu.config.printToConsole = False
    try:
        with threadpool_limits(limits=1, user_api="blas"), noting_interrupts() as interrupted:
            try:
                exu.SolveDynamic(mbs, simulation, solverType=_solver_type(integrator))
            except Exception as exc:
                if interrupted:  # Ctrl-C reached Python inside Exudyn's call of the pre-step: not a divergence
                    raise KeyboardInterrupt from exc
                raise
        return None
    except Exception as exc:  # the solver reports a blown-up state as an exception: that is divergence
        return f"solver stopped: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}"
    finally:
        exu.config.printToConsole = True


@contextmanager
def noting_interrupts() -> Iterator[list[bool]]:
    """A list that gets an entry when SIGINT (Ctrl-C) arrives meanwhile; the interrupt still raises.

    Why: a Ctrl-C that reaches Python while Exudyn calls the pre-step user function becomes a solver error
    ("returned a result with an exception set"), which ``solve`` would report as a divergence; the CLI then
    said "diverged" (exit 1) for about one Ctrl-C in eight instead of "interrupted" (130). Only in the main
    thread with Python's default handler in place (a worker's own handlers are left alone)."""
    noted: list[bool] = []
    if threading.current_thread() is not threading.main_thread():
        yield noted
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous is not signal.default_int_handler:
        yield noted
        return

    def note(signum: int, frame: Any) -> None:
        noted.append(True)
        signal.default_int_handler(signum, frame)

    signal.signal(signal.SIGINT, note)
    try:
        yield noted
    finally:
        signal.signal(signal.SIGINT, previous)


def simulate(
    rig: Type1Rig, settings: SimSettings, on_progress: ProgressCallback | None = None, warm: WarmState | None = None
) -> SimResult:
    """Build and run the model; a diverging model is a result (``diverged``); only bad input raises.

    With ``warm`` (or ``settings.warm_start``: the state of that source run, computed once and kept) the run
    continues from that stored state; ``settings`` give the absolute end time and window. A state of another
    topology or speed is refused (``WarmStartError``): with ``settings.warm_start`` the run then goes from rest
    over the same end time and window (``warm_start_refused`` in the summary says why)."""
    if warm is None and settings.warm_start is not None:
        cpu_started = time.process_time()
        warm = warm_source_state(settings)
        source_cpu_s = time.process_time() - cpu_started  # 0 when the state was kept: the jobs' CPU, honestly
        try:
            result = (
                _simulate(rig, settings, on_progress, warm)
                if warm is not None
                else _from_rest(rig, settings, on_progress, "the source run did not succeed")
            )
        except warm_start.WarmStartError as exc:
            result = _from_rest(rig, settings, on_progress, str(exc))
        result.summary["warm_source_cpu_s"] = source_cpu_s
        return result
    return _simulate(rig, settings, on_progress, warm)


def _from_rest(rig: Type1Rig, settings: SimSettings, on_progress: ProgressCallback | None, why: str) -> SimResult:
    result = _simulate(rig, settings.model_copy(update={"warm_start": None}), on_progress, None)
    result.summary["warm_start_refused"] = why
    return result


def warm_source_state(settings: SimSettings) -> WarmState | None:
    """The end state of ``settings.warm_start``'s source run (from rest, same speed and solver settings): kept
    in ``warm_start.store_dir()``, else run now and kept; None when that run does not succeed."""
    spec = settings.warm_start
    assert spec is not None
    key = warm_start.state_key(settings)
    state = warm_start.load_stored(key)
    if state is None:
        end = spec.from_end_time_s
        source = settings.model_copy(update={"warm_start": None, "end_time_s": end, "window_s": (end / 2, end)})
        state = _simulate(Type1Rig.model_validate(spec.from_rig), source, None, None).end_state
        if state is not None:
            warm_start.store(key, state)
    return state


def _simulate(
    rig: Type1Rig, settings: SimSettings, on_progress: ProgressCallback | None, warm: WarmState | None
) -> SimResult:
    started = time.perf_counter()
    cpu_started = time.process_time()
    built = build_model(rig, settings)
    build_cpu_s = time.process_time() - cpu_started
    recorder = Recorder(built, on_progress, started)
    if warm is not None:
        warm_start.check(built, warm, settings)
        warm_start.load(built, warm, recorder)
    built.mbs.SetPreStepUserFunction(recorder.pre_step)
    error = solve(built.mbs, simulation_settings(built, 0.0 if warm is None else warm.time_s), settings.integrator)
    if recorder.callback_error is not None:
        raise recorder.callback_error  # the caller's progress callback failed: that is not a divergence
    wall = time.perf_counter() - started
    status, cause = recorder.outcome(error)
    series = recorder.series()
    summary = summarize(
        built, series, status, cause, recorder.last_time_s, wall, recorder.steps, recorder.diverged_at_s
    )
    summary["cpu_time_s"] = time.process_time() - cpu_started  # wall time is noisy on a shared machine
    summary["build_cpu_s"] = build_cpu_s  # of cpu_time_s: the checks, the build and loading the compiled kernel
    summary["step_s"] = stable_step_s(built.rig, settings)  # the refined rig's (settings.bodies_per_pitch)
    summary["notes"] = list(built.notes)
    summary["max_path_deviation_mm"] = recorder.max_deviation_m * 1e3
    summary["loss_budget"] = None if recorder.losses is None else recorder.losses.budget()
    # issue 17.6: is the averaging window steady (drift, spread, speed)? docs/uncertainty.md
    summary["steady"] = window_steadiness(series, settings.window_s, settings.speed_kmh).as_dict()
    poses = np.array(recorder.pose_frames) if recorder.pose_frames else np.zeros((0, rig.track.n_segments, 3))
    if warm is not None:
        summary["warm_start_s"] = warm.time_s
    end_state = None
    if status == "succeeded" and settings.speed_schedule is None:
        end_state = warm_start.capture(built, recorder.controller, recorder.last_time_s, float(settings.speed_kmh or 0))
    return SimResult(
        status=cast(Status, status),
        summary=summary,
        series=series,
        pose_times_s=np.array(recorder.pose_times),
        poses=poses,
        holder_names=[n for n in built.holder_nodes],
        end_state=end_state,
    )


def simulate_warm(
    rig: Type1Rig,
    settings: SimSettings,
    warm: WarmState | None,
    settle_s: float,
    average_s: float,
    on_progress: ProgressCallback | None = None,
) -> SimResult:
    """From ``warm`` (``settle_s`` settling, ``average_s`` averaging after its time) when it fits the rig and
    the speed, else from rest with ``settings`` (the summary's ``warm_start_refused`` says why)."""
    if warm is not None:
        try:
            return _simulate(rig, warm_start.warm_settings(settings, warm, settle_s, average_s), on_progress, warm)
        except warm_start.WarmStartError as exc:
            result = _simulate(rig, settings, on_progress, None)
            result.summary["warm_start_refused"] = str(exc)
            return result
    return simulate(rig, settings, on_progress)


def finite_or_none(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)
