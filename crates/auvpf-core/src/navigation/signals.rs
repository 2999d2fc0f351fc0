//! The navigator's per-sample signals (SPEC §15), declared once with [`crate::signals!`]:
//! the trajectory columns `*_nav`, `P_*`, `nis_*`, `rejected_*` of a run with
//! `[navigation]`, the Python telemetry keys and the C signal names.

use super::filter::NavTelemetry;

crate::signals! {
    /// The estimate the controller gets (the output stage's, [`NavTelemetry::output`]),
    /// the variances of the filter's estimate, and per channel the latest NIS and the
    /// gate's rejection count ([`NavTelemetry::signals`]).
    pub struct NavSignals {
        /// Estimated x given to the controller (the output stage, `output_tau`; the
        /// `P_*` are the variances of the filter's own estimate), m.
        x_nav: "m",
        /// Estimated depth z given to the controller, m.
        z_nav: "m",
        /// Estimated pitch θ given to the controller, rad.
        theta_nav: "rad",
        /// Estimated surge velocity u given to the controller, m/s.
        u_nav: "m/s",
        /// Estimated heave velocity w given to the controller, m/s.
        w_nav: "m/s",
        /// Estimated pitch rate q given to the controller, rad/s.
        q_nav: "rad/s",
        /// Variance of the x estimate, m².
        p_x as "P_x": "m²",
        /// Variance of the z estimate, m².
        p_z as "P_z": "m²",
        /// Variance of the θ estimate, rad².
        p_theta as "P_theta": "rad²",
        /// Variance of the u estimate, m²/s².
        p_u as "P_u": "m²/s²",
        /// Variance of the w estimate, m²/s².
        p_w as "P_w": "m²/s²",
        /// Variance of the q estimate, rad²/s².
        p_q as "P_q": "rad²/s²",
        /// NIS ν²/S of the latest gated x reading (NaN before the first), 1.
        nis_x: "1",
        /// NIS of the latest gated z reading, 1.
        nis_z: "1",
        /// NIS of the latest gated θ reading, 1.
        nis_theta: "1",
        /// NIS of the latest gated u reading, 1.
        nis_u: "1",
        /// NIS of the latest gated w reading, 1.
        nis_w: "1",
        /// NIS of the latest gated q reading, 1.
        nis_q: "1",
        /// x readings rejected by the gate since the reset, count.
        rejected_x: "1",
        /// z readings rejected by the gate since the reset, count.
        rejected_z: "1",
        /// θ readings rejected by the gate since the reset, count.
        rejected_theta: "1",
        /// u readings rejected by the gate since the reset, count.
        rejected_u: "1",
        /// w readings rejected by the gate since the reset, count.
        rejected_w: "1",
        /// q readings rejected by the gate since the reset, count.
        rejected_q: "1",
    }
}

impl NavTelemetry {
    /// This telemetry as the declared signals.
    pub fn signals(&self) -> NavSignals {
        let (s, v, c) = (&self.output, &self.variance, &self.channels);
        NavSignals {
            x_nav: s[0],
            z_nav: s[1],
            theta_nav: s[2],
            u_nav: s[3],
            w_nav: s[4],
            q_nav: s[5],
            p_x: v[0],
            p_z: v[1],
            p_theta: v[2],
            p_u: v[3],
            p_w: v[4],
            p_q: v[5],
            nis_x: c[0].nis,
            nis_z: c[1].nis,
            nis_theta: c[2].nis,
            nis_u: c[3].nis,
            nis_w: c[4].nis,
            nis_q: c[5].nis,
            rejected_x: c[0].rejected as f64,
            rejected_z: c[1].rejected as f64,
            rejected_theta: c[2].rejected as f64,
            rejected_u: c[3].rejected as f64,
            rejected_w: c[4].rejected as f64,
            rejected_q: c[5].rejected as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::navigation::{Channel, Entry, Navigator, NavigatorParams, Reading};
    use crate::signal::Signals;
    use crate::state::State;

    /// Each declared signal carries the telemetry value of its name: the estimate of
    /// state i the controller gets, its variance, the NIS and the rejections of channel i.
    #[test]
    fn each_signal_is_the_telemetry_value_of_its_name() {
        let mut history = [Entry::EMPTY; 4];
        let mut nav = Navigator::new(NavigatorParams::typical(), &mut history[..]).unwrap();
        nav.reset(&State {
            x: 2.0,
            z: 11.0,
            theta: 0.1,
            u: 1.5,
            w: 0.2,
            q: 0.01,
        })
        .unwrap();
        nav.step(10.0, -1.0).unwrap();
        nav.update(Reading {
            channel: Channel::Z,
            value: 11.01,
            age: 0,
        })
        .unwrap();
        nav.update(Reading {
            channel: Channel::Theta,
            value: 0.102,
            age: 0,
        })
        .unwrap();
        // A spike the gate rejects.
        nav.update(Reading {
            channel: Channel::U,
            value: 50.0,
            age: 0,
        })
        .unwrap();
        // The readings are fused when the estimate is asked for.
        let estimate = nav.estimate();
        let t = *nav.telemetry();
        assert_eq!(t.output, estimate.values());
        assert_ne!(
            t.output[2], t.state[2],
            "the output stage lags the filter in θ"
        );
        let mut v = [0.0; 24];
        assert_eq!(t.signals().write(&mut v), 24);
        assert_eq!(NavSignals::SIGNALS.len(), 24);
        let names = |i: usize| NavSignals::SIGNALS[i].name;
        for (i, name) in crate::state::State::NAMES.iter().enumerate() {
            assert_eq!(names(i).strip_suffix("_nav"), Some(*name));
            assert_eq!(v[i], t.output[i]);
            assert_eq!(names(6 + i).strip_prefix("P_"), Some(*name));
            assert_eq!(v[6 + i], t.variance[i]);
            assert_eq!(names(12 + i).strip_prefix("nis_"), Some(*name));
            let nis = v[12 + i];
            assert!(nis == t.channels[i].nis || (nis.is_nan() && t.channels[i].nis.is_nan()));
            assert_eq!(names(18 + i).strip_prefix("rejected_"), Some(*name));
            assert_eq!(v[18 + i], t.channels[i].rejected as f64);
        }
        assert_eq!(t.signals().get("rejected_u"), Some(1.0));
        assert!(t.signals().get("nis_z").unwrap().is_finite());
    }
}
