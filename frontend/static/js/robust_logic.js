// Pure layout of the robust-comparison pictures (issue 17.5): whiskers of the paired power change per variant
// and speed, and the tornado of one answer's drivers. No DOM here, so node --test can check it.

// Rows of the whisker chart: one per variant x speed with a finished paired change, in the API's order.
export function whiskerRows(changes) {
  return (changes || []).filter((c) => c.median_change_pct != null).map((c) => ({
    label: `${c.variant} @ ${c.speed_kmh} km/h`, p05: c.p05_change_pct, median: c.median_change_pct,
    p95: c.p95_change_pct, pCheaper: c.p_cheaper, verdict: c.verdict,
  }));
}

// A symmetric x range (percent) around zero that holds every whisker, with 10 % margin; at least +-1 %.
export function whiskerRange(rows) {
  const extent = Math.max(1, ...rows.flatMap((r) => [Math.abs(r.p05), Math.abs(r.p95)]));
  return [-1.1 * extent, 1.1 * extent];
}

// Pixel x of a value in [lo, hi] mapped onto [left, right].
export function scaleX(value, [lo, hi], left, right) {
  return left + ((value - lo) / (hi - lo)) * (right - left);
}

// Tornado bars of one change entry: drivers by |rank correlation|, strongest first, signed.
export function tornadoRows(entry) {
  return [...(entry?.drivers || [])].sort((a, b) => Math.abs(b.rank_correlation) - Math.abs(a.rank_correlation))
    .map((d) => ({ label: shortName(d.parameter), value: d.rank_correlation }));
}

// "materials.steel-clip-on-uhmwpe.mu_dynamic" -> "steel-clip-on-uhmwpe mu_dynamic" (the last two parts).
export function shortName(path) {
  const parts = String(path).split(".");
  return parts.slice(-2).join(" ");
}

// The entry whose driver ranking the tornado shows: the largest |median change| that is not "equal".
export function headlineEntry(changes) {
  const useful = (changes || []).filter((c) => c.median_change_pct != null && c.verdict !== "equal");
  return useful.sort((a, b) => Math.abs(b.median_change_pct) - Math.abs(a.median_change_pct))[0] || null;
}

// uPlot columns of an ensemble's band: speeds (with the measured speed merged in, sorted), p05, median, p95
// torque, and the measured torque only at its own speed (null elsewhere).
export function bandSeries(speeds, measured) {
  // measured: one point {speed_kmh, torque_nm}, a list of them (the calibration point, a stored measurement) or null
  const points = (Array.isArray(measured) ? measured : [measured]).filter(Boolean);
  const xs = [...new Set([...(speeds || []).map((s) => s.speed_kmh), ...points.map((p) => p.speed_kmh)])]
    .sort((a, b) => a - b);
  const at = (x, key) => (speeds.find((s) => s.speed_kmh === x) || {})[key] ?? null;
  const measuredAt = (x) => points.filter((p) => p.speed_kmh === x).at(-1)?.torque_nm ?? null;
  return [xs, xs.map((x) => at(x, "p05_torque_nm")), xs.map((x) => at(x, "median_torque_nm")),
    xs.map((x) => at(x, "p95_torque_nm")), xs.map(measuredAt)];
}

export function measuredPoint(series) {
  // A stored measurement's point on the torque-speed plot: the mean speed (km/h) and the mean sprocket torque
  // (N·m) of its series (GET /api/measurements/{id}?series=true; the import already cut it to its window).
  const torque = series?.sprocket_torque_nm || [];
  const speed = series?.speed_kmh || [];
  if (!torque.length || torque.length !== speed.length) return null;
  const mean = (values) => values.reduce((a, b) => a + b, 0) / values.length;
  return { speed_kmh: mean(speed), torque_nm: mean(torque), n: torque.length };
}
