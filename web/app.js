// The playground page: picks a scenario (vertical-plane or 3-D), turns sliders, switches,
// typed overrides and an edited TOML file into the CLI's `--set KEY=VALUE` overrides and
// scenario file, steps the simulation in the WebAssembly module a chunk per animation
// frame (a 3-D run: computed by web/worker.js, then drawn the same way) and draws what it
// records. `window.playground` lets a test (and a curious user's console) read what the
// page shows.

import { loadAuvpf } from "./auvpf.js";
import { Plot } from "./plot.js";

/** The sliders: scenario key, label, log-scale range; `observer`: Controller 1 only. */
const SLIDERS = [
  { key: "controller.k1", label: "k1", lo: 0.1, hi: 50 },
  { key: "controller.k4", label: "k4", lo: 0.1, hi: 50 },
  { key: "controller.eso.omega1", label: "ω1", lo: 0.5, hi: 500, observer: true },
  { key: "controller.eso.omega2", label: "ω2", lo: 0.5, hi: 500, observer: true },
  { key: "controller.eso.omega3", label: "ω3", lo: 0.5, hi: 500, observer: true },
  { key: "controller.eso.omega4", label: "ω4", lo: 0.05, hi: 50, observer: true },
  { key: "controller.delta", label: "Δ (m)", lo: 1, hi: 100 },
  { key: "controller.ntd.r", label: "r", lo: 1, hi: 10000, observer: true },
];
const POSITIONS = 1000;

/** The switches' overrides (the sea's from scenarios/ocean.toml). */
const SWITCHES = {
  disturbance: {
    on: (v) => v["disturbance.kind"] !== "none",
    sets: (on, base) => [`disturbance.kind=${on ? (base["disturbance.kind"] !== "none" ? base["disturbance.kind"] : "eq35") : "none"}`],
  },
  sea: {
    on: (v) => v["ocean.current.speed"] > 0 || v["ocean.current.gm_sd"] > 0 || v["ocean.waves.hs"] > 0,
    sets: (on) =>
      on
        ? ["ocean.current.speed=0.3", "ocean.current.elevation=2.99", "ocean.current.gm_sd=0.05",
           "ocean.current.gm_tau=30.0", "ocean.waves.hs=2.0", "ocean.waves.tp=8.0"]
        : ["ocean.current.speed=0.0", "ocean.current.gm_sd=0.0", "ocean.waves.hs=0.0"],
  },
  sensors: {
    on: (v) => v["sensors.preset"] !== "ideal",
    sets: (on) => [`sensors.preset=${on ? "typical" : "ideal"}`],
  },
};

/** The controller kinds each kind of scenario offers: [value, label] (SPEC §17: two laws in 3-D). */
const KINDS = {
  vertical: [
    ["eso-ntd-backstepping", "eso-ntd-backstepping (the paper's)"],
    ["backstepping", "backstepping"],
    ["fuzzy-smc", "fuzzy-smc"],
    ["pid-depth", "pid-depth (MSS)"],
    ["open-loop", "open-loop (the scenario's schedule)"],
  ],
  threeD: [
    ["eso-ntd-backstepping", "eso-ntd-backstepping (both planes)"],
    ["pid-depth-heading", "pid-depth-heading (MSS depth, PVS heading)"],
  ],
};
/** B's default kind. */
const KIND_B = { vertical: "backstepping", threeD: "pid-depth-heading" };
/** The switches a 3-D scenario has (its loop refuses `[disturbance]`; its sea is its own). */
const SWITCHES_3D = ["sensors"];

const COLORS = ["#1f5fbf", "#d2561e"];
const $ = (id) => document.getElementById(id);

const app = {
  m: null,
  base: null, // the scenario as loaded without overrides: its values
  toml: null, // the edited scenario file the runs start from, else null (the built-in)
  values: {}, // the sliders' values
  lanes: [],
  run: 0, // increases with every (re)start
  state: "loading",
  error: null,
};

/** A number as a TOML float literal (`5` → `5.0`). */
function tomlFloat(v) {
  return Number.isInteger(v) ? v.toFixed(1) : String(v);
}

function sliderValue(s, pos) {
  return Number((s.lo * (s.hi / s.lo) ** (pos / POSITIONS)).toPrecision(3));
}

function sliderPos(s, v) {
  const p = Math.round((POSITIONS * Math.log(v / s.lo)) / Math.log(s.hi / s.lo));
  return Math.min(POSITIONS, Math.max(0, p));
}

function fmt(v, unit = "") {
  if (v === null || v === undefined) return "–";
  if (typeof v !== "number") return String(v);
  if (Number.isInteger(v) && Math.abs(v) < 1e12) return String(v) + unit;
  return (Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : String(Number(v.toPrecision(4)))) + unit;
}

function buildSliders() {
  const box = $("gains");
  for (const s of SLIDERS) {
    const row = document.createElement("div");
    row.className = "slider";
    row.dataset.key = s.key;
    row.innerHTML = `<label for="s-${s.key}">${s.label}</label>
      <input type="range" id="s-${s.key}" min="0" max="${POSITIONS}" step="1">
      <output id="o-${s.key}"></output>`;
    box.appendChild(row);
    const input = row.querySelector("input");
    input.addEventListener("input", () => {
      app.values[s.key] = sliderValue(s, Number(input.value));
      showSlider(s);
      restartSoon();
    });
  }
}

function showSlider(s) {
  const row = document.querySelector(`.slider[data-key="${s.key}"]`);
  const v = app.values[s.key];
  row.querySelector("output").textContent = fmt(v);
  row.querySelector("input").value = sliderPos(s, v);
  row.classList.toggle("changed", v !== app.base.values[s.key]);
}

/** The typed overrides: the non-empty lines of the box, trimmed. */
function extraSets() {
  return $("extra").value.split("\n").map((l) => l.trim()).filter((l) => l && !l.startsWith("#"));
}

/** Whether switch `name` applies to the current scenario. */
function switchOn(name) {
  return !app.base.three_d || SWITCHES_3D.includes(name);
}

/** Fills a controller picker with the kinds of this kind of scenario. */
function fillKinds(select, threeD, first) {
  select.innerHTML = "";
  for (const [value, label] of [...(first ? [first] : []), ...KINDS[threeD ? "threeD" : "vertical"]]) {
    const o = document.createElement("option");
    o.value = value;
    o.textContent = label;
    select.appendChild(o);
  }
}

/** The overrides of run A (sliders, switches, controller, typed) or B (switches, B's
 * controller, typed). */
function sets(lane) {
  const out = [];
  const kind = $("controller").value;
  const kindB = $("controller-b").value || kind;
  const chosen = lane === 0 ? kind : kindB;
  if (chosen !== app.base.controller) out.push(`controller.kind=${chosen}`);
  for (const [name, sw] of Object.entries(SWITCHES)) {
    if (!switchOn(name)) continue;
    const on = $(`sw-${name}`).checked;
    if (on !== sw.on(app.base.values)) out.push(...sw.sets(on, app.base.values));
  }
  if (lane === 0) {
    for (const s of SLIDERS) {
      const v = app.values[s.key];
      if (v !== app.base.values[s.key]) out.push(`${s.key}=${tomlFloat(v)}`);
    }
  }
  out.push(...extraSets());
  return out;
}

function showError(message) {
  app.error = message;
  $("error").hidden = !message;
  $("error").textContent = message ? `error: ${message}` : "";
}

function setState(state) {
  app.state = state;
  document.body.dataset.state = state;
}

async function selectScenario(name) {
  $("scenario").value = name;
  app.m.clear(1);
  const info = app.m.request({ op: "load", lane: 0, scenario: name });
  app.m.clear(0);
  app.toml = null;
  $("toml").value = info.toml;
  applyBase(info);
  restart();
}

/** Runs the editor's text as the scenario file (`auvpf run scenario.toml`). */
function runToml() {
  const text = $("toml").value;
  let info;
  try {
    info = app.m.request({ op: "load", lane: 0, toml: text });
  } catch (e) {
    showError(e.message);
    setState("error");
    return;
  }
  app.m.clear(0);
  app.toml = text;
  applyBase(info);
  restart();
}

/** The page's controls for the scenario `info` describes (loaded without overrides). */
function applyBase(info) {
  app.base = info;
  $("description").textContent = info.description;
  document.body.classList.toggle("three-d", info.three_d);
  fillKinds($("controller"), info.three_d);
  fillKinds($("controller-b"), info.three_d, ["", "the scenario's own gains"]);
  $("controller-b").value = KIND_B[info.three_d ? "threeD" : "vertical"];
  $("controller").value = info.controller;
  for (const s of SLIDERS) {
    app.values[s.key] = info.values[s.key];
    showSlider(s);
  }
  for (const [n, sw] of Object.entries(SWITCHES)) {
    $(`sw-${n}`).checked = sw.on(info.values);
    $(`sw-${n}`).disabled = !switchOn(n);
    $(`sw-${n}`).parentElement.classList.toggle("off", !switchOn(n));
  }
}

let restartTimer = null;
/** Restarts after the slider has rested 60 ms (dragging does not start 50 runs). */
function restartSoon() {
  clearTimeout(restartTimer);
  restartTimer = setTimeout(restart, 60);
}

function newLane(index, info, sets) {
  const cols = info.columns;
  const capacity = Math.ceil(info.total_samples / 10) + 2;
  const col = (name) => cols.indexOf(name);
  const plotted = ["t", "x", "z", "z_e", "F_u", "F_q",
    "d_u_hat", "d_w_hat", "d_q_hat", "d_v_hat", "d_u", "d_w", "d_q", "d_v",
    "y", "y_e", "omega", "delta_cmd", "delta_r_cmd", "phi", "psi"];
  const series = {};
  for (const c of plotted) if (col(c) >= 0) series[c] = new Float64Array(capacity);
  return {
    index, info, sets, cols, capacity, series,
    all: new Float64Array(capacity * cols.length),
    n: 0, done: false, summary: null, wall: 0, computeMs: null,
  };
}

function append(lane, rows) {
  const nc = lane.cols.length;
  const count = rows.length / nc;
  if (lane.n + count > lane.capacity) {
    const cap = Math.max(2 * lane.capacity, lane.n + count);
    const grow = (a, k) => { const b = new Float64Array(cap * k); b.set(a); return b; };
    lane.all = grow(lane.all, nc);
    for (const c of Object.keys(lane.series)) lane.series[c] = grow(lane.series[c], 1);
    lane.capacity = cap;
  }
  lane.all.set(rows, lane.n * nc);
  for (const [c, arr] of Object.entries(lane.series)) {
    const j = lane.cols.indexOf(c);
    for (let r = 0; r < count; r++) arr[lane.n + r] = rows[r * nc + j];
  }
  lane.n += count;
}

function restart() {
  clearTimeout(restartTimer);
  const run = ++app.run;
  showError(null);
  const comparing = $("compare").checked;
  document.body.classList.toggle("comparing", comparing);
  app.lanes = [];
  app.m.clear(0);
  app.m.clear(1);
  try {
    for (const i of comparing ? [0, 1] : [0]) {
      const s = sets(i);
      const from = app.toml !== null ? { toml: app.toml } : { scenario: $("scenario").value };
      const info = app.m.request({ op: "load", lane: i, ...from, sets: s });
      app.lanes.push(newLane(i, info, s));
    }
  } catch (e) {
    showError(e.message);
    setState("error");
    app.lanes = [];
    draw();
    return;
  }
  const a = app.lanes[0];
  $("command").textContent = a.info.command;
  for (const s of SLIDERS) {
    document.querySelector(`.slider[data-key="${s.key}"]`)
      .classList.toggle("unused", !!s.observer && !a.cols.includes("d_u_hat"));
  }
  if (a.info.warnings.length) showError(a.info.warnings.join("\n"));
  setState("running");
  if (app.lanes.some((l) => l.info.three_d)) {
    $("status").textContent = "computing the 3-D run in a worker (the whole loop first, then drawn at the speed chosen)…";
    retireBusyWorker();
    for (const lane of app.lanes) if (lane.info.three_d) compute3d(lane, run);
  }
  let last = performance.now();
  const started = last;
  app.started = started;
  const frame = (now) => {
    if (run !== app.run) return; // a newer run took over
    try {
      advance(now);
    } catch (e) {
      // A trap in the module (a bug: the simulator does not panic on finite input)
      // leaves its state unusable: say so and start a fresh instance.
      showError(`the simulation stopped: ${e.message}; the module was restarted`);
      setState("error");
      loadAuvpf("auvpf_web.wasm").then((m) => { app.m = m; });
    }
  };
  const advance = (now) => {
    if (app.lanes.some((l) => l.info.three_d && !l.replay && !l.done)) {
      // The worker is computing a 3-D run: the clock starts when it has.
      last = now;
      draw();
      requestAnimationFrame(frame);
      return;
    }
    const speed = $("speed").value;
    const elapsed = Math.min(now - last, 100) / 1000;
    last = now;
    const t0 = performance.now();
    for (const lane of app.lanes) {
      if (lane.done) continue;
      const lt0 = performance.now();
      if (lane.replay) {
        // A computed 3-D run: its rows are drawn at the speed chosen.
        const samples = speed === "max" ? Infinity : (Number(speed) * elapsed) / lane.info.sample_time;
        replayLane(lane, Math.max(1, Math.round(samples)));
      } else if (speed === "max") {
        // Step until this frame's share of ~14 ms is used.
        const budget = 14 / app.lanes.length;
        while (!lane.done && performance.now() - lt0 < budget) stepLane(lane, 4000);
      } else {
        const samples = Math.max(1, Math.round((Number(speed) * elapsed) / lane.info.sample_time));
        stepLane(lane, samples);
      }
      lane.wall += performance.now() - lt0;
    }
    app.frameMs = performance.now() - t0;
    if (app.lanes.every((l) => l.done)) {
      for (const lane of app.lanes) lane.summary ??= app.m.request({ op: "summary", lane: lane.index });
      app.elapsed = performance.now() - started;
      draw();
      showMetrics();
      if (app.firstRunMs === undefined) app.firstRunMs = performance.now();
      setState("done");
      return;
    }
    draw();
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

/** Samples per recorded row (`auvpf run`'s default `--every`, the module's too). */
const EVERY = 10;

// The 3-D worker (web/worker.js), its jobs in flight and the downloads it owes.
let worker = null;
let jobs = 0;
const owed = new Map();

/** Called as a run starts: a worker still busy with a replaced run is ended, so that
 * the new run does not wait for it. */
function retireBusyWorker() {
  if (worker && jobs > 0) {
    worker.terminate();
    worker = null;
    jobs = 0;
    for (const [, reject] of owed.values()) reject(new Error("the run was replaced"));
    owed.clear();
  }
}

function theWorker() {
  if (!worker) {
    worker = new Worker("worker.js", { type: "module" });
    worker.onmessage = onWorker;
    worker.onerror = (e) => {
      showError(`the 3-D worker failed: ${e.message}`);
      setState("error");
    };
  }
  return worker;
}

/** Has the worker compute lane's 3-D run (the page's lane stays unstepped). */
function compute3d(lane, run) {
  const from = app.toml !== null ? { toml: app.toml } : { scenario: $("scenario").value };
  const w = theWorker();
  jobs += 1;
  w.postMessage({ kind: "run", run, lane: lane.index, req: { op: "load", lane: lane.index, ...from, sets: lane.sets } });
  app.m.clear(lane.index);
}

function onWorker(e) {
  const msg = e.data;
  if (msg.kind === "csv" || (msg.kind === "error" && msg.token !== undefined)) {
    const [resolve, reject] = owed.get(msg.token) ?? [];
    owed.delete(msg.token);
    if (msg.kind === "csv") resolve?.(msg.text);
    else reject?.(new Error(msg.message));
    return;
  }
  jobs = Math.max(0, jobs - 1);
  if (msg.run !== app.run) return; // a newer run took over
  if (msg.kind === "error") {
    showError(msg.message);
    setState("error");
    return;
  }
  const lane = app.lanes.find((l) => l.index === msg.lane);
  lane.replay = msg.rows;
  lane.summary = msg.summary;
  lane.computeMs = msg.ms;
  lane.wall += msg.ms;
  lane.samples = 0;
}

/** Hands out the rows of `samples` more samples of a computed 3-D run (as the module's
 * lane does: sample k records a row when k % EVERY == 0). */
function replayLane(lane, samples) {
  const nc = lane.cols.length;
  const total = lane.summary.samples;
  lane.samples = Math.min(lane.samples + samples, total);
  const rows = lane.samples === total ? lane.replay.length / nc : Math.ceil(lane.samples / EVERY);
  if (rows > lane.n) append(lane, lane.replay.subarray(lane.n * nc, rows * nc));
  lane.done = lane.samples === total;
}

/** Lane's trajectory.csv: from the module, or for a 3-D run from the worker that ran it. */
function csvOf(lane) {
  const l = app.lanes.find((x) => x.index === lane);
  if (!l?.info.three_d) return Promise.resolve(app.m.csv(lane));
  if (!worker) return Promise.reject(new Error(`lane ${lane} has no run`));
  const token = Math.random();
  return new Promise((resolve, reject) => {
    owed.set(token, [resolve, reject]);
    worker.postMessage({ kind: "csv", token, lane });
  });
}

function stepLane(lane, samples) {
  const rows = app.m.step(lane.index, samples);
  if (rows > 0) append(lane, app.m.chunk(lane.index));
  lane.done = app.m.done(lane.index);
}

let plots = null;
function makePlots() {
  plots = {
    path: new Plot($("plot-path"), { title: "Path and track", xlabel: "x (m)", ylabel: "depth z (m)", invertY: true }),
    ze: new Plot($("plot-ze"), { title: "Cross-track error z_e", xlabel: "t (s)", ylabel: "z_e (m)", timeSeries: true }),
    fq: new Plot($("plot-fq"), { title: "Pitch input F_q", xlabel: "t (s)", ylabel: "F_q (N·m)", timeSeries: true }),
    fu: new Plot($("plot-fu"), { title: "Surge input F_u", xlabel: "t (s)", ylabel: "F_u (N)", timeSeries: true }),
    eso: new Plot($("plot-eso"), { title: "ESO estimate and truth", xlabel: "t (s)", ylabel: "", timeSeries: true }),
  };
}

/** The plots' titles and axes, for a vertical-plane (false) or 3-D (true) scenario. */
function layout(threeD) {
  if (plots.threeD === threeD) return;
  plots.threeD = threeD;
  const set = (p, o) => { p.o = { ...o }; };
  if (threeD) {
    set(plots.path, { title: "Plan view x–y: path and track", xlabel: "x (m)", ylabel: "y (m, starboard down)", invertY: true, equal: true });
    set(plots.ze, { title: "Cross-track errors y_e (solid) and z_e (dashed)", xlabel: "t (s)", ylabel: "m", timeSeries: true });
    set(plots.fq, { title: "Depth along the path: z_F(ω) and z", xlabel: "ω (m along the path)", ylabel: "depth z (m)", invertY: true });
    set(plots.fu, { title: "Fin commands δ_s (stern plane, solid) and δ_r (rudder, dashed)", xlabel: "t (s)", ylabel: "rad", timeSeries: true });
    set(plots.eso, { title: "Roll φ (solid) and yaw ψ (dashed)", xlabel: "t (s)", ylabel: "rad", timeSeries: true });
  } else {
    set(plots.path, { title: "Path and track", xlabel: "x (m)", ylabel: "depth z (m)", invertY: true });
    set(plots.ze, { title: "Cross-track error z_e", xlabel: "t (s)", ylabel: "z_e (m)", timeSeries: true });
    set(plots.fq, { title: "Pitch input F_q", xlabel: "t (s)", ylabel: "F_q (N·m)", timeSeries: true });
    set(plots.fu, { title: "Surge input F_u", xlabel: "t (s)", ylabel: "F_u (N)", timeSeries: true });
    set(plots.eso, { title: "ESO estimate and truth", xlabel: "t (s)", ylabel: "", timeSeries: true });
  }
}

/** The 3-D figures (SPEC §17): plan view, depth along the path, y_e and z_e, fin
 * commands, roll and yaw. */
function draw3d(lanes, name) {
  const duration = lanes[0]?.info.duration ?? 1;
  for (const p of [plots.ze, plots.fu]) p.o.xRange = [0, duration];
  const path = lanes[0]?.info.path ?? [];
  const col = (k) => Float64Array.from(path, (p) => p[k]);
  const [pw, px, py, pz] = [0, 1, 2, 3].map(col);
  const pathLine = (x, y) => ({ label: "path", color: "#888", dash: [6, 4], x, y, n: path.length });
  const line = (l, x, y, extra = {}) => ({ label: name(l), color: COLORS[l.index], x: l.series[x], y: l.series[y], n: l.n, ...extra });
  plots.path.setSeries([pathLine(px, py), ...lanes.map((l) => line(l, "x", "y"))]);
  plots.fq.setSeries([pathLine(pw, pz), ...lanes.map((l) => line(l, "omega", "z"))]);
  // The time series' legends name the lane only (A, B): the plan view names the laws.
  const tag = (l) => (lanes.length > 1 ? (l.index === 0 ? "A " : "B ") : "");
  plots.ze.setSeries(lanes.flatMap((l) => [
    line(l, "t", "y_e", { label: `${tag(l)}y_e` }),
    line(l, "t", "z_e", { label: `${tag(l)}z_e`, dash: [5, 3] }),
  ]));
  plots.fu.setSeries(lanes.flatMap((l) => [
    line(l, "t", "delta_cmd", { label: `${tag(l)}δ_s cmd`, width: 1 }),
    line(l, "t", "delta_r_cmd", { label: `${tag(l)}δ_r cmd`, width: 1, dash: [5, 3] }),
  ]));
  plots.eso.o.xRange = [0, duration];
  plots.eso.setSeries(lanes.flatMap((l) => [
    line(l, "t", "phi", { label: `${tag(l)}φ`, width: 1 }),
    line(l, "t", "psi", { label: `${tag(l)}ψ`, width: 1, dash: [5, 3] }),
  ]));
  for (const p of Object.values(plots)) if (p instanceof Plot) p.draw();
  showStatus();
}

function draw() {
  const lanes = app.lanes;
  layout(!!app.base?.three_d);
  const name = (l) => (lanes.length > 1 ? (l.index === 0 ? "A " : "B ") : "") + l.info.controller;
  if (plots.threeD) {
    draw3d(lanes, name);
    return;
  }
  const duration = lanes[0]?.info.duration ?? 1;
  for (const p of [plots.ze, plots.fq, plots.fu, plots.eso]) p.o.xRange = [0, duration];
  const pathXY = lanes[0]?.info.path ?? [];
  const px = Float64Array.from(pathXY, (p) => p[0]);
  const pz = Float64Array.from(pathXY, (p) => p[1]);
  const track = lanes.map((l) => ({ label: name(l), color: COLORS[l.index], x: l.series.x, y: l.series.z, n: l.n }));
  plots.path.setSeries([{ label: "path", color: "#888", dash: [6, 4], x: px, y: pz, n: px.length }, ...track]);
  const ts = (col, width) => lanes.map((l) => ({
    label: name(l), color: COLORS[l.index], x: l.series.t, y: l.series[col], n: l.series[col] ? l.n : 0, width,
  }));
  plots.ze.setSeries(ts("z_e"));
  plots.fq.setSeries(ts("F_q", 1));
  plots.fu.setSeries(ts("F_u", 1));
  const ch = $("eso-channel").value;
  plots.eso.o.ylabel = ch === "v" ? "rad/s" : ch === "q" ? "rad/s²" : "m/s²";
  plots.eso.o.title = `ESO estimate d̂_${ch} and the true d_${ch}`;
  const eso = [];
  for (const l of lanes) {
    const y = l.series[`d_${ch}_hat`];
    if (y) eso.push({ label: `${name(l)} d̂_${ch}`, color: COLORS[l.index], x: l.series.t, y, n: l.n, width: 1.5 });
  }
  // The truth on top, thin and dashed: where the estimate holds it, both stay visible.
  const a = lanes[0];
  if (a?.series[`d_${ch}`]) eso.push({ label: `true d_${ch}`, color: "#111", x: a.series.t, y: a.series[`d_${ch}`], n: a.n, width: 1, dash: [4, 4] });
  plots.eso.setSeries(eso);
  for (const p of Object.values(plots)) if (p instanceof Plot) p.draw();
  showStatus();
}

function showStatus() {
  if (!app.lanes.length) {
    $("status").textContent = app.error ? "" : "…";
    return;
  }
  const wall = (performance.now() - app.started) / 1000;
  const parts = app.lanes.map((l) => {
    const t = l.n ? l.series.t[l.n - 1] : 0;
    const who = app.lanes.length > 1 ? (l.index === 0 ? "A" : "B") + ": " : "";
    const alone = l.wall > 0 ? `; the module alone ${fmt(t / (l.wall / 1000))}×` : "";
    const loop = l.computeMs !== null ? `; the 3-D loop took ${fmt(l.computeMs / 1000)} s` : "";
    return `${who}t = ${t.toFixed(1)} of ${l.info.duration} s (${fmt(t / wall)}× real time${alone}${loop})`;
  });
  const done = app.lanes.every((l) => l.done);
  $("status").textContent = (done ? "done: " : "running: ") + parts.join("; ");
}

const METRICS = [
  ["status", (s) => s.status],
  ["z_e IAE (m·s)", (s) => s.metrics.z_e.iae],
  ["z_e RMS (m)", (s) => s.metrics.z_e.rms],
  ["z_e steady RMS (m)", (s) => s.metrics.z_e.steady_rms],
  ["max |z_e| (m)", (s) => s.metrics.z_e.max_abs],
  ["y_e RMS (m, 3-D)", (s) => s.metrics.three_d?.y_e.rms],
  ["max |y_e| (m, 3-D)", (s) => s.metrics.three_d?.y_e.max_abs],
  ["cross-track RMS √(y_e²+z_e²) (m, 3-D)", (s) => s.metrics.three_d?.cross_track.rms],
  ["δ_r saturated (% of samples, 3-D)", (s) => (s.metrics.three_d ? 100 * s.metrics.three_d.saturation_delta_r : null)],
  ["settling time of z_e (s)", (s) => s.metrics.settling_time_z_e],
  ["∫|F_q| dt (N·m·s)", (s) => s.metrics.effort_F_q],
  ["total variation of F_q (N·m)", (s) => s.metrics.tv_F_q],
  ["F_q saturated (% of samples)", (s) => 100 * s.metrics.saturation_F_q],
  ["samples", (s) => s.samples],
  ["trajectory hash", (s) => s.hash],
];

function showMetrics() {
  const body = document.querySelector("#metrics tbody");
  body.innerHTML = "";
  for (const [label, get] of METRICS) {
    const tr = document.createElement("tr");
    tr.innerHTML = `<td>${label}</td>`;
    for (const i of [0, 1]) {
      const td = document.createElement("td");
      td.className = i === 0 ? "a" : "b";
      const lane = app.lanes[i];
      td.textContent = lane?.summary ? fmt(get(lane.summary)) : "";
      if (label === "trajectory hash") td.id = i === 0 ? "hash-a" : "hash-b";
      tr.appendChild(td);
    }
    body.appendChild(tr);
  }
  const err = app.lanes.map((l) => l.summary.error).filter(Boolean);
  if (err.length) showError(err.join("\n"));
}

/** Saves `text` as a file `name` of MIME type `type` (the browser's download). */
function save(name, text, type) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

function download() {
  save("scenario.toml", app.m.request({ op: "scenario_toml", lane: 0 }), "application/toml");
}

function downloadCsv() {
  csvOf(0).then((text) => save("trajectory.csv", text, "text/csv"), (e) => showError(e.message));
}

/** Runs `name` to the end in one go, `repeats` times: the page's speed, in ms. */
function benchmark(name, repeats = 5, sets = []) {
  const times = [];
  let summary = null;
  for (let i = 0; i < repeats; i++) {
    const t0 = performance.now();
    app.m.request({ op: "load", lane: 1, scenario: name, sets });
    while (!app.m.done(1)) app.m.step(1, 1 << 30);
    times.push(performance.now() - t0);
    summary = app.m.request({ op: "summary", lane: 1 });
  }
  app.m.clear(1);
  times.sort((x, y) => x - y);
  return { median_ms: times[Math.floor(times.length / 2)], times, hash: summary.hash, rows: summary.rows };
}

window.playground = {
  /** What the page shows: its state and each run's overrides, rows and summary. */
  state: () => ({
    state: app.state,
    run: app.run,
    error: app.error,
    lanes: app.lanes.map((l) => ({
      scenario: l.info.name, edited: l.info.edited, controller: l.info.controller, sets: l.sets, command: l.info.command,
      rows: l.n, columns: l.cols, summary: l.summary, three_d: l.info.three_d, compute_ms: l.computeMs,
    })),
  }),
  /** The recorded values of one column of a run (what the plots draw from). */
  series: (lane, column) => {
    const l = app.lanes[lane];
    const j = l.cols.indexOf(column);
    return Array.from({ length: l.n }, (_, r) => l.all[r * l.cols.length + j]);
  },
  /** For each plot, its series as drawn: label, points, first and last values. */
  plotted: () => Object.fromEntries(Object.entries(plots).filter(([, p]) => p instanceof Plot).map(([k, p]) => [k, p.series.map((s) => ({
    label: s.label, n: s.n, first: s.n ? [s.x[0], s.y[0]] : null, last: s.n ? [s.x[s.n - 1], s.y[s.n - 1]] : null,
  }))])),
  /** Each plot's title. */
  titles: () => Object.fromEntries(Object.entries(plots).filter(([, p]) => p instanceof Plot).map(([k, p]) => [k, p.o.title])),
  scenarioToml: () => app.m.request({ op: "scenario_toml", lane: 0 }),
  /** When the module was ready and when the first run ended (ms since navigation). */
  timing: () => ({ module_ms: app.moduleMs, first_run_ms: app.firstRunMs }),
  select: (name) => selectScenario(name),
  restart: () => restart(),
  benchmark,
};

async function main() {
  buildSliders();
  makePlots();
  try {
    app.m = await loadAuvpf("auvpf_web.wasm");
    app.moduleMs = performance.now();
  } catch (e) {
    showError(`could not load the WebAssembly module: ${e.message}`);
    setState("error");
    return;
  }
  const list = app.m.request({ op: "scenarios" });
  for (const s of list) {
    const o = document.createElement("option");
    o.value = s.name;
    o.textContent = s.three_d ? `${s.name} (3-D)` : s.name;
    o.title = s.description;
    $("scenario").appendChild(o);
  }
  $("scenario").addEventListener("change", (e) => selectScenario(e.target.value));
  for (const id of ["controller", "controller-b", "compare", "sw-disturbance", "sw-sea", "sw-sensors"]) {
    $(id).addEventListener("change", restart);
  }
  $("eso-channel").addEventListener("change", draw);
  $("run").addEventListener("click", restart);
  $("download").addEventListener("click", download);
  $("download-csv").addEventListener("click", downloadCsv);
  $("run-toml").addEventListener("click", runToml);
  $("extra").addEventListener("change", restart);
  $("reset").addEventListener("click", () => {
    for (const s of SLIDERS) {
      app.values[s.key] = app.base.values[s.key];
      showSlider(s);
    }
    restart();
  });
  window.addEventListener("resize", () => draw());
  const wanted = new URLSearchParams(location.search).get("scenario");
  await selectScenario(list.some((s) => s.name === wanted) ? wanted : "uncertain");
}

main();
