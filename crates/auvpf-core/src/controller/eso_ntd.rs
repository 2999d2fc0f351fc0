//! Controller 1: the paper's back-stepping controller augmented with reduced-order ESOs
//! and Han's NTD, Eq. (20), discretised as SPEC §5.
//!
//! q_d = c_c ṡ + v̇_LOS + d̂_v − k1(v_e − v_LOS)                 (Eq. 12)
//! F_q = m33[−k4(q − q_c) + q̇_c − d̂_q − F13] + B L sinθ        (Eq. 17)
//! F_u = m11[−k3(u − u_d) − d̂_u − F11]                          (Eq. 19)
//!
//! NOTE: the paper prints "ḋ_v" in Eq. (12) and (20); it means the estimate d̂_v.

use super::common::{CommonParams, Gains};
use super::frame::{Demand, Law, PathFollower, Sample};
use super::observers::{EsoParams, Estimates, Observers};
use crate::differentiator::Ntd;
use crate::error::ParamError;
use crate::key::keyed;
use crate::model::Dynamics;
use crate::path::Path;
use crate::state::Command;

/// NTD parameters (Eq. 15): the `controller.ntd.*` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct NtdParams {
    /// Acceleration bound r, rad/s³ (tracking q_d in rad/s).
    pub r: f64,
    /// Filter factor h, s.
    pub h: f64,
}

crate::param::keyed_group!(NtdParams {
    tunable r: "rad/s³",
    tunable h: "s",
});

impl NtdParams {
    /// Tables 3 and 4: r = 100, h = 0.01 s.
    pub const TABLE4: Self = Self { r: 100.0, h: 0.01 };
}

impl Default for NtdParams {
    fn default() -> Self {
        Self::TABLE4
    }
}

/// All parameters of Controller 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoNtdParams {
    /// Shared gains, model and limits.
    pub common: CommonParams,
    /// ESO bandwidths.
    pub eso: EsoParams,
    /// NTD parameters.
    pub ntd: NtdParams,
}

impl EsoNtdParams {
    /// Table 3 (§5.1, nominal).
    pub const fn table3() -> Self {
        Self {
            common: CommonParams::table3(),
            eso: EsoParams::TABLE3,
            ntd: NtdParams::TABLE4,
        }
    }

    /// Table 4 (§5.2–5.3).
    pub const fn table4() -> Self {
        Self {
            common: CommonParams::table4(),
            eso: EsoParams::TABLE4,
            ntd: NtdParams::TABLE4,
        }
    }
}

crate::signals! {
    /// Controller 1's estimates and differentiator outputs at t_k (SPEC §8).
    pub struct EsoNtdSignals {
        /// ESO estimate d̂_u of the surge uncertainty, m/s².
        d_u_hat: "m/s²",
        /// ESO estimate d̂_w of the heave uncertainty, m/s².
        d_w_hat: "m/s²",
        /// ESO estimate d̂_q of the pitch uncertainty, rad/s².
        d_q_hat: "rad/s²",
        /// ESO estimate d̂_v of the attack-angle rate, rad/s.
        d_v_hat: "rad/s",
        /// NTD output q_c used at t_k, rad/s.
        q_c: "rad/s",
        /// NTD output q̇_c used at t_k, rad/s².
        q_c_dot: "rad/s²",
    }
}

crate::signals! {
    /// What Controller 1 carries from one sample to the next: the ESOs' auxiliary states
    /// (named by the estimate each gives) and the NTD's.
    pub struct EsoNtdState {
        /// The surge ESO's p_1, m/s².
        p_u as "d_u_hat": "m/s²",
        /// The heave ESO's p_2, m/s².
        p_w as "d_w_hat": "m/s²",
        /// The pitch ESO's p_3, rad/s².
        p_q as "d_q_hat": "rad/s²",
        /// The attack-angle ESO's p_4, rad/s.
        p_v as "d_v_hat": "rad/s",
        /// The NTD's q_c for the next sample, rad/s.
        q_c: "rad/s",
        /// The NTD's q̇_c for the next sample, rad/s².
        q_c_dot: "rad/s²",
    }
}

/// The law of Controller 1: four reduced-order ESOs and the NTD around back-stepping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoNtdLaw {
    eso: Observers,
    ntd: Ntd,
    initialised: bool,
    /// sin θ of the sample being stepped, from [`Law::command`] (Eq. 17's restoring
    /// moment) to [`Law::advance`] (the ESOs' model, Eq. 2): one sin per sample, not two.
    /// Scratch, not state: written before every read, never saved.
    sin_theta: f64,
}

/// Controller 1 (Eq. 20) over any path `P`.
pub type EsoNtdBackstepping<P> = PathFollower<EsoNtdLaw, P>;

impl Law for EsoNtdLaw {
    type Params = EsoNtdParams;
    type Groups = (EsoParams, NtdParams);
    type Signals = EsoNtdSignals;
    type State = EsoNtdState;
    const NAME: &'static str = "eso-ntd-backstepping";
    const GAINS: Gains<bool> = Gains::ALL;
    const PAPER_NUMBER: Option<u8> = Some(1);

    fn params(common: CommonParams, (eso, ntd): (EsoParams, NtdParams)) -> EsoNtdParams {
        EsoNtdParams { common, eso, ntd }
    }

    fn common(params: &EsoNtdParams) -> &CommonParams {
        &params.common
    }

    fn new(params: &EsoNtdParams) -> Result<Self, ParamError> {
        let t_s = params.common.sample_time;
        Ok(Self {
            eso: Observers::new(&params.eso, t_s)?,
            ntd: Ntd::new(
                keyed!("controller", params => ntd.r),
                keyed!("controller", params => ntd.h),
                t_s,
            )?,
            initialised: false,
            sin_theta: 0.0,
        })
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        params: &EsoNtdParams,
        model: &Dynamics,
        s: &Sample,
        _: &P,
    ) -> Demand<EsoNtdSignals> {
        let c = &params.common;
        let (m, g) = (&s.m, &s.g);
        if !self.initialised {
            self.eso.initialise(s);
        }
        let Estimates {
            d_u: d_u_hat,
            d_w: d_w_hat,
            d_q: d_q_hat,
            d_v: d_v_hat,
        } = self.eso.estimates(s);
        let q_d = g.geometry.c_c * g.s_dot + g.v_los_dot + d_v_hat - c.gains.k1 * g.v_e_tilde;
        if !self.initialised {
            self.ntd.initialise(q_d);
            self.initialised = true;
        }
        let (q_c, q_c_dot) = (self.ntd.value(), self.ntd.rate());
        let a_q = -c.gains.k4 * (m.q - q_c) + q_c_dot - d_q_hat;
        self.sin_theta = crate::elementary::sin(s.body.theta);
        Demand {
            f_u: c.surge_force(model, &s.body, d_u_hat),
            f_q: c.pitch_torque_with_sin(model, &s.body, self.sin_theta, a_q),
            q_d,
            signals: EsoNtdSignals {
                d_u_hat,
                d_w_hat,
                d_q_hat,
                d_v_hat,
                q_c,
                q_c_dot,
            },
            actuators: None,
        }
    }

    #[inline]
    fn advance(
        &mut self,
        _: &EsoNtdParams,
        model: &Dynamics,
        s: &Sample,
        demand: &Demand<EsoNtdSignals>,
        applied: &Command,
    ) {
        let nominal = model.accel_with_sin(&s.body, self.sin_theta, applied.f_u, applied.f_q);
        self.eso.advance(nominal, s);
        self.ntd.advance(demand.q_d);
    }

    /// The observers' and the NTD's states and whether the law has started: 7 values,
    /// not the 144-byte law with its gains.
    type Saved = (EsoNtdState, bool);

    #[inline(always)]
    fn save(&self) -> (EsoNtdState, bool) {
        (self.state(), self.initialised)
    }

    #[inline(always)]
    fn restore(&mut self, (s, initialised): (EsoNtdState, bool)) {
        self.eso.set_state([s.p_u, s.p_w, s.p_q, s.p_v]);
        self.ntd.set(s.q_c, s.q_c_dot);
        self.initialised = initialised;
    }

    #[inline]
    fn state(&self) -> EsoNtdState {
        let [p_u, p_w, p_q, p_v] = self.eso.state();
        EsoNtdState {
            p_u,
            p_w,
            p_q,
            p_v,
            q_c: self.ntd.value(),
            q_c_dot: self.ntd.rate(),
        }
    }

    fn reset(&mut self) {
        self.initialised = false;
        self.sin_theta = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Rejected;
    use crate::controller::{Controller, Measurement};
    use crate::path::{SinePath, StepPath};

    #[test]
    fn first_step_hand_computed() {
        // Table 3, step path, vehicle at (1, 45), θ = 0.05, at rest: the nominal start.
        let p = EsoNtdParams::table3();
        let mut ctrl = EsoNtdBackstepping::new(p, StepPath::paper(), 0.0).unwrap();
        let m = Measurement {
            x: 1.0,
            z: 45.0,
            theta: 0.05,
            u: 0.0,
            w: 0.0,
            q: 0.0,
        };
        let cmd = ctrl.step(&m).unwrap();
        // U = 0 ⇒ α = 0, v = θ = 0.05, v_F = 0 ⇒ v_e = 0.05; x_e = 1, z_e = −5.
        // ṡ = 0·cos + 10·1 = 10; c_c = 0; ż_e = 0 ⇒ v̇_LOS = 0; d̂ = 0.
        // v_LOS = atan(−5/11.12); q_d = −1·(0.05 − v_LOS); q_c = q_d, q̇_c = 0.
        let v_los = libm::atan(-5.0 / 11.12);
        let q_d = -(0.05 - v_los);
        let t = ctrl.telemetry();
        assert!((t.v_los - v_los).abs() < 1e-15 && (t.q_d - q_d).abs() < 1e-15);
        assert_eq!((t.x_e, t.z_e, t.v_e), (1.0, -5.0, 0.05));
        // F_u = 1116·(−1·(0 − 2)) = 2232 → saturated to 2000.
        assert_eq!(t.f_u_cmd, 2232.0);
        assert_eq!(cmd.f_u, 2000.0);
        // F_q = 4061·(−1·(0 − q_d) + 0 − 0 − 0) + 10690.9·0.0065·sin 0.05.
        let f_q = 4061.0 * q_d + 10690.9 * 0.0065 * libm::sin(0.05);
        assert!((t.f_q_cmd - f_q).abs() < 1e-9, "{} vs {f_q}", t.f_q_cmd);
        assert_eq!(cmd.f_q, f_q.clamp(-2000.0, 2000.0));
        assert_eq!(t.omega, 0.0);
        // ω advanced by T ṡ dω/ds = 0.001·10·1.
        ctrl.step(&m).unwrap();
        assert!((ctrl.telemetry().omega - 0.01).abs() < 1e-15);
    }

    #[test]
    fn second_step_uses_advanced_observer_states() {
        let p = EsoNtdParams::table4();
        let mut ctrl = EsoNtdBackstepping::new(p, SinePath::paper(), 0.0).unwrap();
        let m = Measurement {
            x: 2.0,
            z: 11.0,
            theta: 0.0,
            u: 1.5,
            w: 0.0,
            q: 0.0,
        };
        let c1 = ctrl.step(&m).unwrap();
        // Vehicle did not move as the model predicts (same measurement again): the
        // surge ESO sees u̇ = 0 while the model predicted F11 + F_u/m11.
        ctrl.step(&m).unwrap();
        let mut o = [0.0; 6];
        assert_eq!(ctrl.write_signals(&mut o), 6);
        let o = EsoNtdSignals {
            d_u_hat: o[0],
            ..EsoNtdSignals::default()
        };
        let pred = -25.5 / 1116.0 * 1.5 + c1.f_u / 1116.0;
        // p1 ← p1 + T(−ω p1 − ω² u − ω b) with p1 = −ω u ⇒ p1' = p1 − Tω b; d̂_u = −Tω b.
        assert!((o.d_u_hat - (-0.001 * 20.0 * pred)).abs() < 1e-12);
    }

    #[test]
    fn non_finite_measurement_gives_zero_and_keeps_state() {
        let mut ctrl =
            EsoNtdBackstepping::new(EsoNtdParams::table4(), SinePath::paper(), 0.0).unwrap();
        let m = Measurement {
            x: f64::NAN,
            ..Measurement::default()
        };
        assert!(matches!(ctrl.step(&m), Err(Rejected::NonFinite { .. })));
        assert_eq!(ctrl.telemetry().omega, 0.0);
    }

    #[test]
    fn construction_refuses_bad_parameters() {
        let mut p = EsoNtdParams::table4();
        p.eso.omega2 = 2500.0;
        let e = EsoNtdBackstepping::new(p, SinePath::paper(), 0.0).unwrap_err();
        assert_eq!(e.key, "controller.eso.omega2");
        let mut p = EsoNtdParams::table4();
        p.common.gains.delta = -1.0;
        assert_eq!(
            EsoNtdBackstepping::new(p, SinePath::paper(), 0.0)
                .unwrap_err()
                .key,
            "controller.delta"
        );
    }
}

#[cfg(test)]
mod retune_tests {
    use super::*;
    use crate::controller::{Controller, Measurement};
    use crate::error::Violation;
    use crate::path::SinePath;

    fn measurement(k: usize) -> Measurement {
        let t = k as f64 * 0.001;
        Measurement {
            x: 2.0 + 1.5 * t,
            z: 11.0 + 0.3 * libm::sin(t),
            theta: 0.02 * libm::cos(3.0 * t),
            u: 1.5 + 0.1 * t,
            w: 0.01,
            q: -0.002,
        }
    }

    fn run(
        ctrl: &mut EsoNtdBackstepping<SinePath>,
        from: usize,
        to: usize,
    ) -> std::vec::Vec<[f64; 8]> {
        (from..to)
            .map(|k| {
                let cmd = ctrl.step(&measurement(k)).unwrap();
                let mut s = [0.0; 6];
                ctrl.write_signals(&mut s);
                [cmd.f_u, cmd.f_q, s[0], s[1], s[2], s[3], s[4], s[5]]
            })
            .collect()
    }

    #[test]
    fn retuning_to_the_same_parameters_changes_nothing() {
        let p = EsoNtdParams::table4();
        let mut a = EsoNtdBackstepping::new(p, SinePath::paper(), 0.0).unwrap();
        let mut b = a.clone();
        let (ra, rb) = (run(&mut a, 0, 300), run(&mut b, 0, 150));
        b.retune(p).unwrap();
        let rb: std::vec::Vec<_> = rb.into_iter().chain(run(&mut b, 150, 300)).collect();
        assert_eq!(ra, rb);
    }

    #[test]
    fn a_new_gain_acts_from_the_next_sample_with_the_state_kept() {
        let p = EsoNtdParams::table4();
        let mut a = EsoNtdBackstepping::new(p, SinePath::paper(), 0.0).unwrap();
        run(&mut a, 0, 200);
        let mut b = a.clone();
        let mut q = p;
        q.common.gains.k3 = 2.5;
        q.eso.omega1 = 10.0;
        let state = b.law_mut().state();
        b.retune(q).unwrap();
        // The state is carried, not re-initialised.
        assert_eq!(b.law_mut().state(), state);
        assert_eq!(b.law_mut().initialised, a.law_mut().initialised);
        assert_eq!(b.guidance().target.omega, a.guidance().target.omega);
        assert_eq!(b.telemetry(), a.telemetry());
        let m = measurement(200);
        a.step(&m).unwrap();
        b.step(&m).unwrap();
        // Eq. (19): F_u = m11[−k3(u − u_d) − d̂_u − F11], d̂_u = p_u + ω1 u (reduced-order
        // ESO): the new k3 and ω1 change F_u by −m11[Δk3 (u − u_d) + Δω1 u], p_u kept.
        let m11 = p.common.vehicle.m11;
        let expected = -m11 * ((2.5 - 1.0) * (m.u - 2.0) + (10.0 - 20.0) * m.u);
        let got = b.telemetry().f_u_cmd - a.telemetry().f_u_cmd;
        assert!((got - expected).abs() < 1e-9 * m11, "{got} vs {expected}");
        // Nothing else of this sample depends on k3 or ω1.
        assert_eq!(b.telemetry().f_q_cmd, a.telemetry().f_q_cmd);
        assert_eq!(b.telemetry().omega, a.telemetry().omega);
    }

    #[test]
    fn a_refused_retune_changes_nothing() {
        let p = EsoNtdParams::table4();
        let mut a = EsoNtdBackstepping::new(p, SinePath::paper(), 0.0).unwrap();
        run(&mut a, 0, 50);
        let mut b = a.clone();
        let mut q = p;
        q.eso.omega2 = 2500.0;
        assert_eq!(b.retune(q).unwrap_err().key, "controller.eso.omega2");
        let mut q = p;
        q.common.sample_time = 0.002;
        let e = b.retune(q).unwrap_err();
        assert_eq!(
            (e.key, e.violation),
            (
                "sample_time",
                Violation::Other("cannot change in a running controller")
            )
        );
        let mut q = p;
        q.common.guidance.kind = crate::guidance::GuidanceKind::Ilos;
        assert_eq!(b.retune(q).unwrap_err().key, "controller.guidance.kind");
        assert_eq!(run(&mut a, 50, 100), run(&mut b, 50, 100));
    }
}
