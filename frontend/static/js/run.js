// One run: live progress and plots from the job's event stream, summary, embedded 3D view, CSV download.
import { api, el, fmt, fmtTime, badge, metric } from "./api.js";
import { FINAL_STATES, applyEvent, newRecord, parseCsv, thin, windowMean } from "./logic.js";
import { lineChart } from "./plot.js";
import { renderLosses } from "./run_losses.js";
import { renderVehicle, showVehiclePending } from "./run_vehicle.js";
import { isVehicleRun } from "./vehicle_logic.js";

const jobId = document.getElementById("run-id").textContent.trim();
const record = newRecord();
let job = null, charts = null, source = null, drawPending = false;
let sawBodies = false, columns = null; // a vehicle run's poses carry bodies; the results CSV, read once

function ensureCharts() {
  if (charts || !window.uPlot) return charts;
  charts = {
    torque: lineChart(document.getElementById("plot-torque"), { xLabel: "time (s)", yLabel: "N·m",
      series: [{ label: "torque" }, { label: "window mean", width: 2.5, color: "#e0712c" }] }),
    speed: lineChart(document.getElementById("plot-speed"), { xLabel: "time (s)", yLabel: "km/h",
      series: [{ label: "sprocket" }, { label: "track", color: "#2aa876" }] }),
  };
  return charts;
}

function windowOf() { return (job?.settings?.window_s) || [6, 9]; }

function draw() {
  drawPending = false;
  if (!ensureCharts()) return;
  const s = record.series;
  const [t, q, vs, vt] = thin([s.time_s, s.sprocket_torque_nm, s.sprocket_speed_kmh, s.track_speed_kmh], 2500);
  const [a, b] = windowOf();
  const mean = windowMean(s.time_s, s.sprocket_torque_nm, [a, b]);
  charts.torque.set([t, q, t.map((x) => (mean != null && x >= a && x <= b ? mean : null))]);
  charts.speed.set([t, vs, vt]);
  renderSummary(mean);
}

function scheduleDraw() { if (!drawPending) { drawPending = true; requestAnimationFrame(draw); } }

function renderSummary(liveMean) {
  const sum = record.summary || job?.summary;
  const box = document.getElementById("summary");
  const [a, b] = windowOf();
  const torque = sum?.mean_torque_nm ?? liveMean;
  box.replaceChildren(
    metric(`Mean torque ${a}–${b} s`, fmt(torque, 1), "N·m"),
    metric("Torque spread", fmt(sum?.torque_spread_nm, 1), "N·m"),
    metric("Power", fmt(sum?.power_w != null ? sum.power_w / 1000 : null, 2), "kW"),
    metric("Mean speed", fmt(sum?.mean_speed_kmh, 1), "km/h"),
    metric("Simulated", fmt(sum?.sim_time_s ?? record.series.time_s.at(-1), 2), "s"),
    metric("Wall time", fmt(sum?.wall_time_s, 1), "s"));
}

function renderState() {
  const state = record.state || job?.state;
  document.getElementById("run-state").replaceWith(Object.assign(badge(state), { id: "run-state" }));
  const pct = Math.round(100 * (record.progress || 0));
  document.getElementById("run-progress").style.width = `${pct}%`;
  document.querySelector(".progress[role=progressbar]").setAttribute("aria-valuenow", pct);
  const finished = FINAL_STATES.has(state);
  document.getElementById("run-cancel").hidden = finished;
  document.getElementById("run-csv").setAttribute("aria-disabled", String(state !== "succeeded" && state !== "diverged"));
  if (job?.error) document.getElementById("run-error").textContent = `${job.state}: ${typeof job.error === "string" ? job.error : JSON.stringify(job.error)}`;
}

/** A running run whose poses carry bodies is a full-vehicle run: its section shows, filled once it ends. */
function noteVehicle() {
  sawBodies = true;
  showVehiclePending();
}

function follow() {
  // The page draws no poses (the 3D view reads them itself): of a catch-up it needs only the newest.
  source = new EventSource(`/api/jobs/${jobId}/events?after=${record.lastSeq}&poses=latest`);
  // The server names each event by its kind (event: samples ...); unnamed events arrive as "message".
  const handle = (message) => {
    const event = JSON.parse(message.data);
    if (!applyEvent(record, event)) return;
    if (event.kind === "samples") scheduleDraw();
    if (event.kind === "poses" && !sawBodies && event.data?.body_names?.length) noteVehicle();
    if (event.kind === "state" || event.kind === "progress") renderState();
    if (event.kind === "state" && FINAL_STATES.has(event.data?.state)) finish();
  };
  for (const kind of ["message", "state", "progress", "samples", "poses"]) source.addEventListener(kind, handle);
  source.onerror = async () => {
    source.close();
    await refreshJob();
    if (!FINAL_STATES.has(record.state)) setTimeout(follow, 1500); else finish();
  };
}

async function finish() {
  source?.close();
  await refreshJob();
  const ended = job?.state === "succeeded" || job?.state === "diverged";
  const summary = record.summary || job?.summary;
  const vehicle = isVehicleRun(summary, sawBodies);
  if (ended && (vehicle || !record.series.time_s.length)) columns ??= await loadCsv();
  if (columns && !record.series.time_s.length) {
    for (const name of Object.keys(record.series)) record.series[name] = columns[name] || [];
  }
  if (vehicle) renderVehicle(summary, columns, windowOf());
  renderLosses(summary);
  renderState();
  scheduleDraw();
}

async function loadCsv() {
  try {
    const response = await api(`/api/jobs/${jobId}/results.csv`, { raw: true });
    return parseCsv(await response.text());
  } catch { return null; /* the plots stay as streamed */ }
}

async function refreshJob() {
  try {
    job = await api(`/api/jobs/${jobId}`);
    record.state = job.state;
    record.progress = job.progress ?? record.progress;
    record.summary = job.summary || record.summary;
    const s = job.settings || {};
    const speed = typeof s.speed_kmh === "number" ? `${s.speed_kmh} km/h` : "speed schedule";
    document.getElementById("run-meta").textContent =
      `${job.assembly} revision ${job.revision ?? "latest"} · ${speed} · ${s.end_time_s ?? "?"} s · submitted by ${job.submitted_by || "?"} ${fmtTime(job.created_at)}` +
      (job.cancelled_by ? ` · cancelled by ${job.cancelled_by} ${fmtTime(job.cancelled_at)}` : "") + ` · exudyn ${job.exudyn_version || "?"}`;
    renderState();
  } catch (err) {
    document.getElementById("run-error").textContent = err.status === 404 ? `There is no run ${jobId}.` : err.message;
    document.getElementById("run-meta").textContent = "";
  }
}

document.getElementById("run-cancel").addEventListener("click", async () => {
  try { await api(`/api/jobs/${jobId}/cancel`, { method: "POST" }); } catch (err) { document.getElementById("run-error").textContent = err.message; }
});
ensureCharts();
await refreshJob();
if (job) follow();
renderSummary(null);
