// Computes a 3-D run off the page's thread (a module worker with its own instance of
// auvpf_web.wasm): a 3-D run is `three_d::simulate` whole, seconds for the long
// scenarios, and the page stays responsive meanwhile. Messages (app.js sends them):
//   {kind: "run", run, lane, req}  → {kind: "ran", run, lane, rows, summary, ms}
//                                     (rows: every recorded row, row-major, transferred)
//   {kind: "csv", token, lane}     → {kind: "csv", token, text} (the lane's trajectory.csv)
// and {kind: "error", run | token, message} when the module refuses or traps.

import { loadAuvpf } from "./auvpf.js";

const ready = loadAuvpf("auvpf_web.wasm");

self.onmessage = async (e) => {
  const msg = e.data;
  try {
    const m = await ready;
    if (msg.kind === "run") {
      m.request(msg.req);
      const t0 = performance.now();
      // One step computes the whole run and hands out every row.
      m.step(msg.lane, 0x7fffffff);
      const ms = performance.now() - t0;
      const rows = m.chunk(msg.lane);
      const summary = m.request({ op: "summary", lane: msg.lane });
      self.postMessage({ kind: "ran", run: msg.run, lane: msg.lane, rows, summary, ms }, [rows.buffer]);
    } else if (msg.kind === "csv") {
      self.postMessage({ kind: "csv", token: msg.token, text: m.csv(msg.lane) });
    }
  } catch (err) {
    self.postMessage({ kind: "error", run: msg.run, token: msg.token, message: err.message });
  }
};
