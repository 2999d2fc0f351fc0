//! # auvpf-web
//!
//! The browser playground's WebAssembly module: auvpf's core and simulator, unchanged,
//! behind a dozen plain `extern "C"` exports ([`exports`]) that `web/auvpf.js` calls. A
//! run in the page is a [`lane::Lane`]: a built-in scenario (or an edited scenario file)
//! with `--set` overrides, read as the CLI reads them, advanced a chunk of samples per
//! animation frame by the simulator's own [`auvpf_sim::run::Stepper`], or for a 3-D
//! scenario (SPEC §17) computed whole by [`auvpf_sim::three_d::simulate`] and handed out
//! a chunk at a time. Its rows are those `auvpf run` writes to
//! `trajectory.csv`, to the bit: the simulator's elementary functions are the `libm`
//! crate's here (`portable-math`, always on for wasm32), and the [`hash`] of the rows is
//! compared with the native run's by `tests/browser.rs`.
//!
//! The same code builds natively, where the tests run it:
//!
//! ```
//! use auvpf_web::lane::Lane;
//!
//! let mut lane = Lane::load("uncertain", &["duration=1".into()], 10).unwrap();
//! let mut rows = 0;
//! while lane.outcome().is_none() {
//!     rows += lane.step(250); // what the page does each animation frame
//! }
//! assert_eq!(rows, 101); // t = 0, 0.01, …, 1.0
//! assert_eq!(lane.outcome().unwrap().samples, 1001);
//! assert!(auvpf_sim::elementary::PORTABLE);
//! ```

pub mod api;
// `#[no_mangle]` is what `unsafe_code` objects to there, and the exports are nothing else
// (no `unsafe` block: see the module).
#[allow(unsafe_code)]
pub mod exports;
pub mod hash;
pub mod lane;
