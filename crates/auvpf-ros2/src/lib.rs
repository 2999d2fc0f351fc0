//! auvpf on a ROS 2 bus (issue 27, items 1, 2 and 5): the controller as a ROS 2 node
//! ([`node`], `auvpf ros2`) and the plant as a separate process ([`plant`],
//! `auvpf sim-serve`), over pure-Rust DDS (`ros2-client` on `rustdds`), with ROS 2's
//! wire names so any ROS 2 graph (and any DDS implementation that speaks them, e.g.
//! Cyclone DDS, ROS 2's default RMW) can take either end.
//!
//! Topics, types and QoS: [`bus`]. Messages (standard `nav_msgs/Odometry`; auvpf's own
//! `auvpf_msgs/{Command, VehicleState}`, defined in `ros2/auvpf_msgs/msg/`): [`msg`].
//! Frames (REP 103/105 ENU/FLU on Odometry, NED/FRD on VehicleState) and their exact
//! conversions: [`frames`]. Both ends run a vertical-plane scenario or a 3-D one (SPEC
//! §17, `remus100-6dof`: the twelve states on the bus, the rudder and yaw torque in the
//! command; the field mapping in [`node`]'s doc).
//!
//! Where things run: the plant process holds everything of the scenario but the control
//! law: plant, ocean, sensors, the navigation filter (`[navigation]`: the vehicle's
//! navigation publishes the estimate as its state), faults and the supervisor
//! (`[supervisor]`: it watches the received command before it is applied, as a vehicle's
//! safety layer would). The node holds the controller (law, guidance, path) and reads the
//! scenario TOML with the CLI's loader.

pub mod bus;
pub mod frames;
pub mod msg;
pub mod node;
pub mod plant;
