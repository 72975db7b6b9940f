// The terramechanics calculator: one track at one slip, and the slip curve.
import { api, el, fmt } from "./api.js";
import { lineChart } from "./plot.js";

const form = document.getElementById("terra-form");
const error = document.getElementById("terra-error");
const NUMBER_FIELDS = ["width_m", "contact_length_m", "mass_kg", "slip", "grouser_height_m", "grouser_spacing_m", "max_sinkage_m"];
const RESULTS = [
  ["load_n", "Load", "N", 0], ["pressure_pa", "Ground pressure", "Pa", 0], ["sinkage_m", "Sinkage", "m", 3],
  ["compaction_resistance_n", "Compaction resistance", "N", 1], ["tractive_effort_n", "Tractive effort", "N", 1],
  ["max_tractive_effort_n", "Max tractive effort", "N", 1], ["drawbar_pull_n", "Drawbar pull", "N", 1],
  ["shear_strength_pa", "Shear strength", "Pa", 0], ["side_wall_thrust_n", "Side-wall thrust", "N", 1],
];
let chart = null;

function caseFromForm() {
  const body = { soil: document.getElementById("soil").value };
  for (const id of NUMBER_FIELDS) {
    const raw = document.getElementById(id).value;
    if (raw !== "" && Number(raw) > 0 || (id === "slip" && raw !== "")) body[id] = Number(raw);
  }
  return body;
}

async function calculate(event) {
  event?.preventDefault();
  error.textContent = "";
  const body = caseFromForm();
  if (!body.soil) { error.textContent = "Choose a snow."; return; }
  try {
    const [one, curve] = await Promise.all([
      api("/api/terra/track", { method: "POST", body }),
      api("/api/terra/curve", { method: "POST", body: { ...body, slip_points: 41 } }),
    ]);
    renderResults(one);
    if (window.uPlot) {
      chart = chart || lineChart(document.getElementById("plot-slip"), { xLabel: "slip (-)", yLabel: "N",
        series: [{ label: "tractive effort" }, { label: "drawbar pull", color: "#2aa876" }] });
      chart.set([curve.slip, curve.tractive_effort_n, curve.drawbar_pull_n]);
    }
  } catch (err) { error.textContent = err.message; }
}

function renderResults(result) {
  const list = document.getElementById("terra-results");
  const rows = RESULTS.filter(([key]) => result[key] != null).flatMap(([key, label, unit, digits]) =>
    [el("dt", {}, label), el("dd", {}, `${fmt(result[key], digits)} ${unit}`)]);
  rows.push(el("dt", {}, "Mobile"), el("dd", {}, result.mobile ? "yes — drawbar pull ≥ 0" : "no — the track digs in"));
  for (const note of result.notes || []) rows.push(el("dt", {}, "Note"), el("dd", { class: "hint" }, note));
  list.replaceChildren(...rows);
}

async function loadSoils() {
  const select = document.getElementById("soil");
  try {
    const page = await api("/api/terra/soils");
    const usable = (page.items || []).filter((s) => s.usable !== false);
    select.replaceChildren(...usable.map((s) => el("option", { value: s.name }, s.title || s.name)));
    const note = () => {
      const soil = usable.find((s) => s.name === select.value);
      document.getElementById("soil-note").textContent = soil?.source || "";
    };
    select.addEventListener("change", note);
    note();
    if (!usable.length) select.replaceChildren(el("option", { value: "" }, "No usable snow in the library"));
  } catch (err) {
    select.replaceChildren(el("option", { value: "" }, "Soil library unavailable"));
    error.textContent = err.message;
  }
}

form.addEventListener("submit", calculate);
await loadSoils();
if (document.getElementById("soil").value) calculate();
