// Comparisons: runs side by side (summary table), torque over time and torque-speed curves overlaid.
import { api, el, fmt, badge } from "./api.js";
import { overlayOverTime, parseCsv, parseIds, torqueSpeedCurves } from "./logic.js";
import { lineChart } from "./plot.js";

const input = document.getElementById("job-ids");
const error = document.getElementById("compare-error");

async function loadRun(id) {
  const job = await api(`/api/jobs/${id}`);
  let series = {};
  if (job.state === "succeeded" || job.state === "diverged") {
    const response = await api(`/api/jobs/${id}/results.csv`, { raw: true });
    series = parseCsv(await response.text());
  }
  return { job, series };
}

function renderTable(runs) {
  const table = document.getElementById("compare-table");
  const base = runs[0]?.job.summary?.mean_torque_nm;
  const rows = [
    ["Assembly", (r) => `${r.job.assembly} r${r.job.revision ?? "?"}`],
    ["State", (r) => badge(r.job.state)],
    ["Speed", (r) => (typeof r.job.settings?.speed_kmh === "number" ? `${r.job.settings.speed_kmh} km/h` : "schedule")],
    ["Mean torque (N·m)", (r) => fmt(r.job.summary?.mean_torque_nm, 1)],
    ["Δ to first", (r) => (base != null && r.job.summary ? `${fmt(r.job.summary.mean_torque_nm - base, 1)} N·m` : "–")],
    ["Torque spread (N·m)", (r) => fmt(r.job.summary?.torque_spread_nm, 1)],
    ["Power (kW)", (r) => fmt(r.job.summary?.power_w != null ? r.job.summary.power_w / 1000 : null, 2)],
    ["Mean speed (km/h)", (r) => fmt(r.job.summary?.mean_speed_kmh, 1)],
  ];
  table.querySelector("thead").replaceChildren(el("tr", {}, el("th", {}, ""),
    ...runs.map((r) => el("th", { scope: "col", class: "num" }, el("a", { href: `/runs/${r.job.id}` }, `Run #${r.job.id}`)))));
  table.querySelector("tbody").replaceChildren(...rows.map(([label, cell]) =>
    el("tr", {}, el("th", { scope: "row" }, label), ...runs.map((r) => el("td", { class: "num" }, cell(r))))));
  document.getElementById("compare-empty").hidden = runs.length > 0;
}

function renderPlots(runs) {
  const labels = runs.map((r) => ({ label: `#${r.job.id} ${r.job.assembly}`, spanGaps: true }));
  const timeChart = lineChart(document.getElementById("plot-time"), { xLabel: "time (s)", yLabel: "N·m", series: labels });
  timeChart.set(overlayOverTime(runs.map((r) => r.series)));
  const speedChart = lineChart(document.getElementById("plot-speed"), { xLabel: "track speed (km/h)", yLabel: "N·m",
    series: labels.map((l) => ({ ...l, points: true })) });
  speedChart.set(torqueSpeedCurves(runs.map((r) => r.series)));
}

async function compare(ids) {
  error.textContent = "";
  if (ids.length < 1) { error.textContent = "Give at least one run id."; return; }
  history.replaceState(null, "", `/compare?jobs=${ids.join(",")}`);
  const results = await Promise.allSettled(ids.map(loadRun));
  const runs = results.filter((r) => r.status === "fulfilled").map((r) => r.value);
  const failed = results.map((r, i) => (r.status === "rejected" ? `#${ids[i]}: ${r.reason.message}` : null)).filter(Boolean);
  if (failed.length) error.textContent = `Left out ${failed.join("; ")}`;
  renderTable(runs);
  if (window.uPlot && runs.length) renderPlots(runs);
}

async function recent() {
  try {
    const page = await api("/api/jobs?state=succeeded&limit=12");
    const box = document.getElementById("recent");
    box.replaceChildren(...(page.items || []).map((job) => el("button", { type: "button", class: "chip", "aria-pressed": "false",
      onclick: (e) => {
        const ids = parseIds(input.value);
        const id = String(job.id);
        const next = ids.includes(id) ? ids.filter((x) => x !== id) : [...ids, id];
        input.value = next.join(", ");
        e.currentTarget.setAttribute("aria-pressed", String(next.includes(id)));
      } }, `#${job.id} ${job.assembly} ${typeof job.settings?.speed_kmh === "number" ? job.settings.speed_kmh + " km/h" : ""}`)));
  } catch { /* the id field still works */ }
}

document.getElementById("pick").addEventListener("submit", (event) => { event.preventDefault(); compare(parseIds(input.value)); });
const initial = parseIds(new URLSearchParams(location.search).get("jobs"));
input.value = initial.join(", ");
recent();
if (initial.length) compare(initial);
