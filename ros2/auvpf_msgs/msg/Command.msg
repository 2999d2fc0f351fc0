# auvpf_msgs/msg/Command: the auvpf controller's command answering one vehicle state
# (auvpf, crates/auvpf-ros2; DDS type auvpf_msgs::msg::dds_::Command_). The vehicle holds
# it until the next command (zero-order hold over one sample time T).
# Frame: base_link (REP 103 FLU: x forward, y left, z up).

uint8 MODE_NOMINAL=0
uint8 MODE_DEGRADED=1
uint8 MODE_ABORT=2
uint8 MODE_NONE=255       # the node runs no supervisor (auvpf's [supervisor] runs with the plant)

uint8 STATUS_OK=0
uint8 STATUS_REFUSED=1    # the controller refused the measurement: commands 0, see refused

std_msgs/Header header    # stamp: the stamp of the state answered (copied); frame_id: base_link
uint64 sample             # the state's index among those the node stepped, from 0 (sim-serve's k)

float64 thrust            # surge force F_u, N (saturated to the vehicle's limits), along +x
float64 pitch_torque      # torque about +y (left), N*m: -F_q, F_q > 0 pitching the nose up
float64 yaw_torque        # torque about +z (up), N*m: -F_r, F_r > 0 turning the nose to
                          # starboard (6-DOF; 0 in the vertical plane)
bool has_actuators        # true: propeller_speed, stern_plane (and rudder) are commands
                          # (REMUS 100; always for the 6-DOF one)
float64 propeller_speed   # n_cmd, rad/s
float64 stern_plane       # delta_cmd, rad; positive pitches the nose down (auvpf's sign)
float64 rudder            # delta_r_cmd, rad; positive turns the nose to port (auvpf's sign,
                          # SPEC section 17); 0 for a vertical-plane vehicle (none)

uint8 mode                # MODE_*
uint8 status              # STATUS_*
string refused            # the refused field or signal (measurement.z, F_q_cmd, ...); empty if ok
float64 refused_value     # its value (NaN if ok)

# For logging and for auvpf sim-serve's trajectory.csv, in auvpf's units and NED/FRD frame:
float64[] telemetry       # the frame's signals. Vertical plane, 12 in SPEC section 8 order:
                          # x_F, z_F, x_e, z_e, v_e, v_LOS, F_u_cmd, F_q_cmd, F_u, F_q, q_d, omega
                          # 6-DOF, 17 (SPEC section 17): x_F, y_F, z_F, x_e, y_e, z_e, v_e,
                          # v_los, chi_e, chi_los, F_u_cmd, F_q_cmd, F_r_cmd, F_u, F_q, F_r, omega
float64[] signals         # the controller's declared signals (vertical plane: guidance law's,
                          # then law's; 6-DOF: the law's), in its order (trajectory.csv's
                          # columns after omega)
