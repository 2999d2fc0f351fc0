//! `auvpf ros2`: the scenario's controller as a ROS 2 node. Each state message (the
//! vehicle's `nav_msgs/Odometry`, or the exact `auvpf_msgs/VehicleState`) is one sample:
//! the controller steps once on it (`Controller::step`, SPEC §5 step 3; a 3-D scenario's
//! `Controller3d::step`, SPEC §17) and the node publishes the `auvpf_msgs/Command` that
//! answers it, stamped with the state's stamp.
//!
//! The node is event driven: it computes when a state arrives, at the vehicle's rate,
//! with no clock of its own. A state whose stamp equals the last one answered is a resend
//! (the vehicle repeats a message until it is answered, since a volatile topic loses what
//! was written before discovery): the node publishes the same command again without
//! stepping. An older stamp is ignored. It ends after stepping the scenario's number of
//! samples (round(duration / T) + 1, whatever the stamps: a vehicle's may be wall-clock
//! times; then lingers [`LINGER`] to answer resends), or with an error when no state came
//! for `idle_timeout`.
//!
//! **A 3-D scenario** (`vehicle.preset = "remus100-6dof"`, SPEC §17) runs its 3-D
//! controller on the twelve-state measurement: from `VehicleState`'s twelve doubles, or
//! from `Odometry`'s full pose and twist ([`frames::from_odometry_3d`], the heading
//! unwrapped to the turn nearest the last one, from `initial.psi`). The depth hold of
//! `hold_depth` comes with the heading of `hold_heading` (NaN there: the measured
//! heading). Its [`auvpf_core::controller3d::Command3d`] goes out in the same
//! `auvpf_msgs/Command` as the vertical plane's:
//!
//! | `Command` field | vertical plane ([`Command`]) | 3-D (`Command3d`) |
//! |---|---|---|
//! | `thrust`, N | F_u | F_u |
//! | `pitch_torque`, N·m (FLU y) | −F_q | −F_q |
//! | `yaw_torque`, N·m (FLU z) | 0 | −F_r |
//! | `has_actuators` | whether the vehicle has them | true |
//! | `propeller_speed`, rad/s | n_cmd | `fins.n` |
//! | `stern_plane`, rad | δ_cmd | `fins.delta_s` |
//! | `rudder`, rad | 0 | `fins.delta_r` (auvpf's sign: + turns the nose to port) |
//! | `status`, `refused`, `refused_value` | a refusal ([`Rejected`]) | always ok (a 3-D controller answers a non-finite measurement with zero commands) |
//! | `telemetry` | the 12 of `Telemetry::SIGNALS` | the 17 of `FrameSignals::SIGNALS` |
//! | `signals` | guidance law's, then law's | the law's |

use crate::bus::{publish, Bus, BusError, ControllerEnd, Inbox};
use crate::frames;
use crate::msg::{self, Header, Odometry, Time, VehicleState};
use auvpf_core::controller::{Command, Controller, Rejected, Telemetry};
use auvpf_core::controller3d::{Command3d, Controller3d, Fins, FrameSignals};
use auvpf_core::signal::Signals as _;
use auvpf_core::state3d::State3d;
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

/// A state as the node takes it: stamp, measurement (a vertical-plane one with y, φ, ψ,
/// v, p, r = 0), and `VehicleState`'s (hold_depth, hold_heading), NaN: none (None:
/// Odometry, which carries no hold).
type Received = (Time, State3d, Option<(f64, f64)>);

/// The measurement inbox of the chosen input.
enum Inputs {
    Odometry(Inbox<Odometry>),
    State(Inbox<VehicleState>),
}

/// Where the states come from, and how they read.
struct States {
    inbox: Inputs,
    /// A 3-D scenario's: Odometry in the 6-DOF mapping.
    spatial: bool,
    /// The last heading read, rad (Odometry's ψ is unwrapped to its turn).
    psi: f64,
}

impl States {
    /// The next state, see [`Received`].
    fn take_until(&mut self, deadline: Instant) -> Result<Option<Received>, BusError> {
        let got = match &mut self.inbox {
            Inputs::Odometry(i) => i.take_until(deadline)?.map(|o| {
                let m = if self.spatial {
                    frames::from_odometry_3d(&o, self.psi)
                } else {
                    State3d::from_vertical(&frames::from_odometry(&o))
                };
                (o.header.stamp, m, None)
            }),
            Inputs::State(i) => i.take_until(deadline)?.map(|v| {
                let hold = (v.hold_depth, v.hold_heading);
                (
                    v.header.stamp,
                    frames::from_vehicle_state_3d(&v),
                    Some(hold),
                )
            }),
        };
        if let Some((_, m, _)) = &got {
            if m.psi.is_finite() {
                self.psi = m.psi;
            }
        }
        Ok(got)
    }
}

/// The scenario's controller: the vertical plane's or the 3-D one (boxed: one of either
/// per node, of very different sizes).
enum Law {
    Vertical(Box<auvpf_sim::build::AnyController>),
    Spatial(Box<auvpf_sim::controllers::AnyController3d<auvpf_sim::paths::AnyPath3>>),
}

impl Law {
    fn of(s: &Scenario) -> Result<Self, NodeError> {
        Ok(if auvpf_sim::three_d::is_3d(s) {
            Law::Spatial(Box::new(
                auvpf_sim::three_d::controller(s).map_err(NodeError::Scenario)?,
            ))
        } else {
            Law::Vertical(Box::new(
                auvpf_sim::build::controller(s).map_err(NodeError::Scenario)?,
            ))
        })
    }

    /// Takes the hold (if the message carries one), steps on `m`, and says whether the
    /// measurement was refused.
    fn answer(
        &mut self,
        stamp: Time,
        sample: u64,
        m: &State3d,
        hold: Option<(f64, f64)>,
    ) -> (msg::Command, bool) {
        match self {
            Law::Vertical(ctrl) => {
                if let Some((depth, _)) = hold {
                    ctrl.hold_depth((!depth.is_nan()).then_some(depth));
                }
                let result = ctrl.step(&m.vertical());
                let refused = result.is_err();
                (
                    command_message(stamp, sample, ctrl.as_ref(), result),
                    refused,
                )
            }
            Law::Spatial(ctrl) => {
                if let Some((depth, heading)) = hold {
                    let heading = if heading.is_nan() { m.psi } else { heading };
                    ctrl.hold((!depth.is_nan()).then_some((depth, heading)));
                }
                let c = ctrl.step(m);
                (command_message_3d(stamp, sample, ctrl.as_ref(), &c), false)
            }
        }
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
                yaw_torque: 0.0,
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

/// The command message answering the state stamped `stamp` (sample `sample`) from a
/// 3-D controller's step `c` (the field mapping in the module doc).
pub fn command_message_3d<C: Controller3d + ?Sized>(
    stamp: Time,
    sample: u64,
    ctrl: &C,
    c: &Command3d,
) -> msg::Command {
    let frame = FrameSignals::SIGNALS.len();
    let (mut telemetry, mut signals) = (Vec::with_capacity(frame), Vec::new());
    ctrl.visit_signals(&mut |_, v| {
        if telemetry.len() < frame {
            telemetry.push(v);
        } else {
            signals.push(v);
        }
    });
    msg::Command {
        header: Header {
            stamp,
            frame_id: frames::BASE_FRAME.into(),
        },
        sample,
        thrust: c.f_u,
        pitch_torque: -c.f_q,
        yaw_torque: -c.f_r,
        has_actuators: true,
        propeller_speed: c.fins.n,
        stern_plane: c.fins.delta_s,
        rudder: c.fins.delta_r,
        mode: msg::MODE_NONE,
        status: msg::STATUS_OK,
        refused: String::new(),
        refused_value: f64::NAN,
        telemetry,
        signals,
    }
}

/// The 3-D command a message carries (its fields whatever its status: a refusal's are 0,
/// the zero commands a 3-D controller answers a non-finite measurement with).
pub fn decode_command_3d(c: &msg::Command) -> Command3d {
    Command3d {
        f_u: c.thrust,
        f_q: -c.pitch_torque,
        f_r: -c.yaw_torque,
        fins: Fins {
            n: c.propeller_speed,
            delta_s: c.stern_plane,
            delta_r: c.rudder,
        },
    }
}

/// The frame's telemetry from its values in `Telemetry::SIGNALS` order (None: not 12).
pub fn telemetry_from(v: &[f64]) -> Option<Telemetry> {
    Telemetry::from_signal_values(v)
}

/// Runs the node for scenario `s` (its controller, guidance and path, in the vertical
/// plane or in 3-D; its duration gives the last sample) until it has answered the last
/// sample.
pub fn run_node(s: &Scenario, o: &NodeOptions) -> Result<NodeReport, NodeError> {
    let mut law = Law::of(s)?;
    let mut bus = Bus::new(&o.namespace, "auvpf_controller", o.domain)?;
    let ControllerEnd {
        odom,
        state,
        command,
    } = bus.controller(o.input)?;
    let mut states = States {
        inbox: match o.input {
            Input::Odometry => Inputs::Odometry(odom.expect("subscribed")),
            Input::State => Inputs::State(state.expect("subscribed")),
        },
        spatial: matches!(law, Law::Spatial(_)),
        psi: s.initial.psi.unwrap_or(0.0),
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
        let (c, refused) = law.answer(stamp, sample, &m, hold);
        report.steps += 1;
        report.refused += refused as u64;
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

    #[test]
    fn a_3d_command_goes_through_its_message_exactly() {
        let source = auvpf_sim::builtin::resolve("remus-helix").unwrap();
        let (s, _) = Scenario::load(&source, &[]).unwrap();
        let mut ctrl = auvpf_sim::three_d::controller(&s).unwrap();
        let c = ctrl.step(&auvpf_sim::three_d::initial_state(&s).vehicle);
        assert!(c.f_r != 0.0 && c.fins.delta_r != 0.0, "{c:?}");
        let m = command_message_3d(Time::from_ns(7_000_000), 7, &ctrl, &c);
        // FLU: the pitch and yaw torques about +y (left) and +z (up) are −F_q and −F_r.
        assert_eq!(m.pitch_torque, -c.f_q);
        assert_eq!(m.yaw_torque, -c.f_r);
        assert_eq!((m.rudder, m.stern_plane), (c.fins.delta_r, c.fins.delta_s));
        assert!(m.has_actuators && m.status == msg::STATUS_OK);
        assert_eq!(decode_command_3d(&m), c);
        // The frame's 17 values, then the law's, as the controller visits them.
        let mut all = Vec::new();
        ctrl.visit_signals(&mut |_, v| all.push(v));
        assert_eq!(m.telemetry.len(), 17);
        assert_eq!(m.signals.len(), ctrl.signal_list()[1].len());
        assert_eq!([m.telemetry.clone(), m.signals.clone()].concat(), all);
        let f = FrameSignals::from_signal_values(&m.telemetry).unwrap();
        assert_eq!(&f, ctrl.frame_signals());
    }
}
