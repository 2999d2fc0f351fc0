//! Controller 3: fuzzy sliding-mode control, a *reconstruction* of the paper's
//! Controller 3 (fuzzy SMC after its ref. \[17\]). The paper does not print the law; this
//! follows SPEC §6. Guidance, virtual target and q_d, q̇_d are those of Controller 2
//! ([`Backstepping`](super::Backstepping)); there is no ESO and no NTD.
//!
//! σ_u = u − u_d,  σ_q = (q − q_d) + λ ṽ_e,  σ̇ by backward difference (0 on the first sample)
//! F_u = m11[−F11 − k3 σ_u + η_u Φ(σ_u/φ_u, σ̇_u/φ̇_u)]
//! F_q = m33[−F13 + q̇_d − k4 σ_q + η_q Φ(σ_q/φ_q, σ̇_q/φ̇_q)] + B L sinθ
//! with Φ = [`fuzzy_switch`], the rule table of SPEC §6 taken literally.
//!
//! NOTE (sign): SPEC §6 prints "− η Φ", reading Φ as a smooth sign(σ). But the rule
//! table it prescribes (output index −(i + j)) makes Φ(a, b) ≈ −sat(a + b), i.e.
//! **−sign(σ)**: it is the classic fuzzy-SMC table whose output is already the corrective
//! action. Taken together, "− η Φ" would push σ *away* from 0. Inside the boundary layer
//! (Φ ≈ −σ/φ − σ̇/φ̇, nominal plant) the literal reading gives, with the defaults and
//! k3 = k4 = 1 (Tables 3–4), (1 − η_u/φ̇_u) σ̇_u = −(k3 − η_u/φ_u) σ_u = 0: a surge
//! loop with no restoring action; and
//! (1 − η_q/φ̇_q) σ̇_q = (λ − k4 + η_q/φ_q) σ_q − λ(λ + k1) ṽ_e with
//! d(ṽ_e)/dt = σ_q − (λ + k1) ṽ_e: a saddle (determinant −3(1 + k1) < 0).
//! We therefore keep Φ exactly as SPEC defines it and **add + η Φ**, so the switching term
//! is −η·(smooth sign σ) and drives σ toward 0 (the loops above become
//! 1.2 σ̇_u = −2 σ_u and 1.5 σ̇_q = −2.5 σ_q − λ(λ + k1) ṽ_e, both stable). This is the
//! same command as SPEC's "− η Φ′" with the mirrored table Φ′ = −Φ (index i + j).

use super::common::{CommonParams, Gains};
use super::frame::{Demand, Law, PathFollower, Sample};
use super::fuzzy::fuzzy_switch;
use super::nominal_rate::{BackwardDifference, NominalRate};
use crate::error::{finite, non_negative, positive, ParamError};
use crate::key::checks;
use crate::model::Dynamics;
use crate::path::Path;
use crate::signal::NoSignals;
use crate::state::Command;

/// Sliding-mode parameters (SPEC §6): the `controller.smc.*` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SmcParams {
    /// Surge switching gain η_u, m/s² (≥ 0).
    pub eta_u: f64,
    /// Pitch switching gain η_q, rad/s² (≥ 0).
    pub eta_q: f64,
    /// Surge boundary layer φ_u, m/s (> 0): σ_u/φ_u is Φ's first input.
    pub phi_u: f64,
    /// Pitch boundary layer φ_q, rad/s (> 0).
    pub phi_q: f64,
    /// Surge rate scale φ̇_u, m/s² (> 0): σ̇_u/φ̇_u is Φ's second input.
    pub phi_dot_u: f64,
    /// Pitch rate scale φ̇_q, rad/s² (> 0).
    pub phi_dot_q: f64,
    /// Weight λ of ṽ_e in σ_q, 1/s.
    pub lambda: f64,
}

crate::param::keyed_group!(SmcParams {
    tunable eta_u: "m/s²",
    tunable eta_q: "rad/s²",
    tunable phi_u: "m/s",
    tunable phi_q: "rad/s",
    tunable phi_dot_u: "m/s²",
    tunable phi_dot_q: "rad/s²",
    tunable lambda: "1/s",
});

impl SmcParams {
    /// SPEC §6 defaults: η_u = 0.5, η_q = 0.5, φ_u = 0.5, φ_q = 0.2, φ̇_u = 2.5, φ̇_q = 1, λ = 1.
    pub const DEFAULT: Self = Self {
        eta_u: 0.5,
        eta_q: 0.5,
        phi_u: 0.5,
        phi_q: 0.2,
        phi_dot_u: 2.5,
        phi_dot_q: 1.0,
        lambda: 1.0,
    };

    /// Checks φ's > 0, η's ≥ 0, λ finite; errors name the key (`controller.smc.phi_u`, …).
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("controller.smc", self => {
            non_negative(eta_u),
            non_negative(eta_q),
            positive(phi_u),
            positive(phi_q),
            positive(phi_dot_u),
            positive(phi_dot_q),
            finite(lambda),
        });
        Ok(())
    }
}

impl Default for SmcParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// All parameters of Controller 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FuzzySmcParams {
    /// Shared gains (k1, k2, k3, k4 in 1/s), model, limits, T (s), u_d (m/s), Δ (m).
    pub common: CommonParams,
    /// Sliding-mode parameters.
    pub smc: SmcParams,
}

impl FuzzySmcParams {
    /// Table 3 gains with the SPEC §6 SMC defaults.
    pub const fn table3() -> Self {
        Self {
            common: CommonParams::table3(),
            smc: SmcParams::DEFAULT,
        }
    }

    /// Table 4 gains with the SPEC §6 SMC defaults.
    pub const fn table4() -> Self {
        Self {
            common: CommonParams::table4(),
            smc: SmcParams::DEFAULT,
        }
    }
}

/// Sliding variables (σ_u m/s, σ_q rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Surfaces {
    u: f64,
    q: f64,
}

impl Surfaces {
    /// σ_u = u − u_d, σ_q = (q − q_d) + λ ṽ_e.
    fn at(p: &FuzzySmcParams, s: &Sample, q_d: f64) -> Self {
        Self {
            u: s.body.u - p.common.gains.u_d,
            q: (s.body.q - q_d) + p.smc.lambda * s.g.v_e_tilde,
        }
    }
}

crate::signals! {
    /// What Controller 3 remembers from one sample to the next.
    pub struct FuzzySmcState {
        /// q_d,k−1, rad/s (0 before the first sample).
        q_d: "rad/s",
        /// F_u,prev, the applied surge force of the previous sample, N.
        f_u as "F_u": "N",
        /// The surge surface σ_u,k−1, m/s.
        sigma_u: "m/s",
        /// The pitch surface σ_q,k−1, rad/s.
        sigma_q: "rad/s",
    }
}

/// The law of Controller 3: q_d as Controller 2, fuzzy switching on two sliding surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FuzzySmcLaw {
    rate: NominalRate,
    sigma_u: BackwardDifference,
    sigma_q: BackwardDifference,
}

/// Controller 3 (reconstruction, SPEC §6) over any path `P`.
pub type FuzzySmc<P> = PathFollower<FuzzySmcLaw, P>;

impl Law for FuzzySmcLaw {
    type Params = FuzzySmcParams;
    type Groups = (SmcParams,);
    type Signals = NoSignals;
    type State = FuzzySmcState;
    const NAME: &'static str = "fuzzy-smc";
    const GAINS: Gains<bool> = Gains::ALL;
    const PAPER_NUMBER: Option<u8> = Some(3);

    fn params(common: CommonParams, (smc,): (SmcParams,)) -> FuzzySmcParams {
        FuzzySmcParams { common, smc }
    }

    fn common(params: &FuzzySmcParams) -> &CommonParams {
        &params.common
    }

    fn new(params: &FuzzySmcParams) -> Result<Self, ParamError> {
        params.smc.validate()?;
        Ok(Self::default())
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        params: &FuzzySmcParams,
        model: &Dynamics,
        s: &Sample,
        _: &P,
    ) -> Demand<NoSignals> {
        let (c, smc) = (&params.common, &params.smc);
        let d = self.rate.demand(c, model, &s.body, &s.g);
        let sigma = Surfaces::at(params, s, d.q_d);
        let sigma_dot_u = self.sigma_u.rate(sigma.u, c.sample_time);
        let sigma_dot_q = self.sigma_q.rate(sigma.q, c.sample_time);
        // σ's memory does not depend on the applied inputs: remember it now.
        self.sigma_u.advance(sigma.u);
        self.sigma_q.advance(sigma.q);
        let phi_u = fuzzy_switch(sigma.u / smc.phi_u, sigma_dot_u / smc.phi_dot_u);
        let phi_q = fuzzy_switch(sigma.q / smc.phi_q, sigma_dot_q / smc.phi_dot_q);
        // surge_force subtracts its last argument: −(−η_u Φ) = +η_u Φ (see NOTE (sign)).
        let a_q = d.q_d_dot - c.gains.k4 * sigma.q + smc.eta_q * phi_q;
        Demand {
            f_u: c.surge_force(model, &s.body, -smc.eta_u * phi_u),
            f_q: c.pitch_torque(model, &s.body, a_q),
            q_d: d.q_d,
            signals: NoSignals,
            actuators: None,
        }
    }

    #[inline]
    fn advance(
        &mut self,
        _: &FuzzySmcParams,
        _: &Dynamics,
        _: &Sample,
        d: &Demand<NoSignals>,
        applied: &Command,
    ) {
        self.rate.advance(d.q_d, applied.f_u);
    }

    type Saved = Self;

    #[inline(always)]
    fn save(&self) -> Self {
        *self
    }

    #[inline(always)]
    fn restore(&mut self, saved: Self) {
        *self = saved;
    }

    #[inline]
    fn state(&self) -> FuzzySmcState {
        let rate = self.rate.state();
        FuzzySmcState {
            q_d: rate.q_d,
            f_u: rate.f_u,
            sigma_u: self.sigma_u.last(),
            sigma_q: self.sigma_q.last(),
        }
    }

    fn reset(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Rejected;
    use crate::controller::{Controller, Measurement, Telemetry};
    use crate::path::{SinePath, StepPath};

    const T: f64 = 0.001;
    const DELTA: f64 = 11.12;
    const BL: f64 = 10690.9 * 0.0065;

    /// Moving vehicle 1 m above the flat part of the step path (v_F = c_c = 0).
    fn moving(u: f64) -> Measurement {
        Measurement {
            x: 1.0,
            z: 49.0,
            theta: 0.05,
            u,
            w: 0.1,
            q: 0.02,
        }
    }

    /// F11 at `moving(u)`, m/s².
    fn f11(u: f64) -> f64 {
        -(2133.0 / 1116.0) * 0.1 * 0.02 - (25.5 / 1116.0) * u
    }

    fn f13(u: f64) -> f64 {
        (1017.0 / 4061.0) * u * 0.1 - (490.0 / 4061.0) * 0.02
    }

    fn ctrl() -> FuzzySmc<StepPath> {
        FuzzySmc::new(FuzzySmcParams::table3(), StepPath::paper(), 0.0).unwrap()
    }

    #[test]
    fn first_step_hand_computed() {
        let mut ctrl = ctrl();
        let cmd = ctrl.step(&moving(1.5)).unwrap();
        let t = *ctrl.telemetry();
        // q_d as Controller 2 (hand-checked there); ṽ_e = v_e − v_LOS with v_F = 0.
        let v_e_tilde = (0.05 - libm::atan2(0.1, 1.5)) - libm::atan(-1.0 / DELTA);
        assert!((t.v_e - t.v_los - v_e_tilde).abs() < 1e-15);
        // σ_u = −0.5, σ̇_u = 0 ⇒ Φ(−1, 0) = +1 (rule NB, ZE → index 3 = PB → 1).
        // F_u = 1116[−F11 + 0.5 + 0.5·1] = 1116 − 1116 F11.
        assert!(
            (t.f_u_cmd - 1116.0 * (1.0 - f11(1.5))).abs() < 1e-9,
            "{}",
            t.f_u_cmd
        );
        assert!((t.f_u_cmd - 1158.516).abs() < 1e-9);
        assert_eq!(cmd.f_u, t.f_u_cmd);
        // σ_q = (q − q_d) + ṽ_e; σ̇_q = 0; |σ_q/φ_q| ≤ 1 with b = 0 lies where no rule is
        // clipped, so Φ = −σ_q/φ_q.
        let sigma_q = (0.02 - t.q_d) + v_e_tilde;
        assert!((sigma_q / 0.2).abs() <= 1.0);
        let phi = -sigma_q / 0.2;
        let f_q = 4061.0 * (-f13(1.5) + 0.0 - sigma_q + 0.5 * phi) + BL * libm::sin(0.05);
        assert!((t.f_q_cmd - f_q).abs() < 1e-9, "{} vs {f_q}", t.f_q_cmd);
        assert_eq!(cmd.f_q, f_q.clamp(-2000.0, 2000.0));
        assert!(ctrl.signals().is_empty());
    }

    #[test]
    fn second_step_backward_difference() {
        let mut ctrl = ctrl();
        ctrl.step(&moving(1.5)).unwrap();
        let t1 = *ctrl.telemetry();
        ctrl.step(&moving(1.6)).unwrap();
        let t = *ctrl.telemetry();
        // σ_u: −0.5 → −0.4 ⇒ σ̇_u = 100 m/s², b = 40 → clipped to 1 (PB);
        // a = −0.8: μ_NB = 0.4 (rule → 0), μ_NM = 0.6 (rule → −1/3) ⇒ Φ = −0.2.
        let f_u = 1116.0 * (-f11(1.6) + 0.4 + 0.5 * -0.2);
        assert!((t.f_u_cmd - f_u).abs() < 1e-9, "{} vs {f_u}", t.f_u_cmd);
        // Pitch: q̇_d and σ̇_q from the two samples' q_d and ṽ_e.
        let sigma = |tel: &Telemetry| (0.02 - tel.q_d) + (tel.v_e - tel.v_los);
        let (s1, s2) = (sigma(&t1), sigma(&t));
        let phi = fuzzy_switch(s2 / 0.2, (s2 - s1) / T / 1.0);
        let q_d_dot = (t.q_d - t1.q_d) / T;
        let f_q = 4061.0 * (-f13(1.6) + q_d_dot - s2 + 0.5 * phi) + BL * libm::sin(0.05);
        assert!((t.f_q_cmd - f_q).abs() < 1e-8, "{} vs {f_q}", t.f_q_cmd);
    }

    #[test]
    fn switching_term_drives_sigma_to_zero() {
        // Above u_d (σ_u > 0) the switching part of F_u must brake, below it push.
        let p = FuzzySmcParams::table3();
        let m = |u: f64| Measurement { u, ..moving(0.0) };
        for (u, sign) in [(2.2, -1.0), (1.8, 1.0)] {
            let mut with = FuzzySmc::new(p, StepPath::paper(), 0.0).unwrap();
            let mut without = FuzzySmc::new(
                FuzzySmcParams {
                    smc: SmcParams {
                        eta_u: 0.0,
                        ..p.smc
                    },
                    ..p
                },
                StepPath::paper(),
                0.0,
            )
            .unwrap();
            let delta = with.step(&m(u)).unwrap().f_u - without.step(&m(u)).unwrap().f_u;
            assert!(sign * delta > 0.0, "u = {u}: ΔF_u = {delta}");
        }
    }

    #[test]
    fn reset_forgets_previous_sample() {
        let mut ctrl = ctrl();
        let first = ctrl.step(&moving(1.5)).unwrap();
        ctrl.step(&moving(1.7)).unwrap();
        ctrl.reset(0.0);
        assert_eq!(ctrl.step(&moving(1.5)).unwrap(), first);
    }

    #[test]
    fn non_finite_measurement_gives_zero_and_keeps_state() {
        let mut c = ctrl();
        let first = c.step(&moving(1.5)).unwrap();
        let m = Measurement {
            z: f64::NAN,
            ..moving(1.5)
        };
        assert!(matches!(c.step(&m), Err(Rejected::NonFinite { .. })));
        // The rejected sample left σ, q_d and ω as they were: the next one is the
        // genuine second sample.
        let mut reference = ctrl();
        assert_eq!(reference.step(&moving(1.5)).unwrap(), first);
        assert_eq!(
            c.step(&moving(1.6)).unwrap(),
            reference.step(&moving(1.6)).unwrap()
        );
    }

    #[test]
    fn parameter_errors_name_the_field() {
        let with = |f: fn(&mut SmcParams)| {
            let mut p = FuzzySmcParams::table4();
            f(&mut p.smc);
            FuzzySmc::new(p, SinePath::paper(), 0.0).unwrap_err().key
        };
        assert_eq!(with(|s| s.phi_u = 0.0), "controller.smc.phi_u");
        assert_eq!(with(|s| s.phi_q = -1.0), "controller.smc.phi_q");
        assert_eq!(with(|s| s.phi_dot_u = f64::NAN), "controller.smc.phi_dot_u");
        assert_eq!(with(|s| s.phi_dot_q = 0.0), "controller.smc.phi_dot_q");
        assert_eq!(with(|s| s.eta_u = -0.1), "controller.smc.eta_u");
        assert_eq!(with(|s| s.eta_q = f64::INFINITY), "controller.smc.eta_q");
        assert_eq!(with(|s| s.lambda = f64::NAN), "controller.smc.lambda");
        let mut p = FuzzySmcParams::table4();
        p.common.gains.k4 = f64::NAN;
        assert_eq!(
            FuzzySmc::new(p, SinePath::paper(), 0.0).unwrap_err().key,
            "controller.k4"
        );
        // η = 0 is allowed (no switching term).
        let mut p = FuzzySmcParams::table4();
        (p.smc.eta_u, p.smc.eta_q) = (0.0, 0.0);
        assert!(FuzzySmc::new(p, SinePath::paper(), 0.0).is_ok());
    }

    #[test]
    fn identity_and_defaults() {
        let c = FuzzySmc::new(FuzzySmcParams::table4(), SinePath::paper(), 0.0).unwrap();
        assert_eq!(c.name(), "fuzzy-smc");
        assert!(c.signals().is_empty());
        let d = SmcParams::default();
        assert_eq!((d.eta_u, d.eta_q, d.phi_u, d.phi_q), (0.5, 0.5, 0.5, 0.2));
        assert_eq!((d.phi_dot_u, d.phi_dot_q, d.lambda), (2.5, 1.0, 1.0));
        assert!(d.validate().is_ok());
    }
}
