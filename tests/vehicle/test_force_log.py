"""The loss audit's force logs: a log out of room is an explicit error, never missing work in the remainder;
the vehicle's connectors' logged forces do the work of their dampers and the road's compiled twin is its law
(``sim/vehicle/loss_kernel.py``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.audit_kernel import settle_step
from telasto.sim.kernel_base import S_DROPPED, S_ON, log_generalized, new_log
from telasto.sim.losses import ForceLogOverflowError, LossAudit
from telasto.sim.vehicle import loss_kernel as lk
from telasto.sim.vehicle.audit_rows import road_params, road_profile
from telasto.sim.vehicle.profile import NUMPY_OPS, profile_height_m
from telasto.sim.vehicle.road import RoadLaw
from telasto.sim_contract.vehicle_rig import HardRoad


@dataclass
class _Source:
    """A logged source of one slot with a log of two records a call, on one node at ODE2 index 0."""

    power_names: list[str] = field(default_factory=lambda: ["brake"])
    log: tuple[np.ndarray, np.ndarray, np.ndarray] = field(default_factory=lambda: new_log(2))
    idx: np.ndarray = field(default_factory=lambda: np.zeros(1, dtype=np.int64))

    def take_power(self) -> tuple[np.ndarray, int]:
        return np.zeros(1), 1


def test_a_record_beyond_the_log_s_room_makes_the_budget_raise() -> None:
    source = _Source()
    audit = LossAudit(source, (0.0, 1.0), 2, np.ones(3))
    rec_i, rec_f, rs = source.log
    rs[S_ON] = 1
    for _ in range(2):
        log_generalized(rec_i, rec_f, rs, 0, 0, 1.0, 0.0, 0.0)
    audit.check_logs()  # full, not over
    log_generalized(rec_i, rec_f, rs, 0, 0, 1.0, 0.0, 0.0)
    assert rs[S_DROPPED] == 1
    with pytest.raises(ForceLogOverflowError):
        audit.budget()


def test_a_damper_line_s_logged_work_is_its_force_times_the_stretch_rate() -> None:
    """Two free nodes 1 m apart along X separating at 0.3 m/s, a damper c = 200 N s/m between them: over a
    step (same velocities at both ends) the settled work is c L'^2 h, the dissipated energy."""
    q_prev, q = np.zeros(6), np.zeros(6)
    ref = np.zeros((6, 3))
    ref[3, 0] = 1.0
    h, rate, c = 1e-4, 0.3, 200.0
    q[3] = rate * h  # node j moves along +X; node i stays
    row = np.zeros((1, lk.N_ROW))
    row[0, [lk.R_I, lk.R_J, lk.R_C, lk.R_SLOT, lk.R_SENSE]] = 0, 3, c, 0, 0.0
    rec_i, rec_f, rs = log = new_log(4)
    rs[S_ON] = 1
    energy = np.zeros(1)
    v = np.zeros(6)
    v[3] = rate
    empty = np.zeros((0, lk.N_ROW))
    for quarter_s in (0.0, 0.25 * h):  # the first step only turns the buffers; the second settles both calls
        lk.log_connectors(q, q_prev, h, ref, empty, row, np.zeros((0, lk.N_SLIDER)), np.zeros(6), log)
        settle_step(rec_i, rec_f, rs, np.arange(6), v, v, quarter_s, energy)
    assert energy[0] == pytest.approx(c * rate**2 * h, rel=1e-9)


@pytest.mark.parametrize("profile", [(), ((-1.0, 0.0), (0.0, 0.02), (0.5, 0.02), (1.2, -0.01))])
def test_the_compiled_road_law_is_the_road_s_law(profile: tuple[tuple[float, float], ...]) -> None:
    """``loss_kernel.road_law`` (the audit's) against ``road.RoadLaw.force`` (the connectors'), flat and
    profiled, over points in and out of the road, sliding both ways and at rest, pressing in and lifting off."""
    road = seed_vehicle_rig("thesis-sled").terrain
    assert isinstance(road, HardRoad)
    law = RoadLaw(road.contact, road.surface_z_m, profile, 0.004)
    rng = np.random.default_rng(7)
    x = rng.uniform(-1.5, 1.5, 400)
    surface = profile_height_m(profile, x, NUMPY_OPS) if profile else road.surface_z_m + 0.0 * x
    z = surface + rng.uniform(-0.004, 0.01, 400)  # the lugs 4 mm proud of the belt: in below surface + 4 mm
    vx = np.concatenate([rng.uniform(-0.3, 0.3, 200), rng.uniform(-0.005, 0.005, 199), [0.0]])
    vz = rng.uniform(-0.5, 0.5, 400)
    fx, fz = law.force(x, z, vx, vz, NUMPY_OPS)
    par, (xs, zs) = road_params(law), road_profile(law)
    pressing = 0
    for k in range(x.size):
        normal, friction, nx, nz, pen = lk.road_law(par, xs, zs, x[k], z[k], vx[k], vz[k])
        pressing += pen > 0.0
        got = (normal * nx + friction * nz, normal * nz - friction * nx) if pen > 0.0 else (0.0, 0.0)
        assert got == pytest.approx((fx[k], fz[k]), rel=1e-9, abs=1e-9)
    assert 100 < pressing < 400
