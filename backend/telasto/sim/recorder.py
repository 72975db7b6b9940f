"""Per-step bookkeeping of a run: controller update, sampling, pose decimation, divergence watch, progress.

Everything here runs in the pre-step user function, so it touches the Exudyn state only through a few
vectorised reads. Frame: telasto side view (x rearward, z up); the track speed is the mean segment velocity
along its axis."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from telasto.sim.controller import SpeedController
from telasto.sim.losses import LossAudit, rigid_body_masses
from telasto.sim.model import BuiltModel
from telasto.sim.sample_kernel import (
    S_ENERGY,
    S_FINITE,
    S_POINTS,
    S_TRACK_SPEED,
    max_path_distance,
    path_rows,
    sample_belt,
)
from telasto.sim.track_element import TrackElement
from telasto.sim_contract.results import ProgressCallback, ProgressEvent

SERIES_KEYS = (
    "time_s",
    "sprocket_torque_nm",
    "sprocket_speed_kmh",
    "track_speed_kmh",
    "tension_upper_run_n",
    "tension_lower_run_n",
    "idler_offset_mm",
)
EVENT_KEYS = ("time_s", "sprocket_torque_nm", "sprocket_speed_kmh", "track_speed_kmh")
DEVIATION_CHECK_EVERY = 10  # samples between path-deviation checks (the check is the costliest part)
ENERGY_LIMIT_FACTOR = 50.0  # kinetic energy above this many times the target's is a runaway


def tension_points(built: BuiltModel) -> dict[str, np.ndarray]:
    """Fixed side-view points whose nearest connection gives the named tensions: mid upper and lower run."""
    lines = [p for p in built.wrap.path.pieces if not p.is_arc and p.length_m > 0]
    centroid_z = float(np.mean(built.wrap.joints[:, 1]))
    mids = [(p.length_m, np.add(p.start, p.end) / 2) for p in lines]
    upper = max((m for m in mids if m[1][1] > centroid_z), key=lambda m: m[0])[1]
    lower = max((m for m in mids if m[1][1] <= centroid_z), key=lambda m: m[0])[1]
    return {"upper_run": upper, "lower_run": lower}


class DivergenceWatch:
    """The run state every pre-step recorder keeps (type 1 and the full vehicle): steps taken, the last time,
    and when and why the run stopped early; ``outcome`` turns it and the solver's error into the status."""

    def __init__(self) -> None:
        self.steps, self.last_time_s = 0, 0.0
        self.diverged_at_s: float | None = None
        self.cause: str | None = None

    def _diverge(self, t: float, cause: str) -> bool:
        self.diverged_at_s, self.cause = t, cause
        return False

    def outcome(self, solver_error: str | None) -> tuple[str, str | None]:
        if self.cause is not None:
            return "diverged", self.cause
        if solver_error is not None:
            self.diverged_at_s = self.last_time_s
            return "diverged", solver_error
        return "succeeded", None


class Recorder(DivergenceWatch):
    """Callable state of the pre-step user function."""

    def __init__(self, built: BuiltModel, on_progress: ProgressCallback | None, started: float) -> None:
        s = built.settings
        self.built, self.on_progress, self.started = built, on_progress, started
        self.controller = SpeedController(built.rig.controller, s.target_speed_kmh)
        super().__init__()
        self.cancelled = False
        self.max_deviation_m = 0.0
        self.callback_error: Exception | None = None
        self.rows: list[list[float]] = []
        self.pose_times: list[float] = []
        self.pose_frames: list[np.ndarray] = []
        self._event_row, self._event_pose = 0, 0
        self._next_sample = self._next_pose = 0.0
        self._next_progress = s.progress_interval_s
        self._torque = 0.0
        self._n = built.rig.track.n_segments
        self._seg0 = built.mbs.GetNodeODE2Index(built.segment_nodes[0])
        self._spr = built.mbs.GetNodeODE2Index(built.sprocket_node)
        idler = next((w.name for w in built.rig.wheels if w.on_tensioner), None)
        self._idler = None if idler is None else built.mbs.GetNodeODE2Index(built.holder_nodes[idler])
        self._rail_e = np.subtract(built.rig.rail.rear, built.rig.rail.front)
        self._rail_e = self._rail_e / np.linalg.norm(self._rail_e)
        self._points = tension_points(built)  # upper_run, lower_run: the order of SERIES_KEYS' tensions
        self._point_array = np.array(list(self._points.values()), dtype=float)
        self._poses = np.zeros((self._n, 3))
        self._sample_out = np.zeros(S_POINTS + 2 * len(self._points))
        self._path_rows = path_rows(built.wrap.path.pieces)
        self._next = np.roll(np.arange(self._n), -1)  # index of the following segment round the loop
        self._wheels = [(w.name, built.mbs.GetNodeODE2Index(built.holder_nodes[w.name]) + 2) for w in built.rig.wheels]
        element = built.general_contact
        # the loss budget needs the compiled element's power slots (the Exudyn-item formulation has none)
        self.losses = (
            LossAudit(
                element, s.window_s, self._spr + 2, rigid_body_masses(built.mbs), s.integrator == "VelocityVerlet"
            )
            if isinstance(element, TrackElement)
            else None
        )
        self.keys = SERIES_KEYS + tuple(f"{name}_speed_rad_s" for name, _ in self._wheels)
        v_ref = max(built.settings.max_speed_kmh() / 3.6, 2.0)
        mass = self._n * built.rig.track.segment_mass_kg
        self._energy_limit = ENERGY_LIMIT_FACTOR * 0.5 * mass * v_ref**2 + 50.0

    # --- the pre-step user function -------------------------------------------------------------------
    def pre_step(self, mbs: Any, t: float) -> bool:
        self.steps += 1
        self.last_time_s = t
        if (self.steps - 1) % self.built.settings.controller_every_steps == 0:  # steps 1, 1+n, 1+2n, ...
            omega = float(mbs.systemData.GetODE2Coordinates_t(copy=False)[self._spr + 2])
            self._torque = self.controller.update(t, omega if math.isfinite(omega) else 0.0)
            mbs.SetLoadParameter(self.built.torque_load, "load", self._torque)
        if self.losses is not None and t >= self.losses.opens_s:  # before the window the audit has nothing to do
            self.losses.step(mbs, t, self._torque)
        if t + 1e-12 >= self._next_sample:
            self._next_sample += 1.0 / self.built.settings.sample_rate_hz
            if not self._sample(mbs, t):
                return False
        if t + 1e-12 >= self._next_progress:
            self._next_progress += self.built.settings.progress_interval_s
            return self._progress(t)
        return True

    def _sample(self, mbs: Any, t: float) -> bool:
        q = mbs.systemData.GetODE2Coordinates(copy=False)
        qt = mbs.systemData.GetODE2Coordinates_t(copy=False)
        tr, out, poses = self.built.rig.track, self._sample_out, self._poses
        sample_belt(
            q,
            qt,
            self._seg0,
            self.built.segment_reference,
            0.5 * tr.pitch_m,
            tr.segment_mass_kg,
            tr.segment_inertia_kgm2,
            self._point_array,
            poses,
            out,
        )
        if out[S_FINITE] == 0.0:
            return self._diverge(t, "non-finite state")
        energy = float(out[S_ENERGY])
        if energy > self._energy_limit:
            return self._diverge(t, f"runaway kinetic energy {energy:.0f} J")
        if len(self.rows) % DEVIATION_CHECK_EVERY == 0 and not self._within_path(t, poses):
            return False
        tensions = self._tensions(out)
        idler = 0.0 if self._idler is None else float(q[self._idler : self._idler + 2] @ self._rail_e)
        r_eff = self.built.rig.controller.effective_radius_m
        omega = float(qt[self._spr + 2])
        self.rows.append(
            [t, self._torque, omega * r_eff * 3.6, float(out[S_TRACK_SPEED]) * 3.6, *tensions, idler * 1e3]
            + [float(qt[i]) for _, i in self._wheels]
        )
        if t + 1e-12 >= self._next_pose:
            self._next_pose += 1.0 / self.built.settings.pose_rate_hz
            self.pose_times.append(t)
            self.pose_frames.append(poses.copy())
        return True

    def _within_path(self, t: float, poses: np.ndarray) -> bool:
        """Check the segments' front joints against the wrap path; False (diverged) when one left it."""
        deviation = float(max_path_distance(poses, 0.5 * self.built.rig.track.pitch_m, self._path_rows))
        self.max_deviation_m = max(self.max_deviation_m, deviation)
        if deviation > self.built.settings.max_path_deviation_m:
            return self._diverge(t, f"a segment left its path by {deviation * 1e3:.0f} mm")
        return True

    def _tensions(self, out: np.ndarray) -> list[float]:
        """Longitudinal force (N) of the connection nearest each tension point (``sample_belt``'s ``out``), in
        the order of ``tension_points``; with the hysteretic joints the branch stresses are included."""
        pairs = out[S_POINTS:].reshape(-1, 2)
        return [float(f) for f in self.built.connection_force_n(pairs[:, 1], pairs[:, 0].astype(np.int64))]

    def _progress(self, t: float) -> bool:
        if self.on_progress is None:
            return True
        rows = self.rows[self._event_row :]
        self._event_row = len(self.rows)
        samples = {key: [r[i] for r in rows] for i, key in enumerate(EVENT_KEYS)}
        poses = {
            "times_s": self.pose_times[self._event_pose :],
            "frames": [f.tolist() for f in self.pose_frames[self._event_pose :]],
        }
        self._event_pose = len(self.pose_times)
        event = ProgressEvent(
            sim_time_s=t,
            fraction=min(t / self.built.settings.end_time_s, 1.0),
            wall_time_s=time.perf_counter() - self.started,
            samples=samples,
            poses=poses,
        )
        try:
            keep_going = self.on_progress(event)
        except Exception as exc:  # re-raised by simulate() after the solver has stopped cleanly
            self.callback_error = exc
            return False
        if keep_going is False:
            self.cancelled = True
            return False
        return True

    # --- after the run ----------------------------------------------------------------------------------
    def outcome(self, solver_error: str | None) -> tuple[str, str | None]:
        status, cause = super().outcome(solver_error)
        if status == "succeeded" and self.cancelled:
            return "cancelled", "cancelled by the caller"
        return status, cause

    def series(self) -> dict[str, np.ndarray]:
        data = np.array(self.rows, dtype=float).reshape(-1, len(self.keys))
        out = {key: data[:, i].copy() for i, key in enumerate(self.keys)}
        out.update(holder_force_series(self.built, out["time_s"]))
        return out


def holder_force_series(built: BuiltModel, times: np.ndarray) -> dict[str, np.ndarray]:
    """Magnitude of each holder's bearing force (N), i.e. the track's contact force on it, at ``times``."""
    from telasto.sim.model import BEARING_STIFFNESS_N_PER_M

    out: dict[str, np.ndarray] = {}
    for name, sensor in built.sensors.items():
        kind, _, holder = name.partition("_force_") if "_force_" in name else name.partition("_displacement_")
        if kind not in ("holder", "idler"):
            continue
        data = np.asarray(built.mbs.GetSensorStoredData(sensor), dtype=float)
        key = f"{holder}_contact_force_n"
        if data.ndim != 2 or len(data) == 0 or len(times) == 0:
            out[key] = np.zeros(len(times))
            continue
        if kind == "idler":  # spring along the rail (preloaded), stiff bearing across it
            along = built.wrap.idler_preload_n - built.rig.tensioner.stiffness_n_per_m * data[:, 1]
            magnitude = np.hypot(along, BEARING_STIFFNESS_N_PER_M * data[:, 2])
        else:
            magnitude = np.linalg.norm(data[:, 1:3], axis=1)
        out[key] = np.nan_to_num(np.interp(times, data[:, 0], magnitude), nan=0.0, posinf=0.0, neginf=0.0)
    return out


def subwindow_means(
    series: dict[str, np.ndarray], window: tuple[float, float], key: str, parts: int = 3
) -> list[float] | None:
    """Means of ``key`` over ``parts`` equal sub-windows of the window (None when too few samples)."""
    t = series["time_s"]
    inside = (t >= window[0]) & (t <= window[1])
    if inside.sum() < parts:
        return None
    return [float(np.mean(chunk)) for chunk in np.array_split(series[key][inside], parts)]


def window_stats(
    series: dict[str, np.ndarray], window: tuple[float, float], key: str, parts: int = 3
) -> tuple[float | None, float | None]:
    """Mean of ``key`` over the window and the spread (max - min) of the means of ``parts`` sub-windows."""
    means = subwindow_means(series, window, key, parts)
    if means is None:
        return None, None
    t = series["time_s"]
    inside = (t >= window[0]) & (t <= window[1])
    return float(np.mean(series[key][inside])), float(max(means) - min(means))


def summarize(
    built: BuiltModel,
    series: dict[str, np.ndarray],
    status: str,
    cause: str | None,
    sim_time_s: float,
    wall_time_s: float,
    steps: int,
    diverged_at_s: float | None,
) -> dict[str, Any]:
    """The run summary (docs/CONTRACTS.md): window means, power = mean(torque * sprocket speed)."""
    window = built.settings.window_s
    torque, spread = window_stats(series, window, "sprocket_torque_nm")
    speed, _ = window_stats(series, window, "track_speed_kmh")
    omega = series["sprocket_speed_kmh"] / 3.6 / built.rig.controller.effective_radius_m
    power_series = {"time_s": series["time_s"], "p": series["sprocket_torque_nm"] * omega}
    power, _ = window_stats(power_series, window, "p")
    return {
        "status": status,
        "mean_torque_nm": torque,
        "torque_spread_nm": spread,
        # the study comparison takes its uncertainty from the scatter of these (docs/studies.md)
        "torque_subwindow_means_nm": subwindow_means(series, window, "sprocket_torque_nm"),
        "mean_speed_kmh": speed,
        "power_w": power,
        "sim_time_s": float(sim_time_s),
        "wall_time_s": float(wall_time_s),
        "steps": int(steps),
        "diverged_at_s": diverged_at_s,
        "cause": cause,
        "wall_per_sim_s": float(wall_time_s / sim_time_s) if sim_time_s > 0 else None,
    }
