//! Disturbance models of the paper's scenarios (SPEC §7): Eq. (35) forces and the
//! segmented accelerations of §5.3, Case 1 and Case 2 (with seeded noise).

use crate::elementary;
use crate::rng::Rng;
use auvpf_core::model::{Accel, BodyState, VehicleParams};

/// Time at which the §5.3 disturbances switch segment, s.
pub const CASE_SWITCH_TIME: f64 = 75.0;
/// Standard deviation of `normrnd(0, 0.01)` in Case 2.
pub const CASE2_SIGMA: f64 = 0.01;

/// The noise of one sample: Case 2's `normrnd(0, 0.01)` draws, in the fixed order
/// [u amplitude, u phase, w amplitude, w phase, q amplitude, q phase]. After t = 75 s
/// the u, w, q formulas use the amplitude draws (indices 0, 2, 4).
pub type SampleNoise = [f64; 6];

/// External disturbance applied to the plant as extra body accelerations.
#[derive(Debug, Clone)]
pub enum Disturbance {
    /// No disturbance.
    None,
    /// Eq. (35): forces computed with the nominal masses, divided by the true masses.
    Eq35 {
        /// The controller's nominal model (the forces use its m11, m22, m33).
        nominal: VehicleParams,
        /// The true plant (its masses turn forces into accelerations).
        plant: VehicleParams,
    },
    /// §5.3 Case 1: segmented accelerations.
    Case1,
    /// §5.3 Case 2: Case 1's shape with Gaussian noise drawn every sample.
    Case2 {
        /// Seeded generator, advanced once per sample.
        rng: Rng,
    },
}

impl Disturbance {
    /// Draws this sample's noise (a no-op for noiseless kinds), SPEC §5.
    #[inline]
    pub fn draw_noise(&mut self) -> SampleNoise {
        match self {
            Disturbance::Case2 { rng } => core::array::from_fn(|_| rng.normal(0.0, CASE2_SIGMA)),
            _ => [0.0; 6],
        }
    }

    /// Extra accelerations (u̇, ẇ, q̇) at time `t` s and body state `s`, with this sample's noise.
    pub fn accel(&self, t: f64, s: &BodyState, n: &SampleNoise) -> Accel {
        self.accel_at(&self.at(t), s, auvpf_core::math::sin_cos(s.theta), n)
    }

    /// What the disturbance needs of the time `t` s, to be given to
    /// [`Disturbance::accel_at`] for any state at that time.
    #[inline]
    pub fn at(&self, t: f64) -> DisturbanceTime {
        let eq35_f = match self {
            Disturbance::Eq35 { .. } => eq35_profile(t),
            _ => 0.0,
        };
        DisturbanceTime { t, eq35_f }
    }

    /// [`Disturbance::accel`] at `time` = [`Disturbance::at`]`(t)`, for a caller that
    /// already has (sin θ, cos θ) of `s.theta`. Inlined always: RK4 calls it at every
    /// stage, and as a call it cost its arguments' trip through memory each time.
    #[inline(always)]
    pub fn accel_at(
        &self,
        time: &DisturbanceTime,
        s: &BodyState,
        sin_cos_theta: (f64, f64),
        n: &SampleNoise,
    ) -> Accel {
        match self {
            Disturbance::None => Accel::default(),
            Disturbance::Eq35 { nominal, plant } => {
                eq35(time.eq35_f, sin_cos_theta, &Eq35Kind::of(nominal, plant))
            }
            Disturbance::Case1 => case1(time.t, s),
            Disturbance::Case2 { .. } => case2(time.t, s, n),
        }
    }
}

/// One disturbance kind known at compile time: what [`Disturbance::at`] and
/// [`Disturbance::accel_at`] do for that kind, without their `match`. A plant that
/// integrates a whole sample takes the kind once ([`Disturbance::with_kind`]) and is
/// compiled once per kind, so its RK4 stages call the kind's arithmetic directly (the
/// match on the kind at every stage kept the stage out of line, its operands through
/// memory). The arithmetic is the same functions' ([`eq35`], [`case1`], [`case2`]):
/// every result is the same bits.
pub(crate) trait Kind: Copy {
    /// [`Disturbance::at`] for this kind.
    fn at(&self, t: f64) -> DisturbanceTime;
    /// [`Disturbance::accel_at`] for this kind.
    fn accel_at(
        &self,
        time: &DisturbanceTime,
        s: &BodyState,
        sin_cos_theta: (f64, f64),
        n: &SampleNoise,
    ) -> Accel;
}

/// What runs once per [`Kind`]: [`Disturbance::with_kind`] calls [`ForKind::run`] with
/// the disturbance's kind.
pub(crate) trait ForKind {
    /// What the run returns.
    type Out;
    /// Runs with the kind `kind`.
    fn run<K: Kind>(self, kind: K) -> Self::Out;
}

/// [`Disturbance::None`] as a [`Kind`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct NoneKind;

/// [`Disturbance::Eq35`] as a [`Kind`]: Eq. (35)'s force factors of the nominal
/// masses, taken once for a whole sample instead of at every RK4 stage (the same
/// products: `-0.2 * m11 * cos θ` is `(-0.2 * m11) * cos θ`), and the true masses.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Eq35Kind<'a> {
    /// −0.2 m11 of the nominal model, kg.
    surge: f64,
    /// 0.1 m22 of the nominal model, kg.
    heave: f64,
    /// −0.1 m33 of the nominal model, kg·m².
    pitch: f64,
    /// The true parameters (their m11, m22, m33).
    plant: &'a VehicleParams,
}

impl<'a> Eq35Kind<'a> {
    /// The factors of the nominal parameters `nom` and the true ones `plant`.
    #[inline(always)]
    fn of(nom: &VehicleParams, plant: &'a VehicleParams) -> Self {
        Self {
            surge: -0.2 * nom.m11,
            heave: 0.1 * nom.m22,
            pitch: -0.1 * nom.m33,
            plant,
        }
    }
}

/// [`Disturbance::Case1`] as a [`Kind`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Case1Kind;

/// [`Disturbance::Case2`] as a [`Kind`] (the sample's noise comes with each call).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Case2Kind;

impl Kind for NoneKind {
    #[inline(always)]
    fn at(&self, t: f64) -> DisturbanceTime {
        DisturbanceTime { t, eq35_f: 0.0 }
    }
    #[inline(always)]
    fn accel_at(
        &self,
        _: &DisturbanceTime,
        _: &BodyState,
        _: (f64, f64),
        _: &SampleNoise,
    ) -> Accel {
        Accel::default()
    }
}

impl Kind for Eq35Kind<'_> {
    #[inline(always)]
    fn at(&self, t: f64) -> DisturbanceTime {
        DisturbanceTime {
            t,
            eq35_f: eq35_profile(t),
        }
    }
    #[inline(always)]
    fn accel_at(
        &self,
        time: &DisturbanceTime,
        _: &BodyState,
        sin_cos_theta: (f64, f64),
        _: &SampleNoise,
    ) -> Accel {
        eq35(time.eq35_f, sin_cos_theta, self)
    }
}

impl Kind for Case1Kind {
    #[inline(always)]
    fn at(&self, t: f64) -> DisturbanceTime {
        DisturbanceTime { t, eq35_f: 0.0 }
    }
    #[inline(always)]
    fn accel_at(
        &self,
        time: &DisturbanceTime,
        s: &BodyState,
        _: (f64, f64),
        _: &SampleNoise,
    ) -> Accel {
        case1(time.t, s)
    }
}

impl Kind for Case2Kind {
    #[inline(always)]
    fn at(&self, t: f64) -> DisturbanceTime {
        DisturbanceTime { t, eq35_f: 0.0 }
    }
    #[inline(always)]
    fn accel_at(
        &self,
        time: &DisturbanceTime,
        s: &BodyState,
        _: (f64, f64),
        n: &SampleNoise,
    ) -> Accel {
        case2(time.t, s, n)
    }
}

impl Disturbance {
    /// Runs `v` with this disturbance's [`Kind`] (one `match` for a whole sample).
    #[inline(always)]
    pub(crate) fn with_kind<V: ForKind>(&self, v: V) -> V::Out {
        match self {
            Disturbance::None => v.run(NoneKind),
            Disturbance::Eq35 { nominal, plant } => v.run(Eq35Kind::of(nominal, plant)),
            Disturbance::Case1 => v.run(Case1Kind),
            Disturbance::Case2 { .. } => v.run(Case2Kind),
        }
    }
}

/// The time-only part of a disturbance at one instant, evaluated once and shared by
/// every evaluation at that time (RK4's second and third stages are both at t + h/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceTime {
    /// t, s.
    pub t: f64,
    /// Eq. (35)'s f(t) = 1 + 0.1 sin 2t (0 for the other kinds).
    eq35_f: f64,
}

/// f(t) = 1 + 0.1 sin 2t of Eq. (35).
#[inline]
fn eq35_profile(t: f64) -> f64 {
    1.0 + 0.1 * elementary::sin(2.0 * t)
}

/// Eq. (35): ΔF_u = (−0.2 m11 cos θ − 0.1 m22 sin θ) f, ΔF_w = (−0.2 m11 sin θ + 0.1 m22
/// cos θ) f, ΔF_q = −0.1 m33 f with the nominal masses (N, N·m), as accelerations of the
/// true plant (divided by its masses), for f = f(t) ([`eq35_profile`]) and (sin θ, cos θ).
#[inline]
fn eq35(f: f64, (s, c): (f64, f64), k: &Eq35Kind<'_>) -> Accel {
    let df_u = (k.surge * c - k.heave * s) * f;
    let df_w = (k.surge * s + k.heave * c) * f;
    let df_q = k.pitch * f;
    Accel {
        u: df_u / k.plant.m11,
        w: df_w / k.plant.m22,
        q: df_q / k.plant.m33,
    }
}

/// §5.3 Case 1.
fn case1(t: f64, s: &BodyState) -> Accel {
    if t < CASE_SWITCH_TIME {
        Accel {
            u: 0.03 * elementary::sin(0.1 * t - 0.1),
            w: 0.03 * elementary::sin(0.1 * t - 0.2),
            q: 0.03 * elementary::cos(0.1 * t + 0.1),
        }
    } else {
        let (u, w, q) = (s.u, s.w, s.q);
        Accel {
            u: 0.03 * u * elementary::cos(0.1 * t) + 0.04 * elementary::sin(0.2 * t) + 0.03 * u * u
                - 0.03,
            w: 0.04 * w * elementary::sin(0.1 * t) + 0.03 * elementary::cos(0.1 * t)
                - 0.03 * w * w
                - 0.03,
            q: 0.03 * q * elementary::cos(0.1 * t) + 0.04 * elementary::sin(0.2 * t) - 0.03 * q * q
                + 0.03,
        }
    }
}

/// §5.3 Case 2, as printed: noisy amplitude and phase before 75 s, additive noise after.
fn case2(t: f64, s: &BodyState, n: &SampleNoise) -> Accel {
    if t < CASE_SWITCH_TIME {
        Accel {
            u: (0.03 + n[0]) * elementary::sin(0.1 * t - 0.1 + n[1]),
            w: (0.03 + n[2]) * elementary::sin(0.1 * t - 0.2 + n[3]),
            q: (0.03 + n[4]) * elementary::cos(0.1 * t + 0.1 + n[5]),
        }
    } else {
        let (u, w, q) = (s.u, s.w, s.q);
        Accel {
            u: 0.03 * u * elementary::cos(0.1 * t) + 0.04 * elementary::sin(0.2 * t) + 0.03 * u * u
                - n[0],
            w: 0.04 * w * elementary::sin(0.1 * t) + 0.03 * elementary::cos(0.1 * t)
                - 0.03 * w * w
                - n[2],
            q: 0.03 * q * elementary::cos(0.1 * t) + 0.04 * elementary::sin(0.2 * t) - 0.03 * q * q
                + n[4],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(u: f64, w: f64, q: f64) -> BodyState {
        BodyState {
            theta: 0.0,
            u,
            w,
            q,
        }
    }

    #[test]
    fn case1_hand_values() {
        let a = Disturbance::Case1.accel(10.0, &state(2.0, 0.1, 0.01), &[0.0; 6]);
        assert!((a.u - 0.03 * 0.9f64.sin()).abs() < 1e-15);
        assert!((a.q - 0.03 * 1.1f64.cos()).abs() < 1e-15);
        let a = Disturbance::Case1.accel(80.0, &state(2.0, 0.1, 0.01), &[0.0; 6]);
        let u = 0.06 * 8f64.cos() + 0.04 * 16f64.sin() + 0.12 - 0.03;
        assert!((a.u - u).abs() < 1e-15);
    }

    #[test]
    fn case2_without_noise_matches_case1_before_switch() {
        let s = state(1.0, 0.2, 0.0);
        for t in [0.0, 30.0, 74.9] {
            let (a, b) = (
                Disturbance::Case1.accel(t, &s, &[0.0; 6]),
                case2(t, &s, &[0.0; 6]),
            );
            assert_eq!(a, b);
        }
    }

    #[test]
    fn case2_noise_is_seeded_and_scaled() {
        let mut d = Disturbance::Case2 { rng: Rng::seed(3) };
        let mut e = Disturbance::Case2 { rng: Rng::seed(3) };
        let draws: Vec<SampleNoise> = (0..5000).map(|_| d.draw_noise()).collect();
        assert_eq!(draws[17], {
            for _ in 0..17 {
                e.draw_noise();
            }
            e.draw_noise()
        });
        let all: Vec<f64> = draws.iter().flatten().copied().collect();
        let sd = (all.iter().map(|x| x * x).sum::<f64>() / all.len() as f64).sqrt();
        assert!((sd - CASE2_SIGMA).abs() < 0.0005, "{sd}");
        assert_eq!(Disturbance::Case1.draw_noise(), [0.0; 6]);
    }

    /// Each [`Kind`] (what the calm plant's step is compiled with) gives exactly the
    /// bits of the dynamic [`Disturbance::at`] and [`Disturbance::accel_at`] (what the
    /// sea and 6-DOF plants call), on both sides of the 75-s switch, with noise.
    #[test]
    fn each_kind_is_the_dynamic_disturbance_bit_for_bit() {
        struct Check<'a> {
            d: &'a Disturbance,
        }
        impl ForKind for Check<'_> {
            type Out = usize;
            fn run<K: Kind>(self, kind: K) -> usize {
                let mut checked = 0;
                let noise = [0.004, -0.002, 0.011, 0.0, -0.007, 0.003];
                for t in [0.0, 0.005, 12.34, 74.995, 75.0, 80.0, 149.99] {
                    let (a, b) = (self.d.at(t), kind.at(t));
                    assert_eq!(a.t.to_bits(), b.t.to_bits());
                    assert_eq!(a.eq35_f.to_bits(), b.eq35_f.to_bits(), "t = {t}");
                    for (theta, u, w, q) in [(0.0, 0.0, 0.0, 0.0), (-0.3, 2.0, 0.1, 0.02)] {
                        let s = BodyState { theta, u, w, q };
                        let trig = auvpf_core::math::sin_cos(theta);
                        let (x, y) = (
                            self.d.accel_at(&a, &s, trig, &noise),
                            kind.accel_at(&b, &s, trig, &noise),
                        );
                        for (x, y) in [(x.u, y.u), (x.w, y.w), (x.q, y.q)] {
                            assert_eq!(x.to_bits(), y.to_bits(), "{:?} t = {t}", self.d);
                        }
                        checked += 1;
                    }
                }
                checked
            }
        }
        let nom = VehicleParams::table2();
        let mut plant = nom;
        plant.m22 *= 1.2;
        for d in [
            Disturbance::None,
            Disturbance::Eq35 {
                nominal: nom,
                plant,
            },
            Disturbance::Case1,
            Disturbance::Case2 { rng: Rng::seed(1) },
        ] {
            assert_eq!(d.with_kind(Check { d: &d }), 14);
        }
    }

    #[test]
    fn eq35_uses_nominal_forces_over_true_masses() {
        let nom = VehicleParams::table2();
        let mut plant = nom;
        plant.m11 *= 0.8;
        let d = Disturbance::Eq35 {
            nominal: nom,
            plant,
        };
        let a = d.accel(0.0, &state(0.0, 0.0, 0.0), &[0.0; 6]);
        assert!((a.u - (-0.2 * 1116.0) / (0.8 * 1116.0)).abs() < 1e-15);
        assert!((a.w - 0.1).abs() < 1e-15);
        assert!((a.q + 0.1).abs() < 1e-15);
    }
}
