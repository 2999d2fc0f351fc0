//! Fault injection (SPEC §16): `[[faults]]` events that break a sensor channel or an
//! actuator for a time window.
//!
//! Each event is `{kind, at, until, …}`: active for `at` ≤ t < `until` s (`until` absent:
//! to the end of the run). Kinds:
//!
//! | kind | target | effect | `magnitude` |
//! |---|---|---|---|
//! | `sensor_dropout` | `channel` | silent: the controller keeps the last reading, its age grows | — |
//! | `sensor_freeze` | `channel` | stuck at the reading before `at`, timestamps still fresh | — |
//! | `sensor_spike` | `channel` | ± `magnitude` outliers at `rate` Hz (Bernoulli per sample, seeded) | spike size, channel unit (required) |
//! | `dvl_bottom_lock_lost` | u, w | both DVL channels silent | — |
//! | `fin_jam` | `actuator`: stern plane (default) or rudder | δ held at its angle at `at` (or at `magnitude` rad); on a force-actuated vehicle F_q held (or `magnitude` N·m) | optional |
//! | `fin_loss` | `actuator`: stern plane (default) or rudder | effectiveness × k: δ × k (lift linear in δ), or F_q × k | k in [0, 1] (required) |
//! | `thrust_loss` | propeller | thrust × k: n × √k (thrust ∝ n\|n\|), or F_u × k | k in [0, 1] (required) |
//! | `current_step` | the current | `magnitude` m/s added to the current along x (negative: toward −x, a head current on a path heading +x), in 3-D along the horizontal `direction` rad from +x (default 0); needs `[ocean.current]` in the vertical plane | step, m/s (required) |
//!
//! The rudder (`actuator = "rudder"`) and `direction` exist on a 3-D vehicle only
//! (SPEC §17, `vehicle.preset = "remus100-6dof"`); a vertical-plane scenario refuses them
//! ([`refuse_3d_only`]).
//!
//! On a 3-D vehicle the sensor kinds name any of its twelve channels (also `y`, `phi`,
//! `psi`, `v`, `p`, `r`) and `dvl_bottom_lock_lost` silences u, v and w.
//!
//! Sensor faults act on what the sensors deliver (after [`crate::sensors::Sensors`]),
//! actuator faults on the command the plant receives (after the supervisor). The fault
//! state is two columns, `fault_sensors` (bit i set: channel i x, z, θ, u, w, q faulted)
//! and `fault_actuators` (bit 0 stern plane jammed, 1 stern plane weakened, 2 thrust
//! lost, 3 current stepped, 4 rudder jammed, 5 rudder weakened). No allocation per
//! sample.

use crate::error::ScenarioError;
use crate::named::{self, Named};
use crate::plant::Actuators;
use crate::rng::{streams, Rng};
use crate::sensors::{CHANNELS, CHANNELS_3D, INDEX_6DOF};
use auvpf_core::controller::Command;
use auvpf_core::state::State;
use auvpf_core::state3d::{Fins, State3d};
use serde::{Deserialize, Serialize};

/// A fault kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum FaultKind {
    SensorDropout,
    SensorFreeze,
    SensorSpike,
    DvlBottomLockLost,
    FinJam,
    FinLoss,
    ThrustLoss,
    CurrentStep,
}

impl Named for FaultKind {
    const WHAT: &'static str = "fault kind";
    const ALL: &'static [Self] = &[
        FaultKind::SensorDropout,
        FaultKind::SensorFreeze,
        FaultKind::SensorSpike,
        FaultKind::DvlBottomLockLost,
        FaultKind::FinJam,
        FaultKind::FinLoss,
        FaultKind::ThrustLoss,
        FaultKind::CurrentStep,
    ];

    fn name(&self) -> &'static str {
        match self {
            FaultKind::SensorDropout => "sensor_dropout",
            FaultKind::SensorFreeze => "sensor_freeze",
            FaultKind::SensorSpike => "sensor_spike",
            FaultKind::DvlBottomLockLost => "dvl_bottom_lock_lost",
            FaultKind::FinJam => "fin_jam",
            FaultKind::FinLoss => "fin_loss",
            FaultKind::ThrustLoss => "thrust_loss",
            FaultKind::CurrentStep => "current_step",
        }
    }
}

named::serde_by_name!(FaultKind);

impl FaultKind {
    /// Whether the kind needs a `channel`.
    fn on_channel(self) -> bool {
        matches!(
            self,
            FaultKind::SensorDropout | FaultKind::SensorFreeze | FaultKind::SensorSpike
        )
    }

    /// The actuators the kind may act on, the default first (none: it acts on none).
    fn actuators(self) -> &'static [&'static str] {
        match self {
            FaultKind::FinJam | FaultKind::FinLoss => &FINS,
            FaultKind::ThrustLoss => &["propeller"],
            _ => &[],
        }
    }
}

/// The fins a fin fault may name, in the order of their index ([`FaultEvent::fin`]).
const FINS: [&str; 2] = ["stern_plane", "rudder"];

/// One `[[faults]]` event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultEvent {
    /// What fails.
    pub kind: FaultKind,
    /// Sensor channel (`x`, `z`, `theta`, `u`, `w`, `q`) of a sensor kind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub channel: Option<String>,
    /// Actuator of an actuator kind: `stern_plane` (the default) or `rudder` (3-D only)
    /// for fins, `propeller` for thrust.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator: Option<String>,
    /// Onset, s.
    pub at: f64,
    /// End, s (absent: the end of the run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until: Option<f64>,
    /// Size (see the module table).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnitude: Option<f64>,
    /// Spikes per second of `sensor_spike`, Hz (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// Horizontal direction of a `current_step`, rad from +x toward +y (3-D only,
    /// default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<f64>,
    /// Seed of a random fault's draws.
    #[serde(default = "one")]
    pub seed: u64,
}

fn one() -> u64 {
    1
}

impl FaultEvent {
    /// Checks the event, naming `faults[i].<key>`.
    pub fn validate(&self, i: usize) -> Result<(), ScenarioError> {
        let key = |k: &str| format!("faults[{i}].{k}");
        let kind = self.kind;
        if !(self.at.is_finite() && self.at >= 0.0) {
            return Err(ScenarioError::invalid(
                key("at"),
                format!("must be a finite time >= 0 s (got {})", self.at),
            ));
        }
        if let Some(u) = self.until {
            if !(u.is_finite() && u > self.at) {
                return Err(ScenarioError::invalid(
                    key("until"),
                    format!("must be a finite time > at = {} s (got {u})", self.at),
                ));
            }
        }
        match (&self.channel, kind.on_channel()) {
            (None, true) => {
                return Err(ScenarioError::invalid(
                    key("channel"),
                    format!(
                        "{} needs a channel: one of {}",
                        kind.name(),
                        CHANNELS.join(", ")
                    ),
                ))
            }
            (Some(c), true)
                if !CHANNELS.contains(&c.as_str()) && !CHANNELS_3D.contains(&c.as_str()) =>
            {
                return Err(ScenarioError::invalid(
                    key("channel"),
                    format!(
                        "unknown channel `{c}`; expected one of {} (on a 3-D vehicle also {})",
                        CHANNELS.join(", "),
                        CHANNELS_3D.join(", ")
                    ),
                ))
            }
            (Some(_), false) => {
                return Err(ScenarioError::invalid(
                    key("channel"),
                    format!("{} acts on no sensor channel", kind.name()),
                ))
            }
            _ => {}
        }
        match (&self.actuator, kind.actuators()) {
            (Some(_), []) => {
                return Err(ScenarioError::invalid(
                    key("actuator"),
                    format!("{} acts on no actuator", kind.name()),
                ))
            }
            (Some(a), own) if !own.contains(&a.as_str()) => {
                return Err(ScenarioError::invalid(
                    key("actuator"),
                    format!(
                        "{} acts on the {} (got `{a}`)",
                        kind.name(),
                        own.join(" or ")
                    ),
                ))
            }
            _ => {}
        }
        match (self.direction, kind) {
            (Some(d), FaultKind::CurrentStep) if !d.is_finite() => {
                return Err(ScenarioError::invalid(
                    key("direction"),
                    format!("must be a finite angle in rad (got {d})"),
                ))
            }
            (Some(_), k) if k != FaultKind::CurrentStep => {
                return Err(ScenarioError::invalid(
                    key("direction"),
                    format!("{} takes no direction", k.name()),
                ))
            }
            _ => {}
        }
        let needs = matches!(
            kind,
            FaultKind::SensorSpike
                | FaultKind::FinLoss
                | FaultKind::ThrustLoss
                | FaultKind::CurrentStep
        );
        let allowed = needs || kind == FaultKind::FinJam;
        match self.magnitude {
            None if needs => {
                return Err(ScenarioError::invalid(
                    key("magnitude"),
                    format!("{} needs a magnitude", kind.name()),
                ))
            }
            Some(_) if !allowed => {
                return Err(ScenarioError::invalid(
                    key("magnitude"),
                    format!("{} takes no magnitude", kind.name()),
                ))
            }
            Some(m) if !m.is_finite() => {
                return Err(ScenarioError::invalid(
                    key("magnitude"),
                    format!("must be a finite number (got {m})"),
                ))
            }
            Some(m)
                if matches!(kind, FaultKind::FinLoss | FaultKind::ThrustLoss)
                    && !(0.0..=1.0).contains(&m) =>
            {
                return Err(ScenarioError::invalid(
                    key("magnitude"),
                    format!("the effectiveness multiplier must lie in [0, 1] (got {m})"),
                ))
            }
            Some(m) if kind == FaultKind::SensorSpike && m <= 0.0 => {
                return Err(ScenarioError::invalid(
                    key("magnitude"),
                    format!("the spike size must be > 0 (got {m})"),
                ))
            }
            _ => {}
        }
        match (self.rate, kind) {
            (Some(r), FaultKind::SensorSpike) if !(r.is_finite() && r > 0.0) => {
                Err(ScenarioError::invalid(
                    key("rate"),
                    format!("must be a finite rate > 0 Hz (got {r})"),
                ))
            }
            (Some(_), k) if k != FaultKind::SensorSpike => Err(ScenarioError::invalid(
                key("rate"),
                format!("{} takes no rate", k.name()),
            )),
            _ => Ok(()),
        }
    }

    /// The fin a fin fault acts on: 0 the stern plane, 1 the rudder.
    fn fin(&self) -> usize {
        self.actuator
            .as_deref()
            .and_then(|a| FINS.iter().position(|f| *f == a))
            .unwrap_or(0)
    }

    /// The channels a sensor kind silences, freezes or spikes, as a bit mask over the
    /// sensor channels (bits 0–5 x, z, θ, u, w, q; 6–11 y, φ, ψ, v, p, r). Losing the
    /// bottom lock silences the DVL: u, w, and v on a 3-D vehicle.
    fn channel_mask(&self) -> u16 {
        match self.kind {
            FaultKind::DvlBottomLockLost => 1 << 3 | 1 << 4 | 1 << 9,
            _ => self
                .channel
                .as_deref()
                .and_then(|c| {
                    CHANNELS
                        .iter()
                        .position(|n| *n == c)
                        .or_else(|| CHANNELS_3D.iter().position(|n| *n == c).map(|i| 6 + i))
                })
                .map_or(0, |i| 1 << i),
        }
    }
}

/// Refuses what only a 3-D vehicle has in the validated `events` of a vertical-plane
/// scenario: a rudder fault and a current step's `direction`, naming the key.
pub fn refuse_3d_only(events: &[FaultEvent]) -> Result<(), ScenarioError> {
    for (i, e) in events.iter().enumerate() {
        if e.actuator.as_deref() == Some("rudder") {
            return Err(ScenarioError::invalid(
                format!("faults[{i}].actuator"),
                "a vertical-plane vehicle has no rudder: a rudder fault needs the 3-D \
                 vehicle (vehicle.preset = \"remus100-6dof\"); use `stern_plane` here",
            ));
        }
        if let Some(c) = e.channel.as_deref().filter(|c| CHANNELS_3D.contains(c)) {
            return Err(ScenarioError::invalid(
                format!("faults[{i}].channel"),
                format!(
                    "`{c}` is a 3-D channel: the vertical-plane vehicle has only {}",
                    CHANNELS.join(", ")
                ),
            ));
        }
        if e.direction.is_some() {
            return Err(ScenarioError::invalid(
                format!("faults[{i}].direction"),
                "a current step's direction needs the 3-D vehicle (vehicle.preset = \
                 \"remus100-6dof\"); in the vertical plane the step is along x, its sign \
                 in `magnitude`",
            ));
        }
    }
    Ok(())
}

/// The fault-state columns.
pub const COLUMNS: [&str; 2] = ["fault_sensors", "fault_actuators"];

/// What the actuator faults act on at one sample: the thrust (n rad/s when `speed`, else
/// F_u N) and the fins (stern plane δ_s rad or F_q N·m; rudder δ_r rad).
#[derive(Debug, Clone, Copy)]
struct Effectors {
    thrust: f64,
    speed: bool,
    fins: [f64; 2],
}

/// An event of a run and what it remembers.
#[derive(Debug, Clone)]
struct Armed {
    kind: FaultKind,
    channels: u16,
    at: f64,
    until: f64,
    magnitude: Option<f64>,
    /// The fin of a fin fault (0 stern plane, 1 rudder).
    fin: usize,
    /// A current step's horizontal direction, rad.
    direction: f64,
    /// Probability of a spike per sample.
    spike_p: f64,
    rng: Rng,
    /// The stuck readings per sensor channel (freeze) or the jammed command, taken at the
    /// onset.
    held: Option<[f64; 12]>,
}

/// The faults of a run: call [`Faults::sense`] then [`Faults::actuate`] once per sample.
#[derive(Debug, Clone)]
pub struct Faults {
    events: Vec<Armed>,
    sensors: bool,
    /// The last reading delivered per sensor channel (x z θ u w q, then y φ ψ v p r) and
    /// the time of its sample, s.
    delivered: [f64; 12],
    fresh_at: [f64; 12],
    /// The command the plant received last sample (a force-level jam holds it).
    last_applied: Command,
    state: [f64; 2],
}

impl Faults {
    /// The armed events of a validated list; None when there are none.
    pub fn new(events: &[FaultEvent], sample_time: f64) -> Result<Option<Self>, ScenarioError> {
        if events.is_empty() {
            return Ok(None);
        }
        let mut armed = Vec::with_capacity(events.len());
        for (i, e) in events.iter().enumerate() {
            e.validate(i)?;
            armed.push(Armed {
                kind: e.kind,
                channels: e.channel_mask(),
                at: e.at,
                until: e.until.unwrap_or(f64::INFINITY),
                magnitude: e.magnitude,
                fin: e.fin(),
                direction: e.direction.unwrap_or(0.0),
                spike_p: (e.rate.unwrap_or(1.0) * sample_time).min(1.0),
                rng: Rng::stream(e.seed, streams::FAULTS + i as u64),
                held: None,
            });
        }
        Ok(Some(Self {
            sensors: armed.iter().any(|a| a.channels != 0),
            events: armed,
            delivered: [0.0; 12],
            fresh_at: [0.0; 12],
            last_applied: Command::default(),
            state: [0.0; 2],
        }))
    }

    /// Whether any event steps the current.
    pub fn steps_current(&self) -> bool {
        self.events.iter().any(|e| e.kind == FaultKind::CurrentStep)
    }

    /// The current step (ΔV_x, ΔV_z) m/s active at t s, the sum of the active events'.
    pub fn current_step(&self, t: f64) -> Option<(f64, f64)> {
        self.current_steps(t)
            .map(|e| e.magnitude.unwrap_or(0.0))
            .reduce(|a, b| a + b)
            .map(|dx| (dx, 0.0))
    }

    /// The current step (ΔV_x, ΔV_y, ΔV_z) m/s active at t s in 3-D: each active event's
    /// `magnitude` along its horizontal `direction`, summed.
    pub fn current_step_3d(&self, t: f64) -> Option<[f64; 3]> {
        self.current_steps(t)
            .map(|e| {
                let m = e.magnitude.unwrap_or(0.0);
                let (s, c) = crate::elementary::sin_cos(e.direction);
                [m * c, m * s, 0.0]
            })
            .reduce(|a, b| [a[0] + b[0], a[1] + b[1], 0.0])
    }

    /// The current steps active at t s.
    fn current_steps(&self, t: f64) -> impl Iterator<Item = &Armed> {
        self.events
            .iter()
            .filter(move |e| e.kind == FaultKind::CurrentStep && t >= e.at && t < e.until)
    }

    /// Whether any event acts on a sensor channel.
    pub fn touches_sensors(&self) -> bool {
        self.sensors
    }

    /// This sample's fault state ([`COLUMNS`]).
    pub fn state(&self) -> &[f64; 2] {
        &self.state
    }

    /// The sensor faults at t s on the reading `m` whose channels' newest samples are
    /// `ages` s old; both are changed in place (a silent channel ages).
    pub fn sense(&mut self, t: f64, m: &mut State, ages: &mut [f64; 6]) {
        let mut v = m.values();
        let faulted = self.sense_channels(t, &mut v, ages, &[0, 1, 2, 3, 4, 5]);
        *m = State::from_values(v);
        self.state[0] = (faulted & 0x3f) as f64;
    }

    /// [`Faults::sense`] on a 3-D vehicle's twelve channels (`m` and `ages` in
    /// [`crate::sensors::CHANNELS_6DOF`] order); the `fault_sensors` bits are the sensor
    /// channels' (0–5 x z θ u w q, 6–11 y φ ψ v p r).
    pub fn sense_3d(&mut self, t: f64, m: &mut State3d, ages: &mut [f64; 12]) {
        let mut v = m.values();
        let faulted = self.sense_channels(t, &mut v, ages, &INDEX_6DOF);
        *m = State3d::from_values(v);
        self.state[0] = faulted as f64;
    }

    /// The sensor faults on readings `v` and ages `ages`, position p being sensor channel
    /// `index[p]`; returns the faulted channels' mask.
    fn sense_channels<const N: usize>(
        &mut self,
        t: f64,
        v: &mut [f64; N],
        ages: &mut [f64; N],
        index: &[usize; N],
    ) -> u16 {
        let mut silent = 0u16;
        let mut faulted = 0u16;
        for e in &mut self.events {
            if e.channels == 0 {
                continue;
            }
            let active = t >= e.at && t < e.until;
            if !active {
                e.held = None;
                continue;
            }
            faulted |= e.channels;
            match e.kind {
                FaultKind::SensorDropout | FaultKind::DvlBottomLockLost => silent |= e.channels,
                FaultKind::SensorFreeze => {
                    let held = *e.held.get_or_insert(self.delivered);
                    for (x, &ch) in v.iter_mut().zip(index) {
                        if e.channels & (1 << ch) != 0 {
                            *x = held[ch];
                        }
                    }
                }
                FaultKind::SensorSpike => {
                    let size = e.magnitude.unwrap_or(0.0);
                    if e.rng.uniform() < e.spike_p {
                        let sign = if e.rng.uniform() < 0.5 { -1.0 } else { 1.0 };
                        for (x, &ch) in v.iter_mut().zip(index) {
                            if e.channels & (1 << ch) != 0 {
                                *x += sign * size;
                            }
                        }
                    }
                }
                _ => {}
            }
        }
        for (p, &ch) in index.iter().enumerate() {
            if silent & (1 << ch) != 0 {
                v[p] = self.delivered[ch];
                ages[p] = t - self.fresh_at[ch];
            } else {
                self.fresh_at[ch] = t - ages[p];
            }
            self.delivered[ch] = v[p];
        }
        faulted
    }

    /// The actuator faults at t s on the command `cmd` the plant is about to receive
    /// (changed in place); `fins` is the stern plane's state on a vehicle with one.
    pub fn actuate(&mut self, t: f64, cmd: &mut Command, fins: Option<Actuators>) {
        let mut e = match cmd.actuators {
            Some(a) => Effectors {
                thrust: a.n,
                speed: true,
                fins: [a.delta, 0.0],
            },
            None => Effectors {
                thrust: cmd.f_u,
                speed: false,
                fins: [cmd.f_q, 0.0],
            },
        };
        // A jam at its angle holds the stern plane's, or the torque applied last.
        let now = [fins.map_or(self.last_applied.f_q, |a| a.delta), 0.0];
        self.apply(t, &mut e, now);
        match cmd.actuators.as_mut() {
            Some(a) => {
                a.n = e.thrust;
                a.delta = e.fins[0];
            }
            None => {
                cmd.f_u = e.thrust;
                cmd.f_q = e.fins[0];
            }
        }
        self.last_applied = *cmd;
    }

    /// The actuator faults at t s on a 3-D vehicle's commanded propeller and fins `cmd`
    /// (changed in place); `state` is the fins' state (a jam at its angle holds it).
    pub fn actuate_3d(&mut self, t: f64, cmd: &mut Fins, state: &Fins) {
        let mut e = Effectors {
            thrust: cmd.n,
            speed: true,
            fins: [cmd.delta_s, cmd.delta_r],
        };
        self.apply(t, &mut e, [state.delta_s, state.delta_r]);
        cmd.n = e.thrust;
        cmd.delta_s = e.fins[0];
        cmd.delta_r = e.fins[1];
    }

    /// The active actuator events on `e` in order; `now` is each fin's angle (or the
    /// stern plane's torque) a jam beginning now holds without a `magnitude`.
    fn apply(&mut self, t: f64, e: &mut Effectors, now: [f64; 2]) {
        let mut mask = 0u8;
        for ev in &mut self.events {
            let active = t >= ev.at && t < ev.until;
            if !active {
                if ev.channels == 0 {
                    ev.held = None;
                }
                continue;
            }
            // Bits of the stern plane (0 jam, 1 loss); the rudder's are 4 and 5.
            let fin_bits = if ev.fin == 1 { 4 } else { 0 };
            match ev.kind {
                FaultKind::FinJam => {
                    mask |= 1 << fin_bits;
                    let stuck = ev.magnitude.unwrap_or(now[ev.fin]);
                    let held = *ev.held.get_or_insert([stuck; 12]);
                    e.fins[ev.fin] = held[0];
                }
                FaultKind::FinLoss => {
                    mask |= 2 << fin_bits;
                    e.fins[ev.fin] *= ev.magnitude.unwrap_or(1.0);
                }
                FaultKind::ThrustLoss => {
                    mask |= 4;
                    let k = ev.magnitude.unwrap_or(1.0);
                    e.thrust *= if e.speed { k.sqrt() } else { k };
                }
                FaultKind::CurrentStep => mask |= 8,
                _ => {}
            }
        }
        self.state[1] = mask as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auvpf_core::controller::ActuatorCommand;

    fn event(kind: FaultKind) -> FaultEvent {
        FaultEvent {
            kind,
            channel: None,
            actuator: None,
            at: 1.0,
            until: Some(2.0),
            magnitude: None,
            rate: None,
            direction: None,
            seed: 1,
        }
    }

    fn truth(t: f64) -> State {
        State {
            x: t,
            z: 10.0 + t,
            theta: 0.1 * t,
            u: 1.5 + t,
            w: 0.2 * t,
            q: -t,
        }
    }

    trait SpikeSize {
        fn abs_diff_eq_spike(self, truth: f64) -> f64;
    }

    impl SpikeSize for f64 {
        /// |reading − truth|, rounded to 1e-12 (a spike's size).
        fn abs_diff_eq_spike(self, truth: f64) -> f64 {
            ((self - truth).abs() * 1e12).round() / 1e12
        }
    }

    #[test]
    fn a_dropout_holds_the_last_reading_and_ages_the_channel_then_recovers() {
        let e = FaultEvent {
            channel: Some("z".into()),
            ..event(FaultKind::SensorDropout)
        };
        let mut f = Faults::new(&[e], 0.1).unwrap().unwrap();
        let mut seen = Vec::new();
        for k in 0..30 {
            let t = k as f64 * 0.1;
            let mut m = truth(t);
            let mut ages = [0.0; 6];
            f.sense(t, &mut m, &mut ages);
            seen.push((t, m, ages, f.state()[0]));
        }
        // At t = 0.9 fresh; 1.0 ≤ t < 2.0 holds z(0.9) and ages from 0.9.
        let (_, m, ages, s) = seen[15];
        assert_eq!(m.z, truth(0.9).z);
        assert!((ages[1] - 0.6).abs() < 1e-12, "{ages:?}");
        assert_eq!(m.x, truth(1.5).x, "other channels untouched");
        assert_eq!(s, 2.0, "bit 1: z");
        let (t, m, ages, s) = seen[25];
        assert_eq!((m.z, ages[1], s), (truth(t).z, 0.0, 0.0));
    }

    #[test]
    fn bottom_lock_loss_silences_u_and_w() {
        let mut f = Faults::new(&[event(FaultKind::DvlBottomLockLost)], 0.1)
            .unwrap()
            .unwrap();
        let mut last = (State::default(), [0.0; 6]);
        for k in 0..15 {
            let t = k as f64 * 0.1;
            let mut m = truth(t);
            let mut ages = [0.0; 6];
            f.sense(t, &mut m, &mut ages);
            last = (m, ages);
        }
        let (m, ages) = last;
        assert_eq!((m.u, m.w), (truth(9.0 * 0.1).u, truth(9.0 * 0.1).w));
        assert_eq!(m.theta, truth(14.0 * 0.1).theta);
        assert!(ages[3] > 0.49 && ages[4] > 0.49 && ages[2] == 0.0);
        assert_eq!(f.state()[0], 24.0);
    }

    #[test]
    fn a_freeze_sticks_the_reading_with_fresh_timestamps() {
        let e = FaultEvent {
            channel: Some("theta".into()),
            ..event(FaultKind::SensorFreeze)
        };
        let mut f = Faults::new(&[e], 0.1).unwrap().unwrap();
        for k in 0..18 {
            let t = k as f64 * 0.1;
            let mut m = truth(t);
            let mut ages = [0.0; 6];
            f.sense(t, &mut m, &mut ages);
            if k >= 10 {
                assert_eq!(m.theta, truth(0.9).theta);
                assert_eq!(ages, [0.0; 6]);
            }
        }
    }

    #[test]
    fn spikes_come_at_their_rate_with_their_size() {
        let e = FaultEvent {
            channel: Some("q".into()),
            at: 0.0,
            until: None,
            magnitude: Some(0.5),
            rate: Some(10.0),
            ..event(FaultKind::SensorSpike)
        };
        let mut f = Faults::new(&[e], 0.01).unwrap().unwrap();
        let n = 100_000;
        let mut spikes = 0;
        for k in 0..n {
            let mut m = State::default();
            f.sense(k as f64 * 0.01, &mut m, &mut [0.0; 6]);
            if m.q != 0.0 {
                assert_eq!(m.q.abs(), 0.5);
                spikes += 1;
            }
        }
        // Binomial(n, p = 0.1): mean 10 000, sd 95; ±5 sd.
        assert!((spikes as f64 - 10_000.0).abs() < 475.0, "{spikes}");
    }

    #[test]
    fn actuator_faults_jam_weaken_and_cut() {
        let cmd = |n, delta| Command {
            f_u: 1.0,
            f_q: 2.0,
            actuators: Some(ActuatorCommand { n, delta }),
        };
        let jam = event(FaultKind::FinJam);
        let loss = FaultEvent {
            magnitude: Some(0.25),
            ..event(FaultKind::ThrustLoss)
        };
        let mut f = Faults::new(&[jam, loss], 0.1).unwrap().unwrap();
        let fins = |delta| Some(Actuators { n: 0.0, delta });
        let mut c = cmd(100.0, 0.1);
        f.actuate(0.5, &mut c, fins(0.05));
        assert_eq!(c, cmd(100.0, 0.1));
        assert_eq!(f.state()[1], 0.0);
        let mut c = cmd(100.0, 0.1);
        f.actuate(1.0, &mut c, fins(0.07));
        assert_eq!(c, cmd(50.0, 0.07), "jammed at the angle of the onset");
        let mut c = cmd(100.0, -0.2);
        f.actuate(1.5, &mut c, fins(-0.1));
        assert_eq!(c, cmd(50.0, 0.07));
        assert_eq!(f.state()[1], 5.0);
        // A force-actuated vehicle: F_q held at the torque applied before the onset.
        let mut g = Faults::new(&[event(FaultKind::FinJam)], 0.1)
            .unwrap()
            .unwrap();
        let mut c = Command::forces(10.0, 300.0);
        g.actuate(0.9, &mut c, None);
        let mut c = Command::forces(10.0, -50.0);
        g.actuate(1.0, &mut c, None);
        assert_eq!(c, Command::forces(10.0, 300.0));
        let mut h = Faults::new(
            &[FaultEvent {
                magnitude: Some(0.5),
                ..event(FaultKind::FinLoss)
            }],
            0.1,
        )
        .unwrap()
        .unwrap();
        let mut c = Command::forces(10.0, -50.0);
        h.actuate(1.2, &mut c, None);
        assert_eq!(c, Command::forces(10.0, -25.0));
    }

    #[test]
    fn bad_events_name_their_key() {
        let bad = |e: FaultEvent| match Faults::new(&[event(FaultKind::FinJam), e], 0.1) {
            Err(ScenarioError::Invalid { key, .. }) => key,
            other => panic!("{other:?}"),
        };
        let dropout = event(FaultKind::SensorDropout);
        assert_eq!(bad(dropout.clone()), "faults[1].channel");
        assert_eq!(
            bad(FaultEvent {
                channel: Some("depth".into()),
                ..dropout.clone()
            }),
            "faults[1].channel"
        );
        let ok = FaultEvent {
            channel: Some("z".into()),
            ..dropout
        };
        assert_eq!(
            bad(FaultEvent {
                at: -1.0,
                ..ok.clone()
            }),
            "faults[1].at"
        );
        assert_eq!(
            bad(FaultEvent {
                until: Some(0.5),
                ..ok.clone()
            }),
            "faults[1].until"
        );
        assert_eq!(
            bad(FaultEvent {
                magnitude: Some(1.0),
                ..ok.clone()
            }),
            "faults[1].magnitude"
        );
        assert_eq!(
            bad(FaultEvent {
                rate: Some(1.0),
                ..ok
            }),
            "faults[1].rate"
        );
        assert_eq!(bad(event(FaultKind::ThrustLoss)), "faults[1].magnitude");
        assert_eq!(
            bad(FaultEvent {
                magnitude: Some(1.5),
                ..event(FaultKind::FinLoss)
            }),
            "faults[1].magnitude"
        );
        assert_eq!(
            bad(FaultEvent {
                actuator: Some("propeller".into()),
                ..event(FaultKind::FinJam)
            }),
            "faults[1].actuator"
        );
        assert!(Faults::new(&[], 0.1).unwrap().is_none());
        assert_eq!(bad(event(FaultKind::CurrentStep)), "faults[1].magnitude");
    }

    #[test]
    fn a_rudder_jam_holds_the_rudder_and_leaves_the_stern_plane_alone() {
        let rudder = |kind, magnitude| FaultEvent {
            actuator: Some("rudder".into()),
            magnitude,
            ..event(kind)
        };
        let mut f = Faults::new(&[rudder(FaultKind::FinJam, None)], 0.1)
            .unwrap()
            .unwrap();
        let fins = |n, delta_s, delta_r| Fins {
            n,
            delta_s,
            delta_r,
        };
        let mut c = fins(150.0, 0.1, 0.2);
        f.actuate_3d(0.9, &mut c, &fins(150.0, 0.05, 0.03));
        assert_eq!((c, f.state()[1]), (fins(150.0, 0.1, 0.2), 0.0));
        // From the onset the rudder stays at its angle then; the plane still obeys.
        for (t, cmd) in [
            (1.0, fins(150.0, -0.1, -0.2)),
            (1.9, fins(140.0, 0.2, 0.25)),
        ] {
            let mut c = cmd;
            f.actuate_3d(
                t,
                &mut c,
                &fins(150.0, 0.0, if t == 1.0 { 0.03 } else { 0.0 }),
            );
            assert_eq!(
                c,
                Fins {
                    delta_r: 0.03,
                    ..cmd
                }
            );
            assert_eq!(f.state()[1], 16.0, "bit 4: rudder jammed");
        }
        let mut c = fins(150.0, 0.1, 0.2);
        f.actuate_3d(2.0, &mut c, &fins(150.0, 0.0, 0.03));
        assert_eq!((c, f.state()[1]), (fins(150.0, 0.1, 0.2), 0.0), "released");
        // A jam at a given angle, a weakened rudder, a stern-plane loss and the thrust.
        let mut g = Faults::new(
            &[
                rudder(FaultKind::FinJam, Some(-0.1)),
                FaultEvent {
                    magnitude: Some(0.5),
                    ..event(FaultKind::FinLoss)
                },
                FaultEvent {
                    magnitude: Some(0.25),
                    ..event(FaultKind::ThrustLoss)
                },
            ],
            0.1,
        )
        .unwrap()
        .unwrap();
        let mut c = fins(100.0, 0.2, 0.2);
        g.actuate_3d(1.5, &mut c, &fins(0.0, 0.0, 0.0));
        assert_eq!(c, fins(50.0, 0.1, -0.1));
        assert_eq!(g.state()[1], (16 + 2 + 4) as f64);
        let mut h = Faults::new(&[rudder(FaultKind::FinLoss, Some(0.25))], 0.1)
            .unwrap()
            .unwrap();
        let mut c = fins(100.0, 0.2, 0.2);
        h.actuate_3d(1.5, &mut c, &fins(0.0, 0.0, 0.0));
        assert_eq!((c, h.state()[1]), (fins(100.0, 0.2, 0.05), 32.0));
    }

    #[test]
    fn rudder_faults_and_a_current_direction_are_3d_only() {
        let rudder = FaultEvent {
            actuator: Some("rudder".into()),
            ..event(FaultKind::FinJam)
        };
        assert!(Faults::new(std::slice::from_ref(&rudder), 0.1).is_ok());
        let key = |r: Result<(), ScenarioError>| match r {
            Err(e @ ScenarioError::Invalid { .. }) => e.to_string(),
            other => panic!("{other:?}"),
        };
        let text = key(refuse_3d_only(&[event(FaultKind::FinJam), rudder]));
        assert!(
            text.contains("faults[1].actuator") && text.contains("no rudder"),
            "{text}"
        );
        let turned = FaultEvent {
            magnitude: Some(0.3),
            direction: Some(1.0),
            ..event(FaultKind::CurrentStep)
        };
        let text = key(refuse_3d_only(std::slice::from_ref(&turned)));
        assert!(text.contains("faults[0].direction"), "{text}");
        assert!(refuse_3d_only(&[event(FaultKind::FinJam)]).is_ok());
        // A thrust fault names no rudder; a direction belongs to a current step.
        let bad = |e: FaultEvent| match Faults::new(&[e], 0.1) {
            Err(ScenarioError::Invalid { key, .. }) => key,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            bad(FaultEvent {
                actuator: Some("rudder".into()),
                magnitude: Some(0.5),
                ..event(FaultKind::ThrustLoss)
            }),
            "faults[0].actuator"
        );
        assert_eq!(
            bad(FaultEvent {
                direction: Some(0.5),
                ..event(FaultKind::FinJam)
            }),
            "faults[0].direction"
        );
        assert_eq!(
            bad(FaultEvent {
                direction: Some(f64::NAN),
                ..turned
            }),
            "faults[0].direction"
        );
    }

    #[test]
    fn a_3d_current_step_goes_along_its_direction() {
        let step = |m, direction| FaultEvent {
            at: 1.0,
            until: None,
            magnitude: Some(m),
            direction,
            ..event(FaultKind::CurrentStep)
        };
        let f = Faults::new(
            &[
                step(0.4, Some(std::f64::consts::FRAC_PI_2)),
                step(-0.2, None),
            ],
            0.1,
        )
        .unwrap()
        .unwrap();
        assert_eq!(f.current_step_3d(0.5), None);
        let [vx, vy, vz] = f.current_step_3d(1.0).unwrap();
        assert!((vx - -0.2).abs() < 1e-15 && (vy - 0.4).abs() < 1e-15 && vz == 0.0);
    }

    #[test]
    fn sensor_faults_reach_the_3d_channels() {
        let truth = |t: f64| State3d::from_values(core::array::from_fn(|i| i as f64 + t));
        let dropout = FaultEvent {
            channel: Some("psi".into()),
            ..event(FaultKind::SensorDropout)
        };
        let spike = FaultEvent {
            channel: Some("r".into()),
            magnitude: Some(0.5),
            rate: Some(1e9),
            ..event(FaultKind::SensorSpike)
        };
        let mut f = Faults::new(&[dropout, spike, event(FaultKind::DvlBottomLockLost)], 0.1)
            .unwrap()
            .unwrap();
        let mut seen = Vec::new();
        for k in 0..25 {
            let t = k as f64 * 0.1;
            let mut m = truth(t);
            let mut ages = [0.0; 12];
            f.sense_3d(t, &mut m, &mut ages);
            seen.push((t, m, ages, f.state()[0]));
        }
        let (t, m, ages, bits) = seen[15];
        let before = truth(0.9);
        // ψ and the DVL's u, v, w hold their readings of 0.9 s and age from then.
        assert_eq!(
            (m.psi, m.u, m.v, m.w),
            (before.psi, before.u, before.v, before.w)
        );
        for i in [5, 6, 7, 8] {
            assert!((ages[i] - (t - 0.9)).abs() < 1e-12, "{i}: {ages:?}");
        }
        assert_eq!(m.r.abs_diff_eq_spike(truth(t).r), 0.5, "r spiked by ±0.5");
        assert_eq!(
            (m.x, m.y, m.phi, m.q),
            (truth(t).x, truth(t).y, truth(t).phi, truth(t).q)
        );
        // Bits: u 3, w 4, ψ 8, v 9, r 11.
        assert_eq!(bits, (1 << 3 | 1 << 4 | 1 << 8 | 1 << 9 | 1 << 11) as f64);
        let (t, m, ages, bits) = seen[22];
        assert_eq!((m, ages, bits), (truth(t), [0.0; 12], 0.0));
        // On a vertical-plane vehicle the DVL loss is u and w only, as before.
        let mut g = Faults::new(&[event(FaultKind::DvlBottomLockLost)], 0.1)
            .unwrap()
            .unwrap();
        let mut m = State::default();
        g.sense(1.0, &mut m, &mut [0.0; 6]);
        assert_eq!(g.state()[0], 24.0);
        // A 3-D channel is refused on a vertical-plane vehicle, by name.
        let e = refuse_3d_only(&[FaultEvent {
            channel: Some("psi".into()),
            ..event(FaultKind::SensorFreeze)
        }])
        .unwrap_err();
        assert!(e.to_string().contains("faults[0].channel"), "{e}");
    }

    #[test]
    fn current_steps_add_while_active() {
        let step = |at, until, m| FaultEvent {
            at,
            until,
            magnitude: Some(m),
            ..event(FaultKind::CurrentStep)
        };
        let f = Faults::new(&[step(1.0, Some(3.0), -0.5), step(2.0, None, 0.2)], 0.1)
            .unwrap()
            .unwrap();
        assert!(f.steps_current() && !f.touches_sensors());
        assert_eq!(f.current_step(0.5), None);
        assert_eq!(f.current_step(1.0), Some((-0.5, 0.0)));
        assert_eq!(f.current_step(2.5), Some((-0.5 + 0.2, 0.0)));
        assert_eq!(f.current_step(3.0), Some((0.2, 0.0)));
    }
}
