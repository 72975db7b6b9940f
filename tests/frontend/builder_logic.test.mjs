// node --test: the study builder's pure logic (builder_logic.js): job count, time estimate, the study file.
import { test } from "node:test";
import assert from "node:assert/strict";
import {
  estimateSeconds, fmtDuration, jobCount, medianCost, parseNumbers, studyYaml, summaryLine, variantCount,
} from "../../frontend/static/js/builder_logic.js";

// The shipped example's grid (examples/studies/thesis-sled.yaml): 2 x 2 x 2 variants at 3 speeds.
const EXAMPLE = {
  name: "thesis-sled",
  description: "thesis-sled: sprockets x wheel sizes x rail materials at 10, 25 and 50 km/h",
  base: { assembly: "thesis-sled-type1" },
  speeds_kmh: [10, 25, 50],
  settings: { end_time_s: 6, window_s: [4, 6] },
  grid: [
    { axis: "sprocket", options: [{ name: "8T-92mm", changes: {} },
      { name: "9T-104mm", changes: { "sprocket.teeth": 9, "sprocket.pitch_radius_mm": 104.05 } }] },
    { axis: "wheels", options: [{ name: "stock", changes: {} }, { name: "big-rear",
      changes: { "rear_suspension.r_wheel_radius_mm": 95, "rear_suspension.armwheel_radius_mm": 75 } }] },
    { axis: "rail", options: [{ name: "uhmwpe", changes: {} },
      { name: "ptfe-uhmwpe", changes: { "rear_suspension.contacts.rails_track": "steel-clip-on-ptfe-uhmwpe" } }] },
  ],
};

test("the example's grid makes 8 variants and 24 jobs", () => {
  assert.equal(variantCount(EXAMPLE.grid), 8);
  assert.equal(jobCount(EXAMPLE), 24);
  assert.equal(variantCount([]), 1); // the base alone
  assert.equal(jobCount({ ...EXAMPLE, grid: [], speeds_kmh: [25] }), 1);
  assert.equal(jobCount({ ...EXAMPLE, speeds_kmh: [] }), 0);
});

test("speed lists read numbers and name what is not one", () => {
  assert.deepEqual(parseNumbers("10, 25 50"), { values: [10, 25, 50], bad: [] });
  assert.deepEqual(parseNumbers("10, fast"), { values: [10], bad: ["fast"] });
  assert.deepEqual(parseNumbers(""), { values: [], bad: [] });
});

test("the cost is the median wall time per simulated second of finished runs", () => {
  const job = (state, cost) => ({ state, summary: { wall_per_sim_s: cost } });
  assert.deepEqual(medianCost([job("succeeded", 3), job("succeeded", 1), job("failed", 100), job("succeeded", 2)]),
    { value: 2, n: 3 });
  assert.deepEqual(medianCost([job("succeeded", 1), job("succeeded", 4)]), { value: 2.5, n: 2 });
  assert.deepEqual(medianCost([{ state: "succeeded", summary: null }]), { value: null, n: 0 });
});

test("the estimate is jobs x simulated time x cost / workers", () => {
  assert.equal(estimateSeconds(24, 6, 5, 1), 720);
  assert.equal(estimateSeconds(24, 6, 5, 2), 360);
  assert.equal(estimateSeconds(24, 6, null), null);
  assert.equal(fmtDuration(42), "42 s");
  assert.equal(fmtDuration(720), "12.0 min");
  assert.equal(fmtDuration(7200), "2.0 h");
  assert.match(summaryLine(EXAMPLE, { value: 5, n: 7 }), /^8 variants × 3 speeds = 24 jobs · ≈ 12\.0 min .*last 7 finished/);
  // before a run finished here: the benchmark figure, named
  assert.equal(summaryLine(EXAMPLE, { value: null, n: 0 }), "8 variants × 3 speeds = 24 jobs · ≈ 1.7 min (24 × 6 s " +
    "simulated × 0.71 s wall per simulated s: the shipped study's benchmark (docs/studies.md, run 6); 1 worker)");
  assert.match(summaryLine({ ...EXAMPLE, settings: {} }, { value: 5, n: 7 }), /give the simulated time/);
});

test("the study file has the example's shape", () => {
  const text = studyYaml(EXAMPLE);
  assert.match(text, /^name: "thesis-sled"\n/);
  assert.match(text, /\nbase:\n  assembly: "thesis-sled-type1"\nspeeds_kmh: \[10, 25, 50\]\n/);
  assert.match(text, /\nsettings:\n  end_time_s: 6\n  window_s: \[4, 6\]\n/);
  assert.match(text, /  - axis: "sprocket"\n    options:\n      - name: "8T-92mm"\n      - name: "9T-104mm"\n/);
  assert.match(text, /        changes: \{sprocket\.teeth: 9, sprocket\.pitch_radius_mm: 104\.05\}\n/);
  assert.match(text, /changes: \{rear_suspension\.contacts\.rails_track: "steel-clip-on-ptfe-uhmwpe"\}\n$/);
  assert.doesNotMatch(studyYaml({ ...EXAMPLE, grid: [] }), /grid:/);
});
