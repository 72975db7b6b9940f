// The run page's "Where the power goes" section: the loss budget as a stacked bar with a legend (W and %).
import { el, fmt } from "./api.js";
import { budgetSegments, familyTotals } from "./loss_logic.js";

// styles set through the CSSOM, not style attributes, so that a strict content security policy allows them
const styled = (node, style) => Object.assign(node.style, style) && node;
const swatch = (color) => styled(el("span", { class: "swatch" }), { background: color });

/** Fill the section from the run's summary; it stays hidden when the run has no budget. */
export function renderLosses(summary) {
  const box = document.getElementById("losses");
  const bar = budgetSegments(summary?.loss_budget);
  if (!box || !bar) return;
  box.hidden = false;
  const [a, b] = bar.window_s || [null, null];
  document.getElementById("losses-note").textContent =
    `Mean power over ${fmt(a, 2)}–${fmt(b, 2)} s: motor ${fmt(bar.motor_w, 1)} W. ` +
    `Stored energy change ${fmt(bar.stored_change_w, 1)} W; not explained (remainder) ` +
    `${fmt(bar.remainder_w, 1)} W (${fmt(bar.remainder_pct, 2)} %).`;
  const segments = bar.segments.filter((s) => s.watts > 0).map((s) =>
    styled(el("span", { class: "loss-seg", title: `${s.label}: ${fmt(s.watts, 1)} W (${fmt(100 * s.share, 1)} %)`,
      "data-name": s.name }), { flexGrow: String(s.watts), background: s.color }));
  document.getElementById("losses-bar").replaceChildren(...segments);
  const families = familyTotals(summary.loss_budget).map((f) =>
    el("li", {}, swatch(f.color),
      `${f.label}: ${fmt(f.watts, 1)} W (${fmt((100 * f.watts) / bar.motor_w, 1)} %)`));
  const rows = bar.segments.map((s) =>
    el("tr", {}, el("td", {}, swatch(s.color), s.label),
      el("td", { class: "num" }, fmt(s.watts, 1)), el("td", { class: "num" }, fmt(100 * s.share, 1))));
  document.getElementById("losses-legend").replaceChildren(...families);
  document.getElementById("losses-table").replaceChildren(
    el("thead", {}, el("tr", {}, el("th", {}, "mechanism"), el("th", { class: "num" }, "W"), el("th", { class: "num" }, "% of motor"))),
    el("tbody", {}, ...rows));
}
