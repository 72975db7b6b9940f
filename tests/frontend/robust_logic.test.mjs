// node --test: the layout of the study page's robust-comparison pictures (robust_logic.js, issue 17.5).
import { test } from "node:test";
import assert from "node:assert/strict";
import {
  bandSeries, headlineEntry, measuredPoint, scaleX, shortName, tornadoRows, whiskerRange, whiskerRows,
} from "../../frontend/static/js/robust_logic.js";

const CHANGES = [
  { variant: "big", speed_kmh: 25, median_change_pct: -9.1, p05_change_pct: -9.5, p95_change_pct: -8.0, p_cheaper: 1,
    verdict: "cheaper", drivers: [{ parameter: "a.b.mu", rank_correlation: 0.2 }, { parameter: "x.y.mass_kg", rank_correlation: -0.9 }] },
  { variant: "same", speed_kmh: 25, median_change_pct: 0, p05_change_pct: 0, p95_change_pct: 0, p_cheaper: 0, verdict: "equal", drivers: [] },
  { variant: "late", speed_kmh: 50, median_change_pct: null, verdict: null, reason: "no pair yet" },
];

test("whisker rows skip unfinished changes and keep the band", () => {
  const rows = whiskerRows(CHANGES);
  assert.deepEqual(rows.map((r) => r.label), ["big @ 25 km/h", "same @ 25 km/h"]);
  assert.deepEqual([rows[0].p05, rows[0].median, rows[0].p95], [-9.5, -9.1, -8.0]);
});

test("the x range is symmetric about zero and holds every whisker", () => {
  const [lo, hi] = whiskerRange(whiskerRows(CHANGES));
  assert.equal(lo, -hi);
  assert.ok(hi >= 9.5);
  assert.deepEqual(whiskerRange([]), [-1.1, 1.1]);
  assert.equal(scaleX(0, [-10, 10], 100, 300), 200);
  assert.equal(scaleX(-10, [-10, 10], 100, 300), 100);
});

test("the tornado shows the largest non-equal change's drivers, strongest first", () => {
  const entry = headlineEntry(CHANGES);
  assert.equal(entry.variant, "big");
  assert.deepEqual(tornadoRows(entry), [{ label: "y mass_kg", value: -0.9 }, { label: "b mu", value: 0.2 }]);
  assert.equal(headlineEntry([CHANGES[1]]), null);
  assert.equal(shortName("materials.steel-clip-on-uhmwpe.mu_dynamic"), "steel-clip-on-uhmwpe mu_dynamic");
});

test("the band series merges the measured speed and puts the measurement only there", () => {
  const speeds = [{ speed_kmh: 50, p05_torque_nm: 13.5, median_torque_nm: 14.7, p95_torque_nm: 15.6 },
    { speed_kmh: 10, p05_torque_nm: 9.5, median_torque_nm: 9.9, p95_torque_nm: 10.5 }];
  assert.deepEqual(bandSeries(speeds, { speed_kmh: 25, torque_nm: 12.673 }),
    [[10, 25, 50], [9.5, null, 13.5], [9.9, null, 14.7], [10.5, null, 15.6], [null, 12.673, null]]);
  assert.deepEqual(bandSeries(speeds, null)[4], [null, null]);
});

test("a stored measurement joins the calibration point; at a shared speed the later point is drawn", () => {
  const speeds = [{ speed_kmh: 25, p05_torque_nm: 12.5, median_torque_nm: 12.6, p95_torque_nm: 12.7 }];
  const series = bandSeries(speeds, [{ speed_kmh: 25, torque_nm: 12.673 }, { speed_kmh: 40.5, torque_nm: 14.2 }]);
  assert.deepEqual(series, [[25, 40.5], [12.5, null], [12.6, null], [12.7, null], [12.673, 14.2]]);
  assert.deepEqual(bandSeries(speeds, [{ speed_kmh: 25, torque_nm: 1 }, { speed_kmh: 25, torque_nm: 2 }])[4], [2]);
});

test("a measurement's point is the mean speed and torque of its series", () => {
  const point = measuredPoint({ time_s: [0, 1, 2, 3], speed_kmh: [24, 25, 26, 25], sprocket_torque_nm: [12, 13, 14, 13] });
  assert.deepEqual(point, { speed_kmh: 25, torque_nm: 13, n: 4 });
  assert.equal(measuredPoint({ speed_kmh: [1, 2], sprocket_torque_nm: [1] }), null);
  assert.equal(measuredPoint(null), null);
});
