"""One browser client's view: its own scene and panel, showing an assembly or a run (never another user's).

A session owns two threads while it shows a run: the event reader (job events -> :class:`RunRecord`) and the
ticker (playback clock -> segment poses and plots). Both stop when the client disconnects.
"""

from __future__ import annotations

import threading
import time
from typing import Any, Literal

import viser

from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.vehicle_rig import VehicleRig
from telasto.viewer.design_panel import DesignPanel
from telasto.viewer.hardpoints import ArmLink, arm_links, find_hardpoints_mm
from telasto.viewer.run_panel import RunPanel
from telasto.viewer.runs import RunRecord
from telasto.viewer.scene import AssemblyScene
from telasto.viewer.selection import Selection
from telasto.viewer.source import ApiSource, SourceError
from telasto.viewer.vehicle.ground import is_road, travel_m
from telasto.viewer.vehicle.scene import CAMERA_LOOK_AT, CAMERA_POSITION, VehicleScene
from telasto.viewer.wrap import wrap_for_view

TICK_S = 1.0 / 30.0
RECONNECT_S = 1.0


class ClientSession:
    """The per-client state: scene, GUI and the background threads of a shown run."""

    def __init__(self, client: viser.ClientHandle, source: ApiSource) -> None:
        self.client = client
        self.source = source
        self.scene = AssemblyScene(client.scene, client.atomic)
        self.vehicle_scene = VehicleScene(client.scene, client.atomic)  # a type-2/-3 run
        self._vehicle: VehicleRig | None = None
        self._follow: viser.GuiCheckboxHandle | None = None
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._record: RunRecord | None = None
        self._version = 0
        self._rig: Type1Rig | None = None
        self._arms: list[ArmLink] = []
        self._threads: list[threading.Thread] = []
        self._header = client.gui.add_markdown("**telasto** · choose a run or an assembly")
        self._show_track = client.gui.add_checkbox("Show track", initial_value=True, hint="hide the belt")
        self._show_track.on_update(lambda _: self._set_track_visible(bool(self._show_track.value)))
        self._tabs: viser.GuiTabGroupHandle | None = None  # created with the first tab (empty groups show)
        self._run_panel: RunPanel | None = None
        self._design: DesignPanel | None = None

    # --- what to show -------------------------------------------------------------------------------------
    def open(self, selection: Selection) -> None:
        """Show what the client's URL asked for; report problems in the panel instead of raising."""
        try:
            if selection.kind == "job":
                self.open_job(selection.name)
            elif selection.kind == "assembly":
                self.open_assembly(selection.name, selection.revision, selection.project)
            else:
                self._header.content = "**telasto** · choose what to show"
                self._add_chooser()
        except SourceError as exc:
            self._show_error(str(exc))

    def _add_chooser(self) -> None:
        """Without a selection in the URL: pick an assembly or a recent run from dropdowns."""
        assemblies = tuple(self.source.names("assemblies")) or ("–",)
        jobs = self.source.recent_jobs()
        runs = tuple(f"{j['id']} · {j['assembly']} · {j['state']}" for j in jobs) or ("–",)
        with self.client.gui.add_folder("Open"):
            assembly = self.client.gui.add_dropdown("Assembly", assemblies)
            show = self.client.gui.add_button("Show assembly", icon=viser.Icon.BOX)
            run = self.client.gui.add_dropdown("Run", runs)
            play = self.client.gui.add_button("Show run", icon=viser.Icon.PLAYER_PLAY)
        show.on_click(lambda _: self.open(Selection("assembly", str(assembly.value))))
        play.on_click(lambda _: self.open(Selection("job", str(run.value).split(" · ", 1)[0])))

    def open_assembly(self, name: str, revision: int | None, project: str | None = None) -> None:
        self.source.project = project  # the design panel reads, saves and runs in the same project
        try:
            rig = self.source.rig(name, revision)
        except SourceError as exc:
            if "type2" not in str(exc) and "type3" not in str(exc):
                raise
            self._open_vehicle_assembly(name, revision)
            return
        self._header.content = f"**{name}**" + (f" · revision {revision}" if revision else " · latest")
        self.show_rig(rig, self._arms_of(name, revision))
        if self._design is None:
            with self._tab_group().add_tab("Design", viser.Icon.ADJUSTMENTS):
                self._design = DesignPanel(self.client.gui, self, name)
        self._design.load(revision)

    def _open_vehicle_assembly(self, name: str, revision: int | None) -> None:
        """A type-2/-3 assembly: the sled drawn at its placed start pose on its ground (no design panel: its
        preview redraws type-1 rigs; the library page edits the vehicle's subsystems)."""
        self._header.content = (
            f"**{name}**" + (f" · revision {revision}" if revision else " · latest") + " · full vehicle, start pose"
        )
        self.show_vehicle(self.source.vehicle_rig(name, revision), 0.0)

    def open_job(self, job_id: str) -> None:
        job = self.source.job(job_id)
        record = RunRecord(job_id=str(job["id"]))
        record.apply_job(job)
        project = self.source.project_name(job.get("project_id"))  # the job's names resolve in its project
        rig = self._job_rig(job, project)
        self._header.content = f"**Run {job['id']}** · {job['assembly']} rev {job.get('revision', '?')}"
        if isinstance(rig, VehicleRig):
            self.show_vehicle(rig, travel_m(job.get("settings") or {}))
            pitch_radius = rig.track_system.sprocket.pitch_radius_m
        else:
            self.show_rig(rig, self._arms_of(str(job["assembly"]), job.get("revision"), project))
            pitch_radius = rig.sprocket.pitch_radius_m
        if self._run_panel is None:
            with self._tab_group().add_tab("Run", viser.Icon.PLAYER_PLAY):
                self._run_panel = RunPanel(self.client.gui, self._show_frame)
        self._run_panel.start_run(pitch_radius)
        with self._lock:
            self._record = record
            self._version += 1
        self._start(self._read_events, record)
        if not self._threads or not any(t.name.endswith("ticker") and t.is_alive() for t in self._threads):
            self._start(self._tick_forever)

    @property
    def header(self) -> str:
        """The panel's headline: what is shown, or why nothing is."""
        return str(self._header.content)

    @property
    def rig(self) -> Type1Rig | None:
        return self._rig

    @property
    def arms(self) -> list[ArmLink]:
        return self._arms

    def _tab_group(self) -> viser.GuiTabGroupHandle:
        if self._tabs is None:
            self._tabs = self.client.gui.add_tab_group()
        return self._tabs

    def _job_rig(self, job: dict[str, Any], project: str | None) -> Type1Rig | VehicleRig:
        """The rig the job runs (stored with it); the assembly's type-1 rig from an API without that route."""
        try:
            return self.source.job_rig(str(job["id"]))
        except SourceError:
            return self.source.rig(str(job["assembly"]), job.get("revision"), project)

    def show_vehicle(self, rig: VehicleRig, travel: float) -> bool:
        """Draw a full vehicle at its start pose on its ground; False (and a notice) when it cannot be placed."""
        from telasto.sim.vehicle.placement import VehicleStartError
        from telasto.sim.wrapper import WrapError, wrap_track

        self.scene.clear()
        self._rig, self._vehicle = None, rig
        try:
            self.vehicle_scene.show(rig, wrap_track(rig.track_system), travel)
        except (WrapError, VehicleStartError) as exc:
            self._notify("Cannot draw the vehicle", str(exc), "red")
            return False
        self.client.camera.position = CAMERA_POSITION
        self.client.camera.look_at = CAMERA_LOOK_AT
        if self._follow is None:
            self._follow = self.client.gui.add_checkbox(
                "Follow vehicle", initial_value=True, hint="keep the sled in view: the ground moves past"
            )
            self._follow.on_update(lambda _: self._set_follow(bool(self._follow and self._follow.value)))
        return True

    def _set_track_visible(self, visible: bool) -> None:
        self.scene.set_track_visible(visible)
        self.vehicle_scene.set_track_visible(visible)

    def _set_follow(self, follow: bool) -> None:
        self.vehicle_scene.follow = follow
        record = self._record
        if record is not None and record.frames and self._run_panel is not None:
            self._show_frame(record.frame_index_at(self._run_panel.clock.time_s))

    def show_rig(self, rig: Type1Rig, arms: list[ArmLink] | None = None) -> bool:
        """Draw ``rig`` with its wrapped track; False (and a notice) when the track does not wrap."""
        outcome = wrap_for_view(rig)
        if self._vehicle is not None:
            self.vehicle_scene.clear()
            self._vehicle = None
        self._rig = rig
        if arms is not None:
            self._arms = arms
        self.scene.show(rig, outcome.poses, self._arms)
        if outcome.poses is None:
            self._notify("Track not wrapped", outcome.message, "red")
            return False
        return True

    def _arms_of(self, assembly: str, revision: int | None, project: str | None = None) -> list[ArmLink]:
        """Arm links from the hardpoints of the assembly's rear-suspension subsystem and its template."""
        try:
            spec = self.source.item("assemblies", assembly, revision, project)["spec"]
            specs: list[Any] = []
            for ref in (spec.get("subsystems") or {}).values():
                name = ref["name"] if isinstance(ref, dict) else str(ref)
                subsystem = self.source.item("subsystems", name, project=project)["spec"]
                if subsystem.get("template") == "rear_suspension":
                    based_on = self.source.item("templates", subsystem["based_on"], project=project)["spec"]
                    specs += [based_on, subsystem]
        except (SourceError, KeyError, TypeError):
            return []  # arms are decoration: the view works without them
        points: dict[str, tuple[float, float, float]] = {}
        for one in specs:  # subsystem overrides come after the template's defaults
            points.update(find_hardpoints_mm(one.get("hardpoints", {})))
        return arm_links(points)

    # --- threads -----------------------------------------------------------------------------------------
    def _start(self, target: Any, *args: Any) -> None:
        name = f"viewer-{self.client.client_id}-{'ticker' if target == self._tick_forever else 'events'}"
        thread = threading.Thread(target=target, args=args, name=name, daemon=True)
        self._threads.append(thread)
        thread.start()

    def _read_events(self, record: RunRecord) -> None:
        """Fold the job's events into ``record`` until the run is over (reconnecting after breaks)."""
        while not self._stop.is_set() and self._record is record:
            try:
                for event in self.source.events(record.job_id, after=record.last_seq):
                    with self._lock:
                        record.apply_event(event)
                        self._version += 1
                    if self._stop.is_set() or self._record is not record:
                        return
                if record.finished:
                    return
                record.apply_job(self.source.job(record.job_id))  # the stream ended: is the job over?
                if record.finished:
                    return
            except SourceError as exc:
                self._header.content = f"**Run {record.job_id}** · {exc}; retrying…"
            self._stop.wait(RECONNECT_S)

    def _tick_forever(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(TICK_S):
            now = time.monotonic()
            with self._lock:
                record, version = self._record, self._version
            if record is not None and self._run_panel is not None:
                self._run_panel.tick(record, version, now - last)
            last = now

    def _show_frame(self, index: int) -> None:
        record = self._record
        if record is None or index >= len(record.frames):
            return
        frame = record.frames[index]
        if self._vehicle is not None:
            self.vehicle_scene.move(frame, record.bodies_at(index))
            if not is_road(self._vehicle):
                last = index == len(record.frames) - 1 and record.finished
                self.vehicle_scene.update_rut(record.frames, index, force=last)
            return
        if self._rig is not None:
            pitch_radius = self._rig.sprocket.pitch_radius_m
            self.scene.turn_sprocket(record.sprocket_angle_at(record.pose_times_s[index], pitch_radius))
        if len(frame) != self.scene.segment_count and self._rig is not None:
            # The simulated track has a different segment count than the preview wrap: redraw with it.
            self.scene.show(self._rig, frame, self._arms)
        else:
            self.scene.move_track(frame)

    # --- messages ----------------------------------------------------------------------------------------
    def _notify(self, title: str, body: str, color: Literal["blue", "red"] = "blue") -> None:
        self.client.add_notification(title, body, auto_close_seconds=8.0, color=color)

    def _show_error(self, message: str) -> None:
        self._header.content = f"**telasto** · ⚠ {message}"
        self._notify("Cannot show this view", message, "red")

    def close(self) -> None:
        """Stop the threads (called when the client disconnects)."""
        self._stop.set()
        for thread in self._threads:
            if thread is not threading.current_thread():
                thread.join(timeout=2.0)
        self._threads.clear()
