// The run page's "Vehicle" section (type 2 road / type 3 snow runs only): summary cards and plots over time
// from the results CSV. The section stays hidden for a type-1 run.
import { el } from "./api.js";
import { COLORS, lineChart } from "./plot.js";
import { hasValues, plotData, plotSeries, vehicleCards, vehiclePlots } from "./vehicle_logic.js";

const section = () => document.getElementById("vehicle");

function cardNode({ label, value, unit, note }) {
  return el("div", { class: "metric" }, el("div", { class: "label" }, label),
    el("div", {}, el("span", { class: "value" }, value), el("span", { class: "unit" }, unit)),
    note ? el("div", { class: "note" }, note) : null);
}

/** Show the section before the outputs exist (a vehicle run still running). */
export function showVehiclePending() {
  const box = section();
  if (!box || !box.hidden) return;
  box.hidden = false;
  document.getElementById("vehicle-note").textContent = "The vehicle outputs appear when the run has finished.";
}

function chartSeries(plot, span) {
  return plotSeries(plot, span).map((line) => ({
    label: line.label, scale: line.axis === 2 ? "y2" : "y", color: COLORS[line.of % COLORS.length],
    width: line.mean ? 2.5 : 1.5, dash: line.mean ? [6, 4] : undefined,
  }));
}

function drawPlot(grid, plot, columns, span) {
  const data = plotData(columns, plot, span);
  const box = el("div", { id: `plot-${plot.id}`, class: "plot" });
  const panel = el("section", { class: "panel", "aria-label": plot.title, "data-plot": plot.id },
    el("h3", {}, plot.title), box);
  grid.append(panel);
  if (!hasValues(data)) {
    box.replaceWith(el("p", { class: "hint" }, "No samples of this output in the results."));
    return;
  }
  const chart = lineChart(box, { xLabel: "time (s)", yLabel: plot.yLabel, y2Label: plot.y2Label,
    series: chartSeries(plot, span) });
  chart.set(data);
}

/** Fill the section from the finished run's summary and result columns (null: the CSV could not be read). */
export function renderVehicle(summary, columns, span) {
  const box = section();
  if (!box) return;
  box.hidden = false;
  document.getElementById("vehicle-cards").replaceChildren(...(summary ? vehicleCards(summary).map(cardNode) : []));
  const grid = document.getElementById("vehicle-plots");
  grid.replaceChildren();
  const [a, b] = span;
  const note = document.getElementById("vehicle-note");
  note.textContent = `Window means over ${a}–${b} s; dashed lines in the plots mark them.`;
  if (summary?.window_steady === false) {
    note.textContent += ` The window is NOT steady (${summary.steady_reason || "drift"}): its means are not a steady value.`;
    note.classList.add("warn");
  }
  if (!columns?.time_s?.length) {
    note.textContent = `No results to plot (the run has none, or they could not be read).${summary ? " The cards show its summary." : ""}`;
    return;
  }
  if (!window.uPlot) return;
  for (const plot of vehiclePlots(summary?.kind)) drawPlot(grid, plot, columns, span);
}
