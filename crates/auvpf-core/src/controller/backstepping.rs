//! Controller 2: plain back-stepping, a *reconstruction* of the paper's Controller 2
//! (back-stepping after its ref. \[39\]). The paper does not print the law; this follows
//! SPEC §6. It shares Controller 1's LOS guidance and virtual target and has no ESO and
//! no NTD: the attack-angle rate comes from the nominal, disturbance-free model.
//!
//! α̇_m = (u ẇ_m − w u̇_m)/max(U², 1e-9), u̇_m = F11 + F_u,prev/m11, ẇ_m = F12
//! q_d = c_c ṡ + v̇_LOS + α̇_m − k1 ṽ_e                       (ṽ_e = v_e − v_LOS)
//! q̇_d = (q_d,k − q_d,k−1)/T, 0 on the first sample
//! F_q = m33[−k4(q − q_d) − ṽ_e + q̇_d − F13] + B L sinθ
//! F_u = m11[−k3(u − u_d) − F11]

use super::common::{CommonParams, Gains};
use super::frame::{Demand, Law, PathFollower, Sample};
use super::nominal_rate::NominalRate;
use crate::error::ParamError;
use crate::model::Dynamics;
use crate::path::Path;
use crate::signal::NoSignals;
use crate::state::Command;

/// All parameters of Controller 2: only the shared ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BacksteppingParams {
    /// Shared gains (k1, k2, k3, k4 in 1/s), model, limits, T (s), u_d (m/s), Δ (m).
    pub common: CommonParams,
}

impl BacksteppingParams {
    /// Table 3 gains (§5.1, nominal).
    pub const fn table3() -> Self {
        Self {
            common: CommonParams::table3(),
        }
    }

    /// Table 4 gains (§5.2–5.3).
    pub const fn table4() -> Self {
        Self {
            common: CommonParams::table4(),
        }
    }
}

/// The law of Controller 2: q_d from the nominal model, q̇_d by backward difference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BacksteppingLaw {
    rate: NominalRate,
}

/// Controller 2 (reconstruction, SPEC §6) over any path `P`.
pub type Backstepping<P> = PathFollower<BacksteppingLaw, P>;

impl Law for BacksteppingLaw {
    type Params = BacksteppingParams;
    type Groups = ();
    type Signals = NoSignals;
    const NAME: &'static str = "backstepping";
    const GAINS: Gains<bool> = Gains::ALL;
    const PAPER_NUMBER: Option<u8> = Some(2);

    fn params(common: CommonParams, (): ()) -> BacksteppingParams {
        BacksteppingParams { common }
    }

    fn common(params: &BacksteppingParams) -> &CommonParams {
        &params.common
    }

    fn new(_: &BacksteppingParams) -> Result<Self, ParamError> {
        Ok(Self::default())
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        params: &BacksteppingParams,
        model: &Dynamics,
        s: &Sample,
        _: &P,
    ) -> Demand<NoSignals> {
        let c = &params.common;
        let d = self.rate.demand(c, model, &s.body, &s.g);
        let a_q = -c.gains.k4 * (s.body.q - d.q_d) - s.g.v_e_tilde + d.q_d_dot;
        Demand {
            f_u: c.surge_force(model, &s.body, 0.0),
            f_q: c.pitch_torque(model, &s.body, a_q),
            q_d: d.q_d,
            signals: NoSignals,
            actuators: None,
        }
    }

    #[inline]
    fn advance(
        &mut self,
        _: &BacksteppingParams,
        _: &Dynamics,
        _: &Sample,
        d: &Demand<NoSignals>,
        applied: &Command,
    ) {
        self.rate.advance(d.q_d, applied.f_u);
    }

    fn reset(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{Controller, Measurement};
    use crate::path::{SinePath, StepPath};

    const T: f64 = 0.001;
    const DELTA: f64 = 11.12;
    const BL: f64 = 10690.9 * 0.0065;

    /// Moving vehicle 1 m above the flat part of the step path (v_F = c_c = 0).
    fn moving() -> Measurement {
        Measurement {
            x: 1.0,
            z: 49.0,
            theta: 0.05,
            u: 1.5,
            w: 0.1,
            q: 0.02,
        }
    }

    /// Table 2 model terms at `moving()`.
    fn f11() -> f64 {
        -(2133.0 / 1116.0) * 0.1 * 0.02 - (25.5 / 1116.0) * 1.5
    }

    fn f12() -> f64 {
        (1116.0 / 2133.0) * 1.5 * 0.02
            - (138.0 / 2133.0) * 0.1
            - (920.1 / 2133.0) * 0.01
            - (750.0 / 2133.0) * 0.001
    }

    fn f13() -> f64 {
        (1017.0 / 4061.0) * 1.5 * 0.1 - (490.0 / 4061.0) * 0.02
    }

    #[test]
    fn first_step_hand_computed() {
        let p = BacksteppingParams::table3();
        let mut ctrl = Backstepping::new(p, StepPath::paper(), 0.0).unwrap();
        let cmd = ctrl.step(&moving());
        // α = atan2(0.1, 1.5), U² = 2.26, v_e = θ − α (v_F = 0); x_e = 1, z_e = −1.
        let u2: f64 = 2.26;
        let v_e = 0.05 - libm::atan2(0.1, 1.5);
        let v_los = libm::atan(-1.0 / DELTA);
        // ż_e = −U sin v_e (c_c = 0); v̇_LOS = Δ ż_e/(Δ² + z_e²).
        let v_los_dot = DELTA * (-libm::sqrt(u2) * libm::sin(v_e)) / (DELTA * DELTA + 1.0);
        // F_u,prev = 0 ⇒ u̇_m = F11; α̇_m = (u F12 − w F11)/U².
        let alpha_dot_m = (1.5 * f12() - 0.1 * f11()) / u2;
        let v_e_tilde = v_e - v_los;
        let q_d = v_los_dot + alpha_dot_m - 1.0 * v_e_tilde;
        let t = *ctrl.telemetry();
        assert!((t.q_d - q_d).abs() < 1e-14, "{} vs {q_d}", t.q_d);
        assert!(ctrl.signals().is_empty());
        // F_u = 1116[−1·(1.5 − 2) − F11] = 558 + 2133·0.002 + 25.5·1.5 = 600.516 N.
        assert!((t.f_u_cmd - 600.516).abs() < 1e-9);
        assert_eq!(cmd.f_u, t.f_u_cmd);
        // q̇_d = 0 on the first sample.
        let f_q = 4061.0 * (-(0.02 - q_d) - v_e_tilde + 0.0 - f13()) + BL * libm::sin(0.05);
        assert!((t.f_q_cmd - f_q).abs() < 1e-9, "{} vs {f_q}", t.f_q_cmd);
        assert!(f_q.abs() < 2000.0 && cmd.f_q == t.f_q_cmd);
        assert_eq!(t.omega, 0.0);
    }

    #[test]
    fn second_step_backward_difference() {
        let mut ctrl =
            Backstepping::new(BacksteppingParams::table3(), StepPath::paper(), 0.0).unwrap();
        let first = ctrl.step(&moving());
        let q_d1 = ctrl.telemetry().q_d;
        ctrl.step(&moving());
        let t = *ctrl.telemetry();
        // On the flat path, z_e, v_e, v_LOS, v̇_LOS are unchanged; only u̇_m now holds
        // F_u,prev/m11, so q_d moves by −w (F_u,prev/m11)/U².
        let change = -0.1 * (first.f_u / 1116.0) / 2.26;
        assert!((t.q_d - q_d1 - change).abs() < 1e-14);
        let q_d_dot = (t.q_d - q_d1) / T;
        let v_e_tilde = t.v_e - t.v_los;
        let f_q = 4061.0 * (-(0.02 - t.q_d) - v_e_tilde + q_d_dot - f13()) + BL * libm::sin(0.05);
        assert!((t.f_q_cmd - f_q).abs() < 1e-8, "{} vs {f_q}", t.f_q_cmd);
        assert_eq!(t.f_q, f_q.clamp(-2000.0, 2000.0));
        // ω advanced by T ṡ dω/ds with ṡ = U cos v_e + k2 x_e.
        let s_dot = libm::sqrt(2.26) * libm::cos(0.05 - libm::atan2(0.1, 1.5)) + 10.0;
        assert!((t.omega - T * s_dot).abs() < 1e-15);
    }

    #[test]
    fn reset_forgets_previous_sample() {
        let mut ctrl =
            Backstepping::new(BacksteppingParams::table3(), StepPath::paper(), 0.0).unwrap();
        let first = ctrl.step(&moving());
        let t1 = *ctrl.telemetry();
        ctrl.step(&moving());
        ctrl.reset(0.0);
        assert_eq!(ctrl.step(&moving()), first);
        assert_eq!(*ctrl.telemetry(), t1);
    }

    #[test]
    fn non_finite_measurement_gives_zero_and_keeps_state() {
        let mut ctrl =
            Backstepping::new(BacksteppingParams::table4(), SinePath::paper(), 0.0).unwrap();
        let m = Measurement {
            q: f64::INFINITY,
            ..Measurement::default()
        };
        assert_eq!(ctrl.step(&m), Command::default());
        assert_eq!(ctrl.telemetry().omega, 0.0);
        // The first finite sample still sees q̇_d = 0 and F_u,prev = 0.
        let mut fresh =
            Backstepping::new(BacksteppingParams::table4(), SinePath::paper(), 0.0).unwrap();
        assert_eq!(ctrl.step(&moving()), fresh.step(&moving()));
    }

    #[test]
    fn construction_refuses_bad_parameters() {
        let mut p = BacksteppingParams::table4();
        p.common.sample_time = 0.0;
        assert_eq!(
            Backstepping::new(p, SinePath::paper(), 0.0)
                .unwrap_err()
                .key,
            "sample_time"
        );
        let mut p = BacksteppingParams::table4();
        p.common.gains.k1 = f64::NAN;
        assert_eq!(
            Backstepping::new(p, SinePath::paper(), 0.0)
                .unwrap_err()
                .key,
            "controller.k1"
        );
        assert_eq!(
            Backstepping::new(p, SinePath::paper(), f64::NAN)
                .unwrap_err()
                .key,
            "controller.k1"
        );
        let p = BacksteppingParams::table4();
        assert_eq!(
            Backstepping::new(p, SinePath::paper(), f64::NAN)
                .unwrap_err()
                .key,
            "initial.omega"
        );
    }

    #[test]
    fn identity() {
        let ctrl = Backstepping::new(BacksteppingParams::table4(), SinePath::paper(), 0.0).unwrap();
        assert_eq!(ctrl.name(), "backstepping");
        assert!(ctrl.signals().is_empty());
    }
}
