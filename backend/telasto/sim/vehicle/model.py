"""Build the planar Exudyn model of a full vehicle (a pure function: a new SystemContainer per call).

Exudyn plane: telasto (x, z) -> Exudyn (X, Y), gravity along -Y, rotations about +Z (counter-clockwise with x
right, z up). The vehicle drives forward, i.e. towards -x. Bodies start at the nominal geometry moved by the
``Placement`` (pitch + lift) so the track and the front rest on the ground; body-fixed marker positions are
the nominal hardpoints minus the body's nominal cm (every non-segment body has nominal angle 0).

Chassis, rear linkage bodies, wheels, sprocket and the front ski/wheel are 2D rigid bodies. Revolute joints
and wheel/sprocket bearings are stiff Cartesian spring-dampers (explicit integration, exudyn-notes pitfall 2);
the rear idler sits on the tensioner slider on the rails; the front ski/wheel slides along the chassis z axis
on its wheel rate. Track segments and their connections come from ``telasto.sim.model`` unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from telasto.sim.chain import add_connections, compiled_chain_params
from telasto.sim.engine import eii, exu
from telasto.sim.indices import LoadIndex, MarkerIndex, NodeIndex, ObjectIndex
from telasto.sim.model import (
    BEARING_FRICTION_ZONE_RAD_S,
    BEARING_STIFFNESS_N_PER_M,
    STEP_SAFETY,
    add_segments,
    bearing_damping,
    coordinate_load,
    effective_law,
    stable_step_s,
    tooth_phase,
)
from telasto.sim.track_element import Holders, TrackElement, add_track_element
from telasto.sim.vehicle.contacts import add_vehicle_contact
from telasto.sim.vehicle.ground import SnowGround
from telasto.sim.vehicle.joints import FRONT_STOP_LEVER_M, JOINT_STIFFNESS_N_PER_M, effective_mass_kg
from telasto.sim.vehicle.limits import OneSidedSprings
from telasto.sim.vehicle.losses import vehicle_bearings
from telasto.sim.vehicle.placement import Placement, place_on_ground
from telasto.sim.vehicle.road import RoadGround
from telasto.sim.wrapper import TrackWrap, rail_direction, wrap_track
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import CHASSIS, SoftSoil, VehicleRig

TRAVEL_MARGIN_M = 10.0  # road and search box reach this far beyond the distance the run can cover


@dataclass
class VehicleModel:
    """The assembled system and the handles the vehicle runner needs (Exudyn item indices)."""

    system: Any
    mbs: Any
    rig: VehicleRig
    settings: SimSettings
    wrap: TrackWrap
    placement: Placement
    law: Any
    segment_nodes: list[NodeIndex]
    segment_reference: np.ndarray
    nodes: dict[str, NodeIndex]
    point_markers: dict[tuple[str, float, float], MarkerIndex]
    torque_loads: tuple[LoadIndex, LoadIndex]
    straps: list[ObjectIndex]  # tension-only limiter connectors
    segment_bottom_markers: list[MarkerIndex]
    general_contact: Any
    ground: Any = None  # RoadGround (type 2) or SnowGround (type 3): the ground loads
    stops: dict[str, ObjectIndex] = field(default_factory=dict)  # one-sided stops by name
    aero_load: LoadIndex | None = None  # the aerodynamic drag on the chassis cm (a force load; None: no aero)
    notes: list[str] = field(default_factory=list)
    keep_alive: list[Any] = field(default_factory=list)


class _Builder:
    """Holds the mbs and the nominal cm of each body so markers can be made from nominal hardpoints."""

    def __init__(self, mbs: Any, placement: Placement) -> None:
        self.mbs, self.placement = mbs, placement
        self.nodes: dict[str, NodeIndex] = {}
        self.bodies: dict[str, ObjectIndex] = {}
        self.cms: dict[str, np.ndarray] = {}
        self.point_markers: dict[tuple[str, float, float], MarkerIndex] = {}
        self.gravity: list[Any] = []

    def body(self, name: str, cm: tuple[float, float], mass: float, inertia: float, g: float) -> ObjectIndex:
        x, z = self.placement.point(cm)
        node: NodeIndex = self.mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[x, z, self.placement.pitch_rad]))
        body: ObjectIndex = self.mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=mass, inertia=inertia))
        self.nodes[name], self.bodies[name], self.cms[name] = node, body, np.array(cm, dtype=float)
        marker = self.mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=body))
        self.mbs.AddLoad(eii.LoadMassProportional(markerNumber=marker, loadVector=[0.0, -g, 0.0]))
        return body

    def point(self, name: str, p: tuple[float, float] | np.ndarray) -> MarkerIndex:
        """Position marker on body ``name`` at the nominal point ``p`` (cached)."""
        key = (name, round(float(p[0]), 9), round(float(p[1]), 9))
        if key not in self.point_markers:
            local = np.asarray(p, dtype=float) - self.cms[name]
            self.point_markers[key] = self.mbs.AddMarker(
                eii.MarkerBodyPosition(bodyNumber=self.bodies[name], localPosition=[local[0], local[1], 0.0])
            )
        return self.point_markers[key]

    def frame(self, name: str, p: tuple[float, float] | np.ndarray, direction: np.ndarray | None = None) -> MarkerIndex:
        """Rigid marker on body ``name`` at nominal ``p``, its local x along ``direction`` (body frame)."""
        ht = np.eye(4)
        if direction is not None:
            e = direction / np.linalg.norm(direction)
            ht[:3, :3] = [[e[0], -e[1], 0.0], [e[1], e[0], 0.0], [0.0, 0.0, 1.0]]
        ht[:2, 3] = np.asarray(p, dtype=float) - self.cms[name]
        marker: MarkerIndex = self.mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=self.bodies[name], localHT=ht))
        return marker

    def bushing(self, a: MarkerIndex, b: MarkerIndex, mass_kg: float) -> ObjectIndex:
        """Linkage bushing between markers ``a`` and ``b``: a stiff planar spring (N/m) with bearing damping."""
        c = bearing_damping(mass_kg)
        k = JOINT_STIFFNESS_N_PER_M
        bushing: ObjectIndex = self.mbs.AddObject(
            eii.ObjectConnectorCartesianSpringDamper(markerNumbers=[a, b], stiffness=[k, k, 0.0], damping=[c, c, 0.0])
        )
        return bushing


def vehicle_step_s(rig: VehicleRig, settings: SimSettings) -> float:
    """The step: the settings' one, or the type-1 estimate limited by the linkage bushings' frequencies."""
    if settings.step_s is not None:
        return settings.step_s
    counts: dict[str, int] = {}
    light: dict[str, float] = {}
    for j in rig.joints:
        for name in (j.body_i, j.body_j):
            counts[name] = counts.get(name, 0) + 1
            light[name] = min(light.get(name, math.inf), effective_mass_kg(rig, name, j.at))
    omega = max(math.sqrt(counts[n] * JOINT_STIFFNESS_N_PER_M / light[n]) for n in counts)
    limit = {"VelocityVerlet": 2.0, "RK44": 2.8}[settings.integrator] / omega
    step = min(stable_step_s(rig.track_system, settings), STEP_SAFETY * limit)
    return float(max(math.floor(step * 1e6) / 1e6, 1e-6))


def travel_box(
    rig: VehicleRig, settings: SimSettings, wrap: TrackWrap, placement: Placement
) -> tuple[np.ndarray, np.ndarray]:
    """Side-view box (x, z) that holds every contact object for the whole run (driving towards -x)."""
    pts = placement.points(np.vstack([wrap.joints, [rig.front.center]]))
    reach = settings.max_speed_kmh() / 3.6 * settings.end_time_s + TRAVEL_MARGIN_M
    lo = np.array([pts[:, 0].min() - reach, pts[:, 1].min() - 0.5])
    hi = np.array([pts[:, 0].max() + 2.0, pts[:, 1].max() + 0.5])
    return lo, hi


def build_vehicle(rig: VehicleRig, settings: SimSettings) -> VehicleModel:
    """Wrap, place on the ground and build the assembled model (bad input raises before the build).

    Order: the track (segments, connections, weights), the vehicle's bodies and force elements, then the
    contacts and the ground, assemble."""
    ts = rig.track_system
    wrap = wrap_track(ts)
    phase = tooth_phase(ts, settings, wrap)  # the teeth clear of the wrapped belt, as for type 1
    placement = place_on_ground(rig, wrap)
    system = exu.SystemContainer()
    mbs = system.AddSystem()
    law, notes = effective_law(ts, settings)
    b = _Builder(mbs, placement)
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0, 0, 0]))
    segments, seg_markers, reference = add_segments(
        mbs, ts, replace(wrap, segment_poses=placement.poses(wrap.segment_poses))
    )
    compiled_chain = compiled_chain_params(ts, settings, law)
    keep_alive = [None if compiled_chain is not None else add_connections(mbs, ts, settings, law, seg_markers)]
    if settings.track_element == "exudyn":  # the compiled element carries the segments' weight itself
        weight = ts.track.segment_mass_kg * ts.gravity_m_s2  # as coordinate loads: cheaper than mass loads
        for node in segments[0]:
            coordinate_load(mbs, node, 1, -weight)
    parts = _add_vehicle_parts(mbs, rig, wrap, b)
    keep_alive.append(parts.one_sided)
    half_belt = 0.5 * ts.track.thickness_m
    bottoms = [
        mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=body, localPosition=[0.0, -half_belt, 0.0]))
        for body in segments[1]
    ]
    handles = {
        "segments": seg_markers,
        "wheels": parts.wheel_markers,
        "sprocket": b.frame("sprocket", ts.sprocket.center),
        "rails": b.frame(rig.rail_body, b.cms[rig.rail_body]),
        "rails_cm": b.cms[rig.rail_body],
        "rails_body": b.bodies[rig.rail_body],
        "front": parts.front,
        "ground": mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0])),
    }
    box = travel_box(rig, settings, wrap, placement)
    if settings.track_element == "compiled":
        holders = Holders(handles["sprocket"], handles["wheels"], handles["rails"], tuple(handles["rails_cm"]))
        bearings = vehicle_bearings(rig, wrap, b.frame, parts.wheel_markers, handles["sprocket"])
        gc: Any = add_track_element(mbs, ts, wrap, segments[0], holders, phase, compiled_chain, bearings)
    else:
        gc = add_vehicle_contact(mbs, rig, wrap, handles, box, phase)
    keep_alive.append(gc)
    element = gc if isinstance(gc, TrackElement) else None
    if isinstance(rig.terrain, SoftSoil):
        chassis = b.frame(CHASSIS, rig.chassis.cm)
        ground_loads: Any = SnowGround(mbs, rig, bottoms, parts.front, box, chassis, element)
    else:
        ground_loads = RoadGround(mbs, rig, bottoms, parts.front)
    mbs.Assemble()
    if element is not None:
        element.bind(mbs)
    model = VehicleModel(
        system=system,
        mbs=mbs,
        rig=rig,
        settings=settings,
        wrap=wrap,
        placement=placement,
        law=law,
        segment_nodes=segments[0],
        segment_reference=reference,
        nodes=b.nodes,
        point_markers=b.point_markers,
        torque_loads=parts.torque_loads,
        straps=parts.straps,
        segment_bottom_markers=bottoms,
        general_contact=gc,
        ground=ground_loads,
        notes=notes,
        keep_alive=keep_alive,
        stops=parts.stops,
        aero_load=parts.aero,
    )
    ground_loads.bind(model)
    return model


@dataclass
class _Parts:
    """What ``build_vehicle`` needs back from the vehicle's bodies and force elements."""

    one_sided: OneSidedSprings  # the compiled one-sided laws (keep alive)
    straps: list[ObjectIndex]
    stops: dict[str, ObjectIndex]
    wheel_markers: dict[str, MarkerIndex]
    torque_loads: tuple[LoadIndex, LoadIndex]
    front: Any
    aero: LoadIndex | None


def _add_vehicle_parts(mbs: Any, rig: VehicleRig, wrap: TrackWrap, b: _Builder) -> _Parts:
    """Chassis and linkage bodies, their joints, springs, straps, wheels, sprocket, front, stops and the tow."""
    gravity = rig.track_system.gravity_m_s2
    for body in [rig.chassis, *rig.linkage]:
        b.body(body.name, body.cm, body.mass_kg, body.inertia_kgm2, gravity)
    for joint in rig.joints:
        light = min(effective_mass_kg(rig, joint.body_i, joint.at), effective_mass_kg(rig, joint.body_j, joint.at))
        b.bushing(b.point(joint.body_i, joint.at), b.point(joint.body_j, joint.at), light)
    one_sided = OneSidedSprings(mbs)
    straps = _add_link_forces(mbs, rig, b, one_sided)
    wheel_markers = _add_wheels(mbs, rig, wrap, b)
    torque_loads = _add_sprocket(mbs, rig, b)
    front = _add_front(mbs, rig, b)
    stops = _add_stops(rig, b, one_sided)
    if rig.towing_force_n > 0:  # the tow rope pulls the chassis backwards (+x), horizontally
        mbs.AddLoad(
            eii.LoadForceVector(
                markerNumber=b.frame(CHASSIS, rig.chassis.cm), loadVector=[rig.towing_force_n, 0.0, 0.0]
            )
        )
    aero = None
    if rig.aero is not None:  # set from the chassis speed by the recorder
        aero = mbs.AddLoad(eii.LoadForceVector(markerNumber=b.frame(CHASSIS, rig.chassis.cm), loadVector=[0, 0, 0]))
    return _Parts(one_sided, straps, stops, wheel_markers, torque_loads, front, aero)


def _add_link_forces(mbs: Any, rig: VehicleRig, b: _Builder, one_sided: OneSidedSprings) -> list[Any]:
    """Spring-dampers and straps (tension-only, compiled: ``limits.py``) as connectors; returns the straps."""
    straps = []
    for f in rig.forces:
        mi, mj = b.point(f.body_i, f.i_at), b.point(f.body_j, f.j_at)
        if f.kind == "spring_damper":
            mbs.AddObject(
                eii.ObjectConnectorSpringDamper(
                    markerNumbers=[mi, mj],
                    referenceLength=f.free_length_m,
                    stiffness=f.stiffness_n_per_m,
                    damping=f.damping_ns_per_m,
                )
            )
        else:
            straps.append(one_sided.add(mi, mj, f.stiffness_n_per_m, 0.0, f.free_length_m, "tension"))
    return straps


def _add_wheels(mbs: Any, rig: VehicleRig, wrap: TrackWrap, b: _Builder) -> dict[str, Any]:
    """Wheels on bearing springs to their carrying body; the rear idler on the tensioner slider of the rails."""
    ts = rig.track_system
    carrier = dict(rig.wheel_bodies)
    markers = {}
    for w in ts.wheels:
        center = np.array(wrap.idler_center if w.on_tensioner else w.center)
        b.body(w.name, (float(center[0]), float(center[1])), w.mass_kg, w.inertia_kgm2, ts.gravity_m_s2)
        marker = b.frame(w.name, center)
        host = carrier[w.name]
        if w.on_tensioner:
            e = np.asarray(rail_direction(ts), dtype=float)
            # the preload as a pre-stretch of the slider spring, so its reaction acts on the rails, not ground
            anchor = center + wrap.idler_preload_n / ts.tensioner.stiffness_n_per_m * e
            c_across = bearing_damping(w.mass_kg)
            stiffness = np.diag([ts.tensioner.stiffness_n_per_m, BEARING_STIFFNESS_N_PER_M, 0, 0, 0, 0])
            damping = np.diag([ts.tensioner.damping_ns_per_m, c_across, 0, 0, 0, 0])
            mbs.AddObject(
                eii.ObjectConnectorRigidBodySpringDamper(
                    markerNumbers=[b.frame(host, anchor, e), marker], stiffness=stiffness, damping=damping
                )
            )
        else:
            b.bushing(b.point(host, center), marker, w.mass_kg)
        if w.bearing_torque_nm > 0:
            _bearing_friction(mbs, b.nodes[host], b.nodes[w.name], w.bearing_torque_nm)
        markers[w.name] = marker
    return markers


def _bearing_friction(mbs: Any, host_node: Any, wheel_node: Any, torque_nm: float) -> None:
    """Rolling-resistance torque of a wheel's bearings, on its speed relative to the carrying body."""
    mbs.AddObject(
        eii.ObjectConnectorCoordinateSpringDamperExt(
            markerNumbers=[
                mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=host_node, coordinate=2)),
                mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=wheel_node, coordinate=2)),
            ],
            dynamicFrictionForce=torque_nm,
            frictionProportionalZone=BEARING_FRICTION_ZONE_RAD_S,
        )
    )


def _add_sprocket(mbs: Any, rig: VehicleRig, b: _Builder) -> tuple[Any, Any]:
    """Sprocket on its bearing in the chassis; the drive torque and its reaction on the chassis."""
    s = rig.track_system.sprocket
    b.body("sprocket", s.center, s.mass_kg, s.inertia_kgm2, rig.track_system.gravity_m_s2)
    marker = b.frame("sprocket", s.center)
    b.bushing(b.point(CHASSIS, s.center), marker, s.mass_kg)
    drive = mbs.AddLoad(eii.LoadTorqueVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.0]))
    reaction = mbs.AddLoad(eii.LoadTorqueVector(markerNumber=b.frame(CHASSIS, s.center), loadVector=[0.0, 0.0, 0.0]))
    return drive, reaction


def _add_front(mbs: Any, rig: VehicleRig, b: _Builder) -> Any:
    """Front ski/wheel on a slider along the chassis z axis: wheel rate and damping, stiff along x, free spin."""
    f = rig.front
    b.body("front", f.center, f.mass_kg, f.inertia_kgm2, rig.track_system.gravity_m_s2)
    marker = b.frame("front", f.center)
    # preload as a pre-compression: the anchor sits preload/k below the wheel, so the spring pushes it down
    anchor = np.array(f.center) - np.array([0.0, f.preload_n / f.wheel_rate_n_per_m])
    c_x = bearing_damping(f.mass_kg)
    mbs.AddObject(
        eii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[b.frame(CHASSIS, anchor), marker],
            stiffness=np.diag([BEARING_STIFFNESS_N_PER_M, f.wheel_rate_n_per_m, 0, 0, 0, 0]),
            damping=np.diag([c_x, f.damping_ns_per_m, 0, 0, 0, 0]),
        )
    )
    return marker


def _add_stops(rig: VehicleRig, b: _Builder, one_sided: OneSidedSprings) -> dict[str, Any]:
    """Linkage bump stops and the front travel stops as compiled one-sided springs (``limits.py``).

    The front stops act along the slider (chassis z): between the ski/wheel centre and a chassis point
    ``FRONT_STOP_LEVER_M`` above it, so the distance is the lever less the bump travel."""
    stops = {}
    for s in rig.stops:
        mi, mj = b.point(s.body_i, s.i_at), b.point(s.body_j, s.j_at)
        stops[s.name] = one_sided.add(mi, mj, s.stiffness_n_per_m, s.damping_ns_per_m, s.free_length_m, s.sense)
    f = rig.front
    top = b.point(CHASSIS, (f.center[0], f.center[1] + FRONT_STOP_LEVER_M))
    ski = b.point("front", f.center)
    k, c = f.stop_stiffness_n_per_m, f.stop_damping_ns_per_m
    if f.bump_travel_m is not None:
        stops["front_bump"] = one_sided.add(top, ski, k, c, FRONT_STOP_LEVER_M - f.bump_travel_m, "compression")
    if f.rebound_travel_m is not None:
        stops["front_rebound"] = one_sided.add(top, ski, k, c, FRONT_STOP_LEVER_M + f.rebound_travel_m, "tension")
    return stops


def pitch_deg(model: VehicleModel, q: np.ndarray) -> float:
    """Chassis pitch (deg) relative to the nominal geometry, positive nose down (rear up)."""
    i = model.mbs.GetNodeODE2Index(model.nodes[CHASSIS])
    return math.degrees(model.placement.pitch_rad + float(q[i + 2]))
