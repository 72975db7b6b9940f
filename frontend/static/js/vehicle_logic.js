// Pure logic of the run page's "Vehicle" section (no DOM): tested with `node --test` (tests/frontend).
// Keys: the vehicle summary and series of docs/CONTRACTS.md ("Full vehicle"); their meaning: docs/vehicle.md.
import { thin, windowMean } from "./logic.js";

export const VEHICLE_KINDS = new Set(["type2", "type3"]);
export const MISSING = "—";

/** True for a full-vehicle run: its summary's kind, or (while it runs) poses that carry bodies. */
export function isVehicleRun(summary, sawBodies = false) {
  return VEHICLE_KINDS.has(summary?.kind) || !!sawBodies;
}

/** A number with `digits` decimals; "—" for null, undefined, NaN, infinities and non-numbers; no "-0". */
export function show(value, digits = 0) {
  if (typeof value !== "number" || !Number.isFinite(value)) return MISSING;
  const text = value.toFixed(digits);
  return /^-0(\.0*)?$/.test(text) ? text.slice(1) : text;
}

/** A fraction as a percentage (slip 0.123 -> "12.3"); "—" when missing. */
export function showPct(fraction, digits = 1) {
  return typeof fraction === "number" ? show(100 * fraction, digits) : MISSING;
}

function card(label, value, unit, note = "") {
  return { label, value, unit, note };
}

/** True when a belly-drag window mean is worth a card: missing (shown as "—") or at least 0.05 N. */
function bellyTouches(value) {
  return !(typeof value === "number" && Number.isFinite(value) && Math.abs(value) < 0.05);
}

/** Whether the window was steady (summary `window_steady`, docs/vehicle.md): a card with the figures. */
export function steadyCard(summary) {
  const s = summary || {};
  const limits = `limit ${show(s.steady_torque_limit_nm, 2)} Nm, ${show(s.steady_speed_limit_kmh, 2)} km/h`;
  const figures = `torque drift ${show(s.torque_drift_nm, 2)} / spread ${show(s.torque_subwindow_spread_nm, 2)} Nm, `
    + `speed drift ${show(s.speed_drift_kmh, 3)} km/h (${limits})`;
  if (s.window_steady === true) return card("Window", "steady", "", figures);
  if (s.window_steady === false) return card("Window", "NOT steady", "", s.steady_reason ? `${s.steady_reason} (${limits})` : figures);
  return card("Window", MISSING, "", "no steadiness check in this summary");
}

/** The summary cards of a vehicle run: [{label, value, unit, note}], snow-only cards on type 3. */
export function vehicleCards(summary) {
  const s = summary || {};
  const towing = s.towing_force_n;
  const cards = [
    steadyCard(s),
    card("Motion resistance", show(s.motion_resistance_n), "N", "sprocket torque / r − towing force"),
    card("Drawbar pull", show(s.drawbar_pull_n), "N", `towing force ${show(towing)} N`),
    card("Slip", showPct(s.slip), "%", `flat contact ${showPct(s.flat_slip)} %`),
    card("Track speed", show(s.track_speed_kmh, 1), "km/h", `vehicle ${show(s.mean_speed_kmh, 1)} km/h`),
    card("Pitch", show(s.pitch_deg, 2), "deg", `at start ${show(s.start_pitch_deg, 2)} deg`),
    card("Front travel", show(s.front_travel_mm, 1), "mm",
      `springs f ${show(s.f_spring_compression_mm, 1)} / r ${show(s.r_spring_compression_mm, 1)} mm`),
    card("Track load", show(s.ground_normal_n), "N", `front ${show(s.front_normal_n)} N`),
    card("Aero drag", show(s.aero_drag_n, 1), "N", "½ ρ Cd A v² on the chassis"),
  ];
  if (s.kind === "type3") {
    cards.push(card("Max sinkage", show(s.max_sinkage_mm, 1), "mm", `contact ${show(s.contact_length_mm)} mm`));
    cards.push(card("Ski friction", show(s.ski_friction_n, 1), "N", `of ${show(s.front_resistance_n)} N ski drag`));
    if (bellyTouches(s.belly_drag_n)) {
      cards.push(card("Belly drag", show(s.belly_drag_n, 1), "N", `wetted ${show(s.belly_contact_mm)} mm`));
    }
  }
  return cards;
}

// The plots over time: series keys of the results CSV; `axis: 2` puts a series on the right-hand axis,
// `mean: true` adds its window mean over the evaluation window (the torque plot's convention).
export const VEHICLE_PLOTS = [
  { id: "attitude", title: "Pitch and front travel", yLabel: "pitch (deg)", y2Label: "front travel (mm)",
    series: [{ key: "pitch_deg", label: "pitch", mean: true }, { key: "front_travel_mm", label: "front travel", axis: 2, mean: true }] },
  { id: "vspeed", title: "Vehicle and track speed", yLabel: "km/h",
    series: [{ key: "vehicle_speed_kmh", label: "vehicle", mean: true }, { key: "track_speed_kmh", label: "track", mean: true }] },
  { id: "forces", title: "Ground forces", yLabel: "N",
    series: [{ key: "ground_normal_n", label: "track normal" }, { key: "ground_thrust_n", label: "thrust" },
      { key: "ground_resistance_n", label: "track resistance" }, { key: "front_normal_n", label: "front normal" }] },
  { id: "sinkage", title: "Sinkage and contact length", yLabel: "max sinkage (mm)", y2Label: "contact length (mm)",
    snowOnly: true,
    series: [{ key: "max_sinkage_mm", label: "max sinkage", mean: true }, { key: "contact_length_mm", label: "contact length", axis: 2, mean: true }] },
];

/** The plots a run of `kind` shows (the sinkage plot only on snow). */
export function vehiclePlots(kind) {
  return VEHICLE_PLOTS.filter((plot) => !plot.snowOnly || kind === "type3");
}

/** The lines of a plot: each series, then a window-mean line per `mean` series (`of`: the series' index). */
export function plotSeries(plot, [a, b]) {
  const lines = plot.series.map((spec, i) => ({ label: spec.label, axis: spec.axis || 1, of: i, mean: false }));
  const means = lines.filter((line) => plot.series[line.of].mean)
    .map((line) => ({ ...line, label: `${line.label}, mean ${a}–${b} s`, mean: true }));
  return [...lines, ...means];
}

/** uPlot data of a plot from the results columns: [time, series..., window means...], thinned. */
export function plotData(columns, plot, [a, b], maxPoints = 2500) {
  const time = columns.time_s || [];
  const raw = plot.series.map((spec) => columns[spec.key] || time.map(() => null));
  const [t, ...values] = thin([time, ...raw], maxPoints);
  const means = plot.series.flatMap((spec, i) => (spec.mean ? [windowMean(time, raw[i], [a, b])] : []))
    .map((m) => t.map((x) => (m != null && x >= a && x <= b ? m : null)));
  return [t, ...values, ...means];
}

/** True when a plot has at least one finite value to draw (a missing column draws nothing). */
export function hasValues(data) {
  return data.slice(1).some((col) => col.some((v) => typeof v === "number" && Number.isFinite(v)));
}
