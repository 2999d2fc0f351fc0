//! Ocean current (SPEC §11, `[ocean.current]`): an irrotational, spatially uniform
//! earth-frame flow whose speed wanders as a first-order Gauss–Markov process.
//!
//! - Speed V(t) = V0 + b(t), ḃ = −b/τ + σ√(2/τ)·w, clamped to [V_min, V_max] (Fossen
//!   2021, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., §8.3:
//!   a first-order Gauss–Markov speed kept within bounds). b starts from its stationary
//!   distribution (the current has been varying before t = 0).
//! - Direction: the flow's elevation angle γ in the vertical plane, positive for an
//!   **upward** flow; z is down, so (V_x, V_z) = V·(cos γ, −sin γ). γ = π is a head
//!   current for a vehicle heading +x.
//! - Body frame: ν_c = Rᵀ(θ)(V_x, V_z) ([`CurrentSample::body`]); the plant integrates
//!   ν_r = ν − ν_c (Fossen 2021, Property 8.1) and η̇ = R(θ)ν_r + (V_x, V_z).
//!
//! **Sampling.** The speed is drawn once per controller sample and held over the sample
//! (like the paper's noise, SPEC §5): [`Current::sample`] is called once at each t_k.
//! Its body-frame components change within the sample only through θ.

use crate::elementary;
use crate::error::ScenarioError;
use crate::gauss_markov::{GaussMarkov, Invalid, Start};
use crate::rng::{streams, Rng};
use serde::{Deserialize, Serialize};

/// `[ocean.current]`. Default: no current (V0 = 0, σ = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CurrentParams {
    /// Mean speed V0 ≥ 0, m/s (`ocean.current.speed`). The direction is `elevation`.
    pub speed: f64,
    /// Flow elevation angle γ, rad, positive for an upward flow (`ocean.current.elevation`);
    /// 0 flows toward +x, π toward −x.
    pub elevation: f64,
    /// Stationary standard deviation σ of the Gauss–Markov part, m/s (`ocean.current.gm_sd`);
    /// 0 keeps the speed constant.
    pub gm_sd: f64,
    /// Correlation time τ of the Gauss–Markov part, s (`ocean.current.gm_tau`); used when
    /// `gm_sd` > 0. Default 60 s (our choice: a visible wander within a 150-s run).
    pub gm_tau: f64,
    /// Lower speed bound V_min ≥ 0, m/s (`ocean.current.min`).
    pub min: f64,
    /// Upper speed bound V_max ≥ V_min, m/s (`ocean.current.max`). Default 5 m/s, above any
    /// open-ocean current (the Gulf Stream peaks near 2.5 m/s).
    pub max: f64,
    /// Seed of the Gauss–Markov stream (`ocean.current.seed`).
    pub seed: u64,
}

impl Default for CurrentParams {
    fn default() -> Self {
        Self {
            speed: 0.0,
            elevation: 0.0,
            gm_sd: 0.0,
            gm_tau: 60.0,
            min: 0.0,
            max: 5.0,
            seed: 1,
        }
    }
}

/// `key` must be finite and ≥ 0.
fn non_negative(key: &str, v: f64) -> Result<(), ScenarioError> {
    if !v.is_finite() {
        return Err(ScenarioError::invalid(
            key,
            format!("must be a finite number (got {v})"),
        ));
    }
    if v < 0.0 {
        return Err(ScenarioError::invalid(
            key,
            format!("must be >= 0 (got {v})"),
        ));
    }
    Ok(())
}

impl CurrentParams {
    /// True when there is no current at all (V0 = 0 and σ = 0).
    pub fn is_off(&self) -> bool {
        self.speed == 0.0 && self.gm_sd == 0.0
    }

    /// Checks every key: finite values, speed, σ and bounds ≥ 0, τ > 0 when σ > 0,
    /// min ≤ max and min ≤ speed ≤ max. Errors name `ocean.current.<key>`.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        non_negative("ocean.current.speed", self.speed)?;
        if !self.elevation.is_finite() {
            return Err(ScenarioError::invalid(
                "ocean.current.elevation",
                format!("must be a finite number (got {})", self.elevation),
            ));
        }
        non_negative("ocean.current.gm_sd", self.gm_sd)?;
        if !self.gm_tau.is_finite() || (self.gm_sd > 0.0 && self.gm_tau <= 0.0) {
            return Err(ScenarioError::invalid(
                "ocean.current.gm_tau",
                format!(
                    "must be a finite number > 0 when gm_sd > 0 (got {})",
                    self.gm_tau
                ),
            ));
        }
        non_negative("ocean.current.min", self.min)?;
        non_negative("ocean.current.max", self.max)?;
        if self.min > self.max {
            return Err(ScenarioError::invalid(
                "ocean.current.min",
                format!("min = {} exceeds max = {}", self.min, self.max),
            ));
        }
        if self.speed < self.min || self.speed > self.max {
            return Err(ScenarioError::invalid(
                "ocean.current.speed",
                format!(
                    "{} is outside [min, max] = [{}, {}]; widen ocean.current.min/max",
                    self.speed, self.min, self.max
                ),
            ));
        }
        Ok(())
    }
}

/// The current during one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CurrentSample {
    /// Speed V, m/s (after clamping).
    pub speed: f64,
    /// Earth-frame V_x = V cos γ, m/s (forward).
    pub vx: f64,
    /// Earth-frame V_z = −V sin γ, m/s (down).
    pub vz: f64,
}

impl CurrentSample {
    /// The body-frame current ν_c = (u_c, w_c) = Rᵀ(θ)(V_x, V_z), m/s, given (sin θ, cos θ).
    #[inline]
    pub fn body(&self, sin_cos_theta: (f64, f64)) -> (f64, f64) {
        super::earth_to_body(sin_cos_theta, (self.vx, self.vz))
    }

    /// The rate of the body-frame current at pitch rate `q` (rad/s) for this (held)
    /// earth-frame current: d/dt Rᵀ(θ)V = q·(−w_c, u_c), m/s². For a plant that keeps ν
    /// as its state and needs ν̇_r = ν̇ − ν̇_c.
    #[inline]
    pub fn body_rate(&self, sin_cos_theta: (f64, f64), q: f64) -> (f64, f64) {
        let (uc, wc) = self.body(sin_cos_theta);
        (-q * wc, q * uc)
    }
}

/// The current of a run: call [`Current::sample`] once per controller sample.
#[derive(Debug, Clone)]
pub struct Current {
    params: CurrentParams,
    /// (cos γ, −sin γ).
    direction: (f64, f64),
    /// The Gauss–Markov part b (m/s), None when σ = 0.
    gm: Option<GaussMarkov>,
}

impl Current {
    /// The current of `params` sampled every `sample_time` s; validates `params`.
    pub fn new(params: &CurrentParams, sample_time: f64) -> Result<Self, ScenarioError> {
        params.validate()?;
        let gm = if params.gm_sd > 0.0 {
            let rng = Rng::stream(params.seed, streams::CURRENT);
            Some(
                GaussMarkov::new(
                    params.gm_sd,
                    params.gm_tau,
                    sample_time,
                    Start::Stationary,
                    rng,
                )
                .map_err(|e| match e {
                    Invalid::Step(v) => ScenarioError::invalid(
                        "sample_time",
                        format!("must be a finite number > 0 (got {v})"),
                    ),
                    Invalid::Sd(v) => {
                        ScenarioError::invalid("ocean.current.gm_sd", format!("invalid ({v})"))
                    }
                    Invalid::Tau(v) => {
                        ScenarioError::invalid("ocean.current.gm_tau", format!("invalid ({v})"))
                    }
                })?,
            )
        } else {
            None
        };
        let (s, c) = elementary::sin_cos(params.elevation);
        Ok(Self {
            params: *params,
            direction: (c, -s),
            gm,
        })
    }

    /// True when there is no current (every sample is zero).
    pub fn is_off(&self) -> bool {
        self.params.is_off()
    }

    /// The current at t_k for the k-th call (k = 0, 1, …; t_0 = 0 gives the stationary
    /// initial draw), held over [t_k, t_{k+1}); then advances the Gauss–Markov part to
    /// t_{k+1}. Allocation-free; one normal draw per call when σ > 0, none otherwise.
    #[inline]
    pub fn sample(&mut self) -> CurrentSample {
        let b = match &mut self.gm {
            Some(gm) => {
                let b = gm.value();
                gm.step();
                b
            }
            None => 0.0,
        };
        let speed = (self.params.speed + b).clamp(self.params.min, self.params.max);
        CurrentSample {
            speed,
            vx: speed * self.direction.0,
            vz: speed * self.direction.1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(e: ScenarioError) -> String {
        match e {
            ScenarioError::Invalid { key, .. } => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn default_is_exactly_zero() {
        let mut c = Current::new(&CurrentParams::default(), 0.001).unwrap();
        assert!(c.is_off());
        for _ in 0..100 {
            assert_eq!(c.sample(), CurrentSample::default());
        }
    }

    #[test]
    fn direction_follows_the_elevation_convention() {
        // γ > 0 is an upward flow: V_z < 0 with z down.
        let p = CurrentParams {
            speed: 0.5,
            elevation: 0.2,
            ..Default::default()
        };
        let s = Current::new(&p, 0.001).unwrap().sample();
        assert!((s.vx - 0.5 * 0.2f64.cos()).abs() < 1e-15);
        assert!((s.vz + 0.5 * 0.2f64.sin()).abs() < 1e-15);
        let head = CurrentParams {
            speed: 0.5,
            elevation: std::f64::consts::PI,
            ..Default::default()
        };
        let s = Current::new(&head, 0.001).unwrap().sample();
        assert!((s.vx + 0.5).abs() < 1e-15 && s.vz.abs() < 1e-15);
        // At zero pitch the body current is the earth current; a nose-up vehicle in a
        // level current sees part of it as downward body flow (w_c > 0).
        let level = CurrentSample {
            speed: 1.0,
            vx: 1.0,
            vz: 0.0,
        };
        assert_eq!(level.body((0.0, 1.0)), (1.0, 0.0));
        let (uc, wc) = level.body(0.1f64.sin_cos());
        assert!((uc - 0.1f64.cos()).abs() < 1e-15 && (wc - 0.1f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn body_rate_is_the_derivative_of_the_body_current() {
        let s = CurrentSample {
            speed: 0.8,
            vx: 0.7,
            vz: -0.3,
        };
        let (theta, q, h) = (0.2f64, 0.3, 1e-6);
        let plus = s.body((theta + q * h).sin_cos());
        let minus = s.body((theta - q * h).sin_cos());
        let (du, dw) = s.body_rate(theta.sin_cos(), q);
        assert!(((plus.0 - minus.0) / (2.0 * h) - du).abs() < 1e-8);
        assert!(((plus.1 - minus.1) / (2.0 * h) - dw).abs() < 1e-8);
    }

    /// The speed's statistics over a long run: mean V0, sd σ (no clamping at these
    /// values: V0 ± 8σ lies within [0, 5]), lag-τ correlation e^{−1}. Record 4000 τ
    /// at T = 0.1 s; bounds are 5 standard errors (sd of the mean σ√(2τ/D) = 0.022σ,
    /// of the variance ratio √(2τ/D) = 2.2 %, of r(τ) √((1 − 3e^{−2})τ/D) = 0.012).
    #[test]
    fn speed_statistics_and_clamping() {
        let p = CurrentParams {
            speed: 1.0,
            gm_sd: 0.1,
            gm_tau: 20.0,
            seed: 3,
            ..Default::default()
        };
        let dt = 0.1;
        let mut c = Current::new(&p, dt).unwrap();
        let n = (4000.0 * p.gm_tau / dt) as usize;
        let v: Vec<f64> = (0..n).map(|_| c.sample().speed).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let lag = (p.gm_tau / dt) as usize;
        let r = v
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / ((n - lag) as f64 * var);
        let d_over_tau = 4000.0f64;
        let (se_m, se_v, se_r) = (
            (2.0 / d_over_tau).sqrt() * p.gm_sd,
            (2.0 / d_over_tau).sqrt(),
            ((1.0 - 3.0 * (-2.0f64).exp()) / d_over_tau).sqrt(),
        );
        eprintln!(
            "current: mean {mean:.4} (1 ± {:.4}), sd/σ {:.4}, var/σ² {:.4} (1 ± {:.4}), r(τ) {r:.4} (0.3679 ± {:.4})",
            5.0 * se_m,
            var.sqrt() / p.gm_sd,
            var / (p.gm_sd * p.gm_sd),
            5.0 * se_v,
            5.0 * se_r
        );
        assert!((mean - 1.0).abs() < 5.0 * se_m);
        assert!((var / (p.gm_sd * p.gm_sd) - 1.0).abs() < 5.0 * se_v);
        assert!((r - (-1.0f64).exp()).abs() < 5.0 * se_r);

        // Clamped: V0 = 0.1 with σ = 0.5 spends much time at the bound 0.
        let clamped = CurrentParams {
            speed: 0.1,
            gm_sd: 0.5,
            gm_tau: 1.0,
            max: 0.6,
            ..Default::default()
        };
        let mut c = Current::new(&clamped, 0.1).unwrap();
        let v: Vec<f64> = (0..20_000).map(|_| c.sample().speed).collect();
        assert!(v.iter().all(|&x| (0.0..=0.6).contains(&x)));
        assert!(v.iter().filter(|&&x| x == 0.0).count() > 1000);
        assert!(v.iter().filter(|&&x| x == 0.6).count() > 100);
    }

    #[test]
    fn seeded_and_independent_of_the_step_count_before_it() {
        let p = CurrentParams {
            speed: 1.0,
            gm_sd: 0.1,
            ..Default::default()
        };
        let mut a = Current::new(&p, 0.001).unwrap();
        let mut b = Current::new(&p, 0.001).unwrap();
        for _ in 0..1000 {
            assert_eq!(a.sample(), b.sample());
        }
        let mut c = Current::new(&CurrentParams { seed: 2, ..p }, 0.001).unwrap();
        assert_ne!(Current::new(&p, 0.001).unwrap().sample(), c.sample());
    }

    #[test]
    fn every_bad_key_is_named() {
        let bad = |f: fn(&mut CurrentParams)| {
            let mut p = CurrentParams::default();
            f(&mut p);
            key_of(p.validate().unwrap_err())
        };
        assert_eq!(bad(|p| p.speed = -1.0), "ocean.current.speed");
        assert_eq!(bad(|p| p.speed = f64::NAN), "ocean.current.speed");
        assert_eq!(
            bad(|p| p.elevation = f64::INFINITY),
            "ocean.current.elevation"
        );
        assert_eq!(bad(|p| p.gm_sd = -0.1), "ocean.current.gm_sd");
        assert_eq!(
            bad(|p| {
                p.gm_sd = 0.1;
                p.gm_tau = 0.0
            }),
            "ocean.current.gm_tau"
        );
        assert_eq!(bad(|p| p.gm_tau = f64::NAN), "ocean.current.gm_tau");
        assert_eq!(bad(|p| p.min = -0.5), "ocean.current.min");
        assert_eq!(
            bad(|p| {
                p.min = 2.0;
                p.max = 1.0
            }),
            "ocean.current.min"
        );
        assert_eq!(bad(|p| p.max = f64::NAN), "ocean.current.max");
        assert_eq!(bad(|p| p.speed = 6.0), "ocean.current.speed");
        // τ = 0 is fine while σ = 0 (the key is only meaningful when on).
        let p = CurrentParams {
            gm_tau: 0.0,
            ..Default::default()
        };
        p.validate().unwrap();
        let e = Current::new(
            &CurrentParams {
                gm_sd: 0.1,
                ..Default::default()
            },
            0.0,
        )
        .unwrap_err();
        assert_eq!(key_of(e), "sample_time");
    }
}
