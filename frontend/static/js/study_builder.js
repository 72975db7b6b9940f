// The study builder on /studies: base assembly, axes of template parameters and materials, speeds; it shows the
// number of jobs and an estimated time, and writes the study file into the spec text area (editable, downloadable).
import { api, el } from "./api.js";
import { medianCost, parseNumbers, studyYaml, summaryLine } from "./builder_logic.js";

const $ = (id) => document.getElementById(id);
const WORKERS = 1; // embedded mode runs one worker; a team server may run more (the estimate says which it assumed)
const state = { menu: null, axes: [], cost: { value: null, n: 0 } };

function fmtNumber(value) {
  return value == null ? "–" : String(value);
}

/** Every path a change may name: parameters (unit, bounds, current value) and contacts (current material). */
function choices() {
  if (!state.menu) return [];
  const params = state.menu.parameters.map((p) => ({ ...p, label:
    `${p.path} = ${fmtNumber(p.value)}${p.unit ? ` ${p.unit}` : ""} (${fmtNumber(p.min)} … ${fmtNumber(p.max)})` }));
  const contacts = state.menu.contacts.map((c) => ({ ...c, kind: "material", label: `${c.path} = ${c.value} (material)` }));
  return [...params, ...contacts];
}

function model() {
  const speeds = parseNumbers($("builder-speeds").value);
  const window = [Number($("builder-window-a").value), Number($("builder-window-b").value)];
  return {
    name: $("builder-name").value.trim() || "my-study",
    description: $("builder-description").value.trim(),
    base: { assembly: $("builder-base").value },
    speeds_kmh: speeds.values,
    badSpeeds: speeds.bad,
    settings: { end_time_s: Number($("builder-end").value), window_s: window },
    grid: state.axes.map((axis) => ({ axis: axis.axis, options: axis.options })),
  };
}

function refresh() {
  const current = model();
  $("builder-summary").textContent = current.base.assembly ? summaryLine(current, state.cost, WORKERS) : "";
  $("builder-error").textContent = current.badSpeeds.length ? `speeds: not numbers: ${current.badSpeeds.join(", ")}` : "";
  $("builder-write").disabled = !current.base.assembly || current.speeds_kmh.length === 0;
}

function changeText(changes) {
  const entries = Object.entries(changes);
  return entries.length ? entries.map(([path, value]) => `${path} = ${value}`).join(", ") : "the base's own values";
}

function optionRow(axis, option, index) {
  const name = el("input", { class: "option-name", value: option.name, size: 14, "aria-label": "Option name" });
  name.addEventListener("input", () => { option.name = name.value.trim(); refresh(); });
  const remove = el("button", { type: "button", class: "btn small", title: "Remove this option" }, "×");
  remove.addEventListener("click", () => { axis.options.splice(index, 1); render(); });
  return el("div", { class: "builder-option", "data-option": index }, name,
    el("span", { class: "changes" }, changeText(option.changes)), remove);
}

/** The value control of a choice: a number field with its bounds, or the library's materials. */
function valueControl(choice) {
  if (choice && choice.kind === "material") {
    return el("select", { class: "axis-value", "aria-label": "Material" },
      ...state.menu.materials.map((m) => el("option", { value: m, selected: m === choice.value ? "" : null }, m)));
  }
  const attrs = { class: "axis-value", type: "number", "aria-label": "Value", step: choice && choice.kind === "int" ? 1 : "any" };
  if (choice && choice.min != null) attrs.min = choice.min;
  if (choice && choice.max != null) attrs.max = choice.max;
  return el("input", { ...attrs, value: choice ? fmtNumber(choice.value) : "" });
}

function addChange(axis, choice, control, error) {
  const raw = control.value;
  const value = choice.kind === "material" ? raw : Number(raw);
  if (choice.kind !== "material") {
    const outside = !Number.isFinite(value) || (choice.min != null && value < choice.min) || (choice.max != null && value > choice.max);
    if (outside || (choice.kind === "int" && !Number.isInteger(value))) {
      error.textContent = `${choice.path}: ${raw} is not ${choice.kind === "int" ? "an integer" : "a number"} in ${fmtNumber(choice.min)} … ${fmtNumber(choice.max)}`;
      return;
    }
  }
  axis.options[axis.options.length - 1].changes[choice.path] = value;
  render();
}

function axisCard(axis, index) {
  const all = choices();
  const name = el("input", { class: "axis-name", value: axis.axis, size: 14, "aria-label": "Axis name" });
  name.addEventListener("input", () => { axis.axis = name.value.trim(); refresh(); });
  const pick = el("select", { class: "axis-param", "aria-label": "Parameter or contact" },
    ...all.map((c) => el("option", { value: c.path }, c.label)));
  const chosen = () => all.find((c) => c.path === pick.value);
  const slot = el("span", {}, valueControl(all[0]));
  const error = el("span", { class: "error" });
  pick.addEventListener("change", () => slot.replaceChildren(valueControl(chosen())));
  const add = el("button", { type: "button", class: "btn small add-change" }, "Add to the last option");
  add.addEventListener("click", () => addChange(axis, chosen(), slot.firstChild, error));
  const more = el("button", { type: "button", class: "btn small add-option" }, "New option");
  more.addEventListener("click", () => { axis.options.push({ name: `option-${axis.options.length + 1}`, changes: {} }); render(); });
  const drop = el("button", { type: "button", class: "btn small danger" }, "Remove axis");
  drop.addEventListener("click", () => { state.axes.splice(index, 1); render(); });
  return el("div", { class: "builder-axis", "data-axis": index },
    el("div", { class: "form-row" }, el("label", {}, "Axis ", name), drop),
    ...axis.options.map((option, i) => optionRow(axis, option, i)),
    el("div", { class: "form-row" }, el("label", {}, "Change ", pick), el("label", {}, "to ", slot), add, more, error));
}

function render() {
  $("builder-axes").replaceChildren(...state.axes.map(axisCard));
  refresh();
}

async function pickBase() {
  const name = $("builder-base").value;
  state.menu = null;
  state.axes = [];
  $("builder-add-axis").disabled = true;
  render();
  if (!name) return;
  try {
    state.menu = await api(`/api/studies/axes?assembly=${encodeURIComponent(name)}`);
    $("builder-add-axis").disabled = false;
  } catch (err) {
    $("builder-error").textContent = `Could not read what ${name} can vary: ${err.message}`;
  }
}

function writeFile() {
  const text = studyYaml(model());
  const spec = $("spec-text");
  spec.value = text;
  spec.dispatchEvent(new Event("input"));
  const link = $("builder-download");
  if (link.href.startsWith("blob:")) URL.revokeObjectURL(link.href);
  link.href = URL.createObjectURL(new Blob([text], { type: "application/yaml" }));
  link.download = `${model().name}.yaml`;
  link.removeAttribute("aria-disabled");
  $("new-study").scrollIntoView({ behavior: "smooth", block: "start" });
}

export async function startBuilder() {
  try {
    const [assemblies, finished] = await Promise.all([
      api("/api/assemblies?limit=500"), api("/api/jobs?state=succeeded&limit=100")]);
    $("builder-base").replaceChildren(el("option", { value: "" }, "…"),
      ...(assemblies.items || []).map((a) => el("option", { value: a.name }, a.name)));
    state.cost = medianCost(finished.items);
  } catch (err) {
    $("builder-error").textContent = `Could not load the assemblies: ${err.message}`;
  }
  $("builder-base").addEventListener("change", pickBase);
  $("builder-add-axis").addEventListener("click", () => {
    state.axes.push({ axis: `axis-${state.axes.length + 1}`, options: [{ name: "base", changes: {} }] });
    render();
  });
  for (const id of ["builder-name", "builder-speeds", "builder-end", "builder-window-a", "builder-window-b"]) {
    $(id).addEventListener("input", refresh);
  }
  $("builder-write").addEventListener("click", writeFile);
}
