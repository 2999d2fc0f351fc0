//! ESO back-stepping without the NTD: Controller 1 with Han's tracking differentiator
//! removed, the ablation that measures what the NTD contributes (not a controller of
//! the paper).
//!
//! The four ESOs of Eq. (6a–d) and the surge law are Controller 1's; the desired pitch
//! rate enters the pitch law directly, and its rate is the backward difference that
//! Controller 2 uses (SPEC §6) instead of the NTD's filtered q̇_c (Eq. 15):
//!
//! q_d = c_c ṡ + v̇_LOS + d̂_v − k1(v_e − v_LOS)                 (Eq. 12)
//! q̇_d,k = (q_d,k − q_d,k−1)/T, 0 on the first sample            (SPEC §6)
//! F_q = m33[−k4(q − q_d) + q̇_d − d̂_q − F13] + B L sinθ         (Eq. 17 with q_c = q_d)
//! F_u = m11[−k3(u − u_d) − d̂_u − F11]                           (Eq. 19)
//!
//! On the first sample the NTD starts at q_c = q_d with q̇_c = 0, so the two laws give
//! the same commands there and differ from the second sample on.

use super::common::{CommonParams, Gains};
use super::frame::{Demand, Law, PathFollower, Sample};
use super::nominal_rate::BackwardDifference;
use super::observers::{EsoParams, Estimates, Observers};
use crate::error::ParamError;
use crate::model::Dynamics;
use crate::path::Path;
use crate::state::Command;

/// All parameters of the NTD-free law: Controller 1's without the NTD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoBacksteppingParams {
    /// Shared gains (k1, k2, k3, k4 in 1/s), model, limits, T (s), u_d (m/s), Δ (m).
    pub common: CommonParams,
    /// ESO bandwidths, rad/s (`controller.eso.*`).
    pub eso: EsoParams,
}

impl EsoBacksteppingParams {
    /// Table 4 gains and bandwidths (§5.2–5.3).
    pub const fn table4() -> Self {
        Self {
            common: CommonParams::table4(),
            eso: EsoParams::TABLE4,
        }
    }
}

crate::signals! {
    /// The NTD-free law's estimates and the desired pitch rate's difference at t_k.
    pub struct EsoBacksteppingSignals {
        /// ESO estimate d̂_u of the surge uncertainty, m/s².
        d_u_hat: "m/s²",
        /// ESO estimate d̂_w of the heave uncertainty, m/s².
        d_w_hat: "m/s²",
        /// ESO estimate d̂_q of the pitch uncertainty, rad/s².
        d_q_hat: "rad/s²",
        /// ESO estimate d̂_v of the attack-angle rate, rad/s.
        d_v_hat: "rad/s",
        /// Backward difference q̇_d of the desired pitch rate, rad/s².
        q_d_dot: "rad/s²",
    }
}

crate::signals! {
    /// What the NTD-free law carries from one sample to the next.
    pub struct EsoBacksteppingState {
        /// The surge ESO's p_1, m/s².
        p_u as "d_u_hat": "m/s²",
        /// The heave ESO's p_2, m/s².
        p_w as "d_w_hat": "m/s²",
        /// The pitch ESO's p_3, rad/s².
        p_q as "d_q_hat": "rad/s²",
        /// The attack-angle ESO's p_4, rad/s.
        p_v as "d_v_hat": "rad/s",
        /// q_d,k−1, rad/s (0 before the first sample).
        q_d: "rad/s",
    }
}

/// The NTD-free law: Controller 1's ESOs, q̇_d by backward difference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoBacksteppingLaw {
    eso: Observers,
    q_d: BackwardDifference,
    initialised: bool,
}

/// What one sample changes of [`EsoBacksteppingLaw`] ([`Law::Saved`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoBacksteppingSaved {
    p: [f64; 4],
    q_d: BackwardDifference,
    initialised: bool,
}

/// Controller 1 without the NTD over any path `P`.
pub type EsoBackstepping<P> = PathFollower<EsoBacksteppingLaw, P>;

impl Law for EsoBacksteppingLaw {
    type Params = EsoBacksteppingParams;
    type Groups = (EsoParams,);
    type Signals = EsoBacksteppingSignals;
    type State = EsoBacksteppingState;
    const NAME: &'static str = "eso-backstepping";
    const GAINS: Gains<bool> = Gains::ALL;

    fn params(common: CommonParams, (eso,): (EsoParams,)) -> EsoBacksteppingParams {
        EsoBacksteppingParams { common, eso }
    }

    fn common(params: &EsoBacksteppingParams) -> &CommonParams {
        &params.common
    }

    fn new(params: &EsoBacksteppingParams) -> Result<Self, ParamError> {
        Ok(Self {
            eso: Observers::new(&params.eso, params.common.sample_time)?,
            q_d: BackwardDifference::default(),
            initialised: false,
        })
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        params: &EsoBacksteppingParams,
        model: &Dynamics,
        s: &Sample,
        _: &P,
    ) -> Demand<EsoBacksteppingSignals> {
        let (c, g) = (&params.common, &s.g);
        if !self.initialised {
            self.eso.initialise(s);
            self.initialised = true;
        }
        let d: Estimates = self.eso.estimates(s);
        let q_d = g.geometry.c_c * g.s_dot + g.v_los_dot + d.d_v - c.gains.k1 * g.v_e_tilde;
        let q_d_dot = self.q_d.rate(q_d, c.sample_time);
        let a_q = -c.gains.k4 * (s.m.q - q_d) + q_d_dot - d.d_q;
        Demand {
            f_u: c.surge_force(model, &s.body, d.d_u),
            f_q: c.pitch_torque(model, &s.body, a_q),
            q_d,
            signals: EsoBacksteppingSignals {
                d_u_hat: d.d_u,
                d_w_hat: d.d_w,
                d_q_hat: d.d_q,
                d_v_hat: d.d_v,
                q_d_dot,
            },
            actuators: None,
        }
    }

    #[inline]
    fn advance(
        &mut self,
        _: &EsoBacksteppingParams,
        model: &Dynamics,
        s: &Sample,
        demand: &Demand<EsoBacksteppingSignals>,
        applied: &Command,
    ) {
        let nominal = model.accel(&s.body, applied.f_u, applied.f_q);
        self.eso.advance(nominal, s);
        self.q_d.advance(demand.q_d);
    }

    /// The observers' states, the remembered q_d and whether the law has started: not
    /// the bandwidths, so that a retuned law keeps its new ones.
    type Saved = EsoBacksteppingSaved;

    #[inline(always)]
    fn save(&self) -> EsoBacksteppingSaved {
        EsoBacksteppingSaved {
            p: self.eso.state(),
            q_d: self.q_d,
            initialised: self.initialised,
        }
    }

    #[inline(always)]
    fn restore(&mut self, saved: EsoBacksteppingSaved) {
        self.eso.set_state(saved.p);
        self.q_d = saved.q_d;
        self.initialised = saved.initialised;
    }

    #[inline]
    fn state(&self) -> EsoBacksteppingState {
        let [p_u, p_w, p_q, p_v] = self.eso.state();
        EsoBacksteppingState {
            p_u,
            p_w,
            p_q,
            p_v,
            q_d: self.q_d.last(),
        }
    }

    fn reset(&mut self) {
        self.q_d = BackwardDifference::default();
        self.initialised = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{Controller, EsoNtdBackstepping, EsoNtdParams, Measurement};
    use crate::path::SinePath;

    const T: f64 = 0.001;

    fn off_path() -> Measurement {
        Measurement {
            x: 2.0,
            z: 11.0,
            theta: 0.03,
            u: 1.2,
            w: 0.05,
            q: -0.01,
        }
    }

    fn both() -> (EsoBackstepping<SinePath>, EsoNtdBackstepping<SinePath>) {
        (
            EsoBackstepping::new(EsoBacksteppingParams::table4(), SinePath::paper(), 0.0).unwrap(),
            EsoNtdBackstepping::new(EsoNtdParams::table4(), SinePath::paper(), 0.0).unwrap(),
        )
    }

    fn signals<C: Controller>(c: &C) -> [f64; 6] {
        let mut out = [0.0; 6];
        c.write_signals(&mut out);
        out
    }

    #[test]
    fn first_sample_equals_controller_1() {
        // The NTD starts at q_c = q_d, q̇_c = 0; the backward difference is 0 at first.
        let (mut a, mut b) = both();
        let (ca, cb) = (a.step(&off_path()).unwrap(), b.step(&off_path()).unwrap());
        assert_eq!(ca, cb);
        assert_eq!(a.telemetry(), b.telemetry());
        let (sa, sb) = (signals(&a), signals(&b));
        assert_eq!(sa[..4], sb[..4], "d̂_u … d̂_v");
        assert_eq!(sa[4], 0.0, "q̇_d on the first sample");
    }

    #[test]
    fn second_sample_differentiates_q_d_backward_and_keeps_the_estimates() {
        let (mut a, mut b) = both();
        let m2 = Measurement {
            z: 10.9,
            q: 0.0,
            ..off_path()
        };
        a.step(&off_path()).unwrap();
        b.step(&off_path()).unwrap();
        let q_d1 = a.telemetry().q_d;
        a.step(&m2).unwrap();
        b.step(&m2).unwrap();
        let (t, s) = (*a.telemetry(), signals(&a));
        // The observers saw the same measurements and the same applied inputs.
        assert_eq!(s[..4], signals(&b)[..4]);
        assert_eq!(t.q_d, b.telemetry().q_d, "Eq. (12) is the same");
        let q_d_dot = (t.q_d - q_d1) / T;
        assert_eq!(s[4], q_d_dot);
        // F_q = m33[−k4(q − q_d) + q̇_d − d̂_q − F13] + B L sinθ with Table 2's model.
        let (m, p) = (m2, EsoBacksteppingParams::table4().common);
        let f13 = (1017.0 / 4061.0) * m.u * m.w - (490.0 / 4061.0) * m.q;
        let a_q = -p.gains.k4 * (m.q - t.q_d) + q_d_dot - s[2];
        let f_q = 4061.0 * (a_q - f13) + 10690.9 * 0.0065 * libm::sin(m.theta);
        assert!(
            (t.f_q_cmd - f_q).abs() < 1e-9 * f_q.abs().max(1.0),
            "{} vs {f_q}",
            t.f_q_cmd
        );
        assert_ne!(t.f_q_cmd, b.telemetry().f_q_cmd, "the NTD's q_c lags q_d");
    }

    #[test]
    fn reset_forgets_the_previous_q_d() {
        let (mut a, _) = both();
        a.step(&off_path()).unwrap();
        a.step(&off_path()).unwrap();
        a.reset(0.0);
        a.step(&off_path()).unwrap();
        assert_eq!(signals(&a)[4], 0.0);
    }

    #[test]
    fn a_retuned_bandwidth_acts_from_the_next_sample() {
        let (mut a, _) = both();
        a.step(&off_path()).unwrap();
        let mut b = a.clone();
        let mut p = EsoBacksteppingParams::table4();
        p.eso.omega1 = 10.0;
        b.retune(p).unwrap();
        let m = off_path();
        a.step(&m).unwrap();
        b.step(&m).unwrap();
        // d̂_u = p_u + ω1 u with p_u kept: the estimate moves by Δω1·u at once.
        let change = signals(&b)[0] - signals(&a)[0];
        assert!((change - (10.0 - 20.0) * m.u).abs() < 1e-12, "{change}");
    }

    #[test]
    fn bad_bandwidth_names_its_key() {
        let mut p = EsoBacksteppingParams::table4();
        p.eso.omega3 = -1.0;
        let e = EsoBackstepping::new(p, SinePath::paper(), 0.0).unwrap_err();
        assert_eq!(e.key, "controller.eso.omega3");
    }
}
