//! A tick clock for a loop that runs its samples itself (the 3-D loop,
//! `auvpf_sim::three_d::simulate_with`, has no per-sample hook): the loop's controller
//! calls [`Pacer::tick`] before each sample it paces, which ends the previous sample
//! (its compute time, and a miss when it ended after the next deadline, with
//! [`crate::next_deadline`]'s policy) and sleeps to this sample's deadline on
//! CLOCK_MONOTONIC. The first tick's deadline is one period after the call; the grid
//! t₀ + j·P, P the period in ns, follows. [`Pacer::finish`] ends the last sample. What it
//! measures is what [`crate::serve`]'s vertical-plane loop measures: wake-up latency
//! (wake − deadline, ns) and compute (the next tick's call, or finish, − wake, ns).

use crate::{next_deadline, os};
use auvpf_core::controller3d::{Command3d, Controller3d, FrameSignals, Measurement3d};
use auvpf_core::frenet3::PathFrame;
use auvpf_core::signal::Signal;

/// The clock of a paced loop (see the module's doc).
#[derive(Debug, Clone)]
pub struct Pacer {
    /// Tick period, ns.
    period: i64,
    /// The current sample's deadline (None before the first tick), CLOCK_MONOTONIC ns.
    deadline: Option<i64>,
    /// When the current sample woke, CLOCK_MONOTONIC ns.
    wake: i64,
    /// Whether the current sample has ended (its compute recorded).
    ended: bool,
    /// Samples that ended after the next deadline.
    pub misses: u64,
    /// Grid deadlines skipped after those misses.
    pub skipped: u64,
    /// Wake-up latency of each tick, ns.
    pub latency: Vec<i64>,
    /// Compute time of each ended tick, ns.
    pub compute: Vec<i64>,
}

impl Pacer {
    /// A clock of `period` ns for about `ticks` ticks (its records allocated now).
    pub fn new(period: i64, ticks: usize) -> Self {
        Self {
            period,
            deadline: None,
            wake: 0,
            ended: true,
            misses: 0,
            skipped: 0,
            latency: Vec::with_capacity(ticks),
            compute: Vec::with_capacity(ticks),
        }
    }

    /// The tick period, ns.
    pub fn period(&self) -> i64 {
        self.period
    }

    /// Ends the previous sample (if any), sleeps to this one's deadline; returns the
    /// deadline, CLOCK_MONOTONIC ns.
    pub fn tick(&mut self) -> i64 {
        let now = os::now_ns();
        let deadline = match self.deadline {
            None => now + self.period,
            Some(d) => {
                self.end(d, now);
                self.deadline.expect("set by end")
            }
        };
        self.deadline = Some(deadline);
        os::sleep_until_ns(deadline);
        self.wake = os::now_ns();
        self.latency.push(self.wake - deadline);
        self.ended = false;
        deadline
    }

    /// Ends the last sample (nothing if it has ended or none was ticked).
    pub fn finish(&mut self) {
        if let Some(d) = self.deadline {
            if !self.ended {
                self.end(d, os::now_ns());
            }
        }
    }

    fn end(&mut self, deadline: i64, now: i64) {
        self.compute.push(now - self.wake);
        let (next, skip) = next_deadline(deadline, now, self.period);
        if skip > 0 {
            self.misses += 1;
            self.skipped += skip;
        }
        self.deadline = Some(next);
        self.ended = true;
    }
}

/// A 3-D controller paced by a [`Pacer`]: each step first waits for its tick.
pub struct Paced<C> {
    /// The controller.
    pub inner: C,
    /// Its clock.
    pub pacer: Pacer,
}

impl<C: Controller3d> Controller3d for Paced<C> {
    fn step(&mut self, m: &Measurement3d) -> Command3d {
        self.pacer.tick();
        self.inner.step(m)
    }

    fn frame_signals(&self) -> &FrameSignals {
        self.inner.frame_signals()
    }

    fn path_frame(&self) -> Option<&PathFrame> {
        self.inner.path_frame()
    }

    fn keep_path_frame(&mut self, keep: bool) {
        self.inner.keep_path_frame(keep)
    }

    fn visit_signals(&self, f: &mut dyn FnMut(&'static Signal, f64)) {
        self.inner.visit_signals(f)
    }

    fn signal_list(&self) -> [&'static [Signal]; 2] {
        self.inner.signal_list()
    }

    fn guidance_states(&self) -> Option<[(&'static str, f64); 2]> {
        self.inner.guidance_states()
    }

    fn hold(&mut self, hold: Option<(f64, f64)>) {
        self.inner.hold(hold)
    }

    fn reset(&mut self, omega0: f64) {
        self.inner.reset(omega0)
    }

    fn name(&self) -> &'static str {
        self.inner.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_keep_the_grid_and_a_late_sample_is_a_miss() {
        let period = 40_000_000; // 40 ms: far above this machine's wake-up latency
        let mut p = Pacer::new(period, 8);
        let t0 = os::now_ns();
        let d0 = p.tick();
        assert!(d0 >= t0 + period && os::now_ns() >= d0);
        let d1 = p.tick();
        assert_eq!(d1, d0 + period, "an on-time sample: the next grid deadline");
        // A sample that computes 2.5 periods: it ends after d1 + period, so the next
        // tick is the first grid deadline after it ended (two skipped: d1 + 3 P).
        os::sleep_until_ns(d1 + 5 * period / 2);
        let d2 = p.tick();
        assert_eq!((d2 - d1) % period, 0);
        assert!(d2 >= d1 + 3 * period, "{}", (d2 - d1) / period);
        assert_eq!(p.misses, 1);
        assert!(p.skipped >= 2);
        p.finish();
        p.finish(); // once only
        assert_eq!((p.latency.len(), p.compute.len()), (3, 3));
        assert!(
            p.compute[1] >= 5 * period / 2 - period / 10,
            "{:?}",
            p.compute
        );
        assert!(p.latency.iter().all(|&l| l >= 0));
    }
}
