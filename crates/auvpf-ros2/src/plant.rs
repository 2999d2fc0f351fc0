//! `auvpf sim-serve`: the scenario's plant, sensors (and `[navigation]`, `[supervisor]`,
//! `[[faults]]`) as a process of their own on the bus; the controller is whatever answers
//! on `<ns>/command` (`auvpf ros2`, or any ROS 2 node speaking `auvpf_msgs/Command`).
//!
//! It is `auvpf run`'s loop ([`Stepper`], SPEC §5) with the controller replaced by
//! [`Remote`]: at sample k the measurement the controller would read (the sensors', or
//! the navigation filter's estimate: the vehicle's navigation is on this side of the
//! bus) is published as `auvpf_msgs/VehicleState` and `nav_msgs/Odometry` stamped
//! t_k = k·T, and the command that answers it comes back with the controller's
//! telemetry and signals, which the trajectory records as `auvpf run` does.
//!
//! - **Lock-stepped** (default): each sample waits for its command (resending the state
//!   every [`crate::bus::RESEND`] until answered, up to `timeout`). With the exact
//!   `VehicleState` input the two processes reproduce `auvpf run` bit for bit
//!   (trajectory.csv, summary.json), since every double crosses the bus unchanged.
//! - **Real time** (`--real-time`): ticks on CLOCK_MONOTONIC at the rate (1/T by default)
//!   as `auvpf serve` does; at tick k the state is published and its command awaited
//!   until half a period after the tick at most: a command that is later is not
//!   applied at sample k, which holds the newest command received (a *stale* sample,
//!   counted). Sample 0 is lock-stepped (the clock starts once the controller answered),
//!   so discovery does not count.
//!
//! A **3-D scenario** (SPEC §17) runs `auvpf run`'s 3-D loop
//! ([`auvpf_sim::three_d::simulate_with`]) with [`Remote3d`] as its controller: the
//! twelve-state measurement goes out as `VehicleState` (all twelve doubles) and as
//! `Odometry` in the 6-DOF mapping of [`crate::frames`], the [`Command3d`] comes back
//! in `Command` (the mapping in [`crate::node`]'s doc), the frame's 17 signals and the
//! law's as its telemetry. Everything a 3-D run has runs here (sensors, current and
//! waves, `[[faults]]`, `[supervisor]`, whose depth-and-heading hold goes to the node in
//! `hold_depth`/`hold_heading`). Real time as above: [`Remote3d`] keeps the clock itself
//! (the 3-D loop has no per-sample hook) with `auvpf_rt`'s [`Pacer`], sleeping to each
//! tick before it publishes.
//! A bus failure in a 3-D run answers the remaining samples with zero commands without
//! waiting, and the run returns the failure instead of an outcome.
//!
//! Measured per sample: the round trip from publishing the state to receiving its
//! command, ns (states resent are not measured).

use crate::bus::{publish, Bus, BusError, VehicleEnd, RESEND};
use crate::frames;
use crate::msg::{self, Header, Odometry, PoseWithCovariance, Time, TwistWithCovariance};
use crate::node::{decode_command, decode_command_3d, period_ns, telemetry_from};
use auvpf_core::controller::{Command, Controller, Rejected, Signals, Telemetry};
use auvpf_core::controller3d::{Command3d, Controller3d, FrameSignals};
use auvpf_core::signal::{Signal, Signals as _};
use auvpf_core::state::Measurement;
use auvpf_core::state3d::{Measurement3d, State3d};
use auvpf_rt::pacer::Pacer;
use auvpf_rt::stats::Stats;
use auvpf_rt::{next_deadline, os};
use auvpf_sim::recorder::Sink;
use auvpf_sim::run::{RunOutcome, Stepper};
use auvpf_sim::Scenario;
use serde::Serialize;
use std::time::{Duration, Instant};

/// How sim-serve runs.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// Absolute namespace of the topics (`/auvpf`).
    pub namespace: String,
    /// DDS domain (ROS_DOMAIN_ID).
    pub domain: u16,
    /// Free-running at this many ticks per second (None: lock-stepped).
    pub real_time: Option<f64>,
    /// How long one sample may wait for its command before the run fails.
    pub timeout: Duration,
    /// Record every N-th sample (the first always), as `auvpf run --every`.
    pub every: u64,
}

/// What the bus did during a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BusTiming {
    /// `lock-step` or `real-time`.
    pub mode: &'static str,
    /// Ticks per second in real time (null when lock-stepped).
    pub rate_hz: Option<f64>,
    /// Samples simulated.
    pub samples: u64,
    /// Round trip state → command, ns (samples answered in time and not resent).
    pub round_trip: Stats,
    /// States sent again (lock-step: not answered within the resend pause).
    pub resends: u64,
    /// Real time: samples whose own command came too late (the newest earlier one held).
    pub stale: u64,
    /// Real time: ticks whose step ended after the next tick's deadline.
    pub misses: u64,
    /// Real time: grid deadlines skipped after those misses.
    pub skipped_periods: u64,
}

/// The vehicle's end of the exchange, shared by [`Remote`] and [`Remote3d`]: publishes
/// sample k's state, waits for its command, times the round trip.
struct Link {
    end: VehicleEnd,
    period_ns: u64,
    k: u64,
    /// A 3-D scenario's: Odometry in the 6-DOF mapping.
    spatial: bool,
    /// Real time: the wall time (CLOCK_MONOTONIC ns) by which sample k's command must be
    /// in; None: lock-step, wait for it.
    budget_ns: Option<i64>,
    timeout: Duration,
    /// The newest command received (real time: held when the own one is late).
    newest: Option<msg::Command>,
    /// When each sample's state was first published, CLOCK_MONOTONIC ns.
    sent_ns: Vec<i64>,
    round_trips: Vec<i64>,
    resends: u64,
    stale: u64,
    /// The bus failed: the run stops and this is the error.
    error: Option<BusError>,
    /// The hold the supervisor asked for (depth m, heading rad: NaN in the vertical
    /// plane), sent with every state from the next.
    hold: Option<(f64, f64)>,
}

/// The controller on the other side of the bus, as the [`Stepper`] sees it.
pub struct Remote {
    link: Link,
    name: &'static str,
    signals: Signals,
    telemetry: Telemetry,
    signal_values: Vec<f64>,
}

/// The pseudo-refusal that stops a [`Stepper`] when the bus fails (never recorded: the
/// run returns the bus error instead of an outcome).
const BUS_FAILED: Rejected = Rejected::Unusable {
    signal: "bus",
    value: f64::NAN,
};

impl Link {
    fn new(end: VehicleEnd, s: &Scenario, o: &ServeOptions) -> Self {
        Self {
            end,
            period_ns: period_ns(s.sample_time),
            k: 0,
            spatial: auvpf_sim::three_d::is_3d(s),
            budget_ns: None,
            timeout: o.timeout,
            newest: None,
            sent_ns: Vec::with_capacity(s.steps() as usize + 1),
            round_trips: Vec::with_capacity(s.steps() as usize + 1),
            resends: 0,
            stale: 0,
            error: None,
            hold: None,
        }
    }

    fn publish_state(&self, m: &State3d, stamp: Time) -> Result<(), BusError> {
        let (depth, heading) = self.hold.unwrap_or((f64::NAN, f64::NAN));
        let state = msg::VehicleState {
            header: Header {
                stamp,
                frame_id: frames::ODOM_NED_FRAME.into(),
            },
            sample: self.k,
            x: m.x,
            y: m.y,
            z: m.z,
            phi: m.phi,
            theta: m.theta,
            psi: m.psi,
            u: m.u,
            v: m.v,
            w: m.w,
            p: m.p,
            q: m.q,
            r: m.r,
            hold_depth: depth,
            hold_heading: heading,
        };
        publish(&self.end.state, state, "state")?;
        let (pose, twist) = if self.spatial {
            frames::to_enu_3d(m)
        } else {
            frames::to_enu(&m.vertical())
        };
        let odom = Odometry {
            header: Header {
                stamp,
                frame_id: frames::ODOM_FRAME.into(),
            },
            child_frame_id: frames::BASE_FRAME.into(),
            pose: PoseWithCovariance {
                pose,
                ..Default::default()
            },
            twist: TwistWithCovariance {
                twist,
                ..Default::default()
            },
        };
        publish(&self.end.odom, odom, "odom")
    }

    /// Sample k's command: waits for it (lock-step, resending) or until the budget (real
    /// time), keeping the newest command seen. Every command's first answer is timed
    /// when it is read (a late one at the next tick's read: an upper bound).
    fn exchange(&mut self, m: &State3d) -> Result<msg::Command, BusError> {
        let stamp = Time::from_ns(self.k * self.period_ns);
        self.sent_ns.push(os::now_ns());
        self.publish_state(m, stamp)?;
        let give_up = Instant::now() + self.timeout;
        let mut resend = Instant::now() + RESEND;
        let mut resent = false;
        loop {
            let until = match self.budget_ns {
                Some(b) => {
                    let left = (b - os::now_ns()).max(0) as u64;
                    Instant::now() + Duration::from_nanos(left)
                }
                None => resend.min(give_up),
            };
            match self.end.commands.take_until(until)? {
                Some(c) => {
                    let j = (c.header.stamp.ns() + self.period_ns / 2) / self.period_ns.max(1);
                    let first = j <= self.k
                        && self
                            .newest
                            .as_ref()
                            .is_none_or(|n| c.header.stamp.ns() > n.header.stamp.ns());
                    if !first {
                        continue; // a second answer to a resend, or not ours
                    }
                    if !(j == self.k && resent) {
                        self.round_trips
                            .push(os::now_ns() - self.sent_ns[j as usize]);
                    }
                    self.newest = Some(c);
                    if j == self.k {
                        return Ok(self.newest.clone().expect("just set"));
                    }
                }
                None if self.budget_ns.is_some() => {
                    self.stale += 1;
                    return self
                        .newest
                        .clone()
                        .ok_or_else(|| BusError("real time: no command received yet".into()));
                }
                None if Instant::now() >= give_up => {
                    return Err(BusError(format!(
                        "no command for sample {} (t = {} s) within {:?} (is `auvpf ros2` \
                         running on the same namespace and domain?)",
                        self.k,
                        stamp.ns() as f64 * 1e-9,
                        self.timeout
                    )));
                }
                None => {
                    self.publish_state(m, stamp)?;
                    self.resends += 1;
                    resent = true;
                    resend = Instant::now() + RESEND;
                }
            }
        }
    }

    /// The error of a command whose telemetry or signals are not the `telemetry` and
    /// `signals` counts `name`'s controller reports.
    fn mismatch(c: &msg::Command, telemetry: usize, signals: usize, name: &str) -> BusError {
        BusError(format!(
            "command of sample {}: {} telemetry values and {} signals, expected {telemetry} \
             and {signals} (is the node running the same scenario's controller, {name}?)",
            c.sample,
            c.telemetry.len(),
            c.signals.len(),
        ))
    }
}

impl Controller for Remote {
    fn step(&mut self, m: &Measurement) -> Result<Command, Rejected> {
        let c = match self.link.exchange(&State3d::from_vertical(m)) {
            Ok(c) => c,
            Err(e) => {
                self.link.error = Some(e);
                return Err(BUS_FAILED);
            }
        };
        self.link.k += 1;
        let command = decode_command(&c)?;
        match telemetry_from(&c.telemetry) {
            Some(t) if c.signals.len() == self.signals.len() => {
                self.telemetry = t;
                self.signal_values.clone_from(&c.signals);
                Ok(command)
            }
            _ => {
                let n = Telemetry::SIGNALS.len();
                self.link.error = Some(Link::mismatch(&c, n, self.signals.len(), self.name));
                Err(BUS_FAILED)
            }
        }
    }

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    fn signals(&self) -> Signals {
        self.signals
    }

    fn write_signals(&self, out: &mut [f64]) -> usize {
        out[..self.signal_values.len()].copy_from_slice(&self.signal_values);
        self.signal_values.len()
    }

    /// Nothing: the remote controller's state is its own (the Stepper never resets).
    fn reset(&mut self, _omega0: f64) {}

    /// Sent to the node with the next state ([`msg::VehicleState::hold_depth`]), which
    /// holds before it steps: the supervisor runs here, the controller there.
    fn hold_depth(&mut self, depth: Option<f64>) {
        self.link.hold = depth.map(|z| (z, f64::NAN));
    }

    fn name(&self) -> &'static str {
        self.name
    }
}

/// A run through the bus: `auvpf run`'s outcome and the bus's timing.
#[derive(Debug)]
pub struct BusRun {
    /// Metrics and status as `auvpf run` reports them.
    pub outcome: RunOutcome,
    /// The bus.
    pub timing: BusTiming,
}

/// The 3-D controller on the other side of the bus, as the 3-D loop
/// ([`auvpf_sim::three_d::simulate_with`]) sees it.
pub struct Remote3d {
    link: Link,
    name: &'static str,
    /// The law's signals (the frame's are [`FrameSignals`]).
    law: &'static [Signal],
    frame: FrameSignals,
    law_values: Vec<f64>,
    /// Real time: the clock of the ticks from sample 1 on (None: lock-step).
    clock: Option<Pacer>,
}

impl Controller3d for Remote3d {
    fn step(&mut self, m: &Measurement3d) -> Command3d {
        if self.link.error.is_some() {
            return Command3d::default(); // the run is failed: finish it without the bus
        }
        if let Some(clock) = self.clock.as_mut() {
            // Sample 0 lock-stepped: the clock starts when the controller is there.
            if self.link.k > 0 {
                let deadline = clock.tick();
                self.link.budget_ns = Some(deadline + clock.period() / 2);
            }
        }
        let c = match self.link.exchange(m) {
            Ok(c) => c,
            Err(e) => {
                self.link.error = Some(e);
                return Command3d::default();
            }
        };
        self.link.k += 1;
        match FrameSignals::from_signal_values(&c.telemetry) {
            Some(f) if c.signals.len() == self.law.len() => {
                self.frame = f;
                self.law_values.clone_from(&c.signals);
                decode_command_3d(&c)
            }
            _ => {
                let n = FrameSignals::SIGNALS.len();
                self.link.error = Some(Link::mismatch(&c, n, self.law.len(), self.name));
                Command3d::default()
            }
        }
    }

    fn frame_signals(&self) -> &FrameSignals {
        &self.frame
    }

    fn visit_signals(&self, f: &mut dyn FnMut(&'static Signal, f64)) {
        let mut frame = [0.0; 32];
        let n = self.frame.write(&mut frame);
        for (sig, v) in FrameSignals::SIGNALS.iter().zip(&frame[..n]) {
            f(sig, *v);
        }
        for (sig, v) in self.law.iter().zip(&self.law_values) {
            f(sig, *v);
        }
    }

    fn signal_list(&self) -> [&'static [Signal]; 2] {
        [FrameSignals::SIGNALS, self.law]
    }

    /// None: the guidance's states are the node's (not on the bus).
    fn guidance_states(&self) -> Option<[(&'static str, f64); 2]> {
        None
    }

    /// Sent to the node with the next state (`hold_depth`, `hold_heading`), which holds
    /// before it steps: the supervisor runs here, the controller there.
    fn hold(&mut self, hold: Option<(f64, f64)>) {
        self.link.hold = hold;
    }

    /// Nothing: the remote controller's state is its own (the 3-D loop never resets).
    fn reset(&mut self, _omega0: f64) {}

    fn name(&self) -> &'static str {
        self.name
    }
}

/// The bus's timing of a finished run.
fn timing(link: &Link, o: &ServeOptions, samples: u64, misses: u64, skipped: u64) -> BusTiming {
    BusTiming {
        mode: if o.real_time.is_some() {
            "real-time"
        } else {
            "lock-step"
        },
        rate_hz: o.real_time,
        samples,
        round_trip: Stats::of(&link.round_trips),
        resends: link.resends,
        stale: link.stale,
        misses,
        skipped_periods: skipped,
    }
}

/// Runs a validated scenario's plant on the bus, recording into `sink` as `auvpf run`
/// (a 3-D scenario's as `auvpf run` does it, see the module's doc).
pub fn sim_serve<S: Sink>(
    s: &Scenario,
    o: &ServeOptions,
    sink: &mut S,
) -> Result<BusRun, ServeError> {
    if let Some(rate) = o.real_time {
        if !(rate.is_finite() && rate > 0.0 && rate <= auvpf_rt::MAX_RATE_HZ) {
            return Err(ServeError::Options(format!(
                "--rate: {rate} Hz is not a rate in (0, {}] Hz",
                auvpf_rt::MAX_RATE_HZ
            )));
        }
    }
    if auvpf_sim::three_d::is_3d(s) {
        return sim_serve_3d(s, o, sink);
    }
    let local = auvpf_sim::build::controller(s).map_err(ServeError::Scenario)?;
    let mut bus = Bus::new(&o.namespace, "auvpf_vehicle", o.domain)?;
    let mut remote = Remote {
        link: Link::new(bus.vehicle()?, s, o),
        name: local.name(),
        signals: local.signals(),
        telemetry: Telemetry::default(),
        signal_values: Vec::new(),
    };
    drop(local);
    let mut run = Stepper::new(s, &mut remote, o.every).map_err(ServeError::Scenario)?;
    sink.begin(&run.columns())?;
    let (mut misses, mut skipped) = (0, 0);
    match o.real_time {
        None => while run.step(sink)? {},
        Some(rate) => {
            let tick = (1e9 / rate).round() as i64;
            // Sample 0 lock-stepped: the clock starts when the controller is there.
            let mut more = run.step(sink)?;
            let mut deadline = os::now_ns() + tick;
            while more {
                os::sleep_until_ns(deadline);
                run.controller_mut().link.budget_ns = Some(deadline + tick / 2);
                more = run.step(sink)?;
                let (next, skip) = next_deadline(deadline, os::now_ns(), tick);
                if skip > 0 {
                    misses += 1;
                    skipped += skip;
                }
                deadline = next;
            }
        }
    }
    sink.finish()?;
    let outcome = run.finish();
    if let Some(e) = remote.link.error.take() {
        return Err(e.into());
    }
    Ok(BusRun {
        timing: timing(&remote.link, o, outcome.samples, misses, skipped),
        outcome,
    })
}

/// [`sim_serve`] of a 3-D scenario: the 3-D loop with [`Remote3d`].
fn sim_serve_3d<S: Sink>(
    s: &Scenario,
    o: &ServeOptions,
    sink: &mut S,
) -> Result<BusRun, ServeError> {
    let local = auvpf_sim::three_d::controller(s).map_err(ServeError::Scenario)?;
    let mut bus = Bus::new(&o.namespace, "auvpf_vehicle", o.domain)?;
    let mut remote = Remote3d {
        link: Link::new(bus.vehicle()?, s, o),
        name: local.name(),
        law: local.signal_list()[1],
        frame: FrameSignals::default(),
        law_values: Vec::new(),
        clock: o
            .real_time
            .map(|rate| Pacer::new((1e9 / rate).round() as i64, s.steps() as usize + 1)),
    };
    drop(local);
    let outcome =
        auvpf_sim::three_d::simulate_with(s, &mut remote, o.every, sink).map_err(|e| match e {
            auvpf_sim::run::RunError::Scenario(e) => ServeError::Scenario(e),
            auvpf_sim::run::RunError::Io(e) => ServeError::Io(e),
        })?;
    if let Some(e) = remote.link.error.take() {
        return Err(e.into());
    }
    let (misses, skipped) = match remote.clock.as_mut() {
        Some(c) => {
            c.finish(); // the last sample's step, as the vertical loop counts it
            (c.misses, c.skipped)
        }
        None => (0, 0),
    };
    Ok(BusRun {
        timing: timing(&remote.link, o, outcome.samples, misses, skipped),
        outcome,
    })
}

/// Why sim-serve stopped.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The scenario's plant cannot be built.
    #[error(transparent)]
    Scenario(auvpf_sim::error::ScenarioError),
    /// A refused option, naming it.
    #[error("{0}")]
    Options(String),
    /// The bus failed.
    #[error(transparent)]
    Bus(#[from] BusError),
    /// The recorder failed.
    #[error("writing samples: {0}")]
    Io(#[from] std::io::Error),
}
