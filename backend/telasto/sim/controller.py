"""The Adams tracked-vehicle velocity controller (thesis 5.9, figure 28) as a discrete-time PI torque law.

The sprocket torque (Nm, about the sprocket axle, positive driving the lower run rearward) follows the speed
error through P and I gains, is low-passed at the cut-off frequency (so the motor does not feed track
vibrations), and is limited by the maximum engine torque, the maximum power, the brake torque and the rev
limiter. With the initial step on, the target speed rises along the Adams STEP cubic between the step start
and end times."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from telasto.sim_contract.rig import VelocityController


def adams_step(x: float, x0: float, h0: float, x1: float, h1: float) -> float:
    """Adams STEP(x, x0, h0, x1, h1): a cubic from h0 at x0 to h1 at x1, flat outside."""
    if x <= x0:
        return h0
    if x >= x1:
        return h1
    r = (x - x0) / (x1 - x0)
    return h0 + (h1 - h0) * r * r * (3.0 - 2.0 * r)


def gear_to_sprocket_torque_nm(measured_torque_nm: float, gear_ratio: float, efficiency: float) -> float:
    """Thesis eq. 23: T_R = R_G * T_A * eta (sprocket torque from the torque measured before the gearbox)."""
    return gear_ratio * measured_torque_nm * efficiency


@dataclass
class SpeedController:
    """State of the velocity controller; ``update`` returns the new sprocket torque (Nm)."""

    params: VelocityController
    target_speed_kmh: Callable[[float], float]
    integral_rad: float = 0.0
    torque_nm: float = 0.0
    _last_time_s: float | None = field(default=None, repr=False)

    def target_omega_rad_s(self, time_s: float) -> float:
        """Target sprocket angular speed (rad/s) at ``time_s``, with the initial step applied."""
        omega = self.target_speed_kmh(time_s) / 3.6 / self.params.effective_radius_m
        p = self.params
        if p.initial_step:
            omega *= adams_step(time_s, p.step_start_s, 0.0, max(p.step_end_s, p.step_start_s + 1e-9), 1.0)
        return omega

    def update(self, time_s: float, omega_rad_s: float) -> float:
        p = self.params
        dt = 0.0 if self._last_time_s is None else max(time_s - self._last_time_s, 0.0)
        self._last_time_s = time_s
        error = self.target_omega_rad_s(time_s) - omega_rad_s
        raw = p.p_gain_nm_per_rad_s * error + p.i_gain_nm_per_rad * (self.integral_rad + error * dt)
        limited = self._limit(raw, omega_rad_s)
        if limited == raw:  # anti-windup: integrate only while the torque is not saturated
            self.integral_rad += error * dt
        tau = 1.0 / (2.0 * math.pi * p.cutoff_frequency_hz)
        self.torque_nm += (limited - self.torque_nm) * (dt / (tau + dt) if dt > 0 else 0.0)
        return self.torque_nm

    def _limit(self, torque_nm: float, omega_rad_s: float) -> float:
        p = self.params
        upper = p.max_engine_torque_nm
        if abs(omega_rad_s) > 1e-9:
            upper = min(upper, p.max_power_w / abs(omega_rad_s))
        if p.rev_limiter_rad_s is not None and omega_rad_s > p.rev_limiter_rad_s:
            upper = 0.0
        return min(max(torque_nm, -p.max_brake_torque_nm), upper)
