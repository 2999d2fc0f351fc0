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
//! Measured per sample: the round trip from publishing the state to receiving its
//! command, ns (states resent are not measured).

use crate::bus::{publish, Bus, BusError, VehicleEnd, RESEND};
use crate::frames;
use crate::msg::{self, Header, Odometry, PoseWithCovariance, Time, TwistWithCovariance};
use crate::node::{decode_command, period_ns, telemetry_from};
use auvpf_core::controller::{Command, Controller, Rejected, Signals, Telemetry};
use auvpf_core::state::Measurement;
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

/// The controller on the other side of the bus, as the [`Stepper`] sees it.
pub struct Remote {
    end: VehicleEnd,
    period_ns: u64,
    k: u64,
    name: &'static str,
    signals: Signals,
    telemetry: Telemetry,
    signal_values: Vec<f64>,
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
    /// The depth hold the supervisor asked for, sent with every state from the next.
    hold: Option<f64>,
}

/// The pseudo-refusal that stops a [`Stepper`] when the bus fails (never recorded: the
/// run returns the bus error instead of an outcome).
const BUS_FAILED: Rejected = Rejected::Unusable {
    signal: "bus",
    value: f64::NAN,
};

impl Remote {
    fn publish_state(&self, m: &Measurement, stamp: Time) -> Result<(), BusError> {
        let state = msg::VehicleState {
            header: Header {
                stamp,
                frame_id: frames::ODOM_NED_FRAME.into(),
            },
            sample: self.k,
            x: m.x,
            z: m.z,
            theta: m.theta,
            u: m.u,
            w: m.w,
            q: m.q,
            hold_depth: self.hold.unwrap_or(f64::NAN),
        };
        publish(&self.end.state, state, "state")?;
        let (pose, twist) = frames::to_enu(m);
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
    fn exchange(&mut self, m: &Measurement) -> Result<msg::Command, BusError> {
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
}

impl Controller for Remote {
    fn step(&mut self, m: &Measurement) -> Result<Command, Rejected> {
        let c = match self.exchange(m) {
            Ok(c) => c,
            Err(e) => {
                self.error = Some(e);
                return Err(BUS_FAILED);
            }
        };
        self.k += 1;
        let command = decode_command(&c)?;
        match telemetry_from(&c.telemetry) {
            Some(t) if c.signals.len() == self.signals.len() => {
                self.telemetry = t;
                self.signal_values.clone_from(&c.signals);
                Ok(command)
            }
            _ => {
                self.error = Some(BusError(format!(
                    "command of sample {}: {} telemetry values and {} signals, expected 12 \
                     and {} (is the node running the same scenario's controller, {}?)",
                    c.sample,
                    c.telemetry.len(),
                    c.signals.len(),
                    self.signals.len(),
                    self.name
                )));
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
        self.hold = depth;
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

/// Runs a validated scenario's plant on the bus, recording into `sink` as `auvpf run`.
pub fn sim_serve<S: Sink>(
    s: &Scenario,
    o: &ServeOptions,
    sink: &mut S,
) -> Result<BusRun, ServeError> {
    let local = auvpf_sim::build::controller(s).map_err(ServeError::Scenario)?;
    let period = period_ns(s.sample_time);
    if let Some(rate) = o.real_time {
        if !(rate.is_finite() && rate > 0.0 && rate <= auvpf_rt::MAX_RATE_HZ) {
            return Err(ServeError::Options(format!(
                "--rate: {rate} Hz is not a rate in (0, {}] Hz",
                auvpf_rt::MAX_RATE_HZ
            )));
        }
    }
    let mut bus = Bus::new(&o.namespace, "auvpf_vehicle", o.domain)?;
    let mut remote = Remote {
        end: bus.vehicle()?,
        period_ns: period,
        k: 0,
        name: local.name(),
        signals: local.signals(),
        telemetry: Telemetry::default(),
        signal_values: Vec::new(),
        budget_ns: None,
        timeout: o.timeout,
        newest: None,
        sent_ns: Vec::with_capacity(s.steps() as usize + 1),
        round_trips: Vec::with_capacity(s.steps() as usize + 1),
        resends: 0,
        stale: 0,
        error: None,
        hold: None,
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
                run.controller_mut().budget_ns = Some(deadline + tick / 2);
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
    if let Some(e) = remote.error.take() {
        return Err(e.into());
    }
    Ok(BusRun {
        timing: BusTiming {
            mode: if o.real_time.is_some() {
                "real-time"
            } else {
                "lock-step"
            },
            rate_hz: o.real_time,
            samples: outcome.samples,
            round_trip: Stats::of(&remote.round_trips),
            resends: remote.resends,
            stale: remote.stale,
            misses,
            skipped_periods: skipped,
        },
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
