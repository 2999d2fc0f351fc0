//! The 3-D navigator's per-sample signals (SPEC §15 on SPEC §17's twelve channels),
//! declared once with [`crate::signals!`]: the trajectory columns `*_nav`, `P_*`,
//! `nis_*`, `rejected_*` of a 3-D run with `[navigation]` (the vertical run's names for
//! the states both have).

use super::Nav3dTelemetry;

crate::signals! {
    /// The estimate the controller gets, the variances of the estimate, and per channel
    /// the latest NIS and the gate's rejection count ([`Nav3dTelemetry::signals`]).
    pub struct Nav3dSignals {
        /// Estimated x given to the controller, m.
        x_nav: "m",
        /// Estimated y given to the controller, m.
        y_nav: "m",
        /// Estimated depth z given to the controller, m.
        z_nav: "m",
        /// Estimated roll φ given to the controller, rad.
        phi_nav: "rad",
        /// Estimated pitch θ given to the controller, rad.
        theta_nav: "rad",
        /// Estimated yaw ψ given to the controller, rad.
        psi_nav: "rad",
        /// Estimated surge velocity u given to the controller, m/s.
        u_nav: "m/s",
        /// Estimated sway velocity v given to the controller, m/s.
        v_nav: "m/s",
        /// Estimated heave velocity w given to the controller, m/s.
        w_nav: "m/s",
        /// Estimated roll rate p given to the controller, rad/s.
        p_nav: "rad/s",
        /// Estimated pitch rate q given to the controller, rad/s.
        q_nav: "rad/s",
        /// Estimated yaw rate r given to the controller, rad/s.
        r_nav: "rad/s",
        /// Variance of the x estimate, m².
        p_x as "P_x": "m²",
        /// Variance of the y estimate, m².
        p_y as "P_y": "m²",
        /// Variance of the depth z estimate, m².
        p_z as "P_z": "m²",
        /// Variance of the roll φ estimate, rad².
        p_phi as "P_phi": "rad²",
        /// Variance of the pitch θ estimate, rad².
        p_theta as "P_theta": "rad²",
        /// Variance of the yaw ψ estimate, rad².
        p_psi as "P_psi": "rad²",
        /// Variance of the surge velocity u estimate, m²/s².
        p_u as "P_u": "m²/s²",
        /// Variance of the sway velocity v estimate, m²/s².
        p_v as "P_v": "m²/s²",
        /// Variance of the heave velocity w estimate, m²/s².
        p_w as "P_w": "m²/s²",
        /// Variance of the roll rate p estimate, rad²/s².
        p_p as "P_p": "rad²/s²",
        /// Variance of the pitch rate q estimate, rad²/s².
        p_q as "P_q": "rad²/s²",
        /// Variance of the yaw rate r estimate, rad²/s².
        p_r as "P_r": "rad²/s²",
        /// NIS ν²/S of the latest gated x reading (NaN before the first), 1.
        nis_x: "1",
        /// NIS ν²/S of the latest gated y reading (NaN before the first), 1.
        nis_y: "1",
        /// NIS ν²/S of the latest gated depth z reading (NaN before the first), 1.
        nis_z: "1",
        /// NIS ν²/S of the latest gated roll φ reading (NaN before the first), 1.
        nis_phi: "1",
        /// NIS ν²/S of the latest gated pitch θ reading (NaN before the first), 1.
        nis_theta: "1",
        /// NIS ν²/S of the latest gated yaw ψ reading (NaN before the first), 1.
        nis_psi: "1",
        /// NIS ν²/S of the latest gated surge velocity u reading (NaN before the first), 1.
        nis_u: "1",
        /// NIS ν²/S of the latest gated sway velocity v reading (NaN before the first), 1.
        nis_v: "1",
        /// NIS ν²/S of the latest gated heave velocity w reading (NaN before the first), 1.
        nis_w: "1",
        /// NIS ν²/S of the latest gated roll rate p reading (NaN before the first), 1.
        nis_p: "1",
        /// NIS ν²/S of the latest gated pitch rate q reading (NaN before the first), 1.
        nis_q: "1",
        /// NIS ν²/S of the latest gated yaw rate r reading (NaN before the first), 1.
        nis_r: "1",
        /// X readings rejected by the gate since the reset, count.
        rejected_x: "1",
        /// Y readings rejected by the gate since the reset, count.
        rejected_y: "1",
        /// Depth z readings rejected by the gate since the reset, count.
        rejected_z: "1",
        /// Roll φ readings rejected by the gate since the reset, count.
        rejected_phi: "1",
        /// Pitch θ readings rejected by the gate since the reset, count.
        rejected_theta: "1",
        /// Yaw ψ readings rejected by the gate since the reset, count.
        rejected_psi: "1",
        /// Surge velocity u readings rejected by the gate since the reset, count.
        rejected_u: "1",
        /// Sway velocity v readings rejected by the gate since the reset, count.
        rejected_v: "1",
        /// Heave velocity w readings rejected by the gate since the reset, count.
        rejected_w: "1",
        /// Roll rate p readings rejected by the gate since the reset, count.
        rejected_p: "1",
        /// Pitch rate q readings rejected by the gate since the reset, count.
        rejected_q: "1",
        /// Yaw rate r readings rejected by the gate since the reset, count.
        rejected_r: "1",
    }
}

impl Nav3dTelemetry {
    /// This telemetry as the declared signals.
    pub fn signals(&self) -> Nav3dSignals {
        let (s, v, c) = (&self.state, &self.variance, &self.channels);
        Nav3dSignals {
            x_nav: s[0],
            y_nav: s[1],
            z_nav: s[2],
            phi_nav: s[3],
            theta_nav: s[4],
            psi_nav: s[5],
            u_nav: s[6],
            v_nav: s[7],
            w_nav: s[8],
            p_nav: s[9],
            q_nav: s[10],
            r_nav: s[11],
            p_x: v[0],
            p_y: v[1],
            p_z: v[2],
            p_phi: v[3],
            p_theta: v[4],
            p_psi: v[5],
            p_u: v[6],
            p_v: v[7],
            p_w: v[8],
            p_p: v[9],
            p_q: v[10],
            p_r: v[11],
            nis_x: c[0].nis,
            nis_y: c[1].nis,
            nis_z: c[2].nis,
            nis_phi: c[3].nis,
            nis_theta: c[4].nis,
            nis_psi: c[5].nis,
            nis_u: c[6].nis,
            nis_v: c[7].nis,
            nis_w: c[8].nis,
            nis_p: c[9].nis,
            nis_q: c[10].nis,
            nis_r: c[11].nis,
            rejected_x: c[0].rejected as f64,
            rejected_y: c[1].rejected as f64,
            rejected_z: c[2].rejected as f64,
            rejected_phi: c[3].rejected as f64,
            rejected_theta: c[4].rejected as f64,
            rejected_psi: c[5].rejected as f64,
            rejected_u: c[6].rejected as f64,
            rejected_v: c[7].rejected as f64,
            rejected_w: c[8].rejected as f64,
            rejected_p: c[9].rejected as f64,
            rejected_q: c[10].rejected as f64,
            rejected_r: c[11].rejected as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::Signals;
    use crate::state3d::State3d;

    #[test]
    fn the_columns_name_each_state_in_order() {
        let names: [&str; 48] = core::array::from_fn(|i| Nav3dSignals::SIGNALS[i].name);
        for (i, s) in State3d::NAMES.iter().enumerate() {
            assert_eq!(names[i].strip_suffix("_nav"), Some(*s));
            assert_eq!(names[12 + i].strip_prefix("P_"), Some(*s));
            assert_eq!(names[24 + i].strip_prefix("nis_"), Some(*s));
            assert_eq!(names[36 + i].strip_prefix("rejected_"), Some(*s));
        }
        assert_eq!(Nav3dSignals::SIGNALS.len(), 48);
    }
}
