"""Build the planar Exudyn model of a type-1 rig (a pure function: a new SystemContainer per call).

Exudyn plane: telasto (x, z) -> Exudyn (X, Y), gravity along -Y; a rotation about +Z is counter-clockwise in
the side view (x right, z up), and positive sprocket speed drives the lower run rearward. Order: bodies ->
markers -> connectors -> loads -> contacts -> sensors -> assemble. Only built-in C++ items (plus one
compiled symbolic force law shared by the segment connections) act inside the time step; the controller runs
in run.py.

Bodies: the sprocket and every wheel axle are 2D rigid bodies held on their axle by a stiff bearing spring
(whose force is the holder's contact force sensor), the rear idler slides along the rail direction on the
preloaded tensioner spring, the track is N 2D rigid segments joined by the Table 1 connection law."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from telasto.sim import contacts as ct
from telasto.sim import sprocket as sprocket_geometry
from telasto.sim.chain import (
    add_connections,
    compiled_chain_params,
    longitudinal_stiffness_n_per_m,
    step_stiffnesses,
)
from telasto.sim.connection import ConnectionLaw, scaled_law
from telasto.sim.engine import eii, exu
from telasto.sim.indices import LoadIndex, MarkerIndex, NodeIndex, ObjectIndex, SensorIndex
from telasto.sim.refine import refined_rig
from telasto.sim.track_element import BearingLoss, Holders, TrackElement, add_track_element
from telasto.sim.wrapper import TrackWrap, WrapError, rail_direction, static_stretch_m, wrap_track
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings

BEARING_STIFFNESS_N_PER_M = 5e6  # axle bearings and frame: much stiffer than any contact
BEARING_DAMPING_RATIO = 0.5
BEARING_FRICTION_ZONE_RAD_S = 0.2  # rolling-resistance torque is regularised below this wheel speed
OPERATING_TENSION_FACTOR = 3.0  # peak span tension relative to the static target, for the step estimate
STEP_SAFETY = 0.6  # fraction of the undamped explicit stability limit (damping and contact shrink it)
DAMPING_REFERENCE_SAFETY = 0.6  # the damping cap is taken at this fraction of the limit, whatever the step
DAMPING_CAP_FRACTION = 0.25  # fraction of the explicit damping limit m / (2 h) a connection damper may use
DAMPING_CAP_FRACTION_MAX = 0.5  # ... and never more than this at the run's own step


@dataclass
class BuiltModel:
    """The assembled Exudyn system and the handles the runner needs (Exudyn item indices)."""

    system: Any
    mbs: Any
    rig: Type1Rig
    settings: SimSettings
    wrap: TrackWrap
    law: ConnectionLaw
    segment_nodes: list[NodeIndex]
    holder_nodes: dict[str, NodeIndex]
    sprocket_node: NodeIndex
    torque_load: LoadIndex
    sensors: dict[str, SensorIndex]
    general_contact: Any
    segment_reference: np.ndarray
    notes: list[str] = field(default_factory=list)
    keep_alive: list[Any] = field(default_factory=list)
    longitudinal_stiffness_n_per_m: float | None = None  # the linear formulations' joint stiffness

    def connection_force_n(self, stretch_m: np.ndarray, joints: np.ndarray | None = None) -> np.ndarray:
        """Longitudinal force (N) of connections at ``stretch_m`` (m) in the formulation the model uses; with
        the hysteretic joints of the compiled element (``joints``: their indices) the equilibrium spring plus
        the branch stresses of the element's latest call (the stiffness alone would miss the rubber's memory)."""
        element = self.general_contact
        if joints is not None and isinstance(element, TrackElement) and element.branches.shape[1] > 0:
            nb = element.branches.shape[1]
            sigma = element.memory[1, np.asarray(joints), 3 : 3 + nb].sum(axis=-1)
            force: np.ndarray = element.chain[1] * np.asarray(stretch_m) + sigma
            return force
        if self.longitudinal_stiffness_n_per_m is not None:
            linear: np.ndarray = self.longitudinal_stiffness_n_per_m * np.asarray(stretch_m)
            return linear
        return self.law.longitudinal_force_array_n(np.asarray(stretch_m))


def chain_stiffness_n_per_m(rig: Type1Rig, settings: SimSettings, law: ConnectionLaw) -> tuple[float, float]:
    """(longitudinal, shear) joint stiffness (N/m) the step estimate must respect for the chosen formulation.

    ``isotropic``: the one joint stiffness in both directions. The RigidBodySpringDamper laws: the longitudinal
    slope at the stretch carrying ``OPERATING_TENSION_FACTOR`` x the target tension (the polynomial stiffens,
    span tensions peak above the static value) and the shear stiffness.
    """
    if settings.connection_law == "isotropic":  # constant stiffnesses: no stiffening to allow for
        k_long, k_shear, _ = step_stiffnesses(rig, settings, law)
        return k_long, k_shear
    tension = max(OPERATING_TENSION_FACTOR * rig.tensioner.target_tension_n, 1500.0)
    stretch = static_stretch_m(law.longitudinal_poly_n, tension)
    k_long = max(sum((i + 1) * c * stretch**i for i, c in enumerate(law.longitudinal_poly_n)), 0.0)
    return k_long, law.shear_stiffness_n_per_m


def highest_frequency_rad_s(rig: Type1Rig, settings: SimSettings, law: ConnectionLaw) -> float:
    """Estimate of the model's highest natural angular frequency (rad/s), for the explicit step limit.

    The extremes of a closed chain are the alternating modes: neighbours moving (or turning) against each
    other; then the stiffest contact on a segment and the bearing springs on the lightest holder.
    """
    tr = rig.track
    half = 0.5 * tr.pitch_m
    k_long, k_shear = chain_stiffness_n_per_m(rig, settings, law)
    isotropic = settings.connection_law == "isotropic"
    k_bend = max(step_stiffnesses(rig, settings, law)[2] if isotropic else law.bending_poly_nm[0], 0.0)
    k_contact = max(
        ct.linear_contact(c).stiffness_n_per_m
        for c in [rig.sprocket.contact, rig.rail.contact, *[w.contact for w in rig.wheels]]
    )
    lightest_holder = min([rig.sprocket.mass_kg, *[w.mass_kg for w in rig.wheels]])
    omega_sq = [
        4.0 * k_long / tr.segment_mass_kg,
        4.0 * k_shear / tr.segment_mass_kg,
        (4.0 * k_shear * half**2 + 4.0 * k_bend) / tr.segment_inertia_kgm2,
        2.0 * k_contact / tr.segment_mass_kg,
        BEARING_STIFFNESS_N_PER_M / lightest_holder,
    ]
    return math.sqrt(max(omega_sq))


def automatic_step_s(rig: Type1Rig, settings: SimSettings, safety: float | None = None) -> float:
    """``safety`` (default ``STEP_SAFETY``) x the rig's explicit stability limit (s), whatever the settings ask."""
    safety = STEP_SAFETY if safety is None else safety
    law = scaled_law(rig.track.connection, loop_frequency_hz(rig, settings))
    limit = {"VelocityVerlet": 2.0, "RK44": 2.8}[settings.integrator] / highest_frequency_rad_s(rig, settings, law)
    return float(min(max(math.floor(safety * limit * 1e6) / 1e6, 1e-6), 1e-3))


def stable_step_s(rig: Type1Rig, settings: SimSettings) -> float:
    """The step to use: the settings' one, or (``step_s=None``) the automatic step."""
    return settings.step_s if settings.step_s is not None else automatic_step_s(rig, settings)


def effective_law(rig: Type1Rig, settings: SimSettings) -> tuple[ConnectionLaw, list[str]]:
    """The connection law used in the run: frequency-scaled, with damping capped for the explicit step.

    A viscous damper c on a body of mass m is stable in an explicit step h only while c < ~m / h; the Table 1
    damping (a 5 Hz viscous equivalent of the belt's hysteresis) is far above that for the high-frequency
    modes, so it is capped at ``DAMPING_CAP_FRACTION`` of the limit and the cap is reported (docs/physics.md).
    The cap is set at a reference step (``DAMPING_REFERENCE_SAFETY`` of the limit), not at the run's step, so
    the physics does not change with the step (a step-convergence check would otherwise measure the damping);
    only a run step more than ``DAMPING_CAP_FRACTION_MAX / DAMPING_CAP_FRACTION`` times the reference lowers it.
    """
    law = scaled_law(rig.track.connection, loop_frequency_hz(rig, settings))
    h_ref = automatic_step_s(rig, settings, DAMPING_REFERENCE_SAFETY)
    h_run = stable_step_s(rig, settings)
    tr = rig.track
    half = 0.5 * tr.pitch_m

    def cap(mass_like: float) -> float:  # c < fraction x m / (2 h), at the reference and at the run step
        return min(DAMPING_CAP_FRACTION * mass_like / (2 * h_ref), DAMPING_CAP_FRACTION_MAX * mass_like / (2 * h_run))

    caps = {
        "longitudinal_damping_ns_per_m": cap(tr.segment_mass_kg),
        "shear_damping_ns_per_m": cap(min(tr.segment_mass_kg, tr.segment_inertia_kgm2 / half**2)),
        "bending_damping_nms_per_rad": cap(tr.segment_inertia_kgm2),
    }
    h = max(h_ref, h_run * DAMPING_CAP_FRACTION / DAMPING_CAP_FRACTION_MAX)  # the step the caps amount to
    notes: list[str] = []
    changes: dict[str, Any] = {}
    for name, limit in caps.items():
        value = getattr(law, name)
        if value > limit:
            changes[name] = limit
            notes.append(f"connection {name} capped at {limit:.4g} (rig {value:.4g}) for the explicit step {h:.3g} s")
    return replace(law, **changes), _loss_model_notes(law, settings, notes)


def _loss_model_notes(law: ConnectionLaw, settings: SimSettings, cap_notes: list[str]) -> list[str]:
    """The damping caps matter only where the dampers act: the hysteretic law of the compiled isotropic joints
    has none (its loss is said instead); other formulations represent it by the viscous c1 dampers."""
    if law.loss_model != "hysteretic":
        return cap_notes
    if settings.track_element == "compiled" and settings.connection_law == "isotropic":
        return [f"belt loss hysteretic: loss factor {law.loss_factor:g} over {law.loss_band_hz} Hz (no dampers)"]
    return [*cap_notes, "belt loss: this formulation has viscous dampers only (the hysteretic law: compiled isotropic)"]


def loop_frequency_hz(rig: Type1Rig, settings: SimSettings) -> float:
    """How often a piece of belt goes round the loop at the (maximum) target speed, Hz."""
    length = rig.track.n_segments * rig.track.pitch_m
    return settings.max_speed_kmh() / 3.6 / length


def tooth_phase(rig: Type1Rig, settings: SimSettings, wrap: TrackWrap) -> float:
    """Angle of tooth 0 with every tooth clear of the wrapped belt at t = 0; WrapError when a tooth cuts in."""
    phase = ct.tooth_phase_rad(wrap, rig)
    if rig.sprocket.tooth is not None:
        if settings.track_element != "compiled":
            raise ValueError(
                "track_element: the Exudyn-item formulation has knob teeth only; this sprocket's teeth have flanks "
                "(use track_element='compiled')"
            )
        gap = sprocket_geometry.tooth_clearance_m(rig, wrap.joints, phase)
        if gap < 0:
            raise WrapError("sprocket teeth cut into the segments' tooth holes (too thick or too tall)", -gap * 1e3)
    elif (gap := ct.check_tooth_clearance(wrap, rig, phase)) < 0:
        raise WrapError("sprocket teeth overlap the wrapped joints (knob radius too large)", -gap * 1e3)
    return phase


def build_model(rig: Type1Rig, settings: SimSettings) -> BuiltModel:
    """Wrap the track and build the assembled Exudyn model of ``rig`` (raises WrapError before any build), its
    belt cut into ``settings.bodies_per_pitch`` bodies per pitch (``BuiltModel.rig`` is the refined rig)."""
    rig = refined_rig(rig, settings.bodies_per_pitch)
    wrap = wrap_track(rig)
    phase = tooth_phase(rig, settings, wrap)
    system = exu.SystemContainer()
    mbs = system.AddSystem()
    law, notes = effective_law(rig, settings)
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0, 0, 0]))
    segments, seg_markers, reference = add_segments(mbs, rig, wrap)
    compiled_chain = compiled_chain_params(rig, settings, law)
    force_law = None if compiled_chain is not None else add_connections(mbs, rig, settings, law, seg_markers)
    holders, holder_markers, bearings = _add_holders(mbs, rig, wrap, ground)
    torque_load = coordinate_load(mbs, holders["sprocket"], 2, 0.0)  # the drive torque about the axle, Nm
    if settings.track_element == "compiled":  # joints (isotropic), contacts and the segments' weight
        ground_marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
        wheels = {w.name: holder_markers[w.name] for w in rig.wheels}
        contact: Any = add_track_element(
            mbs,
            rig,
            wrap,
            segments[0],
            Holders(holder_markers["sprocket"], wheels, ground_marker),
            phase,
            compiled_chain,
            bearing_losses(rig, holder_markers, ground_marker),
        )
    else:
        # gravity as coordinate loads on the segments' vertical coordinate: same force, cheaper than mass loads
        weight = rig.track.segment_mass_kg * rig.gravity_m_s2
        for node in segments[0]:
            coordinate_load(mbs, node, 1, -weight)
        contact = ct.add_general_contact(mbs, rig, wrap, ground, seg_markers, holder_markers, phase)
    sensors = _add_sensors(mbs, rig, holders, bearings)
    mbs.Assemble()
    if isinstance(contact, TrackElement):
        contact.bind(mbs)
    return BuiltModel(
        system=system,
        mbs=mbs,
        rig=rig,
        settings=settings,
        wrap=wrap,
        law=law,
        segment_nodes=segments[0],
        holder_nodes=holders,
        sprocket_node=holders["sprocket"],
        torque_load=torque_load,
        sensors=sensors,
        general_contact=contact,
        segment_reference=reference,
        notes=notes,
        keep_alive=[force_law, contact],
        longitudinal_stiffness_n_per_m=longitudinal_stiffness_n_per_m(rig, settings, law),
    )


def add_segments(
    mbs: Any, rig: Type1Rig, wrap: TrackWrap
) -> tuple[tuple[list[NodeIndex], list[ObjectIndex]], list[tuple[MarkerIndex, MarkerIndex]], np.ndarray]:
    """Add one rigid 2D node and body per track segment at the wrapped poses (world side view: x, z in m, the
    angle in rad) and its joint markers at the front (-p/2) and rear (+p/2) ends, in the body frame.

    Returns ((nodes, bodies), [(front, rear) marker per segment], the poses as an (N, 3) array). Builder step
    shared with the full vehicle (``sim/vehicle/model.py``)."""
    half = 0.5 * rig.track.pitch_m
    nodes: list[NodeIndex] = []
    bodies: list[ObjectIndex] = []
    markers: list[tuple[MarkerIndex, MarkerIndex]] = []
    for x, z, angle in wrap.segment_poses:
        node = mbs.AddNode(
            eii.NodeRigidBody2D(
                referenceCoordinates=[float(x), float(z), float(angle)], initialVelocities=[0.0, 0.0, 0.0]
            )
        )
        body = mbs.AddObject(
            eii.ObjectRigidBody2D(
                nodeNumber=node, mass=rig.track.segment_mass_kg, inertia=rig.track.segment_inertia_kgm2
            )
        )
        front = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=[-half, 0.0, 0.0]))
        rear = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=[half, 0.0, 0.0]))
        nodes.append(node)
        bodies.append(body)
        markers.append((front, rear))
    return (nodes, bodies), markers, np.array(wrap.segment_poses, dtype=float)


def coordinate_load(mbs: Any, node: NodeIndex, coordinate: int, load: float) -> LoadIndex:
    """Add a constant generalized force on one coordinate of ``node`` (0, 1: N along world X, Y; 2: Nm about Z);
    returns the load's index (its value can be changed later, e.g. the drive torque)."""
    marker = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))
    load_index: LoadIndex = mbs.AddLoad(eii.LoadCoordinate(markerNumber=marker, load=load))
    return load_index


def bearing_damping(mass_kg: float) -> float:
    """Damping coefficient (N s/m) of a bearing spring holding ``mass_kg``: ``BEARING_DAMPING_RATIO`` of the
    critical damping at ``BEARING_STIFFNESS_N_PER_M``. The loss budget uses it to book the same dampers."""
    return 2.0 * BEARING_DAMPING_RATIO * math.sqrt(BEARING_STIFFNESS_N_PER_M * mass_kg)


def bearing_losses(
    rig: Type1Rig, markers: dict[str, MarkerIndex], ground_marker: MarkerIndex
) -> tuple[BearingLoss, ...]:
    """The holders' bearings as the loss budget sees them (the same dampers and friction ``_add_holders`` adds):
    isotropic bearing dampers, the tensioner's damper along the rail, bearing friction torques."""
    c_sprocket = bearing_damping(rig.sprocket.mass_kg)
    out = [BearingLoss("sprocket", markers["sprocket"], ground_marker, c_sprocket, c_sprocket)]
    for w in rig.wheels:
        c = bearing_damping(w.mass_kg)
        loss = BearingLoss(
            w.name,
            markers[w.name],
            ground_marker,
            c,
            c,
            friction_torque_nm=w.bearing_torque_nm,
            friction_zone_rad_s=BEARING_FRICTION_ZONE_RAD_S,
        )
        if w.on_tensioner:
            e = rail_direction(rig)
            loss = replace(
                loss,
                damping_along_ns_per_m=rig.tensioner.damping_ns_per_m,
                axis=(float(e[0]), float(e[1])),
                kind="tensioner",
            )
        out.append(loss)
    return tuple(out)


def _add_holders(
    mbs: Any, rig: Type1Rig, wrap: TrackWrap, ground: ObjectIndex
) -> tuple[dict[str, NodeIndex], dict[str, MarkerIndex], dict[str, ObjectIndex]]:
    """Sprocket and wheel bodies on bearing springs; the rear idler on the tensioner; bearing friction."""
    items = [("sprocket", rig.sprocket.center, rig.sprocket.mass_kg, rig.sprocket.inertia_kgm2, 0.0, False)]
    items += [(w.name, w.center, w.mass_kg, w.inertia_kgm2, w.bearing_torque_nm, w.on_tensioner) for w in rig.wheels]
    ground_coord = mbs.AddMarker(
        eii.MarkerNodeCoordinate(
            nodeNumber=mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0, 0, 0])), coordinate=0
        )
    )
    nodes: dict[str, NodeIndex] = {}
    markers: dict[str, MarkerIndex] = {}
    bearings: dict[str, ObjectIndex] = {}  # the bearing springs (and the tensioner's slider)
    for name, center, mass, inertia, bearing_torque, on_tensioner in items:
        cx, cz = wrap.idler_center if on_tensioner else center
        node = mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[cx, cz, 0.0]))
        body = mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=mass, inertia=inertia))
        marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
        if on_tensioner:
            bearings[name] = _add_tensioner(mbs, rig, wrap, ground, marker, mass)
        else:
            anchor = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground, localPosition=[cx, cz, 0.0]))
            c = bearing_damping(mass)
            bearings[name] = mbs.AddObject(
                eii.ObjectConnectorCartesianSpringDamper(
                    markerNumbers=[anchor, marker],
                    stiffness=[BEARING_STIFFNESS_N_PER_M] * 2 + [0.0],
                    damping=[c, c, 0.0],
                )
            )
        if bearing_torque > 0:
            mbs.AddObject(
                eii.ObjectConnectorCoordinateSpringDamperExt(
                    markerNumbers=[
                        ground_coord,
                        mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=2)),
                    ],
                    dynamicFrictionForce=bearing_torque,
                    frictionProportionalZone=BEARING_FRICTION_ZONE_RAD_S,
                )
            )
        nodes[name], markers[name] = node, marker
    return nodes, markers, bearings


def _add_tensioner(
    mbs: Any, rig: Type1Rig, wrap: TrackWrap, ground: ObjectIndex, marker: MarkerIndex, mass: float
) -> ObjectIndex:
    """Slider spring along the rail direction (stiff across it) plus the preload that balances the track."""
    e = rail_direction(rig)
    rotation = np.array([[e[0], -e[1], 0.0], [e[1], e[0], 0.0], [0.0, 0.0, 1.0]])
    ht = np.eye(4)
    ht[:3, :3] = rotation
    ht[:2, 3] = wrap.idler_center
    anchor = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localHT=ht))
    t = rig.tensioner
    c_across = bearing_damping(mass)
    stiffness = np.diag([t.stiffness_n_per_m, BEARING_STIFFNESS_N_PER_M, 0.0, 0.0, 0.0, 0.0])
    damping = np.diag([t.damping_ns_per_m, c_across, 0.0, 0.0, 0.0, 0.0])
    spring: ObjectIndex = mbs.AddObject(
        eii.ObjectConnectorRigidBodySpringDamper(markerNumbers=[anchor, marker], stiffness=stiffness, damping=damping)
    )
    mbs.AddLoad(
        eii.LoadForceVector(
            markerNumber=marker, loadVector=[wrap.idler_preload_n * e[0], wrap.idler_preload_n * e[1], 0.0]
        )
    )
    return spring


def _add_sensors(
    mbs: Any, rig: Type1Rig, holders: dict[str, NodeIndex], bearings: dict[str, ObjectIndex]
) -> dict[str, SensorIndex]:
    """Named, internally stored sensors: sprocket speed and the bearing (= contact) force of every holder."""
    ovt = exu.OutputVariableType
    idler = next((w.name for w in rig.wheels if w.on_tensioner), None)
    sensors: dict[str, SensorIndex] = {
        "sprocket_angular_velocity": mbs.AddSensor(
            eii.SensorNode(
                nodeNumber=holders["sprocket"],
                outputVariableType=ovt.AngularVelocity,
                storeInternal=True,
                writeToFile=False,
            )
        )
    }
    for name, connector in bearings.items():
        # the tensioner spring reports its local displacement; run-time code adds the preload (recorder.py)
        kind = "idler_displacement" if name == idler else "holder_force"
        variable = ovt.DisplacementLocal if name == idler else ovt.Force
        sensors[f"{kind}_{name}"] = mbs.AddSensor(
            eii.SensorObject(objectNumber=connector, outputVariableType=variable, storeInternal=True, writeToFile=False)
        )
    return sensors
