// Validation: upload a measured CSV (sprocket or engine side, thesis eq. 23), choose averaging windows and
// runs or a study, and show the error in % per speed (thesis figure 42) and measured vs simulated torque.
import { api, el, fmt, toast } from "./api.js";
import { errorBar, fmtPct, measurementQuery, parseWindows, sprocketTorque, validationCurves, validationRows } from "./logic.js";
import { lineChart } from "./plot.js";

const $ = (id) => document.getElementById(id);
const measurementSelect = $("measurement");
const chosenRuns = new Set();
let measurements = [], chart = null, chartKey = "";

function syncSide() {
  const engine = $("m-side").value === "engine";
  document.querySelectorAll(".engine-only").forEach((node) => { node.hidden = !engine; });
  const factor = sprocketTorque(1, $("m-ratio").value, $("m-eff").value);
  $("eq23").replaceChildren("Thesis eq. 23: T", el("sub", {}, "R"), " = R", el("sub", {}, "G"), " · T", el("sub", {}, "A"),
    ` · η = ${Number.isFinite(factor) ? factor.toFixed(3) : "?"} × the measured torque`);
}

function describe(m) {
  const side = m.sensor_side === "engine" ? `engine side, R_G ${m.gear_ratio}, η ${m.efficiency}` : "sprocket side";
  return `${m.n_samples} samples, ${fmt(m.t_start_s, 1)}–${fmt(m.t_end_s, 1)} s, ${side}`;
}

async function loadMeasurements(selectId) {
  try {
    measurements = (await api("/api/measurements?limit=200")).items || [];
    measurementSelect.replaceChildren(...(measurements.length
      ? measurements.map((m) => el("option", { value: m.id }, `#${m.id} ${m.name}`))
      : [el("option", { value: "" }, "none yet: upload one")]));
    if (selectId) measurementSelect.value = String(selectId);
    showMeasurement();
  } catch (err) {
    measurementSelect.replaceChildren(el("option", { value: "" }, "measurements unavailable"));
  }
}

function showMeasurement() {
  const m = measurements.find((x) => String(x.id) === measurementSelect.value);
  $("measurement-info").textContent = m ? describe(m) : "";
}

async function loadRunsAndStudies() {
  try {
    const studies = (await api("/api/studies?limit=200")).items || [];
    $("study").replaceChildren(el("option", { value: "" }, "none"),
      ...studies.map((s) => el("option", { value: s.id }, `#${s.id} ${s.name} (${s.progress?.finished ?? 0}/${s.progress?.total ?? 0} runs)`)));
    const wanted = new URLSearchParams(location.search).get("study"); // from a study page's "Validate…"
    if (wanted && studies.some((s) => String(s.id) === wanted)) $("study").value = wanted;
  } catch { /* runs still work */ }
  try {
    const jobs = (await api("/api/jobs?state=succeeded&limit=40")).items || [];
    $("runs").replaceChildren(...(jobs.length ? jobs.map((job) => el("button", { type: "button", class: "chip", "aria-pressed": "false",
      onclick: (e) => {
        const id = Number(job.id);
        chosenRuns.has(id) ? chosenRuns.delete(id) : chosenRuns.add(id);
        e.currentTarget.setAttribute("aria-pressed", String(chosenRuns.has(id)));
      } }, `#${job.id} ${job.assembly} ${typeof job.settings?.speed_kmh === "number" ? `${job.settings.speed_kmh} km/h` : ""}`))
      : [el("span", { class: "hint" }, "no finished runs")]));
  } catch { $("runs").replaceChildren(el("span", { class: "hint" }, "runs unavailable")); }
}

async function upload(event) {
  event.preventDefault();
  const error = $("upload-error");
  error.textContent = "";
  const file = $("csv-file").files[0];
  if (!file) { error.textContent = "Choose a CSV file first."; return; }
  const query = measurementQuery({ name: $("m-name").value || file.name.replace(/\.[^.]+$/, ""), sensorSide: $("m-side").value,
    gearRatio: $("m-ratio").value, efficiency: $("m-eff").value });
  try {
    const m = await api(`/api/measurements?${query}`, { method: "POST", body: await file.text(), headers: { "Content-Type": "text/csv" } });
    toast(`Measurement ${m.id} stored (${m.n_samples} samples)`);
    await loadMeasurements(m.id);
  } catch (err) {
    error.textContent = `Refused: ${err.message}`;
  }
}

function renderErrors(result) {
  const rows = validationRows(result);
  const scale = Math.max(5, ...rows.map((r) => Math.abs(r.error_pct) + (r.error_sigma_pct || 0)));
  $("errors").querySelector("tbody").replaceChildren(...rows.map((r) => {
    const bar = errorBar(r.error_pct, scale);
    return el("tr", { "data-job": r.job_id },
      el("td", { class: "num" }, `${fmt(r.speed_kmh, 1)} km/h`),
      el("td", {}, el("a", { href: `/runs/${r.job_id}` }, `#${r.job_id}`), r.variant ? el("span", { class: "hint" }, ` ${r.variant}`) : null),
      el("td", { class: "num" }, `${fmt(r.measured?.mean_torque_nm, 3)}${r.measured?.torque_sigma_nm != null ? ` ± ${fmt(r.measured.torque_sigma_nm, 3)}` : ""}`),
      el("td", { class: "num" }, fmt(r.simulated_torque_nm, 3)),
      el("td", { class: "num err" }, fmtPct(r.error_pct, r.error_sigma_pct, 2)),
      el("td", { class: "w-bar" }, el("div", { class: "errbar", role: "img", "aria-label": `error ${fmtPct(r.error_pct, null, 2)}` },
        el("span", { class: `fill ${r.error_pct < 0 ? "neg" : "pos"}`, style: `left:${bar.left}%;width:${bar.width}%` }),
        el("span", { class: "axis" }))));
  }));
  $("errors-empty").hidden = rows.length > 0;
  if (!rows.length) $("errors-empty").textContent = "None of the chosen runs has a result to compare.";
  $("skipped").replaceChildren(...(result.runs || []).filter((r) => typeof r.error_pct !== "number")
    .map((r) => el("li", {}, `run #${r.job_id}: ${r.reason || "no result"}`)));
}

function renderPlot(result) {
  if (!window.uPlot) return;
  const { labels, data } = validationCurves(result);
  $("vplot-empty").hidden = data[0].length > 0;
  const key = labels.join("|");
  if (!chart || key !== chartKey) {
    chart = lineChart($("plot-validation"), { xLabel: "speed (km/h)", yLabel: "sprocket torque (N·m)", height: 260,
      series: labels.map((label, i) => ({ label, points: true, spanGaps: true, width: 2, color: i === 0 ? "#1d2633" : undefined })) });
    chartKey = key;
  }
  chart.set(data);
}

async function validate(event) {
  event.preventDefault();
  const error = $("validate-error");
  error.textContent = "";
  const measurementId = Number(measurementSelect.value);
  if (!measurementId) { error.textContent = "Upload or choose a measurement first."; return; }
  let windows;
  try { windows = parseWindows($("windows").value); } catch (err) { error.textContent = err.message; return; }
  const studyId = Number($("study").value) || null;
  if (!studyId && !chosenRuns.size) { error.textContent = "Pick finished runs or a study."; return; }
  try {
    const result = await api("/api/validation", { method: "POST",
      body: { measurement_id: measurementId, job_ids: [...chosenRuns], study_id: studyId, windows_s: windows } });
    renderErrors(result);
    renderPlot(result);
  } catch (err) { error.textContent = `Not computed: ${err.message}`; }
}

$("m-side").addEventListener("change", syncSide);
$("m-ratio").addEventListener("input", syncSide);
$("m-eff").addEventListener("input", syncSide);
measurementSelect.addEventListener("change", showMeasurement);
$("upload").addEventListener("submit", upload);
$("validate").addEventListener("submit", validate);
syncSide();
loadMeasurements();
loadRunsAndStudies();
