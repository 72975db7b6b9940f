// node --test: the run page's "Vehicle" section logic (frontend/static/js/vehicle_logic.js).
import { test } from "node:test";
import assert from "node:assert/strict";
import {
  MISSING, isVehicleRun, show, showPct, steadyCard, vehicleCards, vehiclePlots, plotSeries, plotData, hasValues,
} from "../../frontend/static/js/vehicle_logic.js";

const SNOW = {
  kind: "type3", motion_resistance_n: 308.1, drawbar_pull_n: 110.13, towing_force_n: 100, slip: 0.1234,
  flat_slip: null, track_speed_kmh: 10.04, mean_speed_kmh: 8.8, pitch_deg: 0.0406, start_pitch_deg: -2.6,
  front_travel_mm: 112.46, f_spring_compression_mm: -7.06, r_spring_compression_mm: 3.4, ground_normal_n: 1517.9,
  front_normal_n: 1839.4, max_sinkage_mm: 149.0, contact_length_mm: 1371.6, belly_drag_n: 0, belly_contact_mm: 0,
};

const byLabel = (cards) => Object.fromEntries(cards.map((c) => [c.label, c]));

test("only type 2 / type 3 summaries (or poses with bodies) are vehicle runs", () => {
  assert.equal(isVehicleRun({ kind: "type2" }), true);
  assert.equal(isVehicleRun({ kind: "type3" }), true);
  assert.equal(isVehicleRun({ mean_torque_nm: 40 }), false);
  assert.equal(isVehicleRun(null), false);
  assert.equal(isVehicleRun(null, true), true);
});

test("missing, null and NaN values read as a dash, never NaN or -0", () => {
  for (const v of [null, undefined, NaN, Infinity, "12"]) assert.equal(show(v, 1), MISSING);
  assert.equal(show(-0.001, 1), "0.0");
  assert.equal(show(-0.4), "0");
  assert.equal(show(-1.26, 1), "-1.3");
  assert.equal(show(353.4), "353");
  assert.equal(showPct(0.1234), "12.3");
  assert.equal(showPct(-0.001), "-0.1");
  assert.equal(showPct(null), MISSING);
  assert.equal(showPct(NaN), MISSING);
});

test("the cards carry units, the towing force with the drawbar pull and slip in percent", () => {
  const cards = byLabel(vehicleCards(SNOW));
  assert.deepEqual([cards["Motion resistance"].value, cards["Motion resistance"].unit], ["308", "N"]);
  assert.equal(cards["Drawbar pull"].value, "110");
  assert.match(cards["Drawbar pull"].note, /towing force 100 N/);
  assert.deepEqual([cards.Slip.value, cards.Slip.unit], ["12.3", "%"]);
  assert.match(cards.Slip.note, /—/); // flat slip missing
  assert.deepEqual([cards.Pitch.value, cards.Pitch.unit], ["0.04", "deg"]);
  assert.deepEqual([cards["Front travel"].value, cards["Front travel"].unit], ["112.5", "mm"]);
  assert.deepEqual([cards["Max sinkage"].value, cards["Max sinkage"].unit], ["149.0", "mm"]);
  assert.equal(cards["Belly drag"], undefined); // exactly zero on snow: no card
  for (const c of vehicleCards(SNOW)) assert.doesNotMatch(`${c.value} ${c.note}`, /NaN|undefined|null/);
});

test("snow-only cards: sinkage on type 3, belly drag when non-zero; road runs have neither", () => {
  const ploughing = byLabel(vehicleCards({ ...SNOW, belly_drag_n: 2012.4, belly_contact_mm: 680 }));
  assert.deepEqual([ploughing["Belly drag"].value, ploughing["Belly drag"].unit], ["2012.4", "N"]);
  const road = byLabel(vehicleCards({ ...SNOW, kind: "type2", belly_drag_n: 5 }));
  assert.equal(road["Max sinkage"], undefined);
  assert.equal(road["Belly drag"], undefined);
  const empty = vehicleCards({ kind: "type3" });
  assert.ok(empty.every((c) => c.value === MISSING), JSON.stringify(empty));
  assert.ok(byLabel(empty)["Belly drag"], "a missing belly drag on snow shows as a dash");
});

test("the sinkage plot is drawn on snow only", () => {
  assert.deepEqual(vehiclePlots("type2").map((p) => p.id), ["attitude", "vspeed", "forces"]);
  assert.deepEqual(vehiclePlots("type3").map((p) => p.id), ["attitude", "vspeed", "forces", "sinkage"]);
});

test("plot data: the series by key, then window means inside the window only", () => {
  const plot = vehiclePlots("type3").find((p) => p.id === "attitude");
  const columns = { time_s: [0, 1, 2, 3], pitch_deg: [1, 2, 4, null], front_travel_mm: [10, 20, 30, 40] };
  const data = plotData(columns, plot, [1, 3]);
  assert.equal(data.length, 1 + 2 + 2);
  assert.deepEqual(data[1], [1, 2, 4, null]);
  assert.deepEqual(data[3], [null, 3, 3, 3]); // pitch mean over 1..3 s skips the gap
  assert.deepEqual(data[4], [null, 30, 30, 30]);
  const lines = plotSeries(plot, [1, 3]);
  assert.deepEqual(lines.map((l) => [l.axis, l.of, l.mean]), [[1, 0, false], [2, 1, false], [1, 0, true], [2, 1, true]]);
  assert.equal(lines[2].label, "pitch, mean 1–3 s");
});

test("a missing column plots as gaps and an all-empty plot has no values", () => {
  const plot = vehiclePlots("type2").find((p) => p.id === "forces");
  const data = plotData({ time_s: [0, 1], ground_normal_n: [5, 6] }, plot, [0, 1]);
  assert.deepEqual(data[2], [null, null]);
  assert.equal(hasValues(data), true);
  assert.equal(hasValues(plotData({ time_s: [0, 1] }, plot, [0, 1])), false);
  const long = { time_s: Array.from({ length: 10000 }, (_, i) => i / 100) };
  long.ground_normal_n = long.time_s.map(() => 1);
  assert.equal(plotData(long, plot, [0, 1], 500)[0].length, 500);
});

test("the window card says whether the window was steady, with its drift and the limits", () => {
  const steady = steadyCard({ window_steady: true, torque_drift_nm: 0.04, torque_subwindow_spread_nm: 0.05,
    speed_drift_kmh: -0.008, steady_torque_limit_nm: 2.89, steady_speed_limit_kmh: 0.25 });
  assert.equal(steady.value, "steady");
  assert.match(steady.note, /drift 0\.04/);
  assert.match(steady.note, /limit 2\.89 Nm/);
  const drifting = steadyCard({ window_steady: false, steady_reason: "torque drift 3.34 Nm", steady_torque_limit_nm: 2.33 });
  assert.equal(drifting.value, "NOT steady");
  assert.match(drifting.note, /torque drift 3\.34 Nm/);
  assert.equal(steadyCard({}).value, MISSING);
  assert.equal(byLabel(vehicleCards({ ...SNOW, window_steady: false }))["Window"].value, "NOT steady");
  assert.ok(byLabel(vehicleCards(SNOW))["Ski friction"]);
  assert.ok(!byLabel(vehicleCards({ ...SNOW, kind: "type2" }))["Ski friction"]);
});
