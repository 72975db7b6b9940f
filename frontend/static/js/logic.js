// Pure logic of the pages (no DOM): tested with `node --test` (tests/frontend).

export const FINAL_STATES = new Set(["succeeded", "failed", "diverged", "cancelled"]);
export const SERIES = ["time_s", "sprocket_torque_nm", "sprocket_speed_kmh", "track_speed_kmh"];

/** An empty run record that job events are folded into. */
export function newRecord() {
  const series = Object.fromEntries(SERIES.map((name) => [name, []]));
  return { lastSeq: 0, state: "queued", progress: 0, series, summary: null };
}

/** Fold one job event ({seq, kind, data}) into the record; returns false for a duplicate. */
export function applyEvent(record, event) {
  if (event.seq && event.seq <= record.lastSeq) return false;
  record.lastSeq = Math.max(record.lastSeq, event.seq || 0);
  const data = event.data || {};
  if (event.kind === "samples") {
    const n = (data.time_s || []).length;
    for (const name of SERIES) {
      const values = data[name] || [];
      for (let i = 0; i < n; i++) record.series[name].push(values.length === n ? values[i] : null);
    }
  } else if (event.kind === "state" || event.kind === "progress") {
    if (data.state) record.state = data.state;
    if (typeof data.progress === "number") record.progress = data.progress;
    else if (typeof data.fraction === "number") record.progress = data.fraction;
    if (data.summary) record.summary = data.summary;
  }
  return true;
}

/** Parse the results CSV (header row, numbers) into columns by header name. */
export function parseCsv(text) {
  const lines = text.trim().split(/\r?\n/).filter((line) => line && !line.startsWith("#"));
  if (!lines.length) return {};
  const header = lines[0].split(",").map((h) => h.trim().replace(/^"(.*)"$/, "$1"));
  const columns = Object.fromEntries(header.map((h) => [h, []]));
  for (const line of lines.slice(1)) {
    const cells = line.split(",");
    header.forEach((h, i) => {
      const v = Number(cells[i]);
      columns[h].push(cells[i] === undefined || cells[i] === "" || Number.isNaN(v) ? null : v);
    });
  }
  return columns;
}

/** Mean of values whose time lies in [a, b]; null when none. */
export function windowMean(times, values, [a, b]) {
  let sum = 0, n = 0;
  for (let i = 0; i < times.length; i++) {
    if (times[i] >= a && times[i] <= b && values[i] != null && Number.isFinite(values[i])) { sum += values[i]; n++; }
  }
  return n ? sum / n : null;
}

/** Evenly thin parallel columns to at most maxPoints rows (keeps first and last). */
export function thin(columns, maxPoints = 2000) {
  const n = columns[0].length;
  if (n <= maxPoints) return columns;
  const keep = [];
  for (let k = 0; k < maxPoints; k++) keep.push(Math.round((k * (n - 1)) / (maxPoints - 1)));
  return columns.map((col) => keep.map((i) => col[i]));
}

/**
 * Torque-speed curves of several runs on one shared speed axis: torque binned by speed (binKmh wide),
 * only samples after `settleS` (the start-up transient is not a point of the curve). Returns uPlot data
 * [speeds, run1, run2, ...] with null where a run has no sample in a bin.
 */
export function torqueSpeedCurves(runs, binKmh = 1, settleS = 2) {
  const bins = runs.map(() => new Map());
  runs.forEach((run, r) => {
    const t = run.time_s || [], v = run.track_speed_kmh || run.sprocket_speed_kmh || [], q = run.sprocket_torque_nm || [];
    const settle = Math.min(settleS, 0.3 * (t.at(-1) ?? 0)); // a short run keeps its last 70 %
    for (let i = 0; i < t.length; i++) {
      if (t[i] < settle || v[i] == null || q[i] == null) continue;
      const key = Math.round(v[i] / binKmh) * binKmh;
      const bin = bins[r].get(key) || [0, 0];
      bin[0] += q[i]; bin[1] += 1;
      bins[r].set(key, bin);
    }
  });
  const speeds = [...new Set(bins.flatMap((m) => [...m.keys()]))].sort((a, b) => a - b);
  return [speeds, ...bins.map((m) => speeds.map((s) => (m.has(s) ? m.get(s)[0] / m.get(s)[1] : null)))];
}

/** Torque over time of several runs on one time axis (union of the runs' times, null elsewhere). */
export function overlayOverTime(runs, maxPoints = 1500) {
  const thinned = runs.map((run) => thin([run.time_s || [], run.sprocket_torque_nm || []], maxPoints));
  const times = [...new Set(thinned.flatMap(([t]) => t))].sort((a, b) => a - b);
  const index = new Map(times.map((t, i) => [t, i]));
  const out = [times];
  for (const [t, q] of thinned) {
    const col = new Array(times.length).fill(null);
    t.forEach((time, i) => { col[index.get(time)] = q[i]; });
    out.push(col);
  }
  return out;
}

/** Flatten a diff's changes for display: [{path, from, to}] with values as short strings. */
export function describeChanges(changes) {
  const show = (v) => (v === undefined ? "—" : typeof v === "object" && v !== null ? JSON.stringify(v) : String(v));
  return (changes || []).map((c) => ({ path: c.path, from: show(c.from), to: show(c.to) }));
}

/** Parse "3, 5 7" into unique ids in order. */
export function parseIds(text) {
  return [...new Set(String(text || "").split(/[\s,;]+/).map((s) => s.trim()).filter(Boolean))];
}

/** The request body of a new constant-speed type-1 run. */
export function jobBody(assembly, speedKmh, endTimeS, windowA, windowB) {
  const end = Number(endTimeS);
  let a = Number(windowA), b = Number(windowB);
  if (!(b > a) || b > end) { b = end; a = Math.min(a, end / 2); }
  return { assembly, revision: null, speed_kmh: Number(speedKmh), end_time_s: end, window_s: [a, b], priority: 0 };
}

// --- studies and validation (pages /studies, /studies/{id}, /validation) ----------------------------------

export const STUDY_STATES = ["queued", "running", "succeeded", "failed", "diverged", "cancelled"];

/** True while a study still has jobs to run (the page keeps polling). */
export function studyActive(progress) {
  return !!progress && (progress.state === "queued" || progress.state === "running");
}

/** True while any of a study's jobs is queued or running (also after a cancel, until the jobs have stopped). */
export function studyPending(progress) {
  const counts = (progress && progress.counts) || {};
  return studyActive(progress) || (counts.queued || 0) + (counts.running || 0) > 0;
}

/** Break opportunities in a long grid variant name: after each "," (returns the pieces, commas kept). */
export function nameParts(name) {
  return String(name ?? "").split(/(?<=,)/);
}

/** Job counts per state in a fixed order, states with no jobs left out: [[state, n], ...]. */
export function stateCounts(progress) {
  const counts = (progress && progress.counts) || {};
  const known = STUDY_STATES.filter((s) => counts[s]).map((s) => [s, counts[s]]);
  const other = Object.keys(counts).filter((s) => !STUDY_STATES.includes(s) && counts[s]).sort().map((s) => [s, counts[s]]);
  return [...known, ...other];
}

/** "1 speed", "3 speeds". */
export function plural(n, word) {
  return `${n} ${word}${n === 1 ? "" : "s"}`;
}

/** A signed percentage with its uncertainty: "−10.0 % ± 1.4"; "–" when unknown. */
export function fmtPct(pct, sigma, digits = 1) {
  if (typeof pct !== "number" || !Number.isFinite(pct)) return "–";
  const sign = pct > 0 ? "+" : pct < 0 ? "−" : "±";
  const body = `${sign}${Math.abs(pct).toFixed(digits)} %`;
  return typeof sigma === "number" && Number.isFinite(sigma) ? `${body} ± ${sigma.toFixed(digits)}` : body;
}

/**
 * How one comparison row's change against the baseline reads: `mark` is "baseline", "ns" (within the
 * run-to-run noise), "less" / "more" (significant, less / more torque), "unknown" (no uncertainty) or "none".
 */
export function changeMark(row, baseline) {
  if (row.variant === baseline) return "baseline";
  if (typeof row.torque_change_pct !== "number") return "none";
  if (row.significant === false) return "ns";
  if (row.significant == null) return "unknown";
  return row.torque_change_pct < 0 ? "less" : "more";
}

/** Comparison rows grouped by variant in the order given (the study's order, baseline first). */
export function groupRows(rows, order = []) {
  const groups = new Map(order.map((name) => [name, []]));
  for (const row of rows || []) {
    if (!groups.has(row.variant)) groups.set(row.variant, []);
    groups.get(row.variant).push(row);
  }
  return [...groups].filter(([, list]) => list.length).map(([variant, list]) => ({
    variant, rows: [...list].sort((a, b) => a.speed_kmh - b.speed_kmh),
  }));
}

/** Overlaid torque-speed curves of a comparison (`curves`): uPlot data [speeds, variant1, ...], null gaps. */
export function studyCurves(curves, key = "mean_torque_nm") {
  const speeds = [...new Set((curves || []).flatMap((c) => c.speed_kmh || []))].sort((a, b) => a - b);
  const data = (curves || []).map((c) => {
    const at = new Map((c.speed_kmh || []).map((s, i) => [s, c[key]?.[i] ?? null]));
    return speeds.map((s) => (at.has(s) ? at.get(s) : null));
  });
  return [speeds, ...data];
}

/** A variant's changes as short "address: value" texts. */
export function describeVariant(changes) {
  return Object.entries(changes || {}).map(([k, v]) => `${k}: ${Array.isArray(v) || (v && typeof v === "object") ? JSON.stringify(v) : v}`);
}

/**
 * Averaging windows from text: "4-10", "2 4; 6 9", "2..4, 6..9" -> [[a, b], ...] ([] for empty text).
 * Throws an Error naming the piece that is not a window a < b.
 */
export function parseWindows(text) {
  const pieces = String(text || "").split(/[;,]/).map((p) => p.trim()).filter(Boolean);
  return pieces.map((piece) => {
    const m = piece.match(/^\[?\s*(-?\d+(?:\.\d+)?)\s*(?:-|–|\.\.|to|\s)\s*(-?\d+(?:\.\d+)?)\s*\]?$/);
    const a = m ? Number(m[1]) : NaN, b = m ? Number(m[2]) : NaN;
    if (!m || !(b > a) || a < 0) throw new Error(`window '${piece}': give it as from-to in seconds, from < to`);
    return [a, b];
  });
}

/** The query string of `POST /api/measurements` with a text/csv body. */
export function measurementQuery({ name, sensorSide = "sprocket", gearRatio, efficiency, description }) {
  const q = new URLSearchParams({ name: String(name || "measurement").trim() || "measurement", sensor_side: sensorSide });
  if (sensorSide === "engine") {
    if (gearRatio !== "" && gearRatio != null) q.set("gear_ratio", String(gearRatio));
    if (efficiency !== "" && efficiency != null) q.set("efficiency", String(efficiency));
  }
  if (description) q.set("description", description);
  return q.toString();
}

/** Thesis eq. 23: sprocket torque from an engine-side torque, T_R = R_G * T_A * eta. */
export function sprocketTorque(engineTorqueNm, gearRatio, efficiency) {
  return Number(gearRatio) * Number(engineTorqueNm) * Number(efficiency);
}

/** Validation runs that have an error, sorted by speed (thesis figure 42: error in % per speed). */
export function validationRows(result) {
  return (result?.runs || []).filter((r) => typeof r.error_pct === "number")
    .sort((a, b) => (a.speed_kmh ?? 0) - (b.speed_kmh ?? 0) || a.job_id - b.job_id);
}

/**
 * Measured vs simulated torque over speed on one speed axis: {labels, data} with data = uPlot
 * [speeds, measured, simulated per variant (or per run without a variant)...], null where a series has no point.
 */
export function validationCurves(result) {
  const groups = new Map([["measured", (result?.measured || []).map((p) => [p.mean_speed_kmh, p.mean_torque_nm])]]);
  for (const r of validationRows(result)) {
    const label = r.variant ? `simulated: ${r.variant}` : `simulated: run #${r.job_id}`;
    if (!groups.has(label)) groups.set(label, []);
    groups.get(label).push([r.speed_kmh ?? r.measured?.mean_speed_kmh, r.simulated_torque_nm]);
  }
  const pairs = [...groups.values()];
  const speeds = [...new Set(pairs.flat().map(([x]) => x))].filter(Number.isFinite).sort((a, b) => a - b);
  const column = (list) => speeds.map((x) => {
    const hit = list.filter(([at]) => at === x);
    return hit.length ? hit.reduce((sum, [, y]) => sum + y, 0) / hit.length : null;
  });
  return { labels: [...groups.keys()], data: [speeds, ...pairs.map(column)] };
}

/** Bar geometry of an error in % on a symmetric scale of +-scalePct: {left, width} in % of the track. */
export function errorBar(pct, scalePct) {
  const scale = scalePct > 0 ? scalePct : 1;
  const clipped = Math.max(-scale, Math.min(scale, pct || 0));
  const half = (50 * Math.abs(clipped)) / scale;
  return clipped < 0 ? { left: 50 - half, width: half } : { left: 50, width: half };
}

// --- study specs as text (New study / Add variants panels) -------------------------------------------------

/** Request headers for a spec typed as text: JSON when it looks like a JSON object, else YAML. */
export function specHeaders(text) {
  return { "Content-Type": /^\s*\{/.test(String(text ?? "")) ? "application/json" : "application/yaml" };
}

/** The path of a spec POST, with ?confirm=true when the user confirmed a study above the job limit. */
export function specPath(path, confirm) {
  return confirm ? `${path}${path.includes("?") ? "&" : "?"}confirm=true` : path;
}

/**
 * A refused spec POST as {message, confirm, nJobs, maxJobs}. The API's one error shape is a list of
 * {loc, msg, type, ctx?}; a problem of type "confirm_required" asks to confirm the size (ctx: n_jobs, max_jobs).
 */
export function refusalOf(status, detail, fallback = "") {
  const problems = Array.isArray(detail) ? detail : [];
  const asks = problems.find((p) => p && p.type === "confirm_required") || null;
  const where = (p) => (p.loc || []).filter((part) => part !== "body").join(".");
  const text = problems.map((p) => (where(p) && !asks ? `${where(p)}: ${p.msg}` : p.msg)).join("; ");
  const message = (typeof detail === "string" ? detail : text) || fallback || `HTTP ${status}`;
  const ctx = (asks && asks.ctx) || {};
  return { message, confirm: !!asks, nJobs: asks ? ctx.n_jobs ?? null : null, maxJobs: asks ? ctx.max_jobs ?? null : null };
}

/** One line for a checked spec: "8 variants × 3 speeds (10, 25, 50 km/h) = 24 jobs on base r1". */
export function checkSummary(check) {
  if (!check) return "";
  const speeds = (check.speeds_kmh || []).join(", ");
  const brings = (check.library_new || []).length ? ` · brings ${plural(check.library_new.length, "new library spec")}` : "";
  const over = check.confirm_required ? ` · more than the limit of ${check.max_jobs}: tick “confirm” to queue them all` : "";
  return `${plural(check.n_variants, "variant")} × ${plural((check.speeds_kmh || []).length, "speed")} (${speeds} km/h)` +
    ` = ${plural(check.n_jobs, "job")} on ${check.base_assembly} r${check.base_revision}${brings}${over}`;
}
