// The study page's robust comparison (issue 17.5): whiskers of the paired power change (median, 90 %
// interval) with P(cheaper) per variant and speed, a tornado chart of what drives the headline answer and the
// baseline's torque-speed band (uPlot). Drawn on canvases, so "Save PNG" is the canvas itself.
import { el, fmt } from "./api.js";
import { lineChart } from "./plot.js";
import { bandSeries, headlineEntry, scaleX, tornadoRows, whiskerRange, whiskerRows } from "./robust_logic.js";

const ROW_H = 26, LEFT = 230, RIGHT_PAD = 140;
let bandChart = null;  // the baseline band's uPlot, made on the first render

function drawBand(bands) {
  if (!window.uPlot || !(bands || []).length) return;
  bandChart = bandChart || lineChart(document.getElementById("plot-robust-band"), { xLabel: "speed (km/h)",
    yLabel: "torque (N·m)", height: 240, series: [
      { label: "p05", color: "#9aa5b1", dash: [4, 4], spanGaps: true },
      { label: "median", width: 2, points: true, spanGaps: true },
      { label: "p95", color: "#9aa5b1", dash: [4, 4], spanGaps: true }] });
  bandChart.set(bandSeries(bands, null).slice(0, 4));  // x, p05, median, p95 (no measured series here)
}

function canvasFor(id, rows) {
  const canvas = document.getElementById(id);
  canvas.width = Math.max((canvas.parentElement.clientWidth || 720) - 40, 480);
  canvas.height = 40 + ROW_H * Math.max(rows, 1);
  const ctx = canvas.getContext("2d");
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.font = "12px sans-serif";
  return { canvas, ctx };
}

function zeroAxis(ctx, range, right, height, unit) {
  const x0 = scaleX(0, range, LEFT, right);
  ctx.strokeStyle = "#888";
  ctx.beginPath(); ctx.moveTo(x0, 8); ctx.lineTo(x0, height - 20); ctx.stroke();
  ctx.fillStyle = "#444";
  ctx.fillText(`${fmt(range[0], 1)} ${unit}`, LEFT, height - 6);
  ctx.fillText(`${fmt(range[1], 1)} ${unit}`, right - 40, height - 6);
}

export function drawWhiskers(changes) {
  const rows = whiskerRows(changes);
  const { canvas, ctx } = canvasFor("robust-whiskers", rows.length);
  const right = canvas.width - RIGHT_PAD, range = whiskerRange(rows);
  zeroAxis(ctx, range, right, canvas.height, "% power");
  rows.forEach((r, i) => {
    const y = 20 + i * ROW_H;
    const color = r.verdict === "cheaper" ? "#2aa876" : r.verdict === "dearer" ? "#c0392b" : "#5c6877";
    ctx.fillStyle = "#222"; ctx.fillText(r.label, 6, y + 4);
    ctx.strokeStyle = color; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(scaleX(r.p05, range, LEFT, right), y); ctx.lineTo(scaleX(r.p95, range, LEFT, right), y);
    ctx.stroke(); ctx.lineWidth = 1;
    ctx.fillStyle = color;
    ctx.beginPath(); ctx.arc(scaleX(r.median, range, LEFT, right), y, 4, 0, 2 * Math.PI); ctx.fill();
    ctx.fillStyle = "#222"; ctx.fillText(`P(cheaper) ${Math.round(100 * r.pCheaper)} %`, right + 8, y + 4);
  });
  return rows.length;
}

export function drawTornado(changes) {
  const entry = headlineEntry(changes);
  const rows = tornadoRows(entry);
  const { canvas, ctx } = canvasFor("robust-tornado", rows.length);
  const right = canvas.width - RIGHT_PAD, range = [-1, 1];
  zeroAxis(ctx, range, right, canvas.height, "rank corr.");
  rows.forEach((r, i) => {
    const y = 20 + i * ROW_H, x0 = scaleX(0, range, LEFT, right), x = scaleX(r.value, range, LEFT, right);
    ctx.fillStyle = "#222"; ctx.fillText(r.label, 6, y + 4);
    ctx.fillStyle = r.value < 0 ? "#2f6fde" : "#e0712c";
    ctx.fillRect(Math.min(x0, x), y - 8, Math.abs(x - x0), 16);
  });
  document.getElementById("tornado-what").textContent = entry ? `${entry.variant} at ${entry.speed_kmh} km/h` : "–";
}

function tableRows(changes) {
  return (changes || []).map((c) => el("tr", {},
    el("td", {}, c.variant), el("td", { class: "num" }, String(c.speed_kmh)),
    el("td", { class: "num" }, c.median_change_pct == null ? "–"
      : `${fmt(c.median_change_pct, 1)} % [${fmt(c.p05_change_pct, 1)}, ${fmt(c.p95_change_pct, 1)}]`),
    el("td", { class: "num" }, c.p_cheaper == null ? "–" : `${Math.round(100 * c.p_cheaper)} %`),
    el("td", {}, c.verdict || c.reason || "–"), el("td", { class: "num" }, `${c.n_pairs}`)));
}

function bandText(band, stem, digits) {
  const m = band[`median_${stem}`];
  return m == null ? "–" : `${fmt(m, digits)} [${fmt(band[`p05_${stem}`], digits)}, ${fmt(band[`p95_${stem}`], digits)}]`;
}

function bandRows(bands) {
  return (bands || []).map((b) => el("tr", {}, el("td", { class: "num" }, `${b.speed_kmh} km/h`),
    el("td", { class: "num" }, bandText(b, "torque_nm", 2)), el("td", { class: "num" }, bandText(b, "power_w", 0))));
}

export function renderRobust(robust) {
  const panel = document.getElementById("robust-panel");
  panel.hidden = !(robust && robust.changes && robust.changes.length);
  if (panel.hidden) return;
  document.getElementById("robust-note").textContent =
    `${robust.samples} samples (seed ${robust.seed}) · ${robust.complete ? "complete" : `${robust.pending_jobs} runs to go`}`;
  document.querySelector("#robust-table tbody").replaceChildren(...tableRows(robust.changes));
  document.querySelector("#robust-band tbody").replaceChildren(...bandRows(robust.baseline_band));
  document.getElementById("robust-ranking").replaceChildren(...(robust.ranking || []).map((r) =>
    el("li", {}, `${r.variant}: ${fmt(r.mean_median_power_change_pct, 1)} % power`)));
  drawWhiskers(robust.changes);
  drawTornado(robust.changes);
  drawBand(robust.baseline_band);
}

export function savePng(canvasId, name) {
  // a canvas id, or the id of a uPlot's container (its canvas is inside)
  const node = document.getElementById(canvasId);
  const canvas = node.tagName === "CANVAS" ? node : node.querySelector("canvas");
  if (!canvas) return;
  const link = el("a", { href: canvas.toDataURL("image/png"), download: name });
  document.body.append(link);
  link.click();
  link.remove();
}
