// A small canvas line plot written for the playground: axes with 1-2-5 ticks, several
// series, time series drawn as min/max per pixel column so 15 000 points cost what the
// plot's width costs. No dependencies.

const FONT = "12px system-ui, sans-serif";

/** Round tick positions covering [lo, hi], about `count` of them. */
function ticks(lo, hi, count) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((f) => f * mag).find((s) => s >= raw) ?? 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
    out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return out;
}

function label(v) {
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(0);
  return String(Number(v.toPrecision(4)));
}

/**
 * One plot. `options`: title, xlabel, ylabel, invertY (depth down), xRange ([lo, hi]
 * fixed, else from the data), timeSeries (x increasing: min/max per pixel column),
 * equal (the same scale on both axes).
 */
export class Plot {
  constructor(canvas, options) {
    this.canvas = canvas;
    this.o = options;
    /** {label, color, x, y, n, dash, width}: the first n points of x and y are drawn. */
    this.series = [];
  }

  setSeries(series) {
    this.series = series;
  }

  /** The data range over every series (and xRange when fixed). */
  ranges() {
    let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const s of this.series) {
      for (let i = 0; i < s.n; i++) {
        const x = s.x[i];
        const y = s.y[i];
        if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
        if (x < x0) x0 = x;
        if (x > x1) x1 = x;
        if (y < y0) y0 = y;
        if (y > y1) y1 = y;
      }
    }
    if (this.o.xRange) [x0, x1] = this.o.xRange;
    if (!(x1 > x0)) [x0, x1] = [x0 || 0, (x0 || 0) + 1];
    if (!(y1 > y0)) [y0, y1] = Number.isFinite(y0) ? [y0 - 1, y0 + 1] : [-1, 1];
    const pad = 0.06 * (y1 - y0);
    return [x0, x1, y0 - pad, y1 + pad];
  }

  draw() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth;
    const h = c.clientHeight;
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    const g = c.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    g.fillStyle = "#fff";
    g.fillRect(0, 0, w, h);
    const m = { l: 58, r: 12, t: 24, b: 34 };
    const pw = w - m.l - m.r;
    const ph = h - m.t - m.b;
    let [x0, x1, y0, y1] = this.ranges();
    if (this.o.equal) {
      // One metre is as long on both axes (a plan view): widen the narrower range.
      const k = Math.max((x1 - x0) / pw, (y1 - y0) / ph);
      const [cx, cy] = [(x0 + x1) / 2, (y0 + y1) / 2];
      [x0, x1, y0, y1] = [cx - (k * pw) / 2, cx + (k * pw) / 2, cy - (k * ph) / 2, cy + (k * ph) / 2];
    }
    const X = (x) => m.l + ((x - x0) / (x1 - x0)) * pw;
    const Y = this.o.invertY
      ? (y) => m.t + ((y - y0) / (y1 - y0)) * ph
      : (y) => m.t + ph - ((y - y0) / (y1 - y0)) * ph;

    g.font = FONT;
    g.strokeStyle = "#e3e3e3";
    g.fillStyle = "#444";
    g.lineWidth = 1;
    g.textAlign = "center";
    g.textBaseline = "top";
    for (const t of ticks(x0, x1, Math.max(2, pw / 90))) {
      const px = Math.round(X(t)) + 0.5;
      g.beginPath();
      g.moveTo(px, m.t);
      g.lineTo(px, m.t + ph);
      g.stroke();
      g.fillText(label(t), px, m.t + ph + 4);
    }
    g.textAlign = "right";
    g.textBaseline = "middle";
    for (const t of ticks(y0, y1, Math.max(2, ph / 45))) {
      const py = Math.round(Y(t)) + 0.5;
      g.beginPath();
      g.moveTo(m.l, py);
      g.lineTo(m.l + pw, py);
      g.stroke();
      g.fillText(label(t), m.l - 5, py);
    }
    g.strokeStyle = "#888";
    g.strokeRect(m.l + 0.5, m.t + 0.5, pw, ph);
    g.textAlign = "left";
    g.textBaseline = "alphabetic";
    g.fillStyle = "#111";
    g.font = "bold " + FONT;
    g.fillText(this.o.title, m.l, 16);
    g.font = FONT;
    g.fillStyle = "#444";
    g.textAlign = "right";
    g.fillText(this.o.xlabel, m.l + pw, h - 4);
    g.save();
    g.translate(13, m.t + ph / 2);
    g.rotate(-Math.PI / 2);
    g.textAlign = "center";
    g.fillText(this.o.ylabel, 0, 0);
    g.restore();

    g.save();
    g.beginPath();
    g.rect(m.l, m.t, pw, ph);
    g.clip();
    for (const s of this.series) {
      if (s.n < 1) continue;
      g.strokeStyle = s.color;
      g.lineWidth = s.width ?? 1.5;
      g.setLineDash(s.dash ?? []);
      g.beginPath();
      if (this.o.timeSeries) this.traceColumns(g, s, X, Y, x0, x1, pw);
      else this.tracePoints(g, s, X, Y);
      g.stroke();
    }
    g.restore();
    g.setLineDash([]);

    // Legend, top right inside the plot.
    const named = this.series.filter((s) => s.label && s.n > 0);
    g.font = FONT;
    g.textAlign = "left";
    g.textBaseline = "middle";
    let lx = m.l + pw - 8;
    for (let i = named.length - 1; i >= 0; i--) {
      const s = named[i];
      const tw = g.measureText(s.label).width;
      lx -= tw + 26;
      g.strokeStyle = s.color;
      g.lineWidth = 2;
      g.setLineDash(s.dash ?? []);
      g.beginPath();
      g.moveTo(lx, m.t + 11);
      g.lineTo(lx + 18, m.t + 11);
      g.stroke();
      g.setLineDash([]);
      g.fillStyle = "#222";
      g.fillText(s.label, lx + 22, m.t + 11);
    }
  }

  /** A curve (x–z, x–y, ω–z): every point, or every k-th beyond 4000. */
  tracePoints(g, s, X, Y) {
    const stride = Math.max(1, Math.floor(s.n / 4000));
    let first = true;
    for (let i = 0; i < s.n; i += stride) {
      const px = X(s.x[i]);
      const py = Y(s.y[i]);
      if (!Number.isFinite(px) || !Number.isFinite(py)) {
        first = true;
        continue;
      }
      if (first) g.moveTo(px, py);
      else g.lineTo(px, py);
      first = false;
    }
    if (s.n > 1 && (s.n - 1) % stride !== 0) g.lineTo(X(s.x[s.n - 1]), Y(s.y[s.n - 1]));
  }

  /** A time series: per pixel column, the first, min, max and last value. */
  traceColumns(g, s, X, Y, x0, x1, pw) {
    let col = -1;
    let lo = 0;
    let hi = 0;
    let last = 0;
    let started = false;
    const flush = () => {
      if (col < 0) return;
      const px = X(x0) + col + 0.5;
      g.lineTo(px, Y(lo));
      g.lineTo(px, Y(hi));
      g.lineTo(px, Y(last));
    };
    for (let i = 0; i < s.n; i++) {
      const y = s.y[i];
      if (!Number.isFinite(y)) continue;
      const c = Math.floor(((s.x[i] - x0) / (x1 - x0)) * pw);
      if (!started) {
        g.moveTo(X(s.x[i]), Y(y));
        started = true;
      }
      if (c !== col) {
        flush();
        col = c;
        lo = hi = last = y;
      } else {
        if (y < lo) lo = y;
        if (y > hi) hi = y;
        last = y;
      }
    }
    flush();
  }
}
