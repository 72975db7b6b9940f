// The studies list: every study with its progress as a whole; polls while any study still runs.
import { api, el, fmtTime, badge, progressBar } from "./api.js";
import { studyPending } from "./logic.js";
import { specForm } from "./spec_form.js";
import { startBuilder } from "./study_builder.js";

const tbody = document.querySelector("#studies tbody");
const empty = document.getElementById("studies-empty");
const error = document.getElementById("studies-error");
let timer;

function row(study) {
  const p = study.progress || {};
  const speeds = (study.speeds_kmh || []).map((s) => `${s}`).join(", ");
  return el("tr", { "data-study": study.id, "data-state": p.state },
    el("td", {}, el("a", { href: study.url || `/studies/${study.id}` }, `#${study.id} ${study.name}`),
      study.description ? el("div", { class: "hint" }, study.description) : null),
    el("td", {}, `${study.base_assembly} `, el("span", { class: "rev" }, `r${study.base_revision}`)),
    el("td", { class: "num" }, String(study.n_variants)),
    el("td", {}, speeds ? `${speeds} km/h` : "–"),
    el("td", {}, badge(p.state || "queued")),
    el("td", {}, progressBar(p.fraction, `Progress of study ${study.id}`),
      el("span", { class: "hint" }, `${p.finished ?? 0} / ${p.total ?? 0} runs finished`)),
    el("td", {}, `${fmtTime(study.created_at)} · ${study.created_by}`));
}

async function refresh() {
  clearTimeout(timer);
  try {
    const page = await api("/api/studies?limit=200");
    const items = page.items || [];
    tbody.replaceChildren(...items.map(row));
    empty.hidden = items.length > 0;
    error.textContent = "";
    document.getElementById("studies-count").textContent = page.total ? `${page.total} in all` : "";
    timer = setTimeout(refresh, items.some((s) => studyPending(s.progress)) ? 2000 : 10000);
  } catch (err) {
    error.textContent = `Could not load the studies: ${err.message}`;
    timer = setTimeout(refresh, 5000);
  }
}

// --- New study: a spec typed or loaded from a shipped example, checked, then created and opened ----------
const specText = document.getElementById("spec-text");
const examplePick = document.getElementById("example-pick");

async function loadExamples() {
  try {
    const { items = [] } = await api("/api/studies/examples");
    examplePick.replaceChildren(...items.map((x) => el("option", { value: x.name, title: x.description }, x.file)));
    document.getElementById("load-example").disabled = items.length === 0;
    document.getElementById("example-info").textContent = items.length ? "" : "no example files on this server";
  } catch (err) {
    document.getElementById("example-info").textContent = `Could not list the examples: ${err.message}`;
  }
}

document.getElementById("load-example").addEventListener("click", async () => {
  const name = examplePick.value;
  if (!name) return;
  try {
    const response = await api(`/api/studies/examples/${encodeURIComponent(name)}`, { raw: true });
    specText.value = await response.text();
    specText.dispatchEvent(new Event("input"));
    document.getElementById("example-info").textContent = `loaded examples/studies/${examplePick.selectedOptions[0]?.textContent}`;
    specText.focus({ preventScroll: true });
    specText.setSelectionRange(0, 0); // show the file from its first line
    specText.scrollTop = 0;
  } catch (err) {
    document.getElementById("spec-error").textContent = `Could not load the example: ${err.message}`;
  }
});

document.getElementById("new-study-link").addEventListener("click", (event) => {
  event.preventDefault();
  document.getElementById("new-study").scrollIntoView({ behavior: "smooth", block: "start" });
  specText.focus({ preventScroll: true });
});

specForm({ text: "spec-text", result: "spec-result", error: "spec-error", confirmWrap: "spec-confirm-wrap",
  confirm: "spec-confirm", confirmText: "spec-confirm-text", submit: "spec-create", check: "spec-check" }, {
  submitPath: "/api/studies", checkPath: "/api/studies/check",
  onDone: (view) => { window.location.assign(view.url || `/studies/${view.id}`); },
});

loadExamples();
startBuilder();
refresh();
