# auvpf_msgs/msg/VehicleState: the state the auvpf controller measures, in auvpf's own
# frames (SPEC sections 2 and 17; REP 156-style odom_ned / base_link_frd: NED earth frame,
# zyx Euler angles, body FRD): the exact doubles, no quaternion (DDS type
# auvpf_msgs::msg::dds_::VehicleState_). The same state as the nav_msgs/Odometry on
# <ns>/odom, which converts it to ENU/FLU. A 6-DOF vehicle (remus100-6dof) fills all
# twelve; a vertical-plane one fills x z theta u w q and leaves y phi psi v p r at 0.

std_msgs/Header header    # stamp: t_k = k*T; frame_id: odom_ned
uint64 sample             # k

float64 x                 # position north (the vertical plane: along the path), m
float64 y                 # position east, m (0 in the vertical plane)
float64 z                 # depth, m (down)
float64 phi               # roll, rad (starboard down; 0 in the vertical plane)
float64 theta             # pitch, rad (positive nose up)
float64 psi               # heading, rad (0 north, to starboard positive, not wrapped; 0 in
                          # the vertical plane)
float64 u                 # surge velocity (body x, forward), m/s
float64 v                 # sway velocity (body y, starboard), m/s (0 in the vertical plane)
float64 w                 # heave velocity (body z, down), m/s
float64 p                 # roll rate (body x), rad/s (0 in the vertical plane)
float64 q                 # pitch rate (body y, right), rad/s (positive nose up)
float64 r                 # yaw rate (body z, down), rad/s (0 in the vertical plane)

float64 hold_depth        # NaN: follow the path; else hold this depth, m, from this sample
                          # (the supervisor's degraded mode, SPEC section 16)
float64 hold_heading      # 6-DOF: NaN, or the heading to hold with hold_depth, rad (NaN in
                          # the vertical plane)
