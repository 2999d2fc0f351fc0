//! The four reduced-order ESOs of Eq. (6a–d) as one bank, shared by the laws that
//! estimate the lumped uncertainties (Controller 1 and its NTD-free ablation).
//!
//! d̂_u, d̂_w, d̂_q observe the surge, heave and pitch velocities (m/s², m/s², rad/s²);
//! d̂_v observes the attack-angle rate through v_e (rad/s), with the sign of Eq. (6d).

use super::frame::Sample;
use crate::error::ParamError;
use crate::key::key;
use crate::model::Accel;
use crate::observer::ReducedOrderEso;

/// Bandwidths of the four ESOs (Eq. 6a–d), rad/s: the `controller.eso.*` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct EsoParams {
    /// ω1 (surge, d_u), rad/s.
    pub omega1: f64,
    /// ω2 (heave, d_w), rad/s.
    pub omega2: f64,
    /// ω3 (pitch, d_q), rad/s.
    pub omega3: f64,
    /// ω4 (attack-angle rate, d_v), rad/s.
    pub omega4: f64,
}

crate::param::keyed_group!(EsoParams {
    tunable omega1: "rad/s",
    tunable omega2: "rad/s",
    tunable omega3: "rad/s",
    tunable omega4: "rad/s",
});

impl EsoParams {
    /// Table 3: ω1 = ω2 = ω3 = 20, ω4 = 5 rad/s.
    pub const TABLE3: Self = Self {
        omega1: 20.0,
        omega2: 20.0,
        omega3: 20.0,
        omega4: 5.0,
    };
    /// Table 4: ω1 = ω2 = ω3 = 20, ω4 = 0.5 rad/s.
    pub const TABLE4: Self = Self {
        omega4: 0.5,
        ..Self::TABLE3
    };
}

impl Default for EsoParams {
    fn default() -> Self {
        Self::TABLE4
    }
}

/// The estimates of the bank at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Estimates {
    /// d̂_u, m/s².
    pub(super) d_u: f64,
    /// d̂_w, m/s².
    pub(super) d_w: f64,
    /// d̂_q, rad/s².
    pub(super) d_q: f64,
    /// d̂_v, rad/s.
    pub(super) d_v: f64,
}

/// The observers of Eq. (6a–d).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Observers {
    u: ReducedOrderEso,
    w: ReducedOrderEso,
    q: ReducedOrderEso,
    v: ReducedOrderEso,
}

impl Observers {
    /// The bank with bandwidths `e` at sample time `t_s` s; errors name
    /// `controller.eso.omega1` … `omega4`.
    pub(super) fn new(e: &EsoParams, t_s: f64) -> Result<Self, ParamError> {
        Ok(Self {
            u: ReducedOrderEso::new(key!("controller.eso", e.omega1), e.omega1, t_s)?,
            w: ReducedOrderEso::new(key!("controller.eso", e.omega2), e.omega2, t_s)?,
            q: ReducedOrderEso::new(key!("controller.eso", e.omega3), e.omega3, t_s)?,
            v: ReducedOrderEso::new(key!("controller.eso", e.omega4), e.omega4, t_s)?,
        })
    }

    /// Starts every observer at the first sample's outputs (zero estimates).
    pub(super) fn initialise(&mut self, s: &Sample) {
        self.u.initialise(s.m.u);
        self.w.initialise(s.m.w);
        self.q.initialise(s.m.q);
        self.v.initialise(s.g.errors.v_e);
    }

    /// The estimates at sample `s`.
    #[inline]
    pub(super) fn estimates(&self, s: &Sample) -> Estimates {
        Estimates {
            d_u: self.u.estimate(s.m.u),
            d_w: self.w.estimate(s.m.w),
            d_q: self.q.estimate(s.m.q),
            d_v: -self.v.estimate(s.g.errors.v_e),
        }
    }

    /// Advances every observer with `nominal`, the nominal model's accelerations under
    /// the applied (saturated) inputs: the known parts b_i (SPEC §4). The caller makes it
    /// (`model.accel(&s.body, applied.f_u, applied.f_q)`, or with a sin θ it already has).
    #[inline]
    pub(super) fn advance(&mut self, nominal: Accel, s: &Sample) {
        let (m, g) = (&s.m, &s.g);
        self.u.advance(m.u, nominal.u);
        self.w.advance(m.w, nominal.w);
        self.q.advance(m.q, nominal.q);
        self.v.advance(g.errors.v_e, m.q - g.geometry.c_c * g.s_dot);
    }

    /// The auxiliary states (p_1 … p_4).
    #[inline]
    pub(super) fn state(&self) -> [f64; 4] {
        [
            self.u.state(),
            self.w.state(),
            self.q.state(),
            self.v.state(),
        ]
    }

    /// Puts back the auxiliary states `p` of [`Observers::state`].
    #[inline]
    pub(super) fn set_state(&mut self, p: [f64; 4]) {
        self.u.set_state(p[0]);
        self.w.set_state(p[1]);
        self.q.set_state(p[2]);
        self.v.set_state(p[3]);
    }
}
