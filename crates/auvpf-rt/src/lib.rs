//! The closed loop of a scenario paced in real time (issue 27, item 3): `auvpf serve`.
//!
//! Each tick is one controller sample: the loop sleeps to the tick's absolute deadline on
//! CLOCK_MONOTONIC (clock_nanosleep with TIMER_ABSTIME, so the time spent computing never
//! shifts later deadlines), then steps [`auvpf_sim::run::Stepper`] once (measure, control,
//! record, integrate the plant over one sample time T, SPEC §5). The plant advances one
//! controller sample per tick whatever the pacing, so the trajectory and metrics are those
//! of `auvpf run` bit for bit; only the wall-clock time differs. The pace is the
//! controller's sample rate 1/T or a given rate (faster or slower than the vehicle's real
//! time: a bench of the loop, not of the vehicle).
//!
//! Measured per tick, in ns of CLOCK_MONOTONIC: the wake-up latency (actual wake − its
//! deadline) and the compute time (end of the step − wake). A tick *misses its deadline*
//! when its step ends after the next tick's deadline.
//!
//! **On a missed deadline**: the loop skips to the first deadline of the original grid
//! (t₀ + j·P, P = 1/rate) after the late step ended, and keeps the sample count: the next
//! tick is still the next controller sample. It does not run the missed ticks back to back
//! to catch up: on a vehicle a burst of commands computed at once from one old
//! measurement is worse than one late command, and the grid stays aligned with t₀ so one
//! overrun costs one slot, not a drift of every later deadline. The skipped periods are
//! counted ([`Timing::skipped_periods`]); the simulated time then lags the wall-clock by
//! that many periods.
//!
//! **Stale input**: none here: the measurement comes from the in-process plant at every
//! tick. A stale bus input belongs to `auvpf sim-serve --real-time` (`auvpf-ros2`), which
//! holds the newest command when a sample's own comes late.
//!
//! **A 3-D scenario** (SPEC §17) runs `auvpf run`'s 3-D loop
//! (`auvpf_sim::three_d::simulate_with`) with its controller wrapped in a
//! [`pacer::Paced`]: each sample waits for its tick before the controller steps, with the
//! same grid, miss policy and measurements (the compute time then runs from one wake to
//! the next sample's tick: control, record, plant). Its trajectory is recorded into a
//! buffer reserved for 96 columns (a 3-D row has at most about that many; beyond, it
//! grows during the loop).
//!
//! SCHED_FIFO and mlockall are asked for on request; when refused (no privilege, bad
//! priority), the refusal is a warning in [`Timing::warnings`] and the loop runs without
//! it. Both are undone when the loop ends.

pub mod os;
pub mod pacer;
pub mod stats;

use auvpf_sim::recorder::{MemorySink, Sink};
use auvpf_sim::run::{RunError, RunOutcome, Stepper};
use auvpf_sim::Scenario;
use serde::Serialize;
use stats::Stats;

/// How to pace the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Ticks per second [default: the controller's 1/T], Hz.
    pub rate_hz: Option<f64>,
    /// Wall-clock time to serve, s: ⌈duration · rate⌉ ticks, the scenario then shortened to
    /// that many samples (duration = (ticks − 1) · T, so the served run is `auvpf run`'s of
    /// the scenario it reports); the whole scenario when that is no longer (and by default).
    pub duration: Option<f64>,
    /// SCHED_FIFO priority (1–99 on Linux) [default: the normal scheduler].
    pub fifo: Option<i32>,
    /// mlockall(MCL_CURRENT | MCL_FUTURE).
    pub mlock: bool,
    /// Record every N-th sample (the first always), as `auvpf run --every`.
    pub every: u64,
}

/// The fastest pace accepted, Hz (a 10 µs period: below it the wake-up latency of an
/// ordinary kernel exceeds the period).
pub const MAX_RATE_HZ: f64 = 100_000.0;

impl Options {
    /// The tick period for scenario sample time `sample_time` s, ns; or why the options
    /// are refused (naming the option).
    pub fn period_ns(&self, sample_time: f64) -> Result<i64, String> {
        let rate = self.rate_hz.unwrap_or(1.0 / sample_time);
        if !(rate.is_finite() && rate > 0.0 && rate <= MAX_RATE_HZ) {
            return Err(format!(
                "--rate: {rate} Hz is not a rate in (0, {MAX_RATE_HZ}] Hz"
            ));
        }
        if let Some(d) = self.duration {
            if !(d.is_finite() && d > 0.0) {
                return Err(format!("--duration: {d} s is not a positive duration"));
            }
        }
        Ok((1e9 / rate).round() as i64)
    }
}

/// What the loop measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Timing {
    /// The pace, Hz.
    pub rate_hz: f64,
    /// The tick period, ns.
    pub period_ns: i64,
    /// Ticks run (= controller samples simulated).
    pub ticks: u64,
    /// Ticks whose step ended after the next tick's deadline.
    pub misses: u64,
    /// Grid deadlines skipped after misses (see the module's policy).
    pub skipped_periods: u64,
    /// SCHED_FIFO priority in force during the loop (null: the normal scheduler).
    pub fifo: Option<i32>,
    /// Whether mlockall was in force during the loop.
    pub mlock: bool,
    /// Wake-up latency: actual wake − deadline, ns.
    pub latency: Stats,
    /// Compute time of a tick (one `Stepper::step`), ns.
    pub compute: Stats,
    /// Requests that were refused (the loop ran without them).
    pub warnings: Vec<String>,
}

/// A served run: the run's outcome (as `auvpf run`'s), its recorded samples, the timing.
#[derive(Debug)]
pub struct Served {
    /// The scenario run: the given one, shortened by [`Options::duration`].
    pub scenario: Scenario,
    /// Metrics and status, equal to `auvpf run`'s for the same samples.
    pub outcome: RunOutcome,
    /// Every `every`-th sample, as `auvpf run` records them.
    pub trajectory: MemorySink,
    /// The timing.
    pub timing: Timing,
}

/// SCHED_FIFO and mlockall for the loop's lifetime, undone on drop.
struct Privileges {
    scheduling: Option<os::Scheduling>,
    locked: bool,
}

impl Privileges {
    fn acquire(o: &Options, warnings: &mut Vec<String>) -> Self {
        let locked = o.mlock
            && os::lock_memory()
                .map_err(|e| warnings.push(format!("{e}; running without locked memory")))
                .is_ok();
        let scheduling = o.fifo.and_then(|p| {
            os::set_fifo(p)
                .map_err(|e| warnings.push(format!("{e}; running under the normal scheduler")))
                .ok()
        });
        Self { scheduling, locked }
    }
}

impl Drop for Privileges {
    fn drop(&mut self) {
        if let Some(s) = self.scheduling.take() {
            os::restore(s);
        }
        if self.locked {
            os::unlock_memory();
        }
    }
}

/// The deadline of the tick after one due at `deadline` whose step ended at `end` (ns),
/// and how many grid deadlines were skipped: `deadline + period` when the step ended by
/// then (ending exactly on it is on time), else the first deadline of the grid
/// `deadline + j · period` after `end` (the module's policy on a missed deadline).
pub fn next_deadline(deadline: i64, end: i64, period: i64) -> (i64, u64) {
    let slots = ((end - deadline - 1).div_euclid(period) + 1).max(1);
    (deadline + slots * period, slots as u64 - 1)
}

/// Runs a validated scenario's closed loop paced by `o` (see the module's doc).
/// `Err(message)` for refused options, naming the option.
pub fn serve(s: &Scenario, o: &Options) -> Result<Result<Served, RunError>, String> {
    let period = o.period_ns(s.sample_time)?;
    Ok(serve_checked(s, o, period))
}

fn serve_checked(s: &Scenario, o: &Options, period: i64) -> Result<Served, RunError> {
    let rate_hz = o.rate_hz.unwrap_or(1.0 / s.sample_time);
    let mut s = s.clone();
    let total = s.steps() + 1;
    let ticks = o
        .duration
        .map_or(total, |d| ((d * rate_hz).ceil() as u64).clamp(1, total));
    if ticks < total {
        s.duration = (ticks - 1) as f64 * s.sample_time;
        debug_assert_eq!(s.steps() + 1, ticks);
    }
    let mut warnings = Vec::new();
    let privileges = Privileges::acquire(o, &mut warnings);
    if auvpf_sim::three_d::is_3d(&s) {
        return serve_3d(s, o, period, rate_hz, ticks, warnings, privileges);
    }
    let mut ctrl = auvpf_sim::build::controller(&s)?;
    let mut run = Stepper::new(&s, &mut ctrl, o.every)?;
    // Everything the loop writes is allocated (and with mlockall locked) beforehand.
    let mut sink = MemorySink::default();
    let columns = run.columns();
    let rows = ticks.div_ceil(o.every.max(1)) as usize + 1;
    sink.data.reserve(rows * columns.len());
    sink.begin(&columns)?;
    let mut latency = Vec::with_capacity(ticks as usize);
    let mut compute = Vec::with_capacity(ticks as usize);
    let (mut misses, mut skipped) = (0u64, 0u64);
    let mut deadline = os::now_ns() + period;
    for _ in 0..ticks {
        os::sleep_until_ns(deadline);
        let wake = os::now_ns();
        let more = run.step(&mut sink)?;
        let end = os::now_ns();
        latency.push(wake - deadline);
        compute.push(end - wake);
        let (next, skip) = next_deadline(deadline, end, period);
        if skip > 0 {
            misses += 1;
            skipped += skip;
        }
        deadline = next;
        if !more {
            break;
        }
    }
    let timing = Timing {
        rate_hz,
        period_ns: period,
        ticks: latency.len() as u64,
        misses,
        skipped_periods: skipped,
        fifo: privileges.scheduling.and(o.fifo),
        mlock: privileges.locked,
        latency: Stats::of(&latency),
        compute: Stats::of(&compute),
        warnings,
    };
    drop(privileges);
    sink.finish()?;
    Ok(Served {
        scenario: s,
        outcome: run.finish(),
        trajectory: sink,
        timing,
    })
}

/// [`serve_checked`] of a 3-D scenario (see the module's doc).
fn serve_3d(
    s: Scenario,
    o: &Options,
    period: i64,
    rate_hz: f64,
    ticks: u64,
    warnings: Vec<String>,
    privileges: Privileges,
) -> Result<Served, RunError> {
    let mut ctrl = pacer::Paced {
        inner: auvpf_sim::three_d::controller(&s)?,
        pacer: pacer::Pacer::new(period, ticks as usize),
    };
    let mut sink = MemorySink::default();
    let rows = ticks.div_ceil(o.every.max(1)) as usize + 1;
    sink.data.reserve(rows * 96);
    let outcome = auvpf_sim::three_d::simulate_with(&s, &mut ctrl, o.every, &mut sink)?;
    let p = &mut ctrl.pacer;
    p.finish();
    let timing = Timing {
        rate_hz,
        period_ns: period,
        ticks: p.latency.len() as u64,
        misses: p.misses,
        skipped_periods: p.skipped,
        fifo: privileges.scheduling.and(o.fifo),
        mlock: privileges.locked,
        latency: Stats::of(&p.latency),
        compute: Stats::of(&p.compute),
        warnings,
    };
    drop(privileges);
    Ok(Served {
        scenario: s,
        outcome,
        trajectory: sink,
        timing,
    })
}

#[cfg(test)]
mod tests {
    use super::next_deadline;

    #[test]
    fn a_late_step_skips_to_the_next_grid_deadline() {
        // Period 1000 ns, tick due at 5000.
        assert_eq!(next_deadline(5000, 5002, 1000), (6000, 0)); // on time
        assert_eq!(next_deadline(5000, 6000, 1000), (6000, 0)); // ends on the deadline
        assert_eq!(next_deadline(5000, 6001, 1000), (7000, 1)); // just late: one slot
        assert_eq!(next_deadline(5000, 7000, 1000), (7000, 1));
        assert_eq!(next_deadline(5000, 8500, 1000), (9000, 3)); // 3.5 periods late
                                                                // Woken early (cannot happen; the clock is monotonic): still the next deadline.
        assert_eq!(next_deadline(5000, 4000, 1000), (6000, 0));
    }
}
