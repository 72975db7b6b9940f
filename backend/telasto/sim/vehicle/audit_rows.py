"""The vehicle's force elements as rows of the loss kernel (``loss_kernel.py``), the held loads it logs, the
road's forces and the kinetic and gravity energy (the loss budget, ``losses.py``).

Body frames: a body's local point is its nominal hardpoint minus its nominal cm (nominal angle 0; the node's
reference angle is the start pitch). Values repeat the ones ``model.py`` gives the connectors, from the same
rig fields and the same helpers, so that the accounting sees the laws the solver integrates.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from telasto.sim.model import BEARING_STIFFNESS_N_PER_M, bearing_damping
from telasto.sim.vehicle import loss_kernel as lk
from telasto.sim.vehicle.joints import FRONT_STOP_LEVER_M, JOINT_STIFFNESS_N_PER_M, effective_mass_kg
from telasto.sim.vehicle.road import RoadLaw
from telasto.sim.wrapper import rail_direction
from telasto.sim_contract.vehicle_rig import CHASSIS, SoftSoil, VehicleRig

LOAD_NAMES = ("skis:compaction", "skis:friction", "skis:normal", "belly", "aero", "towing")
SNOW_NAMES = ("snow:compaction", "snow:shear", "snow:bulldozing")  # in ``loss_kernel.SNOW_*`` order
ROAD_NAMES = ("road:impact", "road:friction", "front_wheels:impact", "front_wheels:friction")


@dataclass
class AuditRows:
    """The vehicle's accounted elements as kernel rows, with the names of their slots."""

    names: list[str]
    bushings: np.ndarray
    lines: np.ndarray
    sliders: np.ndarray
    loads: np.ndarray  # LOAD_NAMES rows, refreshed every step from the ground and the recorder


def _cms(model: Any) -> dict[str, np.ndarray]:
    """Nominal cm (= node position at the nominal geometry) of every vehicle body by name."""
    rig: VehicleRig = model.rig
    ts = rig.track_system
    cms = {b.name: np.array(b.cm) for b in (rig.chassis, *rig.linkage)}
    for w in ts.wheels:
        cms[w.name] = np.array(model.wrap.idler_center if w.on_tensioner else w.center)
    cms["sprocket"], cms["front"] = np.array(ts.sprocket.center), np.array(rig.front.center)
    return cms


class _Slots:
    def __init__(self) -> None:
        self.names: list[str] = []

    def __call__(self, name: str) -> int:
        if name not in self.names:
            self.names.append(name)
        return self.names.index(name)


class _RowMaker:
    """Kernel rows between two body points given as nominal points (``loss_kernel.R_*`` columns)."""

    def __init__(self, model: Any) -> None:
        self.idx = {name: model.mbs.GetNodeODE2Index(node) for name, node in model.nodes.items()}
        self.cms, self.slots = _cms(model), _Slots()

    def __call__(
        self,
        bi: str,
        pi: Any,
        bj: str,
        pj: Any,
        c: float,
        slot: str,
        k: float = 0.0,
        l0: float = 0.0,
        sense: float = 0.0,
    ) -> list[float]:
        li, lj = np.asarray(pi, dtype=float) - self.cms[bi], np.asarray(pj, dtype=float) - self.cms[bj]
        return [self.idx[bi], li[0], li[1], self.idx[bj], lj[0], lj[1], c, self.slots(slot), k, l0, sense]


def _line_rows(rig: VehicleRig, row: _RowMaker) -> list[list[float]]:
    """The spring-dampers (by name), the straps and the linkage and front stops (``stops``)."""
    lines = []
    for f in rig.forces:
        damper = f.kind == "spring_damper"
        lines.append(
            row(
                f.body_i,
                f.i_at,
                f.body_j,
                f.j_at,
                f.damping_ns_per_m if damper else 0.0,  # the straps have no damper (``model._add_link_forces``)
                f.name if damper else "stops",
                f.stiffness_n_per_m,
                f.free_length_m,
                0.0 if damper else 1.0,
            )
        )
    for s in rig.stops:
        lines.append(
            row(
                s.body_i,
                s.i_at,
                s.body_j,
                s.j_at,
                s.damping_ns_per_m,
                "stops",
                s.stiffness_n_per_m,
                s.free_length_m,
                1.0 if s.sense == "tension" else -1.0,
            )
        )
    fr = rig.front
    top = (fr.center[0], fr.center[1] + FRONT_STOP_LEVER_M)
    for travel, sense in ((fr.bump_travel_m, -1.0), (fr.rebound_travel_m, 1.0)):
        if travel is not None:
            length = FRONT_STOP_LEVER_M - travel if sense < 0 else FRONT_STOP_LEVER_M + travel
            lines.append(
                row(
                    CHASSIS,
                    top,
                    "front",
                    fr.center,
                    fr.stop_damping_ns_per_m,
                    "stops",
                    fr.stop_stiffness_n_per_m,
                    length,
                    sense,
                )
            )
    return lines


def build_rows(model: Any) -> AuditRows:
    """Rows of the linkage bushings, the spring-dampers and stops, the front slider and the tensioner spring."""
    rig: VehicleRig = model.rig
    row = _RowMaker(model)
    idx, cms = row.idx, row.cms
    bushings = []
    for j in rig.joints:
        light = min(effective_mass_kg(rig, j.body_i, j.at), effective_mass_kg(rig, j.body_j, j.at))
        bushings.append(
            row(j.body_i, j.at, j.body_j, j.at, bearing_damping(light), "linkage_bushings", JOINT_STIFFNESS_N_PER_M)
        )
    lines = _line_rows(rig, row)
    sliders = [_front_slider(rig, idx, cms, row.slots("front_damper")), *_tensioner_spring(model, idx, cms)]
    names = row.slots.names + list(LOAD_NAMES) + list(SNOW_NAMES if isinstance(rig.terrain, SoftSoil) else ROAD_NAMES)
    load_rows = [[idx["front"], 0, 0, 0, names.index(n)] for n in LOAD_NAMES[:3]]
    load_rows += [[idx[CHASSIS], 0, 0, 0, names.index(n)] for n in LOAD_NAMES[3:]]
    return AuditRows(
        names=names,
        bushings=np.array(bushings, dtype=float).reshape(-1, lk.N_ROW),
        lines=np.array(lines, dtype=float).reshape(-1, lk.N_ROW),
        sliders=np.array(sliders, dtype=float).reshape(-1, lk.N_SLIDER),
        loads=np.array(load_rows, dtype=float).reshape(-1, 5),
    )


def _front_slider(rig: VehicleRig, idx: dict[str, int], cms: dict[str, np.ndarray], slot: int) -> list[float]:
    """The front slider as ``model._add_front`` builds it: anchor preload/k below the ski centre."""
    f = rig.front
    anchor = np.array(f.center) - np.array([0.0, f.preload_n / f.wheel_rate_n_per_m]) - cms[CHASSIS]
    c_x = bearing_damping(f.mass_kg)
    return [
        idx[CHASSIS],
        anchor[0],
        anchor[1],
        idx["front"],
        c_x,
        f.damping_ns_per_m,
        slot,
        0.0,
        BEARING_STIFFNESS_N_PER_M,
        f.wheel_rate_n_per_m,
    ]


def _tensioner_spring(model: Any, idx: dict[str, int], cms: dict[str, np.ndarray]) -> list[list[float]]:
    """The tensioner's spring for the stored energy only (its damper is the element's ``tensioner`` slot)."""
    rig: VehicleRig = model.rig
    ts = rig.track_system
    carrier = dict(rig.wheel_bodies)
    out = []
    for w in ts.wheels:
        if not w.on_tensioner:
            continue
        e = np.asarray(rail_direction(ts), dtype=float)
        center = np.array(model.wrap.idler_center)
        anchor = center + model.wrap.idler_preload_n / ts.tensioner.stiffness_n_per_m * e - cms[carrier[w.name]]
        phi = float(np.arctan2(e[1], e[0]))
        out.append(
            [
                idx[carrier[w.name]],
                anchor[0],
                anchor[1],
                idx[w.name],
                0.0,
                0.0,
                0,
                phi,
                ts.tensioner.stiffness_n_per_m,
                BEARING_STIFFNESS_N_PER_M,
            ]
        )
    return out


def update_loads(model: Any, loads: np.ndarray, aero_n: float) -> None:
    """The held loads of the next step into the load rows (``LOAD_NAMES`` order); ``aero_n``: the drag (+x)."""
    g, rig = model.ground, model.rig
    ski_x, ski_z = getattr(g, "_ski_now", (0.0, 0.0))
    friction = float(getattr(g, "ski_friction_n", 0.0))
    loads[0, lk.LD_FX], loads[1, lk.LD_FX], loads[2, lk.LD_FY] = ski_x - friction, friction, ski_z
    belly = getattr(g, "belly", None)
    fx, fz, moment = (0.0, 0.0, 0.0) if belly is None else belly.load_now
    loads[3, lk.LD_FX], loads[3, lk.LD_FY], loads[3, lk.LD_M] = fx, fz, moment
    loads[4, lk.LD_FX] = aero_n
    loads[5, lk.LD_FX] = rig.towing_force_n


def road_params(law: RoadLaw) -> np.ndarray:
    """A road law's parameters in ``loss_kernel.RP_*`` order (its compiled twin ``loss_kernel.road_law``)."""
    c = law.contact
    p = [0.0] * lk.N_ROAD
    p[lk.RP_FLAT_Z], p[lk.RP_OFFSET] = law.surface_z_m + law.offset_m, law.offset_m
    p[lk.RP_K], p[lk.RP_C], p[lk.RP_DEPTH] = c.stiffness_n_per_m, c.max_damping_ns_per_m, c.penetration_depth_m
    p[lk.RP_MU_S], p[lk.RP_MU_D] = c.mu_static, c.mu_dynamic
    p[lk.RP_V_S], p[lk.RP_V_F] = c.stiction_velocity_m_s, c.friction_velocity_m_s
    return np.array(p)


def road_profile(law: RoadLaw) -> tuple[np.ndarray, np.ndarray]:
    """The law's profile as sorted (x, z) arrays (m); empty: a flat road."""
    pts = sorted(law.profile)
    return np.array([x for x, _ in pts], dtype=float), np.array([z for _, z in pts], dtype=float)


def log_capacity(rows: AuditRows, n_segments: int) -> int:
    """Records one call of the vehicle's force log can hold at most: two per connector row, one per load row,
    two per segment (the snow's pressure and shear, or the road's normal and friction force) and two for the
    front wheel on a road. Exact: the log cannot overflow."""
    connectors = rows.bushings.shape[0] + rows.lines.shape[0] + rows.sliders.shape[0]
    return int(2 * connectors + rows.loads.shape[0] + 2 * (n_segments + 1))


def kinetic_and_gravity_j(model: Any, ref: np.ndarray, q: np.ndarray, qt: np.ndarray) -> float:
    """Kinetic energy (translation and spin) and gravity energy (m g height) of every body and segment (J)."""
    rig: VehicleRig = model.rig
    ts = rig.track_system
    bodies = {b.name: (b.mass_kg, b.inertia_kgm2) for b in (rig.chassis, *rig.linkage)}
    bodies |= {w.name: (w.mass_kg, w.inertia_kgm2) for w in ts.wheels}
    bodies["sprocket"] = (ts.sprocket.mass_kg, ts.sprocket.inertia_kgm2)
    bodies["front"] = (rig.front.mass_kg, rig.front.inertia_kgm2)
    nodes = [(model.mbs.GetNodeODE2Index(model.nodes[name]), m, inertia) for name, (m, inertia) in bodies.items()]
    seg = (ts.track.segment_mass_kg, ts.track.segment_inertia_kgm2)
    nodes += [(model.mbs.GetNodeODE2Index(node), *seg) for node in model.segment_nodes]
    g = ts.gravity_m_s2
    energy = 0.0
    for i, m, inertia in nodes:
        energy += 0.5 * m * (qt[i] ** 2 + qt[i + 1] ** 2) + 0.5 * inertia * qt[i + 2] ** 2
        energy += m * g * (ref[i, 1] + q[i + 1])
    return float(energy)
