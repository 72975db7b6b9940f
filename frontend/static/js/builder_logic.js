// The study builder's pure logic (no DOM): job count, time estimate, and the study file it writes.
// A builder model is the study file's own shape (studies/spec.py, examples/studies/thesis-sled.yaml):
// {name, description, base: {assembly, revision}, speeds_kmh: [..], settings: {end_time_s, window_s: [a, b]},
//  grid: [{axis, options: [{name, changes: {path: value}}]}]}; an option without changes is the base's own value.

/** Variants of a grid: the product of each axis's option count (no axis: the base alone). */
export function variantCount(grid) {
  return (grid || []).filter((axis) => axis.options.length > 0).reduce((n, axis) => n * axis.options.length, 1);
}

/** Jobs a study queues: every variant at every speed. */
export function jobCount(model) {
  return variantCount(model.grid) * (model.speeds_kmh || []).length;
}

/** "10, 25 50" -> {values: [10, 25, 50], bad: []}; anything not a finite number is listed in bad. */
export function parseNumbers(text) {
  const parts = String(text || "").split(/[\s,;]+/).filter(Boolean);
  const values = [], bad = [];
  for (const part of parts) {
    const value = Number(part);
    if (Number.isFinite(value)) values.push(value); else bad.push(part);
  }
  return { values, bad };
}

// Before this server has finished a run: the shipped study's benchmark (docs/studies.md "Benchmark", run 6:
// bench/bench_study.py, 24 x 6 s jobs on two workers, 2-core machine not shared): 0.71 wall s per simulated s.
export const BENCHMARK_COST = { value: 0.71, n: 0, source: "the shipped study's benchmark (docs/studies.md, run 6)" };

/** The median ``wall_per_sim_s`` of finished runs (wall seconds per simulated second, measured here). */
export function medianCost(jobs) {
  const costs = (jobs || [])
    .filter((job) => job && job.state === "succeeded" && job.summary && Number.isFinite(job.summary.wall_per_sim_s))
    .map((job) => job.summary.wall_per_sim_s)
    .sort((a, b) => a - b);
  if (!costs.length) return { value: null, n: 0 };
  const mid = Math.floor(costs.length / 2);
  return { value: costs.length % 2 ? costs[mid] : (costs[mid - 1] + costs[mid]) / 2, n: costs.length };
}

/** Wall seconds for ``nJobs`` runs of ``endTimeS`` simulated seconds at ``wallPerSimS``, on ``workers`` workers. */
export function estimateSeconds(nJobs, endTimeS, wallPerSimS, workers = 1) {
  if (!Number.isFinite(wallPerSimS) || !Number.isFinite(endTimeS) || workers < 1) return null;
  return (nJobs * endTimeS * wallPerSimS) / workers;
}

/** 42 -> "42 s", 750 -> "12.5 min", 7200 -> "2.0 h". */
export function fmtDuration(seconds) {
  if (seconds == null || !Number.isFinite(seconds)) return "–";
  if (seconds < 90) return `${Math.round(seconds)} s`;
  if (seconds < 5400) return `${(seconds / 60).toFixed(1)} min`;
  return `${(seconds / 3600).toFixed(1)} h`;
}

/** The builder's one line: "8 variants × 3 speeds = 24 jobs · ≈ 12.0 min (...)". */
export function summaryLine(model, cost, workers = 1) {
  const nVariants = variantCount(model.grid), nSpeeds = (model.speeds_kmh || []).length, nJobs = jobCount(model);
  const head = `${nVariants} variant${nVariants === 1 ? "" : "s"} × ${nSpeeds} speed${nSpeeds === 1 ? "" : "s"} = ` +
    `${nJobs} job${nJobs === 1 ? "" : "s"}`;
  const endTime = model.settings && model.settings.end_time_s;
  const used = cost && cost.value != null ? cost : BENCHMARK_COST;
  const seconds = estimateSeconds(nJobs, endTime, used.value, workers);
  if (seconds == null) return `${head} · give the simulated time to estimate how long it takes`;
  const source = used.n > 0 ? `the median of the last ${used.n} finished runs on this server` : used.source;
  return `${head} · ≈ ${fmtDuration(seconds)} (${nJobs} × ${endTime} s simulated × ${used.value.toFixed(2)} s wall ` +
    `per simulated s: ${source}; ${workers} worker${workers === 1 ? "" : "s"})`;
}

const PLAIN_KEY = /^[A-Za-z_][A-Za-z0-9_.-]*$/;

function scalar(value) {
  return typeof value === "number" || typeof value === "boolean" ? String(value) : JSON.stringify(String(value));
}

function key(name) {
  return PLAIN_KEY.test(name) ? name : JSON.stringify(name);
}

function flowMap(map) {
  return `{${Object.entries(map).map(([k, v]) => `${key(k)}: ${scalar(v)}`).join(", ")}}`;
}

/** The study file (YAML, the format of examples/studies/*.yaml) of a builder model. */
export function studyYaml(model) {
  const lines = [`name: ${scalar(model.name)}`];
  if (model.description) lines.push(`description: ${scalar(model.description)}`);
  lines.push("base:", `  assembly: ${scalar(model.base.assembly)}`);
  if (model.base.revision != null) lines.push(`  revision: ${model.base.revision}`);
  lines.push(`speeds_kmh: [${(model.speeds_kmh || []).join(", ")}]`);
  const settings = model.settings || {};
  if (settings.end_time_s != null || settings.window_s) {
    lines.push("settings:");
    if (settings.end_time_s != null) lines.push(`  end_time_s: ${settings.end_time_s}`);
    if (settings.window_s) lines.push(`  window_s: [${settings.window_s.join(", ")}]`);
  }
  const grid = (model.grid || []).filter((axis) => axis.options.length > 0);
  if (grid.length) lines.push("grid:");
  for (const axis of grid) {
    lines.push(`  - axis: ${scalar(axis.axis)}`, "    options:");
    for (const option of axis.options) {
      lines.push(`      - name: ${scalar(option.name)}`);
      if (Object.keys(option.changes || {}).length) lines.push(`        changes: ${flowMap(option.changes)}`);
    }
  }
  return `${lines.join("\n")}\n`;
}
