"""The vehicle's launch and drive: a gentle launch, the velocity controller with an inertia feed-forward, and
the default run length and window that follow from them (docs/vehicle.md, "Launch and steady state").

Times in s from the end of the static settle (the controller's clock), speeds in km/h (track speed, the
controller's measure), torques in Nm about the sprocket axle, positive driving the lower run rearward.

Why a feed-forward: the thesis controller's PI gains are estimates for the track system in the air (about
0.14 kg m^2 at the sprocket). On the vehicle the drive accelerates ~20x that inertia (the whole sled at the
sprocket's radius), so the same PI loop is underdamped (damping ratio ~0.26, ringing ~6 s). The torque the
launch needs to accelerate that inertia is known from the rig (``launch_inertia_kgm2``); given to the motor
directly, the PI loop only has to find the resistance, which it builds slowly and without overshoot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from telasto.sim.controller import SpeedController, adams_step
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import Launch, VehicleRig

STEP_PEAK_OVER_MEAN = 1.5  # the Adams STEP cubic's steepest slope is 1.5x its mean slope
DIFF_S = 1e-3  # central difference of a user speed schedule for the feed-forward


def launch_duration_s(rig: VehicleRig, speed_kmh: float) -> float:
    """Duration of the launch to ``speed_kmh``: the motor's initial step, lengthened so that the STEP cubic's
    peak acceleration stays at the rig's ``launch.peak_acceleration_m_s2``."""
    ramp = STEP_PEAK_OVER_MEAN * speed_kmh / 3.6 / rig.launch.peak_acceleration_m_s2
    return max(ramp, rig.track_system.controller.step_end_s)


def default_timing(rig: VehicleRig, speed_kmh: float, settle_s: float) -> tuple[float, tuple[float, float]]:
    """(end time, window) of a steady run at ``speed_kmh``: the static settle, the launch, the hold measured
    to settle the controller and the suspension (``launch.hold_s``), then the averaging window."""
    launch: Launch = rig.launch
    start = settle_s + launch_duration_s(rig, speed_kmh) + launch.hold_s
    end = start + launch.window_length_s
    return round(end, 3), (round(start, 3), round(end, 3))


def default_settings(rig: VehicleRig, speed_kmh: float, settle_s: float, **extra: Any) -> SimSettings:
    """``SimSettings`` of a steady run at ``speed_kmh`` (``extra``: any other settings field)."""
    end, window = default_timing(rig, speed_kmh, settle_s)
    return SimSettings(speed_kmh=speed_kmh, end_time_s=end, window_s=window, **extra)


def launch_inertia_kgm2(rig: VehicleRig) -> float:
    """The inertia the drive accelerates, referred to the sprocket (kg m^2), from the kinetic energy of the
    vehicle moving at v with its belt turning at v relative to the chassis (r: the controller's radius):
    the whole mass translating (M r^2), the belt once more relative to the chassis (m_belt r^2; its
    cross term with the chassis' motion cancels over the closed loop), the sprocket and the wheels spinning."""
    ts = rig.track_system
    r = ts.controller.effective_radius_m
    mass = (
        rig.chassis.mass_kg
        + sum(b.mass_kg for b in rig.linkage)
        + sum(w.mass_kg for w in ts.wheels)
        + ts.sprocket.mass_kg
        + rig.front.mass_kg
    )
    belt = ts.track.n_segments * ts.track.segment_mass_kg
    wheels = sum(w.inertia_kgm2 * (r / w.radius_m) ** 2 for w in ts.wheels)
    return (mass + 2.0 * belt) * r * r + ts.sprocket.inertia_kgm2 + wheels


def vehicle_p_gain(rig: VehicleRig, inertia_kgm2: float) -> float:
    """P gain (Nm s/rad) of the speed loop on the vehicle: the PI loop on an inertia J is a second-order
    system with omega_n = sqrt(I / J) and damping ratio P / (2 sqrt(I J)); keeping the motor's I gain, the
    damping ratio ``launch.drive_damping_ratio`` gives P = 2 zeta sqrt(I J). The motor's own P (sized for the
    track in the air) is the lower bound."""
    p = rig.track_system.controller
    wanted = 2.0 * rig.launch.drive_damping_ratio * math.sqrt(p.i_gain_nm_per_rad * inertia_kgm2)
    return max(p.p_gain_nm_per_rad_s, wanted)


@dataclass
class VehicleDrive:
    """The velocity controller of the track system plus the launch's inertia feed-forward (torque in Nm)."""

    controller: SpeedController
    inertia_kgm2: float
    feed_forward_nm: float = 0.0

    @classmethod
    def for_run(cls, rig: VehicleRig, settings: SimSettings) -> VehicleDrive:
        """A constant target speed launches along the lengthened initial step; a schedule is used as given."""
        params = rig.track_system.controller
        inertia = launch_inertia_kgm2(rig)
        params = params.model_copy(update={"p_gain_nm_per_rad_s": vehicle_p_gain(rig, inertia)})
        if settings.speed_schedule is None and params.initial_step:
            end = params.step_start_s + launch_duration_s(rig, settings.max_speed_kmh())
            params = params.model_copy(update={"step_end_s": end})
        return cls(SpeedController(params, settings.target_speed_kmh), inertia)

    def target_accel_rad_s2(self, time_s: float) -> float:
        """d omega_target / dt (rad/s^2): analytic on the launch step, a central difference otherwise."""
        c = self.controller
        p = c.params
        v = c.target_speed_kmh(time_s) / 3.6 / p.effective_radius_m
        dv = (c.target_speed_kmh(time_s + DIFF_S) - c.target_speed_kmh(time_s - DIFF_S)) / 3.6
        dv_dt = dv / (2.0 * DIFF_S) / p.effective_radius_m
        if not p.initial_step:
            return dv_dt
        x0, x1 = p.step_start_s, max(p.step_end_s, p.step_start_s + 1e-9)
        ramp = adams_step(time_s, x0, 0.0, x1, 1.0)
        r = min(max((time_s - x0) / (x1 - x0), 0.0), 1.0)
        d_ramp = 6.0 * r * (1.0 - r) / (x1 - x0)
        return v * d_ramp + dv_dt * ramp

    def update(self, time_s: float, omega_rad_s: float) -> float:
        """Sprocket torque (Nm) at ``time_s`` for the relative sprocket speed ``omega_rad_s``."""
        pi = self.controller.update(time_s, omega_rad_s)
        self.feed_forward_nm = self.inertia_kgm2 * self.target_accel_rad_s2(time_s) if time_s > 0 else 0.0
        p = self.controller.params
        upper = p.max_engine_torque_nm
        if abs(omega_rad_s) > 1e-9:
            upper = min(upper, p.max_power_w / abs(omega_rad_s))
        return min(max(pi + self.feed_forward_nm, -p.max_brake_torque_nm), upper)


def steady_state_check(torque: list[float] | None, speed: list[float] | None, target_kmh: float) -> dict[str, Any]:
    """Is the window steady? ``torque``/``speed``: the means of its three sub-windows (Nm, km/h).

    Thresholds (docs/vehicle.md): the torque drift (last minus first sub-window mean) and spread (max - min)
    within ``TORQUE_TOL`` of the window mean or ``TORQUE_FLOOR_NM``, whichever is larger; the vehicle speed
    drift within ``SPEED_TOL`` of the target or ``SPEED_FLOOR_KMH``."""
    if not torque or not speed:
        return {"window_steady": False, "steady_reason": "too few samples in the window"}
    mean = sum(torque) / len(torque)
    torque_limit = max(TORQUE_TOL * abs(mean), TORQUE_FLOOR_NM)
    speed_limit = max(SPEED_TOL * target_kmh, SPEED_FLOOR_KMH)
    drift, spread = torque[-1] - torque[0], max(torque) - min(torque)
    speed_drift = speed[-1] - speed[0]
    reasons = [
        f"torque drift {drift:.2f} Nm" if abs(drift) > torque_limit else "",
        f"torque spread {spread:.2f} Nm" if spread > torque_limit else "",
        f"speed drift {speed_drift:.3f} km/h" if abs(speed_drift) > speed_limit else "",
    ]
    return {
        "window_steady": not any(reasons),
        "steady_reason": "; ".join(r for r in reasons if r) or None,
        "torque_drift_nm": drift,
        "torque_subwindow_spread_nm": spread,
        "speed_drift_kmh": speed_drift,
        "steady_torque_limit_nm": torque_limit,
        "steady_speed_limit_kmh": speed_limit,
    }


TORQUE_TOL = 0.05  # 5 % of the mean torque: below the differences the design studies resolve (docs/studies.md)
TORQUE_FLOOR_NM = 1.0  # a free-running sled's small torques: 1 Nm
SPEED_TOL = 0.01  # 1 % of the target speed
SPEED_FLOOR_KMH = 0.1
