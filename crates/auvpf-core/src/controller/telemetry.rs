//! What the frame reports about every sample (SPEC §8): the virtual target, the
//! path-following errors, the LOS angle, the commands before and after saturation, q_d
//! and ω. A law's own signals (Controller 1's estimates, say) and the guidance law's
//! state are declared by the law and the guidance law themselves
//! ([`Law::Signals`](super::Law::Signals), [`crate::guidance::Guidance::signals`]).

crate::signals! {
    /// The frame's signals at t_k, in SPEC §8's column order.
    pub struct Telemetry {
        /// Virtual target x_F, m.
        x_f as "x_F": "m",
        /// Virtual target z_F, m.
        z_f as "z_F": "m",
        /// Along-track error x_e, m.
        x_e: "m",
        /// Cross-track error z_e, m (> 0 below the path).
        z_e: "m",
        /// Course error v_e, rad.
        v_e: "rad",
        /// LOS angle v_LOS, rad.
        v_los: "rad",
        /// Commanded F_u before saturation, N.
        f_u_cmd as "F_u_cmd": "N",
        /// Commanded F_q before saturation, N·m.
        f_q_cmd as "F_q_cmd": "N·m",
        /// Applied F_u, N.
        f_u as "F_u": "N",
        /// Applied F_q, N·m.
        f_q as "F_q": "N·m",
        /// Desired pitch rate q_d, rad/s (NaN for laws without one).
        q_d: "rad/s",
        /// Path parameter ω_k of the virtual target, m.
        omega: "m",
    }
}
