// One study at its stable URL: progress as a whole, the comparison table, overlaid torque-speed curves.
import { api, el, fmt, fmtTime, badge, toast } from "./api.js";
import {
  changeMark, describeVariant, fmtPct, groupRows, nameParts, plural, stateCounts, studyActive, studyCurves, studyPending,
} from "./logic.js";
import { lineChart } from "./plot.js";
import { renderRobust, savePng } from "./robust.js";
import { specForm } from "./spec_form.js";

const studyId = document.getElementById("study-id").textContent.trim();
const error = document.getElementById("study-error");
const cancelButton = document.getElementById("study-cancel");
// distinct colours for up to 10 variants; beyond that they repeat dashed
const PALETTE = ["#2f6fde", "#e0712c", "#2aa876", "#9b59b6", "#c0392b", "#16a2b8", "#8c6d1f", "#d6409f", "#5c6877", "#1d2633"];
let timer, chart = null, chartKey = "";

function variantName(name) {
  return nameParts(name).flatMap((part, i) => (i ? [el("wbr"), part] : [part]));
}

function renderHead(view) {
  document.title = `Study ${view.id} ${view.name} · telasto`;
  document.getElementById("study-name").textContent = view.name;
  const state = document.getElementById("study-state");
  state.className = `badge ${view.progress.state}`;
  state.textContent = view.progress.state;
  const s = view.settings || {};
  const averaged = Array.isArray(s.window_s) ? `, averaged over ${s.window_s[0]}–${s.window_s[1]} s` : "";
  document.getElementById("study-meta").replaceChildren(
    `Base `, el("strong", {}, view.base_assembly),
    ` r${view.base_revision} · ${plural(view.n_variants, "variant")} × ${plural(view.speeds_kmh.length, "speed")} (${view.speeds_kmh.join(", ")} km/h)`,
    ` · ${s.end_time_s ?? "?"} s runs${averaged} · by ${view.created_by}, ${fmtTime(view.created_at)}`,
    view.description ? el("span", { class: "desc" }, ` — ${view.description}`) : "");
  cancelButton.hidden = !studyActive(view.progress);
  document.getElementById("extend-panel").hidden = view.progress.state === "cancelled";
}

function renderProgress(progress) {
  const pct = Math.round(100 * Math.min(Math.max(progress.fraction || 0, 0), 1));
  const bar = document.getElementById("study-progress");
  bar.setAttribute("aria-valuenow", String(pct));
  bar.querySelector("span").style.width = `${pct}%`;
  document.getElementById("study-progress-text").textContent =
    `${progress.finished} of ${progress.total} runs finished · ${pct} %`;
  document.getElementById("study-counts").replaceChildren(...stateCounts(progress).map(([state, n]) =>
    el("span", { class: "count", "data-state": state }, badge(state), el("span", { class: "n" }, String(n)))));
}

function changeCell(row, baseline, pctKey, sigmaKey) {
  const mark = changeMark(row, baseline);
  if (row.mean_torque_nm == null) return el("td", { class: "num chg-cell" }, "–");
  if (mark === "baseline") return el("td", { class: "num chg-cell" }, el("span", { class: "chg base" }, "baseline"));
  const text = fmtPct(row[pctKey], row[sigmaKey]);
  const ns = mark === "ns" && pctKey === "torque_change_pct";
  return el("td", { class: `num chg-cell${ns ? " is-ns" : ""}` },
    el("span", { class: `chg ${pctKey === "torque_change_pct" ? mark : "plain"}`,
      title: ns ? "not significant: within the run-to-run noise" : null }, text),
    ns ? el("abbr", { class: "ns-tag", title: "not significant: |Δ| ≤ k·σ, within the run-to-run noise" }, "n.s.") : null);
}

function renderTable(view) {
  const cmp = view.comparison || {};
  const rankOf = new Map((cmp.ranking || []).map((r) => [r.variant, r.rank]));
  const changesOf = new Map((view.variants || []).map((v) => [v.name, describeVariant(v.changes)]));
  const groups = groupRows(cmp.rows, (view.variants || []).map((v) => v.name));
  const rows = [];
  for (const group of groups) {
    group.rows.forEach((row, i) => {
      const cells = [];
      if (i === 0) {
        const span = group.rows.length;
        const rank = rankOf.get(group.variant);
        cells.push(el("td", { class: "num rank", rowspan: span }, rank ? String(rank) : "–"),
          el("th", { scope: "rowgroup", rowspan: span, class: "variant" }, ...variantName(group.variant),
            ...(changesOf.get(group.variant) || []).map((c) => el("div", { class: "hint change" }, c))));
      }
      const finished = row.state === "succeeded";
      cells.push(
        el("td", { class: "num" }, `${fmt(row.speed_kmh, 0)} km/h`),
        el("td", {}, row.job_id ? el("a", { href: `/runs/${row.job_id}` }, `#${row.job_id}`) : "–", " ",
          finished ? null : badge(row.state),
          row.steady === false ? el("span", { class: "badge failed unsteady", title: (row.unsteady_reasons || []).join("; ") },
            "unsteady") : null),
        el("td", { class: "num" }, finished ? `${fmt(row.mean_torque_nm, 3)} ± ${fmt(row.torque_sigma_nm, 3)}` : "–"),
        el("td", { class: "num" }, finished ? `${fmt(row.power_w, 1)} ± ${fmt(row.power_sigma_w, 1)}` : "–"),
        changeCell(row, cmp.baseline, "torque_change_pct", "torque_change_sigma_pct"),
        changeCell(row, cmp.baseline, "power_change_pct", "power_change_sigma_pct"),
        el("td", { class: "num" }, row.rank_at_speed ? String(row.rank_at_speed) : "–"));
      rows.push(el("tr", { class: i === 0 ? "group-start" : null, "data-variant": row.variant,
        "data-speed": row.speed_kmh, "data-mark": changeMark(row, cmp.baseline) }, ...cells));
    });
  }
  document.querySelector("#comparison tbody").replaceChildren(...rows);
  const anyResult = (cmp.rows || []).some((r) => r.mean_torque_nm != null);
  const empty = document.getElementById("comparison-empty");
  empty.hidden = anyResult;
  empty.textContent = studyPending(view.progress) ? "No results yet: the table fills in as the runs finish."
    : view.progress.state === "cancelled" ? "No results: the study was cancelled before any run finished."
      : "No results: none of the study's runs succeeded.";
  document.getElementById("comparison-note").textContent =
    `baseline: ${cmp.baseline ?? "–"} · significant when |Δ| > ${cmp.significance_k ?? 1}·σ`;
}

function renderRanking(view) {
  const list = document.getElementById("ranking");
  list.replaceChildren(...(view.comparison?.ranking || []).map((r) => el("li", { class: r.is_baseline ? "is-baseline" : null },
    el("span", { class: "rank-no" }, r.rank ? String(r.rank) : "–"),
    el("span", { class: "rank-name" }, ...variantName(r.variant), r.is_baseline ? el("span", { class: "hint" }, " (baseline)") : null),
    el("span", { class: "rank-val" }, r.is_baseline && r.mean_torque_change_pct != null ? "±0 %" : fmtPct(r.mean_torque_change_pct, null)),
    el("span", { class: "hint" }, r.is_baseline ? "" : r.speeds_compared
      ? `significant at ${r.significant_at.length} of ${plural(r.speeds_compared, "speed")}` : "no results yet"))));
}

function renderCurves(view) {
  const curves = view.comparison?.curves || [];
  const data = studyCurves(curves);
  const hasData = data[0].length > 0;
  document.getElementById("curves-empty").hidden = hasData;
  document.getElementById("plot-curves").hidden = !hasData;
  if (!window.uPlot || !hasData) return;
  const key = curves.map((c) => c.variant).join("|");
  if (!chart || key !== chartKey) {
    chart = lineChart(document.getElementById("plot-curves"), { xLabel: "speed (km/h)", yLabel: "mean sprocket torque (N·m)",
      height: 280, series: curves.map((c, i) => ({ label: c.variant, points: true, spanGaps: true, width: 2,
        color: PALETTE[i % PALETTE.length], dash: i >= PALETTE.length ? [6, 4] : undefined })) });
    chartKey = key;
  }
  chart.set(data);
}

function render(view) {
  renderHead(view);
  renderProgress(view.progress);
  renderTable(view);
  renderRanking(view);
  renderCurves(view);
}

function showMissing(message) {
  document.getElementById("study-state").hidden = true;
  document.getElementById("study-meta").textContent = message;
  document.querySelector(".page-head .actions").hidden = true;
  document.querySelectorAll("main > section.panel, main > .grid2").forEach((n) => { n.hidden = true; });
  document.querySelector("main").append(el("section", { class: "panel notfound" },
    el("p", { class: "big-404", "aria-hidden": "true" }, "404"),
    el("p", {}, el("a", { class: "btn primary", href: "/studies" }, "Back to all studies"))));
}

async function refresh() {
  clearTimeout(timer);
  try {
    const view = await api(`/api/studies/${studyId}`);
    error.textContent = "";
    render(view);
    const robust = await api(`/api/studies/${studyId}/robust`).catch(() => null);
    renderRobust(robust);
    if (studyPending(view.progress) || (robust && robust.changes.length && !robust.complete)) {
      timer = setTimeout(refresh, 1500);
    }
  } catch (err) {
    if (err.status === 404) { showMissing(`There is no study ${studyId}.`); return; }
    error.textContent = `Could not load the study: ${err.message}. Retrying…`;
    timer = setTimeout(refresh, 4000);
  }
}

cancelButton.addEventListener("click", async () => {
  if (!window.confirm("Cancel every unfinished run of this study?")) return;
  cancelButton.disabled = true;
  try { render(await api(`/api/studies/${studyId}/cancel`, { method: "POST" })); toast(`Study ${studyId} cancelled`); }
  catch (err) { toast(`Could not cancel: ${err.message}`, "bad"); }
  finally { cancelButton.disabled = false; }
});
specForm({ text: "extend-text", result: "extend-result", error: "extend-error", confirmWrap: "extend-confirm-wrap",
  confirm: "extend-confirm", confirmText: "extend-confirm-text", submit: "extend-submit" }, {
  submitPath: `/api/studies/${studyId}/variants`,
  onDone: (view) => {
    const before = new Set([...document.querySelectorAll("#comparison tbody tr")].map((r) => r.dataset.variant));
    render(view);
    const added = (view.variants || []).filter((v) => !before.has(v.name)).length;
    document.getElementById("extend-text").value = "";
    document.getElementById("extend-result").textContent =
      `Added: ${plural(added, "variant")}, now ${plural(view.progress.total, "run")} in all; the table fills in as they finish.`;
    toast(`Study ${studyId}: ${plural(view.progress.total - view.progress.finished, "run")} to go`);
    refresh();
  },
});
document.getElementById("robust-whiskers-png").addEventListener("click", () =>
  savePng("robust-whiskers", `study-${studyId}-power-change.png`));
document.getElementById("robust-tornado-png").addEventListener("click", () =>
  savePng("robust-tornado", `study-${studyId}-drivers.png`));
document.getElementById("robust-band-png").addEventListener("click", () =>
  savePng("plot-robust-band", `study-${studyId}-baseline-band.png`));
refresh();
