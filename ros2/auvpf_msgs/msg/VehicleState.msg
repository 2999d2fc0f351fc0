# auvpf_msgs/msg/VehicleState: the vertical-plane state the auvpf controller measures, in
# auvpf's own frames (SPEC section 2; REP 156-style odom_ned / base_link_frd): the exact
# doubles, no quaternion (DDS type auvpf_msgs::msg::dds_::VehicleState_). The same state
# as the nav_msgs/Odometry on <ns>/odom, which converts it to ENU/FLU.

std_msgs/Header header    # stamp: t_k = k*T; frame_id: odom_ned
uint64 sample             # k

float64 x                 # horizontal position along the path (ENU x, east), m
float64 z                 # depth, m (down)
float64 theta             # pitch, rad (positive nose up)
float64 u                 # surge velocity (body x, forward), m/s
float64 w                 # heave velocity (body z, down), m/s
float64 q                 # pitch rate (body y, right), rad/s (positive nose up)

float64 hold_depth        # NaN: follow the path; else hold this depth, m, from this sample
                          # (the supervisor's degraded mode, SPEC section 16)
