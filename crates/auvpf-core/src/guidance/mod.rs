//! Guidance: the LOS law (Eq. 8) and its variants for a sea with currents (SPEC §12:
//! integral LOS, adaptive LOS, an error-dependent look-ahead), the virtual target
//! (Eq. 9), and [`Guidance`], the one place where every controller computes its
//! path-following errors.

mod alos;
mod ilos;
mod lookahead;
mod los;
mod virtual_target;

pub use alos::{Alos, AlosSignals};
pub use ilos::{Ilos, IlosSignals, LineOfSight};
pub use lookahead::LookAhead;
pub use los::Los;
pub use virtual_target::VirtualTarget;

use crate::error::{finite, non_negative, positive, ParamError, Violation};
use crate::key::{checks, key, keyed};
use crate::KeyedValue;

use crate::frenet::FrenetErrors;
use crate::math::wrap_angle;
use crate::model::attack_angle;
use crate::path::{Path, PathGeometry};
use crate::signal::{Signal, Signals};
use crate::state::Measurement;

/// Everything the guidance layer knows at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GuidanceState {
    /// Virtual-target geometry at ω_k.
    pub geometry: PathGeometry,
    /// Serret–Frenet errors (Eq. 3).
    pub errors: FrenetErrors,
    /// Attack angle α, rad.
    pub alpha: f64,
    /// Total speed U, m/s.
    pub speed: f64,
    /// Virtual-target speed ṡ (Eq. 9), m/s.
    pub s_dot: f64,
    /// ż_e from Eq. (4), m/s.
    pub z_e_dot: f64,
    /// LOS angle v_LOS (Eq. 8), rad.
    pub v_los: f64,
    /// Analytic v̇_LOS, rad/s.
    pub v_los_dot: f64,
    /// ṽ_e = v_e − v_LOS wrapped, rad.
    pub v_e_tilde: f64,
    /// The rate of the guidance law's own state (ILOS ż_i m/s, ALOS α̂̇ rad/s), 0 for LOS.
    pub state_rate: f64,
}

/// Which line-of-sight law (`controller.guidance.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum GuidanceKind {
    /// Eq. (8): v_LOS = atan(z_e/Δ).
    #[default]
    Los,
    /// Integral LOS.
    Ilos,
    /// Adaptive LOS.
    Alos,
}

/// The guidance law's parameters: the `controller.guidance.*` keys (the fixed
/// look-ahead Δ is `controller.delta`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct GuidanceParams {
    /// The law.
    pub kind: GuidanceKind,
    /// ILOS integral gain κ (dimensionless).
    pub kappa: f64,
    /// ILOS initial integral z_i(0), m.
    pub z_int0: f64,
    /// ALOS adaptation gain γ, rad/(m·s).
    pub gamma: f64,
    /// ALOS projection bound M, rad.
    pub bound: f64,
    /// ALOS initial estimate α̂(0), rad.
    pub alpha_hat0: f64,
    /// Rate γ_Δ of the error-dependent look-ahead, 1/m²; 0 keeps Δ = `controller.delta`.
    pub gamma_delta: f64,
    /// Δ_min of the error-dependent look-ahead, m.
    pub delta_min: f64,
    /// Δ_max of the error-dependent look-ahead, m.
    pub delta_max: f64,
}

// The law's kind is fixed (it chooses the state the guidance carries), and so are
// the initial states z_i(0), α̂(0), read once; the gains and bounds are tunable.
crate::param::keyed_group!(GuidanceParams {
    fixed kind: "",
    tunable kappa: "1",
    fixed z_int0: "m",
    tunable gamma: "rad/(m·s)",
    tunable bound: "rad",
    fixed alpha_hat0: "rad",
    tunable gamma_delta: "1/m²",
    tunable delta_min: "m",
    tunable delta_max: "m",
});

impl GuidanceParams {
    /// Plain LOS with a fixed look-ahead (Eq. 8), as in the paper; the other laws'
    /// parameters at our defaults: κ = 0.5, γ = 0.005 rad/(m·s), M = 20°, and a
    /// look-ahead between 1 and 4 lengths of the paper's vehicle if it is made
    /// error-dependent.
    pub const DEFAULT: Self = Self {
        kind: GuidanceKind::Los,
        kappa: 0.5,
        z_int0: 0.0,
        gamma: 0.005,
        bound: 20.0 * core::f64::consts::PI / 180.0,
        alpha_hat0: 0.0,
        gamma_delta: 0.0,
        delta_min: 5.56,
        delta_max: 22.24,
    };

    /// The law's declared state signals (`z_int`, `alpha_hat`; none for plain LOS).
    pub const fn signals(&self) -> &'static [Signal] {
        match self.kind {
            GuidanceKind::Los => &[],
            GuidanceKind::Ilos => IlosSignals::SIGNALS,
            GuidanceKind::Alos => AlosSignals::SIGNALS,
        }
    }

    /// The initial state of the law.
    const fn initial_state(&self) -> f64 {
        match self.kind {
            GuidanceKind::Los => 0.0,
            GuidanceKind::Ilos => self.z_int0,
            GuidanceKind::Alos => self.alpha_hat0,
        }
    }
}

impl Default for GuidanceParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The line-of-sight law with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
enum LosLaw {
    Los,
    Ilos(Ilos),
    Alos(Alos),
}

/// LOS guidance plus the virtual-target law: shared by all controllers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance {
    /// Eq. (8) with the fixed look-ahead `controller.delta`.
    pub los: Los,
    law: LosLaw,
    lookahead: LookAhead,
    /// The law's state (ILOS z_i m, ALOS α̂ rad; 0 for LOS) and its initial value.
    state: (f64, f64),
    /// Virtual target (holds ω).
    pub target: VirtualTarget,
}

impl Guidance {
    /// The guidance with look-ahead `delta` (m, Eq. 8), law `p`, and the virtual target
    /// `target`; errors name the `controller.guidance.*` key.
    pub fn new(
        delta: KeyedValue,
        p: &GuidanceParams,
        target: VirtualTarget,
    ) -> Result<Self, ParamError> {
        let los = Los::new(delta)?;
        let law = match p.kind {
            GuidanceKind::Los => LosLaw::Los,
            GuidanceKind::Ilos => {
                checks!("controller.guidance", p => {
                    non_negative(kappa),
                    finite(z_int0),
                });
                LosLaw::Ilos(Ilos { kappa: p.kappa })
            }
            GuidanceKind::Alos => {
                checks!("controller.guidance", p => {
                    non_negative(gamma),
                    positive(bound),
                    finite(alpha_hat0),
                });
                if p.alpha_hat0.abs() > p.bound {
                    return Err(ParamError::new(
                        key!("controller.guidance", p.alpha_hat0),
                        p.alpha_hat0,
                        Violation::Other(key!(
                            text "must lie within ±",
                            "controller.guidance",
                            p => bound
                        )),
                    ));
                }
                LosLaw::Alos(Alos {
                    gamma: p.gamma,
                    bound: p.bound,
                })
            }
        };
        checks!("controller.guidance", p => {
            non_negative(gamma_delta),
        });
        let lookahead = if p.gamma_delta > 0.0 {
            LookAhead::error_dependent(
                keyed!("controller.guidance", p.delta_min),
                keyed!("controller.guidance", p.delta_max),
                keyed!("controller.guidance", p.gamma_delta),
            )?
        } else {
            LookAhead::Fixed(delta.value)
        };
        let s0 = p.initial_state();
        Ok(Self {
            los,
            law,
            lookahead,
            state: (s0, s0),
            target,
        })
    }

    /// The law's state at this sample (ILOS z_i m, ALOS α̂ rad; 0 for LOS).
    pub fn state(&self) -> f64 {
        self.state.0
    }

    /// The law's declared state signals ([`GuidanceParams::signals`]).
    pub fn signals(&self) -> &'static [Signal] {
        match self.law {
            LosLaw::Los => &[],
            LosLaw::Ilos(_) => IlosSignals::SIGNALS,
            LosLaw::Alos(_) => AlosSignals::SIGNALS,
        }
    }

    /// Writes `state` (a value of [`Guidance::state`]) as the law's signals into the
    /// start of `out`; returns how many (0 for plain LOS).
    #[inline]
    pub fn write_state(&self, state: f64, out: &mut [f64]) -> usize {
        match self.law {
            LosLaw::Los => 0,
            LosLaw::Ilos(_) => IlosSignals { z_int: state }.write(out),
            LosLaw::Alos(_) => AlosSignals { alpha_hat: state }.write(out),
        }
    }

    /// v_LOS, its analytic rate and the law's state rate, for cross-track error `z_e`
    /// (m) and its rate `z_e_dot` (m/s). (A 3-D controller also uses it for the
    /// horizontal plane, mirrored: χ_LOS = −angle for y_e.)
    #[inline(always)]
    pub fn line_of_sight(&self, z_e: f64, z_e_dot: f64) -> LineOfSight {
        match (&self.law, &self.lookahead) {
            // Eq. (8) exactly as the paper's controller evaluates it.
            (LosLaw::Los, LookAhead::Fixed(_)) => LineOfSight {
                angle: self.los.angle(z_e),
                rate: self.los.rate(z_e, z_e_dot),
                state_rate: 0.0,
            },
            (LosLaw::Los, l) => {
                let (delta, d_delta) = l.at(z_e);
                LineOfSight {
                    angle: crate::elementary::atan(z_e / delta),
                    rate: z_e_dot * (delta - z_e * d_delta) / (delta * delta + z_e * z_e),
                    state_rate: 0.0,
                }
            }
            (LosLaw::Ilos(i), l) => i.line_of_sight(z_e, z_e_dot, self.state.0, l.at(z_e)),
            (LosLaw::Alos(a), l) => a.line_of_sight(z_e, z_e_dot, self.state.0, l.at(z_e)),
        }
    }

    /// SPEC §5 step 5 for the guidance: the virtual target ω and the law's state by
    /// forward Euler with this sample's rates `g`, over `sample_time` s.
    #[inline]
    pub fn advance(&mut self, g: &GuidanceState, sample_time: f64) {
        self.target
            .advance(g.s_dot, g.geometry.domega_ds, sample_time);
        self.advance_law(g.state_rate, sample_time);
    }

    /// The law's own state alone (ILOS z_i, ALOS α̂) by forward Euler with `state_rate`
    /// over `sample_time` s; nothing for LOS.
    #[inline]
    pub fn advance_law(&mut self, state_rate: f64, sample_time: f64) {
        self.state.0 = match &self.law {
            LosLaw::Los => self.state.0,
            LosLaw::Ilos(_) => self.state.0 + sample_time * state_rate,
            LosLaw::Alos(a) => a.advance(self.state.0, state_rate, sample_time),
        };
    }

    /// What [`Guidance::advance`] changes: ω and the law's state.
    #[inline(always)]
    pub fn snapshot(&self) -> (f64, f64) {
        (self.target.omega, self.state.0)
    }

    /// Puts back a [`Guidance::snapshot`] (a refused sample: the controller is as before).
    #[inline(always)]
    pub fn restore(&mut self, snapshot: (f64, f64)) {
        (self.target.omega, self.state.0) = snapshot;
    }

    /// Back to the initial state, the target at ω = `omega0`.
    pub fn reset(&mut self, omega0: f64) {
        self.target.omega = omega0;
        self.state.0 = self.state.1;
    }

    /// Errors, ṡ, v_LOS and v̇_LOS for measurement `m` (SPEC §5 step 2).
    #[inline(always)]
    pub fn evaluate<P: Path>(&self, path: &P, m: &Measurement) -> GuidanceState {
        let geometry = path.geometry(self.target.omega);
        let alpha = attack_angle(m.u, m.w);
        let speed = crate::elementary::sqrt(m.u * m.u + m.w * m.w);
        let errors = FrenetErrors::new(m.x, m.z, m.theta - alpha, &geometry);
        // One sin_cos for Eq. (9)'s cos v_e and Eq. (4)'s sin v_e: the same bits as sin
        // and cos apart (tests/sin_cos_bits.rs), a reduction and a call fewer.
        let (sin_v_e, cos_v_e) = crate::elementary::sin_cos(errors.v_e);
        let s_dot = self.target.s_dot_with_cos(speed, &errors, cos_v_e);
        let z_e_dot = errors.z_e_rate_with_sin(geometry.c_c, s_dot, speed, sin_v_e);
        let los = self.line_of_sight(errors.z_e, z_e_dot);
        GuidanceState {
            geometry,
            errors,
            alpha,
            speed,
            s_dot,
            z_e_dot,
            v_los: los.angle,
            v_los_dot: los.rate,
            v_e_tilde: wrap_angle(errors.v_e - los.angle),
            state_rate: los.state_rate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Δ under `controller.delta`, m.
    fn delta(value: f64) -> KeyedValue {
        KeyedValue::new("controller.delta", value)
    }

    /// k2 under `controller.k2`, 1/s.
    fn k2(value: f64) -> KeyedValue {
        KeyedValue::new("controller.k2", value)
    }

    fn guidance(p: GuidanceParams) -> Guidance {
        Guidance::new(delta(4.0), &p, VirtualTarget::new(k2(1.0), 0.0).unwrap()).unwrap()
    }

    /// v̇_LOS is the exact derivative of v_LOS along any motion: check it against a
    /// central difference of v_LOS(z_e(t), state(t)) with z_e(t) = 1 + 0.3 t and the
    /// law's state following its own rate.
    #[test]
    fn analytic_rates_are_the_derivative_of_the_angle() {
        let base = GuidanceParams::DEFAULT;
        for p in [
            GuidanceParams {
                gamma_delta: 0.2,
                delta_min: 2.0,
                delta_max: 6.0,
                ..base
            },
            GuidanceParams {
                kind: GuidanceKind::Ilos,
                z_int0: 0.7,
                ..base
            },
            GuidanceParams {
                kind: GuidanceKind::Ilos,
                gamma_delta: 0.2,
                delta_min: 2.0,
                delta_max: 6.0,
                ..base
            },
            GuidanceParams {
                kind: GuidanceKind::Alos,
                gamma: 0.3,
                alpha_hat0: 0.05,
                ..base
            },
            GuidanceParams {
                kind: GuidanceKind::Alos,
                gamma: 0.3,
                gamma_delta: 0.2,
                delta_min: 2.0,
                delta_max: 6.0,
                ..base
            },
        ] {
            let g = guidance(p);
            let (z, z_dot, h) = (1.0, 0.3, 1e-5);
            let at = |dt: f64| {
                let los = g.line_of_sight(z, z_dot);
                let mut moved = g;
                moved.state.0 += dt * los.state_rate;
                moved.line_of_sight(z + dt * z_dot, z_dot).angle
            };
            let fd = (at(h) - at(-h)) / (2.0 * h);
            let analytic = g.line_of_sight(z, z_dot).rate;
            assert!(
                (analytic - fd).abs() < 1e-7,
                "{:?}: {analytic} vs {fd}",
                p.kind
            );
        }
    }

    #[test]
    fn plain_los_with_fixed_lookahead_is_eq8_bit_for_bit() {
        let g = guidance(GuidanceParams::DEFAULT);
        let l = g.line_of_sight(0.37, -0.2);
        assert_eq!(l.angle.to_bits(), g.los.angle(0.37).to_bits());
        assert_eq!(l.rate.to_bits(), g.los.rate(0.37, -0.2).to_bits());
    }

    #[test]
    fn ilos_integrates_the_offset_and_alos_stays_within_its_bound() {
        let mut g = guidance(GuidanceParams {
            kind: GuidanceKind::Ilos,
            ..GuidanceParams::DEFAULT
        });
        let state = |z_e: f64, rate: f64| GuidanceState {
            errors: crate::frenet::FrenetErrors {
                z_e,
                ..Default::default()
            },
            state_rate: rate,
            ..Default::default()
        };
        let r = g.line_of_sight(0.5, 0.0).state_rate;
        assert!((r - 4.0 * 0.5 / (16.0 + 0.25)).abs() < 1e-15);
        g.advance(&state(0.5, r), 0.1);
        assert!((g.state() - 0.1 * r).abs() < 1e-15);
        let p = GuidanceParams {
            kind: GuidanceKind::Alos,
            gamma: 100.0,
            bound: 0.1,
            ..GuidanceParams::DEFAULT
        };
        let mut a = guidance(p);
        for _ in 0..1000 {
            let l = a.line_of_sight(2.0, 0.0);
            a.advance(&state(2.0, l.state_rate), 0.01);
            assert!(a.state().abs() <= 0.1, "{}", a.state());
        }
        assert_eq!(a.state(), 0.1, "the estimate did not reach its bound");
        // At the bound the adaptation stops outward but still acts inward.
        assert_eq!(a.line_of_sight(2.0, 0.0).state_rate, 0.0);
        assert!(a.line_of_sight(-2.0, 0.0).state_rate < 0.0);
        a.reset(0.0);
        assert_eq!(a.state(), 0.0);
    }

    #[test]
    fn parameters_are_refused_by_key() {
        let target = VirtualTarget::new(k2(1.0), 0.0).unwrap();
        let with = |p: GuidanceParams| Guidance::new(delta(4.0), &p, target).unwrap_err().key;
        let d = GuidanceParams::DEFAULT;
        assert_eq!(
            with(GuidanceParams {
                kind: GuidanceKind::Ilos,
                kappa: -1.0,
                ..d
            }),
            "controller.guidance.kappa"
        );
        assert_eq!(
            with(GuidanceParams {
                kind: GuidanceKind::Alos,
                bound: 0.0,
                ..d
            }),
            "controller.guidance.bound"
        );
        assert_eq!(
            with(GuidanceParams {
                kind: GuidanceKind::Alos,
                alpha_hat0: 1.0,
                ..d
            }),
            "controller.guidance.alpha_hat0"
        );
        assert_eq!(
            with(GuidanceParams {
                kind: GuidanceKind::Alos,
                gamma: f64::NAN,
                ..d
            }),
            "controller.guidance.gamma"
        );
        assert_eq!(
            with(GuidanceParams {
                gamma_delta: 1.0,
                delta_min: 9.0,
                delta_max: 3.0,
                ..d
            }),
            "controller.guidance.delta_max"
        );
        assert_eq!(
            with(GuidanceParams {
                gamma_delta: -1.0,
                ..d
            }),
            "controller.guidance.gamma_delta"
        );
    }
}
