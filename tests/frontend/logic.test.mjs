// node --test: the pure logic of the workbench pages (frontend/static/js/logic.js).
import { test } from "node:test";
import assert from "node:assert/strict";
import {
  applyEvent, newRecord, parseCsv, windowMean, thin, torqueSpeedCurves, overlayOverTime, describeChanges, parseIds, jobBody,
} from "../../frontend/static/js/logic.js";

test("events fold into a record once, in order", () => {
  const record = newRecord();
  const samples = { seq: 2, kind: "samples", data: { time_s: [0, 0.1], sprocket_torque_nm: [5, 6] } };
  assert.equal(applyEvent(record, samples), true);
  assert.equal(applyEvent(record, samples), false);
  assert.deepEqual(record.series.time_s, [0, 0.1]);
  assert.deepEqual(record.series.track_speed_kmh, [null, null]);
  applyEvent(record, { seq: 3, kind: "progress", data: { fraction: 0.4 } });
  assert.equal(record.progress, 0.4);
  applyEvent(record, { seq: 4, kind: "state", data: { state: "succeeded", summary: { mean_torque_nm: 3 } } });
  assert.equal(record.state, "succeeded");
  assert.equal(record.summary.mean_torque_nm, 3);
});

test("csv parses into columns with gaps as null", () => {
  const cols = parseCsv("time_s,sprocket_torque_nm\n0,1.5\n0.1,\n0.2,x\n");
  assert.deepEqual(cols.time_s, [0, 0.1, 0.2]);
  assert.deepEqual(cols.sprocket_torque_nm, [1.5, null, null]);
  assert.deepEqual(parseCsv(""), {});
  assert.deepEqual(Object.keys(parseCsv('"time_s","x"\n1,2\n')), ["time_s", "x"]);
});

test("window mean uses only the window and finite values", () => {
  assert.equal(windowMean([0, 1, 2, 3], [10, 20, null, 40], [1, 3]), 30);
  assert.equal(windowMean([0, 1], [1, 2], [5, 6]), null);
});

test("thin keeps first and last and bounds the length", () => {
  const t = Array.from({ length: 1001 }, (_, i) => i);
  const [a, b] = thin([t, t.map((x) => 2 * x)], 11);
  assert.equal(a.length, 11);
  assert.equal(a[0], 0);
  assert.equal(a.at(-1), 1000);
  assert.deepEqual(b, a.map((x) => 2 * x));
});

test("torque-speed curves share one speed axis and leave out the start-up", () => {
  const runA = { time_s: [0, 3, 4, 5], track_speed_kmh: [0, 10.2, 9.8, 20], sprocket_torque_nm: [99, 10, 12, 30] };
  const runB = { time_s: [3, 4], track_speed_kmh: [20.1, 30], sprocket_torque_nm: [31, 50] };
  const [speeds, a, b] = torqueSpeedCurves([runA, runB], 1, 2);
  assert.deepEqual(speeds, [10, 20, 30]);
  assert.deepEqual(a, [11, 30, null]);
  assert.deepEqual(b, [null, 31, 50]);
});

test("torque over time overlays runs on the union of their times", () => {
  const [t, a, b] = overlayOverTime([{ time_s: [0, 1], sprocket_torque_nm: [1, 2] }, { time_s: [1, 2], sprocket_torque_nm: [5, 6] }]);
  assert.deepEqual(t, [0, 1, 2]);
  assert.deepEqual(a, [1, 2, null]);
  assert.deepEqual(b, [null, 5, 6]);
});

test("diff changes render as short strings", () => {
  assert.deepEqual(describeChanges([{ path: "a.b", from: 1, to: { x: 2 } }, { path: "c", to: 3 }]),
    [{ path: "a.b", from: "1", to: '{"x":2}' }, { path: "c", from: "—", to: "3" }]);
});

test("ids and job bodies", () => {
  assert.deepEqual(parseIds(" 3, 5;5 7 "), ["3", "5", "7"]);
  assert.deepEqual(jobBody("sled", "25", "10", "6", "9").window_s, [6, 9]);
  assert.deepEqual(jobBody("sled", 25, 4, 6, 9).window_s, [2, 4]); // a short run averages its second half
});

test("a short run keeps its settled part in the torque-speed curve", () => {
  const run = { time_s: [0, 0.5, 0.9, 1.0], track_speed_kmh: [0, 5, 9.6, 10.4], sprocket_torque_nm: [50, 5, 8, 10] };
  const [speeds, curve] = torqueSpeedCurves([run], 1, 2);
  assert.deepEqual(speeds, [5, 10]);
  assert.deepEqual(curve, [5, 9]);
});
