"""The loss budget of a run: where the motor's power goes, per mechanism, over the averaging window.

Velocity Verlet (the default): every force law logs the generalized forces it sets per call into a force log
(``kernel_base.log_force``; the compiled track element's slots: belt bending, longitudinal and shear joint
damping, each holder's normal force and friction, the holders' bearings; the full vehicle adds its own
elements, ``sim/vehicle/losses.py``), and at the end of each step the audit takes each slot's work as the
integrator does it, h/4 (F(n) + F(n+1)) . (v(n) + v(n+1)) (``audit_kernel.settle_step``), and the motor's the
same way. RK44: the mean over a step's calls of the power each law reports, times the step. Over a window in
steady running the stored energy (kinetic, elastic, gravity) returns to about the same value, so the parts
add up to the motor power. The change of the stored energy the model measures over the window is reported as
``stored_change_w`` (type 1: the bodies' kinetic energy, a run still speeding up stores power there; the full
vehicle also its gravity and suspension springs); what neither explains (the belt's and the contacts' elastic
energy, the conservative forces' trapezoid error) is reported as ``remainder_w``, never spread over the parts.
A force log that runs out of room makes ``budget`` raise (``ForceLogOverflowError``): dropped records would
otherwise be missing work.

Summary shape (docs/CONTRACTS.md): ``{"motor_w", "mechanisms_w": {name: W}, "stored_change_w", "remainder_w",
"remainder_pct", "window_s"}``. Names are ``belt_bending``, ``belt_longitudinal``, ``belt_shear`` and
``<holder>:<kind>`` with kind ``impact`` (the normal force: damping and the elastic energy an impact does not
return), ``friction``, ``bearing``, ``tensioner`` and ``bearing_friction``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from telasto.sim.audit_kernel import settle_step
from telasto.sim.kernel_base import S_DROPPED, S_ON, S_POWER


class PowerSource(Protocol):
    """What the audit reads: named slots of absorbed power, summed over the calls since the last take (the
    audit zeroes the array after reading it), and the number of those calls."""

    power_names: list[str]

    def take_power(self) -> tuple[np.ndarray, int]: ...


class ForceLogged(Protocol):
    """Named slots whose forces go to a force log (``kernel_base.log_force``): the end-of-step accounting;
    ``idx``: the first ODE2 index of each of the log's nodes."""

    power_names: list[str]
    log: tuple[np.ndarray, np.ndarray, np.ndarray]
    idx: np.ndarray


class LoggedSource(PowerSource, ForceLogged, Protocol):
    """A source that also logs its forces (the track element)."""


def rigid_body_masses(mbs: Any) -> np.ndarray:
    """Per ODE2 coordinate of the assembled system: the mass (X, Y) or inertia (angle) of its 2D rigid body
    (the node sits at the centre of mass), zero for any other coordinate."""
    masses = np.zeros(mbs.systemData.GetODE2Coordinates().size)
    for number in range(mbs.systemData.NumberOfObjects()):
        body = mbs.GetObject(number)
        if body["objectType"] == "RigidBody2D":
            i = mbs.GetNodeODE2Index(body["nodeNumber"])
            masses[i : i + 3] = (body["mass"], body["mass"], body["inertia"])
    return masses


class ForceLogOverflowError(RuntimeError):
    """A force log ran out of room: the dropped records' work would be missing from the budget."""


class LossAudit:
    """Per-step integration of the absorbed energies and of the motor's work inside ``window`` (s).

    ``end_of_step`` (Velocity Verlet, a source with a force log): each law's and the motor's work as the
    integrator does it (``audit_kernel.settle_step``), over the logs of ``source`` and of the ``extra`` logged
    sources (their slots follow the source's); otherwise (RK44) the mean over a step's calls of the power each
    law reports, times the step, and the motor's torque times the sprocket's rotation. The full vehicle
    (``sim/vehicle/losses.py``) overrides the hooks ``_omega``, ``_stored_prev_j``, ``_log_closed_call`` and
    ``_log_next_call``."""

    def __init__(
        self,
        source: PowerSource,
        window: tuple[float, float],
        sprocket_angle_index: int,
        masses: np.ndarray,
        end_of_step: bool = True,
        extra: Sequence[ForceLogged] = (),
    ) -> None:
        self.source, self.window, self._angle, self._masses = source, window, sprocket_angle_index, masses
        self.end_of_step = end_of_step and hasattr(source, "log")
        sources: list[Any] = [source, *extra] if self.end_of_step else [source]
        self.names = [name for s in sources for name in s.power_names]
        self.energy_j = np.zeros(len(self.names))
        self._logs: list[tuple[tuple[np.ndarray, np.ndarray, np.ndarray], np.ndarray, np.ndarray]] = []
        start = 0
        for s in sources if self.end_of_step else []:  # each log settles into its view of ``energy_j``
            self._logs.append((s.log, s.idx, self.energy_j[start : start + len(s.power_names)]))
            start += len(s.power_names)
        self.motor_j = 0.0
        self.duration_s = 0.0
        self.kinetic_j: list[float] = []  # stored energy at the window's first and latest step
        self.opens_s = window[0] - 1e-3  # the caller may skip ``step`` before this time (a step is < 1 ms)
        self._v_prev = np.zeros(masses.size)  # end-of-step velocities of the previous step
        self._last: tuple[float, float, float | None] | None = None
        self._last_mean: tuple[float, float, float] | None = None  # (time, sprocket angle, torque of the step)
        for log, _, _ in self._logs:  # nobody reads the power slots: spare the kernel their branch power
            log[2][S_POWER] = 0

    def step(self, mbs: Any, t: float, torque_nm: float) -> None:
        """Close the step that ended at ``t`` and open the next, driven by ``torque_nm`` (call every pre-step
        from ``opens_s`` on; after the window ``opens_s`` is infinite)."""
        if self.end_of_step:
            self._step_end_of_step(mbs, t, torque_nm)
        else:
            self._step_mean_power(mbs, t, torque_nm)

    def _step_end_of_step(self, mbs: Any, t: float, torque_nm: float) -> None:
        """``_last`` = (time of the previous pre-step, torque of this step's call, torque of the call before)."""
        v = mbs.systemData.GetODE2Coordinates_t(copy=False)
        if self._last is None:  # switch the logs on: the next call is the first one logged
            for (_, rec_f, rs), _, _ in self._logs:
                rs[:S_POWER] = 0
                rec_f[:] = 0.0
                rs[S_ON] = 1
            self._v_prev[:] = v
            self._log_next_call(mbs)
            self._last = (t, torque_nm, None)
            return
        t0, torque, torque0 = self._last
        h = t - t0
        inside = torque0 is not None and self.window[0] <= t0 and t <= self.window[1] + 1e-12
        if inside and torque0 is not None:
            if not self.kinetic_j:
                self.kinetic_j = [self._stored_prev_j()] * 2
            self.motor_j += 0.25 * h * (torque0 + torque) * (self._omega(self._v_prev) + self._omega(v))
            self.duration_s += h
        self._log_closed_call(mbs, h)
        for (rec_i, rec_f, rs), idx, energy in self._logs:
            settle_step(rec_i, rec_f, rs, idx, self._v_prev, v, 0.25 * h if inside else 0.0, energy)
        self._v_prev[:] = v
        self._log_next_call(mbs)
        if inside and t + h > self.window[1] + 1e-12:  # the window's last step: its end state; the logs off
            self.kinetic_j[1] = self._stored_prev_j()
            for log, _, _ in self._logs:
                log[2][S_ON] = 0
            self.opens_s = math.inf
        self._last = (t, torque_nm, torque)

    def _omega(self, v: np.ndarray) -> float:
        """The speed (rad/s) the drive torque works on."""
        return float(v[self._angle])

    def _stored_prev_j(self) -> float:
        """Stored energy (J) at the end of the latest settled step: here the bodies' kinetic energy."""
        return self._kinetic(self._v_prev)

    def _log_closed_call(self, mbs: Any, h: float) -> None:
        """Hook: log forces of the call of the step that just closed (step ``h``) the kernels did not log."""

    def _log_next_call(self, mbs: Any) -> None:
        """Hook: log the loads held over the next step (its call), after the buffers have turned."""

    def _step_mean_power(self, mbs: Any, t: float, torque_nm: float) -> None:
        angle = float(mbs.systemData.GetODE2Coordinates(copy=False)[self._angle])
        power, calls = self.source.take_power()
        if self._last_mean is not None:
            t0, angle0, torque0 = self._last_mean
            if self.window[0] <= t0 and t <= self.window[1] + 1e-12:
                v = mbs.systemData.GetODE2Coordinates_t(copy=False)
                if not self.kinetic_j:
                    self.kinetic_j = [self._kinetic(v)] * 2
                h = t - t0
                self.energy_j += (h / max(calls, 1)) * power
                self.motor_j += torque0 * (angle - angle0)
                self.duration_s += h
                if t + h > self.window[1] + 1e-12:  # the window's last step: its end state
                    self.kinetic_j[1] = self._kinetic(v)
        power[:] = 0.0
        self._last_mean = (t, angle, torque_nm)

    def _kinetic(self, v: np.ndarray) -> float:
        return 0.5 * float(np.dot(self._masses, np.asarray(v) ** 2))

    def check_logs(self) -> None:
        """Raise ``ForceLogOverflowError`` if a log dropped records (their work would sit in the remainder)."""
        for (_, _, rs), _, _ in self._logs:
            if rs[S_DROPPED] > 0:
                raise ForceLogOverflowError(f"loss audit: a force log dropped {int(rs[S_DROPPED])} records")

    def budget(self) -> dict[str, Any] | None:
        """Mean powers (W) over the part of the window the run covered; None before the window."""
        self.check_logs()
        if self.duration_s <= 0.0:
            return None
        d = self.duration_s
        if self.end_of_step and math.isfinite(self.opens_s):  # the run ended inside the window
            self.kinetic_j[1] = self._stored_prev_j()
        return budget_dict(
            self.motor_j / d,
            {n: float(e) / d for n, e in zip(self.names, self.energy_j, strict=True)},
            (self.kinetic_j[1] - self.kinetic_j[0]) / d,
            (self.window[0], self.window[0] + d),
        )


def budget_dict(
    motor_w: float, mechanisms_w: dict[str, float], stored_change_w: float, window_s: tuple[float, float]
) -> dict[str, Any]:
    """The summary's ``loss_budget``: mechanisms (sorted, largest first), the stored energy's change and the
    remainder they leave."""
    remainder = motor_w - sum(mechanisms_w.values()) - stored_change_w
    return {
        "motor_w": motor_w,
        "mechanisms_w": dict(sorted(mechanisms_w.items(), key=lambda kv: -abs(kv[1]))),
        "stored_change_w": stored_change_w,
        "remainder_w": remainder,
        "remainder_pct": 100.0 * remainder / motor_w if motor_w != 0.0 else None,
        "window_s": [float(window_s[0]), float(window_s[1])],
    }
