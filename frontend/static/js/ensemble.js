// An ensemble's prediction (issue 17.5): the torque band per speed against the measured point it was
// calibrated to and any stored measurement the user picks (its mean speed and torque), with the table of
// bands and drivers; the plot saves as PNG.
import { api, el, fmt } from "./api.js";
import { lineChart } from "./plot.js";
import { bandSeries, measuredPoint } from "./robust_logic.js";

const ensembleId = document.getElementById("ensemble-id").textContent.trim();
let timer, chart = null, lastAnswer = null, stored = null;  // stored: the picked measurement's point

function triple(s, stem, digits) {
  const m = s[`median_${stem}`];
  return m == null ? "–" : `${fmt(m, digits)} [${fmt(s[`p05_${stem}`], digits)}, ${fmt(s[`p95_${stem}`], digits)}]`;
}

function render(answer) {
  lastAnswer = answer;
  const r = answer.report;
  const state = document.getElementById("ensemble-state");
  state.className = `badge ${answer.complete ? "succeeded" : "running"}`;
  state.textContent = answer.complete ? "complete" : answer.stage;
  const cal = r.calibrate_to ? ` · each sample re-fitted to ${r.calibrate_to.torque_nm} N·m at ${r.calibrate_to.speed_kmh} km/h` : "";
  document.getElementById("ensemble-meta").textContent =
    `${r.assembly} r${r.revision} · ${r.samples} samples (seed ${r.seed}) · ${r.end_time_s} s runs${cal}`;
  document.querySelector("#band-table tbody").replaceChildren(...r.speeds.map((s) => el("tr", {},
    el("td", { class: "num" }, `${s.speed_kmh} km/h`), el("td", { class: "num" }, triple(s, "torque_nm", 2)),
    el("td", { class: "num" }, triple(s, "power_w", 0)),
    el("td", { class: "num" }, `${s.n_used} / ${s.n_unsteady} / ${s.n_failed} / ${s.n_pending ?? 0}`),
    el("td", {}, s.sensitivity?.[0] ? `${s.sensitivity[0].parameter} (${fmt(s.sensitivity[0].rank_correlation, 2)})` : "–"))));
  if (!window.uPlot) return;
  chart = chart || lineChart(document.getElementById("plot-band"), { xLabel: "speed (km/h)",
    yLabel: "mean sprocket torque (N·m)", height: 300, series: [
      { label: "p05", color: "#9aa5b1", dash: [4, 4], spanGaps: true }, { label: "median", width: 2, points: true, spanGaps: true },
      { label: "p95", color: "#9aa5b1", dash: [4, 4], spanGaps: true },
      { label: "measured", color: "#c0392b", points: true, line: false, pointSize: 9 }] });
  chart.set(bandSeries(r.speeds, [r.calibrate_to, stored]));
}

async function refresh() {
  clearTimeout(timer);
  try {
    const answer = await api(`/api/ensembles/${ensembleId}`);
    document.getElementById("ensemble-error").textContent = "";
    render(answer);
    if (!answer.complete) timer = setTimeout(refresh, 3000);
  } catch (err) {
    document.getElementById("ensemble-error").textContent = err.status === 404
      ? `There is no ensemble ${ensembleId}.` : `Could not load the ensemble: ${err.message}. Retrying…`;
    if (err.status !== 404) timer = setTimeout(refresh, 5000);
  }
}

async function listMeasurements() {
  const select = document.getElementById("measurement-select");
  try {
    const answer = await api("/api/measurements?limit=200");
    select.append(...answer.items.map((m) => el("option", { value: String(m.id) }, `${m.name} (#${m.id})`)));
  } catch (err) {
    document.getElementById("measurement-note").textContent = `Could not list the measurements: ${err.message}`;
  }
}

async function pickMeasurement() {
  const id = document.getElementById("measurement-select").value;
  const note = document.getElementById("measurement-note");
  stored = null;
  note.textContent = "";
  if (id) {
    try {
      const m = await api(`/api/measurements/${id}?series=true`);
      stored = measuredPoint(m.series);
      note.textContent = stored
        ? `${m.name}: ${fmt(stored.torque_nm, 2)} N·m at ${fmt(stored.speed_kmh, 1)} km/h (mean of ${stored.n} samples)`
        : `${m.name} has no samples to average.`;
    } catch (err) {
      note.textContent = `Could not load measurement ${id}: ${err.message}`;
    }
  }
  if (lastAnswer) render(lastAnswer);
}

document.getElementById("measurement-select").addEventListener("change", pickMeasurement);
document.getElementById("ensemble-png").addEventListener("click", () => {
  const canvas = document.querySelector("#plot-band canvas");
  if (!canvas) return;
  const link = el("a", { href: canvas.toDataURL("image/png"), download: `ensemble-${ensembleId}-band.png` });
  document.body.append(link);
  link.click();
  link.remove();
});
listMeasurements();
refresh();
