// The runs page: the queue with states and progress, cancel, start a run, pick runs to compare.
import { api, el, toast, fmt, fmtTime, badge, progressBar } from "./api.js";
import { FINAL_STATES, jobBody } from "./logic.js";

const tbody = document.querySelector("#jobs tbody");
const empty = document.getElementById("jobs-empty");
const compareButton = document.getElementById("compare-selected");
const chosen = new Set();
let refreshTimer;

function speedOf(job) {
  const s = job.settings || {};
  if (typeof s.speed_kmh === "number") return `${fmt(s.speed_kmh, 0)} km/h`;
  if (Array.isArray(s.speed_schedule)) return "schedule";
  return "–";
}

function row(job) {
  const check = el("input", { type: "checkbox", "aria-label": `Select run ${job.id} to compare`, checked: chosen.has(String(job.id)),
    onchange: (e) => { e.target.checked ? chosen.add(String(job.id)) : chosen.delete(String(job.id)); compareButton.disabled = chosen.size < 2; } });
  const cancel = FINAL_STATES.has(job.state) ? "" : el("button", { type: "button", class: "btn small danger",
    "aria-label": `Cancel run ${job.id}`, onclick: () => cancelJob(job.id) }, "Cancel");
  return el("tr", { "data-job": job.id, "data-state": job.state },
    el("td", {}, check),
    el("td", {}, el("a", { href: `/runs/${job.id}` }, `#${job.id}`)),
    el("td", {}, `${job.assembly} `, el("span", { class: "rev" }, job.revision ? `r${job.revision}` : "")),
    el("td", {}, speedOf(job)),
    el("td", {}, badge(job.state)),
    el("td", {}, progressBar(job.progress, `Progress of run ${job.id}`),
      el("span", { class: "hint" }, `${Math.round(100 * (job.progress || 0))} %${job.eta_s ? ` · ${fmt(job.eta_s, 0)} s left` : ""}`)),
    el("td", { class: "num" }, job.summary ? `${fmt(job.summary.mean_torque_nm, 1)} N·m` : "–"),
    el("td", {}, fmtTime(job.created_at)),
    el("td", {}, cancel));
}

async function refresh() {
  clearTimeout(refreshTimer);
  const filter = document.getElementById("state-filter").value;
  try {
    const page = await api(`/api/jobs?limit=100${filter ? `&state=${filter}` : ""}`);
    const jobs = page.items || [];
    tbody.replaceChildren(...jobs.map(row));
    empty.hidden = jobs.length > 0;
    const active = jobs.some((j) => !FINAL_STATES.has(j.state));
    refreshTimer = setTimeout(refresh, active ? 1000 : 4000);
  } catch (err) {
    tbody.replaceChildren(el("tr", {}, el("td", { colspan: 9, class: "error" }, `Could not load the queue: ${err.message}`)));
    refreshTimer = setTimeout(refresh, 4000);
  }
}

async function cancelJob(id) {
  try { await api(`/api/jobs/${id}/cancel`, { method: "POST" }); toast(`Run ${id} cancelling`); refresh(); }
  catch (err) { toast(`Could not cancel run ${id}: ${err.message}`, "bad"); }
}

async function loadAssemblies() {
  const select = document.getElementById("run-assembly");
  try {
    const page = await api("/api/assemblies?limit=200");
    const names = (page.items || []).map((a) => a.name);
    select.replaceChildren(...(names.length ? names.map((n) => el("option", { value: n }, n)) : [el("option", { value: "" }, "No assemblies — import one")]));
  } catch (err) {
    select.replaceChildren(el("option", { value: "" }, "Library unavailable"));
  }
}

document.getElementById("new-run").addEventListener("submit", async (event) => {
  event.preventDefault();
  const error = document.getElementById("run-error");
  error.textContent = "";
  const value = (id) => document.getElementById(id).value;
  if (!value("run-assembly")) { error.textContent = "Choose an assembly."; return; }
  try {
    const job = await api("/api/jobs", { method: "POST", body: jobBody(value("run-assembly"), value("run-speed"),
      value("run-end"), value("run-window-a"), value("run-window-b")) });
    toast(`Run ${job.id} queued`);
    refresh();
  } catch (err) { error.textContent = `Not started: ${err.message}`; }
});
document.getElementById("state-filter").addEventListener("change", refresh);
compareButton.addEventListener("click", () => { window.location.href = `/compare?jobs=${[...chosen].join(",")}`; });
loadAssemblies();
refresh();
