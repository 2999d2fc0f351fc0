// The glue between the page and auvpf_web.wasm (crates/auvpf-web), written by hand: the
// module has plain C exports and no imports, so this is all it takes. Strings cross as
// UTF-8 in the module's input and output buffers; rows are read in place as f64s and
// copied out. A pointer from the module is valid only until the next call into it
// (memory may grow), so every view is made fresh. Runs in a browser and under Node.

const encoder = new TextEncoder();
const decoder = new TextDecoder();

/** The module, instantiated. */
export class Auvpf {
  constructor(instance) {
    this.x = instance.exports;
  }

  /** Sends a JSON request ({op: ...}); returns the parsed answer or throws its message. */
  request(req) {
    const bytes = encoder.encode(JSON.stringify(req));
    const ptr = this.x.auvpf_input(bytes.length);
    new Uint8Array(this.x.memory.buffer, ptr, bytes.length).set(bytes);
    return JSON.parse(this.output(this.x.auvpf_request()));
  }

  /** The module's last answer as text; throws it when `code` says it is an error. */
  output(code) {
    const out = new Uint8Array(
      this.x.memory.buffer,
      this.x.auvpf_output_ptr(),
      this.x.auvpf_output_len(),
    );
    const text = decoder.decode(out);
    if (code !== 0) throw new Error(text);
    return text;
  }

  /** Simulates up to maxSamples samples of lane; the rows recorded (0: ended). */
  step(lane, maxSamples) {
    return this.x.auvpf_step(lane, maxSamples);
  }

  /** A copy of the rows of lane's last step, row-major (Float64Array). */
  chunk(lane) {
    const len = this.x.auvpf_chunk_len(lane);
    if (len === 0) return new Float64Array(0);
    return new Float64Array(this.x.memory.buffer, this.x.auvpf_chunk_ptr(lane), len).slice();
  }

  /** Lane's rows so far as trajectory.csv (the text `auvpf run` writes), or throws. */
  csv(lane) {
    return this.output(this.x.auvpf_csv(lane));
  }

  /** Whether lane's run has ended. */
  done(lane) {
    return this.x.auvpf_done(lane) === 1;
  }

  /** Forgets lane's run. */
  clear(lane) {
    this.x.auvpf_clear(lane);
  }
}

/** Instantiates the module from a URL (browser) or its bytes (an ArrayBuffer or view). */
export async function loadAuvpf(source = "auvpf_web.wasm") {
  if (typeof source !== "string") {
    const { instance } = await WebAssembly.instantiate(source, {});
    return new Auvpf(instance);
  }
  const response = await fetch(source);
  if (!response.ok) throw new Error(`${source}: HTTP ${response.status}`);
  // instantiateStreaming needs the server to say application/wasm; not every static
  // server does, so fall back to the bytes.
  if (WebAssembly.instantiateStreaming && response.headers.get("content-type") === "application/wasm") {
    const { instance } = await WebAssembly.instantiateStreaming(response, {});
    return new Auvpf(instance);
  }
  const { instance } = await WebAssembly.instantiate(await response.arrayBuffer(), {});
  return new Auvpf(instance);
}
