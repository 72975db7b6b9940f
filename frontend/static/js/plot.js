// uPlot wrapper: a line chart sized to its container with a numeric (not time) x axis; a series with
// `scale: "y2"` is drawn against a second axis on the right (labelled `y2Label`).
export const COLORS = ["#2f6fde", "#e0712c", "#2aa876", "#9b59b6", "#c0392b", "#16a2b8"];

export function lineChart(container, { xLabel, yLabel, y2Label, series, height = 230 }) {
  container.replaceChildren();
  const width = Math.max(container.clientWidth || 480, 280);
  const opts = {
    width, height,
    scales: { x: { time: false } },
    axes: [{ label: xLabel }, { label: yLabel },
      ...(series.some((s) => s.scale === "y2") ? [{ label: y2Label, scale: "y2", side: 1, grid: { show: false } }] : [])],
    series: [{ label: xLabel }, ...series.map((s, i) => ({
      label: s.label, stroke: s.color || COLORS[i % COLORS.length], width: s.width || 1.5, scale: s.scale || "y",
      spanGaps: s.spanGaps ?? false, dash: s.dash, points: { show: s.points ?? false, ...(s.pointSize ? { size: s.pointSize } : {}) },
      // line: false draws the points only (separate measured points are not joined into a curve)
      ...(s.line === false ? { paths: () => null } : {}),
    }))],
    legend: { live: true },
  };
  const empty = [[], ...series.map(() => [])];
  const chart = new window.uPlot(opts, empty, container);
  const resize = () => chart.setSize({ width: Math.max(container.clientWidth, 280), height });
  window.addEventListener("resize", resize);
  return { set: (data) => chart.setData(data), chart };
}
