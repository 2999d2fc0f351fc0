//! The module's exports: plain `extern "C"` functions over one [`Playground`] (no
//! wasm-bindgen; `web/auvpf.js` is the glue). Strings cross as UTF-8 bytes in two
//! buffers the module owns: the page asks [`auvpf_input`] for room, writes its request
//! there and calls [`auvpf_request`]; the answer is at [`auvpf_output_ptr`] for
//! [`auvpf_output_len`] bytes. Rows cross as `f64`s read in place at
//! [`auvpf_chunk_ptr`]. Pointers are valid until the next call into the module.
//!
//! No `unsafe`: the module only hands out pointers into its own `Vec`s; the page reads
//! and writes through them between calls, when no Rust reference to them is alive.

use crate::api::Playground;
use std::cell::RefCell;

thread_local! {
    static PLAYGROUND: RefCell<Playground> = RefCell::new(Playground::default());
    static INPUT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    static OUTPUT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

/// Room for a request of `len` bytes; returns where to write it.
#[no_mangle]
pub extern "C" fn auvpf_input(len: usize) -> *mut u8 {
    INPUT.with_borrow_mut(|b| {
        b.clear();
        b.resize(len, 0);
        b.as_mut_ptr()
    })
}

/// Answers the JSON request in the input buffer; 0 when the answer is a result, 1 when
/// it is an error message (both at [`auvpf_output_ptr`]).
#[no_mangle]
pub extern "C" fn auvpf_request() -> i32 {
    let text = INPUT.with_borrow(|b| String::from_utf8_lossy(b).into_owned());
    let (code, answer) = match PLAYGROUND.with_borrow_mut(|p| p.request(&text)) {
        Ok(a) => (0, a),
        Err(e) => (1, e),
    };
    OUTPUT.with_borrow_mut(|o| *o = answer.into_bytes());
    code
}

/// Where the last answer is.
#[no_mangle]
pub extern "C" fn auvpf_output_ptr() -> *const u8 {
    OUTPUT.with_borrow(|o| o.as_ptr())
}

/// The last answer's length, bytes.
#[no_mangle]
pub extern "C" fn auvpf_output_len() -> usize {
    OUTPUT.with_borrow(Vec::len)
}

/// Simulates up to `max_samples` samples of `lane` ([`Playground::step`]): the rows
/// recorded, 0 when the run has ended, -1 for a lane with no run.
#[no_mangle]
pub extern "C" fn auvpf_step(lane: u32, max_samples: u32) -> i32 {
    let n = PLAYGROUND.with_borrow_mut(|p| p.step(lane as usize, u64::from(max_samples)));
    i32::try_from(n).unwrap_or(i32::MAX)
}

/// Where the rows of `lane`'s last step are (row-major `f64`s, 8-byte aligned).
#[no_mangle]
pub extern "C" fn auvpf_chunk_ptr(lane: u32) -> *const f64 {
    PLAYGROUND.with_borrow(|p| p.chunk(lane as usize).as_ptr())
}

/// How many `f64`s those rows are.
#[no_mangle]
pub extern "C" fn auvpf_chunk_len(lane: u32) -> usize {
    PLAYGROUND.with_borrow(|p| p.chunk(lane as usize).len())
}

/// 1 when `lane`'s run has ended (or it has none), else 0.
#[no_mangle]
pub extern "C" fn auvpf_done(lane: u32) -> i32 {
    i32::from(PLAYGROUND.with_borrow(|p| p.done(lane as usize)))
}

/// Puts `lane`'s rows so far, as `trajectory.csv` ([`Playground::trajectory_csv`]), at
/// [`auvpf_output_ptr`] as plain UTF-8 (not JSON: a long 3-D run is tens of MB); 0 when
/// it is the file, 1 when it is an error message.
#[no_mangle]
pub extern "C" fn auvpf_csv(lane: u32) -> i32 {
    let (code, bytes) = match PLAYGROUND.with_borrow(|p| p.trajectory_csv(lane as usize)) {
        Ok(b) => (0, b),
        Err(e) => (1, e.into_bytes()),
    };
    OUTPUT.with_borrow_mut(|o| *o = bytes);
    code
}

/// Forgets `lane`'s run.
#[no_mangle]
pub extern "C" fn auvpf_clear(lane: u32) {
    PLAYGROUND.with_borrow_mut(|p| p.clear(lane as usize));
}
