// The design library page: browse by kind, view a spec, edit it as a new revision, diff revisions, import, export.
import { api, el, toast, fmtTime, ApiError, currentProject, withProject } from "./api.js";
import { describeChanges, jobBody } from "./logic.js";

const state = { kind: "assemblies", items: [], selected: null, query: "" };
const list = document.getElementById("items");
const detail = document.getElementById("detail");

async function loadList() {
  list.replaceChildren(el("li", { class: "hint" }, "Loading…"));
  try {
    const q = state.query ? `&q=${encodeURIComponent(state.query)}` : "";
    const page = await api(`/api/${state.kind}?limit=200${q}`);
    state.items = page.items || [];
    renderList();
  } catch (err) {
    list.replaceChildren(el("li", { class: "error" }, `Could not load ${state.kind}: ${err.message}`));
  }
}

function renderList() {
  if (!state.items.length) {
    list.replaceChildren(el("li", { class: "empty" }, state.query ? "Nothing matches." : `No ${state.kind} yet — import some.`));
    return;
  }
  list.replaceChildren(...state.items.map((item) => el("li", {},
    el("button", { type: "button", "aria-current": String(state.selected?.name === item.name), "data-name": item.name,
      onclick: () => select(item.name) },
      el("span", { class: "name" }, item.name), el("span", { class: "rev" }, `r${item.revision}`),
      el("span", { class: "sub" }, [item.template, item.spec?.description].filter(Boolean).join(" · "))))));
}

async function select(name, revision) {
  try {
    const path = revision ? `/api/${state.kind}/${name}/revisions/${revision}` : `/api/${state.kind}/${name}`;
    state.selected = await api(path);
    renderList();
    renderDetail();
  } catch (err) {
    detail.replaceChildren(el("div", { class: "error" }, `Could not open ${name}: ${err.message}`));
  }
}

function renderDetail() {
  const item = state.selected;
  const head = el("div", { class: "detail-head" },
    el("div", {}, el("h2", {}, item.name),
      el("div", { class: "hint" }, `${item.kind || state.kind} · ${item.template || ""} · revision ${item.revision} · ${fmtTime(item.created_at)}${item.created_by ? " by " + item.created_by : ""}`)),
    el("div", { class: "actions" }, ...headActions(item)));
  const body = el("div", { id: "detail-body" });
  const tabs = el("div", { class: "tabs detail-tabs", role: "tablist", "aria-label": "Detail" },
    ...[["spec", "Spec"], ["edit", "Edit"], ["revisions", "Revisions & diff"]].map(([key, label], i) =>
      el("button", { type: "button", role: "tab", "aria-selected": String(i === 0), onclick: (e) => {
        tabs.querySelectorAll("button").forEach((b) => b.setAttribute("aria-selected", String(b === e.currentTarget)));
        showTab(key, body);
      } }, label)));
  detail.replaceChildren(head, tabs, body);
  showTab("spec", body);
}

function headActions(item) {
  const actions = [
    el("a", { class: "btn small", href: withProject(`/api/${state.kind}/${item.name}/export?format=yaml`), download: `${item.name}.yaml` }, "Export YAML"),
    el("a", { class: "btn small", href: withProject(`/api/${state.kind}/${item.name}/export?format=json`), download: `${item.name}.json` }, "Export JSON"),
  ];
  if (state.kind === "assemblies") {
    actions.unshift(
      el("a", { class: "btn small", href: viewerHref(item.name), target: "_blank", rel: "noopener" }, "Open 3D"),
      ...runControls(item.name));
  }
  return actions;
}

// The 3D view of an assembly, in the project the page works in (names resolve there first).
function viewerHref(name) {
  const project = currentProject();
  return `/viewer/assembly/${encodeURIComponent(name)}/` + (project ? `?project=${encodeURIComponent(project)}` : "");
}

// A run asks for its speed and simulated time; it averages over 60-90 % of the run (6-9 s of 10 s, thesis 7.1),
// after the controller's speed step.
function runControls(assembly) {
  const speed = el("input", { id: "lib-run-speed", type: "number", min: "0.1", max: "200", step: "any", value: "25", size: 4,
    "aria-label": "Speed (km/h)" });
  const end = el("input", { id: "lib-run-end", type: "number", min: "0.1", step: "any", value: "10", size: 4,
    "aria-label": "Simulated time (s)" });
  const go = el("button", { class: "btn small primary", type: "button", id: "lib-run-start",
    onclick: () => startRun(assembly, speed.value, end.value) }, "Run");
  return [el("label", { class: "inline" }, speed, " km/h"), el("label", { class: "inline" }, end, " s"), go];
}

async function startRun(assembly, speedKmh, endTimeS) {
  try {
    const end = Number(endTimeS);
    const job = await api("/api/jobs", { method: "POST", body: jobBody(assembly, speedKmh, end, 0.6 * end, 0.9 * end) });
    window.location.href = `/runs/${job.id}`;
  } catch (err) { toast(`Run not started: ${err.message}`, "bad"); }
}

function showTab(key, body) {
  const item = state.selected;
  if (key === "spec") body.replaceChildren(el("pre", { class: "spec", tabindex: "0" }, JSON.stringify(item.spec, null, 2)));
  if (key === "edit") body.replaceChildren(editForm(item));
  if (key === "revisions") renderRevisions(body, item);
}

function editForm(item) {
  const area = el("textarea", { rows: 22, spellcheck: "false", "aria-label": "Spec (JSON)" }, JSON.stringify(item.spec, null, 2));
  const error = el("p", { class: "error", role: "alert" });
  const save = async (event) => {
    event.preventDefault();
    error.textContent = "";
    let spec;
    try { spec = JSON.parse(area.value); } catch (err) { error.textContent = `Not valid JSON: ${err.message}`; return; }
    try {
      const saved = await api(`/api/${state.kind}/${item.name}`, { method: "PUT", body: { base_revision: item.revision, spec } });
      toast(`Saved ${saved.name} as revision ${saved.revision}`);
      await loadList();
      await select(saved.name);
    } catch (err) {
      error.textContent = err.status === 409
        ? `Someone saved a newer revision meanwhile (${err.message}). Reload, then apply your change again.`
        : `Not saved: ${err.message}`;
    }
  };
  return el("form", { onsubmit: save }, el("p", { class: "hint" }, `Saving creates revision ${item.revision + 1} on top of revision ${item.revision}.`),
    area, error, el("div", { class: "actions" }, el("button", { class: "btn primary", type: "submit" }, "Save new revision")));
}

async function renderRevisions(body, item) {
  body.replaceChildren(el("p", { class: "hint" }, "Loading revisions…"));
  let revisions, history;
  try {
    const page = await api(`/api/${state.kind}/${item.name}/revisions`);
    const rows = (page.items || page).slice().sort((a, b) => a.revision - b.revision);
    revisions = rows.map((r) => r.revision);
    // the audit trail: who made each revision, and when
    history = el("ol", { class: "history", "aria-label": "Revision history" }, ...rows.slice().reverse().map((r) =>
      el("li", {}, `revision ${r.revision} · ${fmtTime(r.created_at)} · by ${r.created_by || "?"}`)));
  } catch (err) { body.replaceChildren(el("p", { class: "error" }, err.message)); return; }
  if (revisions.length < 2) { body.replaceChildren(history, el("div", { class: "empty" }, "Only one revision so far — nothing to compare.")); return; }
  const options = (selected) => revisions.map((r) => el("option", { value: r, selected: r === selected }, `revision ${r}`));
  const from = el("select", { "aria-label": "From revision" }, ...options(revisions.at(-2)));
  const to = el("select", { "aria-label": "To revision" }, ...options(revisions.at(-1)));
  const out = el("div");
  const run = async () => {
    try {
      const diff = await api(`/api/${state.kind}/${item.name}/diff?from=${from.value}&to=${to.value}`);
      const rows = describeChanges(diff.changes);
      out.replaceChildren(rows.length ? el("table", { class: "diff" }, el("tbody", {}, ...rows.map((c) =>
        el("tr", {}, el("td", {}, c.path), el("td", { class: "from" }, c.from), el("td", { class: "to" }, c.to)))))
        : el("div", { class: "empty" }, "These revisions are identical."));
    } catch (err) { out.replaceChildren(el("p", { class: "error" }, err.message)); }
  };
  from.addEventListener("change", run); to.addEventListener("change", run);
  body.replaceChildren(history, el("div", { class: "form-row" }, el("label", {}, "From", from), el("label", {}, "To", to),
    el("button", { type: "button", class: "btn small", onclick: () => select(item.name, Number(from.value)) }, "Open 'from'")), out);
  run();
}

function setupImport() {
  const dialog = document.getElementById("import-dialog");
  const text = document.getElementById("import-text");
  const error = document.getElementById("import-error");
  document.getElementById("import-open").addEventListener("click", () => { error.textContent = ""; dialog.showModal(); text.focus(); });
  document.getElementById("import-cancel").addEventListener("click", () => dialog.close());
  document.getElementById("import-file").addEventListener("change", async (e) => {
    const file = e.target.files[0];
    if (file) text.value = await file.text();
  });
  document.getElementById("import-form").addEventListener("submit", async (event) => {
    event.preventDefault();
    const body = text.value.trim();
    if (!body) { error.textContent = "Paste a spec or pick a file first."; return; }
    const type = body.startsWith("{") || body.startsWith("[") ? "application/json" : "application/yaml";
    try {
      const result = await api("/api/import", { method: "POST", body, headers: { "Content-Type": type } });
      dialog.close();
      toast(`Imported ${summariseImport(result)}`);
      await loadList();
    } catch (err) { error.textContent = err instanceof ApiError ? err.message : String(err); }
  });
}

function summariseImport(result) {
  const items = result?.items || result?.imported || (Array.isArray(result) ? result : [result]);
  return items.map((i) => (i && i.name ? `${i.name}${i.revision ? " r" + i.revision : ""}` : "")).filter(Boolean).join(", ") || "the specs";
}

document.querySelectorAll('.tabs[aria-label="Kind"] button').forEach((button) => button.addEventListener("click", () => {
  document.querySelectorAll('.tabs[aria-label="Kind"] button').forEach((b) => b.setAttribute("aria-selected", String(b === button)));
  state.kind = button.dataset.kind;
  state.selected = null;
  detail.replaceChildren(el("div", { class: "empty" }, "Select an item to see its spec, revisions and differences."));
  loadList();
}));
let searchTimer;
document.getElementById("search").addEventListener("input", (e) => {
  clearTimeout(searchTimer);
  searchTimer = setTimeout(() => { state.query = e.target.value.trim(); loadList(); }, 200);
});
setupImport();
loadList();
