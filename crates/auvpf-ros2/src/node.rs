//! `auvpf ros2`: the scenario's controller as a ROS 2 node. Each state message (the
//! vehicle's `nav_msgs/Odometry`, or the exact `auvpf_msgs/VehicleState`) is one sample:
//! the controller steps once on it (`Controller::step`, SPEC §5 step 3) and the node
//! publishes the `auvpf_msgs/Command` that answers it, stamped with the state's stamp.
//!
//! The node is event driven: it computes when a state arrives, at the vehicle's rate,
//! with no clock of its own. A state whose stamp equals the last one answered is a resend
//! (the vehicle repeats a message until it is answered, since a volatile topic loses what
//! was written before discovery): the node publishes the same command again without
//! stepping. An older stamp is ignored. It ends after stepping the scenario's number of
//! samples (round(duration / T) + 1, whatever the stamps: a vehicle's may be wall-clock
//! times; then lingers [`LINGER`] to answer resends), or with an error when no state came
//! for `idle_timeout`.

use crate::bus::{publish, Bus, BusError, ControllerEnd, Inbox};
use crate::frames;
use crate::msg::{self, Header, Odometry, Time, VehicleState};
use auvpf_core::controller::{Command, Controller, Rejected, Telemetry};
use auvpf_core::signal::Signals as _;
use auvpf_core::state::Measurement;
use auvpf_sim::Scenario;
use std::time::{Duration, Instant};

/// Which message the node reads its measurement from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// `nav_msgs/Odometry` on `<ns>/odom` (ENU/FLU; θ within an ulp, see [`frames`]).
    Odometry,
    /// `auvpf_msgs/VehicleState` on `<ns>/state` (exact).
    State,
}

impl Input {
    /// Parses `odometry` or `state`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "odometry" => Ok(Self::Odometry),
            "state" => Ok(Self::State),
            _ => Err(format!(
                "--input {s}: expected `odometry` (nav_msgs/Odometry on <ns>/odom) or \
                 `state` (auvpf_msgs/VehicleState on <ns>/state)"
            )),
        }
    }
}

/// How the node runs.
#[derive(Debug, Clone)]
pub struct NodeOptions {
    /// Absolute namespace of the topics (`/auvpf`).
    pub namespace: String,
    /// DDS domain (ROS_DOMAIN_ID).
    pub domain: u16,
    /// Where the measurement comes from.
    pub input: Input,
    /// How long to wait for a state before giving up.
    pub idle_timeout: Duration,
}

/// What the node did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NodeReport {
    /// States answered by a controller step.
    pub steps: u64,
    /// Of those, refused measurements (answered with status refused and zero commands).
    pub refused: u64,
    /// Resent states answered again without a step.
    pub resends: u64,
    /// States older than the last answered, ignored.
    pub ignored: u64,
}

/// How long the node keeps answering resends after the last sample.
pub const LINGER: Duration = Duration::from_millis(500);

/// The sample period in whole ns (the stamps' grid).
pub fn period_ns(sample_time: f64) -> u64 {
    (sample_time * 1e9).round() as u64
}

/// A state as the node takes it: stamp, measurement, depth hold (see [`States::take_until`]).
type Received = (Time, Measurement, Option<Option<f64>>);

/// The measurement inbox of the chosen input.
enum States {
    Odometry(Inbox<Odometry>),
    State(Inbox<VehicleState>),
}

impl States {
    /// The next state's stamp and measurement, and the depth hold it carries
    /// (`Some(None)`: follow the path; `None`: Odometry, which carries none).
    fn take_until(&mut self, deadline: Instant) -> Result<Option<Received>, BusError> {
        Ok(match self {
            States::Odometry(i) => i
                .take_until(deadline)?
                .map(|o| (o.header.stamp, frames::from_odometry(&o), None)),
            States::State(i) => i.take_until(deadline)?.map(|v| {
                let hold = (!v.hold_depth.is_nan()).then_some(v.hold_depth);
                (v.header.stamp, frames::from_vehicle_state(&v), Some(hold))
            }),
        })
    }
}

/// The command message answering the state stamped `stamp` (sample `sample`), from the
/// controller's step `result`.
pub fn command_message<C: Controller + ?Sized>(
    stamp: Time,
    sample: u64,
    ctrl: &C,
    result: Result<Command, Rejected>,
) -> msg::Command {
    let header = Header {
        stamp,
        frame_id: frames::BASE_FRAME.into(),
    };
    match result {
        Ok(c) => {
            let mut t = [0.0; 16];
            let n = ctrl.telemetry().write(&mut t);
            let mut s = vec![0.0; ctrl.signals().len()];
            let m = ctrl.write_signals(&mut s);
            s.truncate(m);
            let a = c.actuators.unwrap_or_default();
            msg::Command {
                header,
                sample,
                thrust: c.f_u,
                pitch_torque: -c.f_q,
                has_actuators: c.actuators.is_some(),
                propeller_speed: a.n,
                stern_plane: a.delta,
                rudder: 0.0,
                mode: msg::MODE_NONE,
                status: msg::STATUS_OK,
                refused: String::new(),
                refused_value: f64::NAN,
                telemetry: t[..n].to_vec(),
                signals: s,
            }
        }
        Err(r) => msg::Command {
            header,
            sample,
            mode: msg::MODE_NONE,
            status: msg::STATUS_REFUSED,
            refused: r.key().into(),
            refused_value: r.value(),
            ..msg::Command::default()
        },
    }
}

/// The command a message carries, or the refusal it reports.
pub fn decode_command(c: &msg::Command) -> Result<Command, Rejected> {
    if c.status == msg::STATUS_REFUSED {
        // The key names a measurement field or a signal: a &'static str in the core's
        // Rejected, leaked here once (a refusal ends the run).
        let key: &'static str = Box::leak(c.refused.clone().into_boxed_str());
        return Err(if key.starts_with("measurement.") {
            Rejected::NonFinite {
                key,
                value: c.refused_value,
            }
        } else {
            Rejected::Unusable {
                signal: key,
                value: c.refused_value,
            }
        });
    }
    Ok(Command {
        f_u: c.thrust,
        f_q: -c.pitch_torque,
        actuators: c
            .has_actuators
            .then_some(auvpf_core::state::ActuatorCommand {
                n: c.propeller_speed,
                delta: c.stern_plane,
            }),
    })
}

/// The frame's telemetry from its values in `Telemetry::SIGNALS` order (None: not 12).
pub fn telemetry_from(v: &[f64]) -> Option<Telemetry> {
    Telemetry::from_signal_values(v)
}

/// Runs the node for scenario `s` (its controller, guidance and path; its duration gives
/// the last sample) until it has answered the last sample.
pub fn run_node(s: &Scenario, o: &NodeOptions) -> Result<NodeReport, NodeError> {
    let mut ctrl = auvpf_sim::build::controller(s).map_err(NodeError::Scenario)?;
    let mut bus = Bus::new(&o.namespace, "auvpf_controller", o.domain)?;
    let ControllerEnd {
        odom,
        state,
        command,
    } = bus.controller(o.input)?;
    let mut states = match o.input {
        Input::Odometry => States::Odometry(odom.expect("subscribed")),
        Input::State => States::State(state.expect("subscribed")),
    };
    let samples = s.steps() + 1;
    let mut report = NodeReport::default();
    let mut last: Option<msg::Command> = None;
    let mut done_at: Option<Instant> = None;
    loop {
        let deadline = match done_at {
            Some(t) => t + LINGER,
            None => Instant::now() + o.idle_timeout,
        };
        let Some((stamp, m, hold)) = states.take_until(deadline)? else {
            return match done_at {
                Some(_) => Ok(report),
                None => Err(NodeError::Idle(o.idle_timeout)),
            };
        };
        if let Some(prev) = &last {
            if stamp == prev.header.stamp {
                report.resends += 1;
                publish(&command, prev.clone(), "command")?;
                continue;
            }
            if stamp.ns() < prev.header.stamp.ns() {
                report.ignored += 1;
                continue;
            }
        }
        // The index of this state among those stepped: sim-serve's k (its stamps start
        // at 0 on the T grid); a vehicle's own stamps (wall-clock time) need not be.
        let sample = report.steps;
        if let Some(depth) = hold {
            ctrl.hold_depth(depth);
        }
        let result = ctrl.step(&m);
        report.steps += 1;
        report.refused += result.is_err() as u64;
        let c = command_message(stamp, sample, &ctrl, result);
        publish(&command, c.clone(), "command")?;
        last = Some(c);
        if report.steps == samples {
            done_at = Some(Instant::now());
        }
    }
}

/// Why the node stopped.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// The scenario's controller cannot be built.
    #[error(transparent)]
    Scenario(auvpf_sim::error::ScenarioError),
    /// The bus failed.
    #[error(transparent)]
    Bus(#[from] BusError),
    /// No state arrived.
    #[error("no vehicle state arrived for {0:?} (is `auvpf sim-serve` running on the same namespace and domain?)")]
    Idle(Duration),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn telemetry_goes_through_its_values_in_order() {
        let v: Vec<f64> = (0..12).map(|i| 1.5 + i as f64).collect();
        let t = telemetry_from(&v).unwrap();
        let mut out = [0.0; 16];
        let n = t.write(&mut out);
        assert_eq!(&out[..n], &v[..]);
        assert!(telemetry_from(&v[..11]).is_none());
    }

    #[test]
    fn a_command_goes_through_its_message_exactly() {
        let c = Command {
            f_u: 12.5,
            f_q: -0.1 - 1e-17,
            actuators: Some(auvpf_core::state::ActuatorCommand {
                n: 100.25,
                delta: -0.3,
            }),
        };
        let source = auvpf_sim::builtin::resolve("remus-tanh").unwrap();
        let (s, _) = Scenario::load(&source, &[]).unwrap();
        let ctrl = auvpf_sim::build::controller(&s).unwrap();
        let m = command_message(Time::from_ns(5_000_000), 5, &ctrl, Ok(c));
        assert_eq!(m.pitch_torque, 0.1 + 1e-17);
        assert_eq!(decode_command(&m).unwrap(), c);
        let r = Rejected::NonFinite {
            key: "measurement.z",
            value: f64::INFINITY,
        };
        let m = command_message(Time::default(), 0, &ctrl, Err(r));
        assert_eq!(decode_command(&m).unwrap_err(), r);
        let r = Rejected::Unusable {
            signal: "F_q_cmd",
            value: f64::NEG_INFINITY,
        };
        let m = command_message(Time::default(), 0, &ctrl, Err(r));
        assert_eq!(decode_command(&m).unwrap_err(), r);
    }
}
