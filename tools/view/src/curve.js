// The learning curve as an inline SVG (from kine learn's curve.csv): low-level actions per
// epoch as faint dots, their moving average as a line, axes with ticks and labels.
const NS = 'http://www.w3.org/2000/svg';

function node(tag, attrs, text) {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

// Round tick steps (1, 2, 5 x 10^k) giving about `count` ticks over [0, max].
function ticks(max, count) {
  const raw = Math.max(max, 1e-9) / count;
  const power = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
  const out = [];
  for (let v = 0; v <= max + step * 1e-6; v += step) out.push(Number(v.toPrecision(6)));
  return out;
}

export function curveSvg(curve) {
  const width = 340, height = 200, left = 46, right = 10, top = 22, bottom = 40;
  const epochs = curve.epoch, raw = curve.actions, average = curve.average;
  const xMax = Math.max(1, ...epochs);
  const yMax = Math.max(1, ...raw, ...average);
  const x = (v) => left + (v / xMax) * (width - left - right);
  const y = (v) => height - bottom - (v / yMax) * (height - top - bottom);
  const svg = node('svg', { id: 'kv-curve-svg', width, height, viewBox: `0 0 ${width} ${height}`, role: 'img',
    'aria-label': 'learning curve: average low-level actions per epoch against epochs' });
  svg.appendChild(node('text', { x: width / 2, y: 14, 'text-anchor': 'middle', 'font-size': 12, 'font-weight': 600 }, 'Learning curve'));
  const axis = { stroke: '#333', 'stroke-width': 1 };
  svg.appendChild(node('line', { x1: left, y1: height - bottom, x2: width - right, y2: height - bottom, ...axis }));
  svg.appendChild(node('line', { x1: left, y1: top, x2: left, y2: height - bottom, ...axis }));
  for (const t of ticks(xMax, 5)) {
    svg.appendChild(node('line', { x1: x(t), y1: height - bottom, x2: x(t), y2: height - bottom + 4, ...axis }));
    svg.appendChild(node('text', { x: x(t), y: height - bottom + 15, 'text-anchor': 'middle', 'font-size': 10 }, String(t)));
  }
  for (const t of ticks(yMax, 4)) {
    svg.appendChild(node('line', { x1: left - 4, y1: y(t), x2: left, y2: y(t), ...axis }));
    svg.appendChild(node('text', { x: left - 6, y: y(t) + 3, 'text-anchor': 'end', 'font-size': 10 }, String(t)));
  }
  svg.appendChild(node('text', { x: (left + width - right) / 2, y: height - 6, 'text-anchor': 'middle', 'font-size': 11 }, 'epoch'));
  svg.appendChild(node('text', { x: 12, y: (top + height - bottom) / 2, 'text-anchor': 'middle', 'font-size': 11,
    transform: `rotate(-90 12 ${(top + height - bottom) / 2})` }, 'actions per epoch'));
  const dots = node('g', { fill: '#7f9cc8', 'fill-opacity': 0.35 });
  const stride = Math.max(1, Math.floor(epochs.length / 600));
  for (let i = 0; i < epochs.length; i += stride) dots.appendChild(node('circle', { cx: x(epochs[i]), cy: y(raw[i]), r: 1.3 }));
  svg.appendChild(dots);
  const points = epochs.map((e, i) => `${x(e).toFixed(1)},${y(average[i]).toFixed(1)}`).join(' ');
  svg.appendChild(node('polyline', { points, fill: 'none', stroke: '#1f4e9c', 'stroke-width': 1.6 }));
  const legend = node('g', { 'font-size': 10 });
  legend.appendChild(node('line', { x1: width - 120, y1: top + 6, x2: width - 104, y2: top + 6, stroke: '#1f4e9c', 'stroke-width': 1.6 }));
  legend.appendChild(node('text', { x: width - 100, y: top + 9 }, 'moving average'));
  legend.appendChild(node('circle', { cx: width - 112, cy: top + 18, r: 2, fill: '#7f9cc8' }));
  legend.appendChild(node('text', { x: width - 100, y: top + 21 }, 'one epoch'));
  svg.appendChild(legend);
  return svg;
}
