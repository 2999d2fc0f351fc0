//! The bus: one ROS 2 node (ros2-client on RustDDS) with auvpf's three topics under a
//! namespace, and a blocking receive with a deadline.
//!
//! Topics, relative to the namespace (`/auvpf` by default), as ROS 2 names them on DDS
//! (`rt/<namespace>/<topic>`):
//!
//! | ROS 2 topic | DDS topic | type (DDS type name) | from → to |
//! |---|---|---|---|
//! | `<ns>/odom` | `rt/<ns>/odom` | `nav_msgs/msg/Odometry` (`nav_msgs::msg::dds_::Odometry_`) | vehicle (sim-serve) → controller |
//! | `<ns>/state` | `rt/<ns>/state` | `auvpf_msgs/msg/VehicleState` (`auvpf_msgs::msg::dds_::VehicleState_`) | vehicle → controller (the exact path) |
//! | `<ns>/command` | `rt/<ns>/command` | `auvpf_msgs/msg/Command` (`auvpf_msgs::msg::dds_::Command_`) | controller → vehicle |
//!
//! QoS on all three: reliable, volatile, keep all (no sample of a lock-stepped loop may be
//! dropped), as `rmw` writes them on the wire.

use crate::msg::{self, Command, Odometry, VehicleState};
use crate::node::Input;
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher,
    QosProfile, Subscription,
};
use rustdds::mio1::{Events, Interest, Poll, Token};
use serde::de::DeserializeOwned;
use std::time::{Duration, Instant};

/// The default namespace.
pub const DEFAULT_NAMESPACE: &str = "/auvpf";

/// A bus failure, with what was being done.
#[derive(Debug, thiserror::Error)]
#[error("ROS 2 bus: {0}")]
pub struct BusError(pub String);

fn err(what: &str) -> impl Fn(&dyn std::fmt::Debug) -> BusError + '_ {
    move |e| BusError(format!("{what}: {e:?}"))
}

/// The QoS of every auvpf topic.
pub fn qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Block)
        .durability(Durability::Volatile)
        .history(History::KeepAll)
}

/// A subscription with a poll to wait on it.
pub struct Inbox<M: 'static> {
    sub: Subscription<M>,
    poll: Poll,
    events: Events,
}

impl<M: DeserializeOwned + 'static> Inbox<M> {
    fn new(mut sub: Subscription<M>) -> Result<Self, BusError> {
        let poll = Poll::new().map_err(|e| err("a poll")(&e))?;
        poll.registry()
            .register(&mut sub, Token(0), Interest::READABLE)
            .map_err(|e| err("registering a subscription")(&e))?;
        Ok(Self {
            sub,
            poll,
            events: Events::with_capacity(4),
        })
    }

    /// The next message already received, if any.
    pub fn try_take(&mut self) -> Result<Option<M>, BusError> {
        match self.sub.take() {
            Ok(m) => Ok(m.map(|(m, _)| m)),
            Err(e) => Err(err("reading a message")(&e)),
        }
    }

    /// The next message, waiting until `deadline` at most (None: it passed).
    pub fn take_until(&mut self, deadline: Instant) -> Result<Option<M>, BusError> {
        loop {
            if let Some(m) = self.try_take()? {
                return Ok(Some(m));
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(None);
            }
            // Edge-triggered: a message that came after the take above wakes the poll.
            self.poll
                .poll(&mut self.events, Some(deadline - now))
                .map_err(|e| err("waiting for a message")(&e))?;
        }
    }
}

/// One end of the loop: the node and its topics.
pub struct Bus {
    // Dropped last: the participant outlives its readers and writers.
    node: Node,
    _context: Context,
}

/// The vehicle's end: publishes the state, receives commands.
pub struct VehicleEnd {
    /// `<ns>/odom`.
    pub odom: Publisher<Odometry>,
    /// `<ns>/state`.
    pub state: Publisher<VehicleState>,
    /// `<ns>/command`.
    pub commands: Inbox<Command>,
}

/// The controller's end: receives the state (one of the two topics), publishes commands.
pub struct ControllerEnd {
    /// `<ns>/odom`, when it is the input.
    pub odom: Option<Inbox<Odometry>>,
    /// `<ns>/state`, when it is the input.
    pub state: Option<Inbox<VehicleState>>,
    /// `<ns>/command`.
    pub command: Publisher<Command>,
}

impl Bus {
    /// A node `name` in `namespace` (absolute, `/auvpf`) on DDS domain `domain`.
    pub fn new(namespace: &str, name: &str, domain: u16) -> Result<Self, BusError> {
        let context = Context::with_options(ContextOptions::new().domain_id(domain))
            .map_err(|e| err("creating the DDS participant")(&e))?;
        let node_name = NodeName::new(namespace, name)
            .map_err(|e| BusError(format!("--namespace {namespace}: {e:?}")))?;
        let node = context
            .new_node(
                node_name,
                NodeOptions::new()
                    .enable_rosout(false)
                    .start_parameter_services(false),
            )
            .map_err(|e| err("creating the node")(&e))?;
        Ok(Self {
            node,
            _context: context,
        })
    }

    fn topic(&mut self, name: &str, (pkg, ty): (&str, &str)) -> Result<rustdds::Topic, BusError> {
        let ns = self.node.namespace().to_string();
        let n = Name::new(&ns, name).map_err(|e| BusError(format!("topic {name}: {e:?}")))?;
        self.node
            .create_topic(&n, MessageTypeName::new(pkg, ty), &qos())
            .map_err(|e| err("creating a topic")(&e))
    }

    /// The vehicle's end of the loop.
    pub fn vehicle(&mut self) -> Result<VehicleEnd, BusError> {
        let odom = self.topic("odom", msg::types::ODOMETRY)?;
        let state = self.topic("state", msg::types::VEHICLE_STATE)?;
        let command = self.topic("command", msg::types::COMMAND)?;
        let e = err("creating a publisher or subscription");
        Ok(VehicleEnd {
            odom: self.node.create_publisher(&odom, None).map_err(|x| e(&x))?,
            state: self
                .node
                .create_publisher(&state, None)
                .map_err(|x| e(&x))?,
            commands: Inbox::new(
                self.node
                    .create_subscription(&command, None)
                    .map_err(|x| e(&x))?,
            )?,
        })
    }

    /// The controller's end of the loop, subscribed to `input`'s topic only (a
    /// keep-all reader of the other would hold every message unread).
    pub fn controller(&mut self, input: Input) -> Result<ControllerEnd, BusError> {
        let command = self.topic("command", msg::types::COMMAND)?;
        let e = err("creating a publisher or subscription");
        let (mut odom, mut state) = (None, None);
        match input {
            Input::Odometry => {
                let t = self.topic("odom", msg::types::ODOMETRY)?;
                odom = Some(Inbox::new(
                    self.node.create_subscription(&t, None).map_err(|x| e(&x))?,
                )?);
            }
            Input::State => {
                let t = self.topic("state", msg::types::VEHICLE_STATE)?;
                state = Some(Inbox::new(
                    self.node.create_subscription(&t, None).map_err(|x| e(&x))?,
                )?);
            }
        }
        Ok(ControllerEnd {
            odom,
            state,
            command: self
                .node
                .create_publisher(&command, None)
                .map_err(|x| e(&x))?,
        })
    }
}

/// Publishes, naming the topic on failure.
pub fn publish<M: serde::Serialize>(p: &Publisher<M>, m: M, topic: &str) -> Result<(), BusError> {
    p.publish(m)
        .map_err(|e| BusError(format!("publishing on {topic}: {e}")))
}

/// A short pause of the resend policy: how long a lock-stepped end waits for an answer
/// before it sends its message again (a volatile topic drops what was written before
/// the peer was discovered).
pub const RESEND: Duration = Duration::from_millis(200);
