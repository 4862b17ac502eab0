// Charts on uPlot (vendored in web/vendor/uplot): per-step lines with a hover legend, and
// mean ± one standard deviation bands for the six-setting comparison.

// Okabe & Ito's colour-blind-safe palette.
export const PALETTE = ['#E69F00', '#56B4E9', '#009E73', '#0072B2', '#D55E00', '#CC79A7', '#F0E442', '#000000'];

function fade(hex, alpha) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${alpha})`;
}

// Keeps a chart as wide as its container.
function fit(plot, container, height) {
  const resize = () => plot.setSize({ width: Math.max(240, container.clientWidth), height });
  new ResizeObserver(resize).observe(container);
  resize();
}

// A line chart: `series` are [{label, color}], data is [xs, ys...].
export function lineChart(container, { title, series, yLabel, xLabel = 'step', height = 200, logY = false }) {
  const opts = {
    title,
    width: Math.max(240, container.clientWidth),
    height,
    scales: { x: { time: false }, y: logY ? { distr: 3 } : {} },
    axes: [{ label: xLabel }, { label: yLabel, size: 60 }],
    series: [{ label: xLabel }, ...series.map((s) => ({ label: s.label, stroke: s.color, width: 2, points: { show: false } }))],
    legend: { live: true },
  };
  const empty = [[], ...series.map(() => [])];
  const plot = new uPlot(opts, empty, container);
  fit(plot, container, height);
  return { setData: (data) => plot.setData(data), plot };
}

// Mean ± SD per setting. `settings` are names; data per setting is {steps, mean, sd}.
// `nonNegative` clips the band at zero for quantities that cannot be negative (times).
export function bandChart(container, { title, settings, yLabel, height = 260, nonNegative = false }) {
  const series = [{ label: 'step' }];
  const bands = [];
  settings.forEach((name, i) => {
    const color = PALETTE[i % PALETTE.length];
    const mean = series.length;
    series.push({ label: name, stroke: color, width: 2, points: { show: false } });
    series.push({ label: `${name} +sd`, stroke: 'transparent', points: { show: false } });
    series.push({ label: `${name} −sd`, stroke: 'transparent', points: { show: false } });
    bands.push({ series: [mean + 1, mean + 2], fill: fade(color, 0.1) });
  });
  const opts = {
    title,
    width: Math.max(240, container.clientWidth),
    height,
    scales: { x: { time: false } },
    axes: [{ label: 'step' }, { label: yLabel, size: 70 }],
    series,
    bands,
    legend: { live: true },
  };
  const plot = new uPlot(opts, [[], ...series.slice(1).map(() => [])], container);
  // uPlot lists every series in the legend; the band edges are not worth a row each.
  plot.root.querySelectorAll('.u-legend .u-series').forEach((row, i) => {
    if (i > 0 && (i - 1) % 3 !== 0) row.style.display = 'none';
  });
  fit(plot, container, height);
  const lower = (m, sd) => (nonNegative ? Math.max(0, m - sd) : m - sd);
  return {
    setData(perSetting) {
      const steps = perSetting[0]?.steps ?? [];
      const cols = [steps];
      for (const s of perSetting) {
        cols.push(s.mean, s.mean.map((m, k) => m + s.sd[k]), s.mean.map((m, k) => lower(m, s.sd[k])));
      }
      plot.setData(cols);
    },
    plot,
  };
}
