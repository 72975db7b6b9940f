// node --test: the studies and validation logic of the workbench pages (logic.js).
import { test } from "node:test";
import assert from "node:assert/strict";
import {
  changeMark, describeVariant, errorBar, fmtPct, groupRows, measurementQuery, parseWindows, plural, sprocketTorque, studyPending, nameParts,
  stateCounts, studyActive, studyCurves, validationCurves, validationRows, specHeaders, specPath, refusalOf, checkSummary,
} from "../../frontend/static/js/logic.js";

test("a study polls while queued or running", () => {
  assert.equal(studyActive({ state: "queued" }), true);
  assert.equal(studyActive({ state: "running" }), true);
  assert.equal(studyActive({ state: "finished" }), false);
  assert.equal(studyActive({ state: "cancelled" }), false);
  assert.equal(studyActive(null), false);
});

test("state counts come in a fixed order without empty states", () => {
  assert.deepEqual(stateCounts({ counts: { succeeded: 3, queued: 1, running: 0, odd: 2 } }),
    [["queued", 1], ["succeeded", 3], ["odd", 2]]);
  assert.deepEqual(stateCounts({}), []);
});

test("percentages are signed and carry their uncertainty", () => {
  assert.equal(fmtPct(-10, 1.3453), "−10.0 % ± 1.3");
  assert.equal(fmtPct(2.345, null, 2), "+2.35 %"); // toFixed rounding of the float
  assert.equal(fmtPct(0, 0.5), "±0.0 % ± 0.5");
  assert.equal(fmtPct(null, 1), "–");
});

test("changes are marked baseline, not significant, less or more", () => {
  assert.equal(changeMark({ variant: "baseline", torque_change_pct: 0 }, "baseline"), "baseline");
  assert.equal(changeMark({ variant: "a", torque_change_pct: -0.2, significant: false }, "baseline"), "ns");
  assert.equal(changeMark({ variant: "a", torque_change_pct: -10, significant: true }, "baseline"), "less");
  assert.equal(changeMark({ variant: "a", torque_change_pct: 3, significant: true }, "baseline"), "more");
  assert.equal(changeMark({ variant: "a", torque_change_pct: 3, significant: null }, "baseline"), "unknown");
  assert.equal(changeMark({ variant: "a", torque_change_pct: null }, "baseline"), "none");
});

test("rows group by variant in the study's order, speeds sorted", () => {
  const rows = [{ variant: "b", speed_kmh: 25 }, { variant: "baseline", speed_kmh: 25 }, { variant: "b", speed_kmh: 10 },
    { variant: "x", speed_kmh: 10 }];
  const groups = groupRows(rows, ["baseline", "b", "unused"]);
  assert.deepEqual(groups.map((g) => g.variant), ["baseline", "b", "x"]);
  assert.deepEqual(groups[1].rows.map((r) => r.speed_kmh), [10, 25]);
});

test("study curves share one speed axis with gaps as null", () => {
  const curves = [{ variant: "baseline", speed_kmh: [10, 25], mean_torque_nm: [8.5, 12.8] },
    { variant: "b", speed_kmh: [25, 50], mean_torque_nm: [12, 14] }, { variant: "c", speed_kmh: [], mean_torque_nm: [] }];
  assert.deepEqual(studyCurves(curves), [[10, 25, 50], [8.5, 12.8, null], [null, 12, 14], [null, null, null]]);
  assert.deepEqual(studyCurves([]), [[]]);
});

test("variant changes read as address: value", () => {
  assert.deepEqual(describeVariant({ "sprocket.teeth": 9, "r.hardpoints.h": [1, 2, 3] }), ["sprocket.teeth: 9", "r.hardpoints.h: [1,2,3]"]);
  assert.deepEqual(describeVariant({}), []);
});

test("averaging windows parse from text and refuse nonsense", () => {
  assert.deepEqual(parseWindows(""), []);
  assert.deepEqual(parseWindows("4-10"), [[4, 10]]);
  assert.deepEqual(parseWindows("2 4; 6.5..9, [12 to 18]"), [[2, 4], [6.5, 9], [12, 18]]);
  assert.throws(() => parseWindows("5-3"), /window '5-3'/);
  assert.throws(() => parseWindows("abc"), /from < to/);
});

test("measurement queries carry the transmission only for an engine-side sensor", () => {
  const engine = new URLSearchParams(measurementQuery({ name: " run 1 ", sensorSide: "engine", gearRatio: "2.9", efficiency: "0.95" }));
  assert.equal(engine.get("name"), "run 1");
  assert.equal(engine.get("sensor_side"), "engine");
  assert.equal(engine.get("gear_ratio"), "2.9");
  assert.equal(engine.get("efficiency"), "0.95");
  const sprocket = new URLSearchParams(measurementQuery({ name: "", sensorSide: "sprocket", gearRatio: "2.9" }));
  assert.equal(sprocket.get("name"), "measurement");
  assert.equal(sprocket.has("gear_ratio"), false);
});

test("thesis eq. 23: 27 Nm * 2 * 0.95 = 51.3 Nm", () => {
  assert.ok(Math.abs(sprocketTorque(27, 2, 0.95) - 51.3) < 1e-9);
});

const RESULT = {
  measured: [{ mean_speed_kmh: 25, mean_torque_nm: 12.673 }, { mean_speed_kmh: 10, mean_torque_nm: 8 }],
  runs: [
    { job_id: 3, speed_kmh: 25, error_pct: 1.18, simulated_torque_nm: 12.8221 },
    { job_id: 1, speed_kmh: 10, error_pct: -5, simulated_torque_nm: 7.6 },
    { job_id: 2, speed_kmh: 25, error_pct: null, reason: "the run is failed" },
  ],
};

test("validation rows are the runs with an error, by speed", () => {
  assert.deepEqual(validationRows(RESULT).map((r) => r.job_id), [1, 3]);
  assert.deepEqual(validationRows({}), []);
});

test("measured vs simulated torque share one speed axis", () => {
  const { labels, data } = validationCurves(RESULT);
  assert.deepEqual(labels, ["measured", "simulated: run #1", "simulated: run #3"]);
  assert.deepEqual(data, [[10, 25], [8, 12.673], [7.6, null], [null, 12.8221]]);
  const study = validationCurves({ measured: [{ mean_speed_kmh: 25, mean_torque_nm: 12 }], runs: [
    { job_id: 5, variant: "baseline", speed_kmh: 25, error_pct: 1, simulated_torque_nm: 12.1 },
    { job_id: 6, variant: "big", speed_kmh: 25, error_pct: 2, simulated_torque_nm: 12.2 }] });
  assert.deepEqual(study.labels, ["measured", "simulated: baseline", "simulated: big"]);
  assert.deepEqual(study.data, [[25], [12], [12.1], [12.2]]);
});

test("error bars grow from the middle and are clipped to the scale", () => {
  assert.deepEqual(errorBar(5, 10), { left: 50, width: 25 });
  assert.deepEqual(errorBar(-5, 10), { left: 25, width: 25 });
  assert.deepEqual(errorBar(-50, 10), { left: 0, width: 50 });
});

test("counts read in the singular or plural", () => {
  assert.equal(plural(1, "speed"), "1 speed");
  assert.equal(plural(3, "variant"), "3 variants");
  assert.equal(plural(0, "run"), "0 runs");
});

test("a cancelled study keeps polling until its jobs have stopped", () => {
  assert.equal(studyPending({ state: "cancelled", counts: { running: 1, cancelled: 3 } }), true);
  assert.equal(studyPending({ state: "cancelled", counts: { cancelled: 4 } }), false);
  assert.equal(studyPending({ state: "queued", counts: {} }), true);
});

test("grid variant names break after their commas", () => {
  assert.deepEqual(nameParts("sprocket=9T,wheels=stock,rail=uhmwpe"), ["sprocket=9T,", "wheels=stock,", "rail=uhmwpe"]);
  assert.deepEqual(nameParts("baseline"), ["baseline"]);
});

test("a spec is sent as JSON when it looks like a JSON object, else as YAML", () => {
  assert.deepEqual(specHeaders('  {"name": "x"}'), { "Content-Type": "application/json" });
  assert.deepEqual(specHeaders("# comment\nname: x\n"), { "Content-Type": "application/yaml" });
  assert.deepEqual(specHeaders(""), { "Content-Type": "application/yaml" });
});

test("a confirmed spec POST carries ?confirm=true", () => {
  assert.equal(specPath("/api/studies", false), "/api/studies");
  assert.equal(specPath("/api/studies", true), "/api/studies?confirm=true");
  assert.equal(specPath("/api/studies?x=1", true), "/api/studies?x=1&confirm=true");
});

test("a refusal asks for confirmation only when the server says so", () => {
  const problem = (loc, msg, type = "invalid", ctx) => ({ loc, msg, type, ...(ctx ? { ctx } : {}) });
  assert.deepEqual(refusalOf(422, [problem([], "variant 'v': sprocket.spokes: no such parameter")]),
    { message: "variant 'v': sprocket.spokes: no such parameter", confirm: false, nJobs: null, maxJobs: null });
  assert.equal(refusalOf(422, [problem(["body", "speed_kmh"], "must be > 0"), problem(["q"], "too long")]).message,
    "speed_kmh: must be > 0; q: too long");
  assert.deepEqual(refusalOf(422, [problem(["confirm"], "600 jobs", "confirm_required", { n_jobs: 600, max_jobs: 500 })]),
    { message: "600 jobs", confirm: true, nJobs: 600, maxJobs: 500 });
  assert.equal(refusalOf(500, null, "").message, "HTTP 500");
  assert.equal(refusalOf(0, null, "cannot reach the server").message, "cannot reach the server");
});

test("a checked spec reads as variants x speeds = jobs", () => {
  const check = { n_variants: 8, speeds_kmh: [10, 25, 50], n_jobs: 24, base_assembly: "thesis-sled-type1",
    base_revision: 1, library_new: ["steel-clip-on-ptfe-uhmwpe"], confirm_required: false, max_jobs: 500 };
  assert.equal(checkSummary(check),
    "8 variants × 3 speeds (10, 25, 50 km/h) = 24 jobs on thesis-sled-type1 r1 · brings 1 new library spec");
  assert.match(checkSummary({ ...check, library_new: [], n_jobs: 600, confirm_required: true }), /more than the limit of 500/);
  assert.equal(checkSummary(null), "");
});
