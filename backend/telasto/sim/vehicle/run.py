"""Run a full-vehicle simulation: ``simulate_vehicle(rig, settings, on_progress) -> SimResult``.

Same result type and summary keys as type 1 (``telasto.sim.run``) plus the vehicle outputs. Timeline: a static
settle of ``SETTLE_S`` with the sprocket held, then the speed schedule of the settings (its initial Adams
step included) shifted by ``SETTLE_S``. Units: torque Nm, speeds km/h, forces N, travel mm, pitch deg."""

from __future__ import annotations

import math
import time
from types import SimpleNamespace
from typing import Any, cast

import numpy as np

from telasto.sim.recorder import subwindow_means, window_stats
from telasto.sim.run import simulation_settings, solve
from telasto.sim.vehicle.drive import steady_state_check
from telasto.sim.vehicle.ground import check_bearing
from telasto.sim.vehicle.model import VehicleModel, build_vehicle, vehicle_step_s
from telasto.sim.vehicle.recorder import SETTLE_S, VehicleRecorder
from telasto.sim_contract.results import ProgressCallback, ProgressEvent, SimResult, Status
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import SoftSoil, VehicleRig
from telasto.terra import relations


def total_mass_kg(rig: VehicleRig) -> float:
    ts = rig.track_system
    return (
        rig.chassis.mass_kg
        + sum(b.mass_kg for b in rig.linkage)
        + sum(w.mass_kg for w in ts.wheels)
        + ts.sprocket.mass_kg
        + rig.front.mass_kg
        + ts.track.n_segments * ts.track.segment_mass_kg
    )


def simulate_vehicle(rig: VehicleRig, settings: SimSettings, on_progress: ProgressCallback | None = None) -> SimResult:
    """Build and run the vehicle; bad input raises before the run, a blow-up is a ``diverged`` result."""
    started, cpu_started = time.perf_counter(), time.process_time()
    if isinstance(rig.terrain, SoftSoil):
        check_bearing(rig, total_mass_kg(rig) * rig.track_system.gravity_m_s2)
    settings = settings.model_copy(update={"step_s": vehicle_step_s(rig, settings)})
    model = build_vehicle(rig, settings)
    build_cpu_s = time.process_time() - cpu_started
    recorder = VehicleRecorder(model)
    progress = _Progress(on_progress, settings, started)

    def pre_step(mbs: Any, t: float) -> bool:
        return recorder.pre_step(mbs, t) and progress.tick(t, recorder)

    model.mbs.SetPreStepUserFunction(pre_step)
    # the type-1 solver settings read only .settings, .rig (for the step) and .mbs of the built model
    shim = cast(Any, SimpleNamespace(settings=settings, rig=rig.track_system, mbs=model.mbs))
    error = solve(model.mbs, simulation_settings(shim), settings.integrator)
    if progress.error is not None:
        raise progress.error
    status, cause = recorder.outcome(error)
    if progress.cancelled and status == "succeeded":
        status, cause = "cancelled", "cancelled by the caller"
    series = recorder.series()
    summary = summarize_vehicle(model, series, status, cause, recorder, time.perf_counter() - started)
    summary["cpu_time_s"] = time.process_time() - cpu_started
    summary["build_cpu_s"] = build_cpu_s  # of cpu_time_s: the checks, the build and loading the compiled kernel
    summary["loss_budget"] = None if recorder.audit is None else recorder.audit.budget()
    return SimResult(
        status=cast(Status, status),
        summary=summary,
        series=series,
        pose_times_s=np.array(recorder.poses.times),
        poses=recorder.poses.segment_array(),
        holder_names=[w.name for w in rig.track_system.wheels],
        body_names=list(recorder.poses.body_names),
        body_poses=recorder.poses.body_array(),
    )


class _Progress:
    """Progress callback of the job worker: the type-1 event keys, the poses with the vehicle's bodies."""

    def __init__(self, callback: ProgressCallback | None, settings: SimSettings, started: float) -> None:
        self.callback, self.settings, self.started = callback, settings, started
        self.next_t = settings.progress_interval_s
        self.row = 0
        self.cancelled = False
        self.error: Exception | None = None

    def tick(self, t: float, recorder: VehicleRecorder) -> bool:
        if self.callback is None or t + 1e-12 < self.next_t:
            return True
        self.next_t += self.settings.progress_interval_s
        rows = recorder.rows[self.row :]
        self.row = len(recorder.rows)
        samples = {
            "time_s": [r[0] for r in rows],
            "sprocket_torque_nm": [r[1] for r in rows],
            "sprocket_speed_kmh": [r[2] for r in rows],
            "track_speed_kmh": [r[2] for r in rows],
        }
        event = ProgressEvent(
            sim_time_s=t,
            fraction=min(t / self.settings.end_time_s, 1.0),
            wall_time_s=time.perf_counter() - self.started,
            samples=samples,
            poses=recorder.poses.take_new(),
        )
        try:
            keep_going = self.callback(event)
        except Exception as exc:  # re-raised after the solver has stopped cleanly
            self.error = exc
            return False
        if keep_going is False:
            self.cancelled = True
            return False
        return True


def summarize_vehicle(
    model: VehicleModel,
    series: dict[str, np.ndarray],
    status: str,
    cause: str | None,
    rec: VehicleRecorder,
    wall: float,
) -> dict[str, Any]:
    """Type-1 summary keys (speed = vehicle ground speed) plus the vehicle outputs, window means.

    ``motion_resistance_n``: sprocket torque / effective radius less the towing force, i.e. all resistance
    the drive overcomes (internal losses of the track system included); ``drawbar_pull_n``: the ground's net
    forward force on the vehicle (equals the towing force in a steady towing test)."""
    rig, s = model.rig, model.settings
    window = s.window_s

    def mean(key: str) -> float | None:
        return window_stats(series, window, key)[0]

    torque, spread = window_stats(series, window, "sprocket_torque_nm")
    r_eff = rig.track_system.controller.effective_radius_m
    omega = series["track_speed_kmh"] / 3.6 / r_eff
    power, _ = window_stats({"time_s": series["time_s"], "p": series["sprocket_torque_nm"] * omega}, window, "p")
    track, vehicle = mean("track_speed_kmh"), mean("vehicle_speed_kmh")
    slip = _slip(rig, vehicle, track)
    resistance = None if torque is None else torque / r_eff - rig.towing_force_n
    settled = series["time_s"] <= SETTLE_S
    weight = total_mass_kg(rig) * rig.track_system.gravity_m_s2
    return {
        "status": status,
        "mean_torque_nm": torque,
        "torque_spread_nm": spread,
        "mean_speed_kmh": vehicle,
        "track_speed_kmh": track,
        "power_w": power,
        "sim_time_s": float(rec.last_time_s),
        "wall_time_s": wall,
        "steps": rec.steps,
        "diverged_at_s": rec.diverged_at_s,
        "cause": cause,
        "wall_per_sim_s": wall / rec.last_time_s if rec.last_time_s > 0 else None,
        "step_s": s.step_s,
        "notes": list(model.notes),
        "kind": rig.kind,
        "slip": slip,
        "flat_slip": _flat_slip(vehicle, mean("belt_slip_speed_m_s")),
        "motion_resistance_n": resistance,
        "towing_force_n": rig.towing_force_n,
        "drawbar_pull_n": _drawbar(
            mean("ground_thrust_n"), mean("ground_resistance_n"), mean("front_resistance_n"), mean("belly_drag_n")
        ),
        "ground_thrust_n": mean("ground_thrust_n"),
        "ground_resistance_n": mean("ground_resistance_n"),
        "pitch_deg": mean("pitch_deg"),
        "front_travel_mm": mean("front_travel_mm"),
        "f_spring_compression_mm": mean("f_spring_mm"),
        "r_spring_compression_mm": mean("r_spring_mm"),
        "ground_normal_n": mean("ground_normal_n"),
        "max_sinkage_mm": mean("max_sinkage_mm"),
        "front_normal_n": mean("front_normal_n"),
        "front_resistance_n": mean("front_resistance_n"),
        "contact_length_mm": mean("contact_length_mm"),
        "belly_drag_n": mean("belly_drag_n"),
        "belly_normal_n": mean("belly_normal_n"),
        "belly_contact_mm": mean("belly_contact_mm"),
        "max_rear_bump_stop_n": _window_max(series, window, "rear_bump_stop_n"),
        "max_front_stop_n": _window_max(series, window, "front_stop_n"),
        "weight_n": weight,
        "start_pitch_deg": float(np.degrees(model.placement.pitch_rad)),
        "static_ground_normal_n": _static_normal(series, settled),
        "aero_drag_n": mean("aero_drag_n"),
        "ski_friction_n": mean("ski_friction_n"),
        "torque_subwindow_means_nm": subwindow_means(series, window, "sprocket_torque_nm"),
        "window_s": [float(window[0]), float(window[1])],
        **steady_state_check(
            subwindow_means(series, window, "sprocket_torque_nm"),
            subwindow_means(series, window, "vehicle_speed_kmh"),
            s.max_speed_kmh(),
        ),
    }


def _slip(rig: VehicleRig, vehicle_kmh: float | None, track_kmh: float | None) -> float | None:
    """Track slip i = 1 - V / (r omega) (thesis eq. 7, ``terra.relations.slip_from_speeds``).

    r is the belt drive's rolling radius N p / (2 pi) (one segment per tooth: the mean belt speed of the
    polygonal drive), not the pitch radius the controller uses (0.5 % apart for the thesis sled)."""
    if vehicle_kmh is None or track_kmh is None or track_kmh < 1.0:
        return None
    ts = rig.track_system
    r_belt = ts.sprocket.teeth * ts.track.pitch_m / (2 * math.pi)
    omega = track_kmh / 3.6 / ts.controller.effective_radius_m
    return float(relations.slip_from_speeds(r_belt, omega, vehicle_kmh / 3.6))


def _flat_slip(vehicle_kmh: float | None, slip_speed_m_s: float | None) -> float | None:
    """Slip of the flat contact alone: the belt's mean slip over the ground there / its speed (docs/vehicle.md)."""
    if vehicle_kmh is None or slip_speed_m_s is None:
        return None
    belt = vehicle_kmh / 3.6 + slip_speed_m_s
    return slip_speed_m_s / belt if abs(belt) > 0.1 else None


def _drawbar(thrust: float | None, track: float | None, front: float | None, belly: float | None) -> float | None:
    """Net forward ground force on the vehicle (thesis eq. 14 for the whole vehicle): F - R_t - R_front - R_be."""
    if thrust is None or track is None or front is None or belly is None:
        return None
    return thrust - track - front - belly


def _window_max(series: dict[str, np.ndarray], window: tuple[float, float], key: str) -> float | None:
    """Largest magnitude of ``key`` inside the window, with its sign (the stops: + bump, - rebound)."""
    t = series["time_s"]
    inside = series[key][(t >= window[0]) & (t <= window[1])]
    return float(inside[np.argmax(np.abs(inside))]) if len(inside) else None


def _static_normal(series: dict[str, np.ndarray], settled: np.ndarray) -> float | None:
    """Total vertical ground force (track + front) at the end of the settle phase, N."""
    if not settled.any():
        return None
    return float(series["ground_normal_n"][settled][-1] + series["front_normal_n"][settled][-1])
