"""The compiled track element: the track's joints and contacts as one Exudyn item (``track_kernel.py``).

Exudyn plane: telasto (x, z) -> Exudyn (X, Y). The element is an ``ObjectGenericODE2`` over the segment and
holder nodes with no mass of its own; its force user function reads the system state and calls the numba
kernel once per right-hand-side evaluation. It holds exactly the laws of the Exudyn-item formulation
(``chain.py`` isotropic joints and ``contacts.py`` GeneralContact, selected by ``track_element="exudyn"``):

- joint sphere (radius half the belt thickness) at every segment's front joint;
- wheels and the sprocket rim as circles; the teeth either as knob circles on the pitch circle or, for a tooth
  profile, as trapezoids in the segments' tooth holes (``Teeth``, law in ``tooth_kernel.py``);
- the rail's sliding surface and the clip guide as polylines (per polyline, the closest piece acts);
- the segments' weight (instead of one Exudyn load per segment) and the loads a ground sets on them
  (``seg_loads``: the snow's, refreshed every few steps);
- IMPACT mapped onto the linear law at the damping depth (``contacts.linear_contact``), each holder's own
  dynamic friction coefficient, friction regularised below the rail's stiction transition velocity;
- the loss budget's accounting: the power each law absorbs, summed per named slot (``power``, ``power_names``)
  over the calls of a step, and the holders' bearing dampers and friction (``BearingLoss`` rows).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from telasto.sim import contacts as ct
from telasto.sim import sprocket as sprocket_geometry
from telasto.sim import track_kernel as tk
from telasto.sim.chain import CompiledChain
from telasto.sim.chain_kernel import new_memory
from telasto.sim.engine import eii
from telasto.sim.kernel_base import new_log
from telasto.sim.wrapper import TrackWrap, joint_radius_m
from telasto.sim_contract.rig import ContactParams, Type1Rig

_track_forces: Any = tk.track_forces  # numba's Dispatcher stub takes no star arguments
FIXED_SLOTS = ("belt_longitudinal", "belt_shear", "belt_bending")  # tk.P_JOINT_ALONG, P_JOINT_ACROSS, P_BENDING


class PowerSlots:
    """Names of the loss budget's slots; a holder gets a pair (``<name>:<first>``, ``<name>:<second>``)."""

    def __init__(self) -> None:
        self.names: list[str] = list(FIXED_SLOTS)

    def pair(self, holder: str, first: str = "impact", second: str = "friction") -> int:
        """Slot of ``holder:first`` (``holder:second`` follows it), made on first use."""
        key = f"{holder}:{first}"
        if key not in self.names:
            self.names += [key, f"{holder}:{second}"]
        return self.names.index(key)


@dataclass(frozen=True)
class BearingLoss:
    """A holder's bearing as the budget sees it: its marker, the anchor marker, damping along / across the
    anchor-frame unit axis ``axis`` (N s/m), friction torque (N m) and its proportional zone (rad/s)."""

    name: str
    marker: Any
    anchor: Any
    damping_along_ns_per_m: float
    damping_across_ns_per_m: float
    axis: tuple[float, float] = (1.0, 0.0)
    friction_torque_nm: float = 0.0
    friction_zone_rad_s: float = 1.0
    kind: str = "bearing"


@dataclass(frozen=True)
class Teeth:
    """The sprocket's tooth profile as the tooth kernel takes it: the sprocket's element node, the loss slot,
    the tooth polygons in its node frame and the hole edges (``sprocket.ToothMesh``)."""

    node: int
    slot: int
    polygons: np.ndarray
    edge: np.ndarray
    law: np.ndarray

    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """``track_forces``'s (teeth, tooth) arguments (``tooth_kernel.TOOTH_*``)."""
        return self.polygons, np.concatenate(([self.node, self.slot], self.edge, self.law)).astype(float)


@dataclass
class TrackElement:
    """Arrays of one compiled track element and its force user function (keep it alive while solving)."""

    nodes: list[int]
    seg: np.ndarray
    chain: np.ndarray
    sphere: np.ndarray
    circles: np.ndarray
    lines: np.ndarray
    n_groups: int
    v_reg: float
    weight_n: float
    power_names: list[str] = field(default_factory=lambda: list(FIXED_SLOTS))
    bearings: np.ndarray = field(default_factory=lambda: np.zeros((0, 9)))
    teeth: Teeth | None = None  # None: knob teeth (circles rows) or none
    calls: int = 0  # force calls since the budget last read ``power``
    branches: np.ndarray = field(default_factory=lambda: np.zeros((10, 0)))  # the joints' Maxwell branches
    memory: np.ndarray = field(init=False)  # the branches' state (chain_kernel.chain_forces)
    clock: np.ndarray = field(init=False)
    power: np.ndarray = field(init=False)
    ref: np.ndarray = field(init=False)
    seg_loads: np.ndarray = field(init=False)  # (n_seg, 3) X, Y, moment: loads the ground sets (snow)
    bend_offsets: np.ndarray = field(init=False)
    idx: np.ndarray = field(init=False)
    out: np.ndarray = field(init=False)
    tooth_arrays: tuple[np.ndarray, np.ndarray] = field(init=False)
    # the force log (kernel_base.log_force: rec_i, rec_f, rec_state), switched on by the loss audit
    log: tuple[np.ndarray, np.ndarray, np.ndarray] = field(init=False)
    _system: Any = field(init=False, default=None)
    _views: tuple[Any, Any] | None = field(init=False, default=None)  # the state vectors' views (user_function)
    _last_t: float = field(init=False, default=-math.inf)
    _head: tuple[Any, ...] = field(init=False, default=())
    _tail: tuple[Any, ...] = field(init=False, default=())

    def bind(self, mbs: Any) -> None:
        """Read the nodes' reference coordinates and ODE2 indices (after ``mbs.Assemble()``)."""
        self.ref = np.array([mbs.GetNode(n)["referenceCoordinates"] for n in self.nodes], dtype=float)
        self.idx = np.array([mbs.GetNodeODE2Index(n) for n in self.nodes], dtype=np.int64)
        self.out = np.zeros(3 * len(self.nodes))
        self.seg_loads = np.zeros((len(self.seg), 3))
        self.bend_offsets = _bend_offsets(self.ref[self.seg, 2])
        self.power = np.zeros(len(self.power_names))
        self.memory, self.clock = new_memory(len(self.seg), self.branches.shape[1])
        self.tooth_arrays = tk.no_teeth() if self.teeth is None else self.teeth.kernel_arrays()
        # the belt's joints in dense rows; records: 4 per contact (up to 3 a segment) and the bearings' 4
        self.log = new_log(12 * len(self.seg) + 4 * len(self.bearings) + 64, len(self.nodes))
        self._system = mbs.systemData
        # the kernel's arguments around (q, qt) and t, bound once: a call's 24 attribute reads cost ~1 us
        self._head = (
            self.ref,
            self.idx,
            self.out,
            self.seg,
            self.bend_offsets,
            self.chain,
            self.sphere,
            self.circles,
            self.lines,
            self.n_groups,
            self.v_reg,
            self.weight_n,
            self.seg_loads,
            self.power,
            self.bearings,
            self.branches,
            self.memory,
            self.clock,
        )
        self._tail = (*self.tooth_arrays, *self.log)

    def forces(self, q: np.ndarray, qt: np.ndarray, t: float = 0.0) -> np.ndarray:
        """Generalized forces (3 per element node) at the system state ``q``, ``qt`` at time ``t`` (s: the
        hysteretic joints' memory advances when it moves on). The element's arrays are bound at ``bind``:
        change them in place, never rebind them."""
        _track_forces(q, qt, *self._head, t, *self._tail)
        self.calls += 1
        return self.out

    def take_power(self) -> tuple[np.ndarray, int]:
        """The absorbed power per slot (W) summed over the force calls since the last take (the array itself:
        the reader zeroes it), and the number of those calls."""
        calls, self.calls = self.calls, 0
        return self.power, calls

    def user_function(self, mbs: Any, t: float, item: int, q: Any, q_t: Any) -> list[float]:
        """Exudyn's force user function. The system vectors hold the stage state being evaluated (checked for
        VelocityVerlet and RK44 against the ``q``, ``q_t`` arguments), and reading them as views is cheaper
        than converting the argument lists.

        The views are taken at the first call and kept: Exudyn allocates the state vectors at ``Assemble`` and
        a solve writes into them in place (one buffer per run, checked for both integrators). A call earlier
        than the last one (a new solve) takes them afresh."""
        views = self._views
        if views is None or t < self._last_t:
            sd = self._system
            views = self._views = (sd.GetODE2Coordinates(copy=False), sd.GetODE2Coordinates_t(copy=False))
        self._last_t = t
        _track_forces(views[0], views[1], *self._head, t, *self._tail)  # (``forces`` inlined: a frame less)
        self.calls += 1
        forces: list[float] = self.out.tolist()
        return forces


class _Nodes:
    """The element's node list, from Exudyn nodes or rigid markers (body frame = node frame)."""

    def __init__(self, mbs: Any) -> None:
        self.mbs = mbs
        self.numbers: list[int] = []

    def index(self, node: Any) -> int:
        if int(node) not in self.numbers:
            self.numbers.append(int(node))
        return self.numbers.index(int(node))

    def of_marker(self, marker: Any) -> tuple[int, np.ndarray]:
        """(element node or -1 for the ground, 3x3 planar transform marker frame -> node frame)."""
        m = self.mbs.GetMarker(marker)
        if m["markerType"] != "BodyRigid":
            raise ValueError(f"track element: unsupported marker type {m['markerType']}")
        body = self.mbs.GetObject(m["bodyNumber"])
        ht = np.asarray(m["localHT"], dtype=float)
        transform = np.array([[ht[0, 0], ht[0, 1], ht[0, 3]], [ht[1, 0], ht[1, 1], ht[1, 3]], [0.0, 0.0, 1.0]])
        if body["objectType"] == "Ground":
            return -1, transform
        if body["objectType"] != "RigidBody2D" or np.any(np.asarray(body["centerOfMass"]) != 0.0):
            raise ValueError("track element: holders must be 2D rigid bodies with the node at the centre of mass")
        return self.index(body["nodeNumber"]), transform


def _circle(
    nodes: _Nodes,
    marker: Any,
    radius: float,
    contact: ContactParams,
    slot: int,
    local: tuple[float, float] = (0.0, 0.0),
) -> list[float]:
    node, tf = nodes.of_marker(marker)
    x, y, _ = tf @ np.array([local[0], local[1], 1.0])
    lin = ct.linear_contact(contact)
    return [node, x, y, radius, lin.stiffness_n_per_m, lin.damping_ns_per_m, contact.mu_dynamic, slot]


def _polyline_rows(
    nodes: _Nodes, marker: Any, points: list[tuple[float, float]], contact: ContactParams, group: int, slot: int
) -> list[list[float]]:
    node, tf = nodes.of_marker(marker)
    local = [tf @ np.array([x, y, 1.0]) for x, y in points]
    lin = ct.linear_contact(contact)
    k, d, mu = lin.stiffness_n_per_m, lin.damping_ns_per_m, contact.mu_dynamic
    return [[node, a[0], a[1], b[0], b[1], k, d, mu, group, slot] for a, b in zip(local, local[1:], strict=False)]


def _bearing_rows(nodes: _Nodes, bearings: tuple[BearingLoss, ...], slots: PowerSlots) -> np.ndarray:
    rows = []
    for b in bearings:
        node, _ = nodes.of_marker(b.marker)
        anchor, tf = nodes.of_marker(b.anchor)
        ex, ey, _ = tf @ np.array([b.axis[0], b.axis[1], 0.0])  # the axis in the anchor node's frame
        slot = slots.pair(b.name, b.kind, "bearing_friction")
        rows.append(
            [
                node,
                anchor,
                b.damping_along_ns_per_m,
                b.damping_across_ns_per_m,
                ex,
                ey,
                b.friction_torque_nm,
                b.friction_zone_rad_s,
                slot,
            ]
        )
    return np.array(rows, dtype=float).reshape(-1, 9)


def _teeth(nodes: _Nodes, marker: Any, rig: Type1Rig, phase_rad: float, slots: PowerSlots) -> Teeth | None:
    """The tooth profile's kernel input (tooth 0 at ``phase_rad``), or None for knob teeth."""
    if rig.sprocket.tooth is None:
        return None
    node, tf = nodes.of_marker(marker)
    mesh = sprocket_geometry.tooth_mesh(rig, phase_rad)
    corners = mesh.teeth.reshape(-1, 2) @ tf[:2, :2].T + tf[:2, 2]  # the marker frame -> the node frame
    polygons = np.ascontiguousarray(corners.reshape(mesh.teeth.shape))
    return Teeth(node=node, slot=slots.pair("sprocket_teeth"), polygons=polygons, edge=mesh.edge, law=mesh.law)


@dataclass(frozen=True)
class Holders:
    """Rigid markers the track touches: ``sprocket`` and ``wheels`` at their centres, ``rail`` the frame in
    which the rail polylines minus ``rail_origin`` are fixed (a ground marker for type 1)."""

    sprocket: Any
    wheels: dict[str, Any]
    rail: Any
    rail_origin: tuple[float, float] = (0.0, 0.0)


def add_track_element(
    mbs: Any,
    rig: Type1Rig,
    wrap: TrackWrap,
    segment_nodes: list[Any],
    holders: Holders,
    phase_rad: float,
    chain: CompiledChain | None,
    bearings: tuple[BearingLoss, ...] = (),
) -> TrackElement:
    """Add the element (call ``element.bind(mbs)`` after ``mbs.Assemble()``). ``chain`` from
    ``chain.compiled_chain_params``, or None when the joints are separate Exudyn connectors (linear/polynomial laws);
    ``bearings``: the holders' bearings for the loss budget (their forces are Exudyn connectors)."""
    nodes, slots = _Nodes(mbs), PowerSlots()
    seg = np.array([nodes.index(n) for n in segment_nodes], dtype=np.int64)
    r_j, half = joint_radius_m(rig), 0.5 * rig.track.pitch_m
    circles = [_circle(nodes, holders.wheels[w.name], w.radius_m, w.contact, slots.pair(w.name)) for w in rig.wheels]
    s = rig.sprocket
    circles.append(_circle(nodes, holders.sprocket, s.pitch_radius_m - r_j, s.contact, slots.pair("sprocket")))
    n_free = len(circles)  # wheels and rim: every joint; the teeth: the pitch joints only (Track.drive_every)
    teeth = _teeth(nodes, holders.sprocket, rig, phase_rad, slots)
    knob = s.knob_radius_m
    for i in range(s.teeth):
        a = phase_rad + 2 * math.pi * i / s.teeth
        tooth = (s.pitch_radius_m * math.cos(a), s.pitch_radius_m * math.sin(a))
        if knob is not None:  # knob teeth (the older model); a tooth profile is in ``teeth``
            circles.append(_circle(nodes, holders.sprocket, knob, s.contact, slots.pair("sprocket"), tooth))
    ox, oy = holders.rail_origin
    lines: list[list[float]] = []
    for group, polyline in enumerate((ct.rail_surface_polyline(wrap, r_j), ct.guide_polyline(rig, r_j))):
        shifted = [(x - ox, y - oy) for x, y in polyline]
        lines += _polyline_rows(nodes, holders.rail, shifted, rig.rail.contact, group, slots.pair("rail"))
    element = TrackElement(
        nodes=nodes.numbers,
        seg=seg,
        chain=np.zeros(0) if chain is None else np.concatenate(([half], chain.params)),
        branches=np.zeros((10, 0)) if chain is None else chain.branches,
        sphere=np.array([half, r_j, rig.track.drive_every, n_free]),
        circles=np.array(circles, dtype=float),
        lines=np.array(lines, dtype=float),
        n_groups=2,
        v_reg=rig.rail.contact.stiction_velocity_m_s,
        weight_n=rig.track.segment_mass_kg * rig.gravity_m_s2,
        bearings=_bearing_rows(nodes, bearings, slots),
        teeth=teeth,
        power_names=slots.names,
    )
    user_function: Any = element.user_function  # Exudyn's stub types the callback by its own protocol
    mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=element.nodes, forceUserFunction=user_function))
    return element


def _bend_offsets(angles: np.ndarray) -> np.ndarray:
    """Per joint: the reference kink (in (-pi, pi], the loop's 2 pi is not a kink) minus the reference
    relative angle, so that the bending spring is zero when neighbours are in line."""
    rel = np.roll(angles, -1) - angles
    offsets: np.ndarray = np.array([math.remainder(d, 2.0 * math.pi) for d in rel]) - rel
    return offsets
