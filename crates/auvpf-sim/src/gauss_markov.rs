//! First-order Gauss–Markov process (SPEC §11): the slowly varying part of the ocean
//! current's speed and of sensor biases.
//!
//! Continuous time: ḃ = −b/τ + σ√(2/τ)·w(t), w unit white noise, so b is stationary
//! with standard deviation σ and autocorrelation e^{−|Δt|/τ}. Sampled every Δt, its
//! **exact** discretisation (no Euler error, for any Δt/τ) is
//!
//!   b_{k+1} = φ b_k + σ √(1 − φ²) n_k,  φ = e^{−Δt/τ},  n_k ~ N(0, 1) i.i.d.,
//!
//! so the statistics do not depend on the step: the same σ and the same e^{−Δt/τ}
//! correlation at Δt = 1 ms and at Δt = 10 ms (tested). √(1 − φ²) is computed as
//! √(−expm1(−2Δt/τ)), accurate also for Δt ≪ τ.
//!
//! The process starts either from its stationary distribution (b_0 ~ N(0, σ²): the
//! ocean current, which has been varying long before t = 0) or from 0 (sensor bias
//! drift after a calibration at t = 0); see [`Start`].

use crate::elementary;
use crate::rng::Rng;

/// How a [`GaussMarkov`] process starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// b_0 ~ N(0, σ²): stationary from the first sample on.
    Stationary,
    /// b_0 = 0: the variance grows as σ²(1 − e^{−2t/τ}).
    Zero,
}

/// A parameter a [`GaussMarkov`] process refuses, with its value; the caller names
/// the dotted key (`ocean.current.gm_sd`, `sensors.q.bias_tau`, …).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Invalid {
    /// σ negative or not finite.
    Sd(f64),
    /// τ not finite, or not > 0 while σ > 0.
    Tau(f64),
    /// The step Δt not finite or not > 0.
    Step(f64),
}

/// A first-order Gauss–Markov process sampled on a fixed step (with [`GaussMarkov::step`])
/// or on arbitrary steps ([`GaussMarkov::advance`]), drawing from its own stream.
#[derive(Debug, Clone)]
pub struct GaussMarkov {
    /// Stationary standard deviation σ, in the process's unit.
    sd: f64,
    /// Correlation time τ, s.
    tau: f64,
    /// The fixed step Δt, s.
    dt: f64,
    /// φ = e^{−Δt/τ} of the fixed step.
    phi: f64,
    /// σ√(1 − φ²) of the fixed step.
    gain: f64,
    /// The last arbitrary step given to [`GaussMarkov::advance`] and its (φ, gain).
    cached: (f64, f64, f64),
    /// b_k.
    value: f64,
    rng: Rng,
}

impl GaussMarkov {
    /// The process with stationary standard deviation `sd` (σ ≥ 0, in its unit),
    /// correlation time `tau` (τ > 0 s; any finite value when σ = 0) and fixed step
    /// `dt` (> 0 s), started as `start` says, drawing from `rng`. With σ = 0 it is
    /// identically 0 and never draws.
    pub fn new(sd: f64, tau: f64, dt: f64, start: Start, mut rng: Rng) -> Result<Self, Invalid> {
        if !(sd.is_finite() && sd >= 0.0) {
            return Err(Invalid::Sd(sd));
        }
        if !tau.is_finite() || (sd > 0.0 && tau <= 0.0) {
            return Err(Invalid::Tau(tau));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Invalid::Step(dt));
        }
        let (phi, gain) = Self::coefficients(sd, tau, dt);
        let value = match start {
            Start::Stationary if sd > 0.0 => sd * rng.standard_normal(),
            _ => 0.0,
        };
        Ok(Self {
            sd,
            tau,
            dt,
            phi,
            gain,
            cached: (dt, phi, gain),
            value,
            rng,
        })
    }

    /// (φ, σ√(1 − φ²)) for a step `dt`; (1, 0) when σ = 0.
    fn coefficients(sd: f64, tau: f64, dt: f64) -> (f64, f64) {
        if sd == 0.0 {
            return (1.0, 0.0);
        }
        let phi = elementary::exp(-dt / tau);
        (phi, sd * (-elementary::exp_m1(-2.0 * dt / tau)).sqrt())
    }

    /// b_k, the current value, in the process's unit.
    #[inline]
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Stationary standard deviation σ.
    pub fn sd(&self) -> f64 {
        self.sd
    }

    /// Correlation time τ, s.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// φ = e^{−Δt/τ} of the fixed step (1 when σ = 0).
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// Advances one fixed step Δt and returns b_{k+1}.
    #[inline]
    pub fn step(&mut self) -> f64 {
        if self.sd > 0.0 {
            self.value = self.phi * self.value + self.gain * self.rng.standard_normal();
        }
        self.value
    }

    /// Advances by an arbitrary `dt` ≥ 0 s (exact for any step; a sensor's bias between
    /// its updates) and returns the new value. Successive equal steps reuse φ. A step
    /// that is not finite or not > 0 leaves the process unchanged.
    #[inline]
    pub fn advance(&mut self, dt: f64) -> f64 {
        if self.sd == 0.0 || !(dt.is_finite() && dt > 0.0) {
            return self.value;
        }
        if dt != self.cached.0 {
            let (phi, gain) = Self::coefficients(self.sd, self.tau, dt);
            self.cached = (dt, phi, gain);
        }
        let (_, phi, gain) = self.cached;
        self.value = phi * self.value + gain * self.rng.standard_normal();
        self.value
    }

    /// The fixed step Δt, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sample mean, variance and lag-`lag` autocorrelation of `xs`.
    fn stats(xs: &[f64], lag: usize) -> (f64, f64, f64) {
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        let cov = xs
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / (n - lag as f64);
        (mean, var, cov / var)
    }

    /// Runs `n` fixed steps of σ = `sd`, τ = `tau`, Δt = `dt` from a stationary start.
    fn run(sd: f64, tau: f64, dt: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut gm =
            GaussMarkov::new(sd, tau, dt, Start::Stationary, Rng::stream(seed, 1)).unwrap();
        let mut xs = Vec::with_capacity(n);
        xs.push(gm.value());
        for _ in 1..n {
            xs.push(gm.step());
        }
        xs
    }

    /// Standard errors of (mean, variance/σ², lag-τ autocorrelation) for a record of
    /// duration `d` = N·Δt of an AR(1) with φ = e^{−Δt/τ} (Bartlett's formulas, exact in
    /// the number of samples): var(mean) = σ²(1+φ)/((1−φ)N), var(s²) = 2σ⁴(1+φ²)/((1−φ²)N),
    /// var(r_m) = [(1+φ²)(1−φ^{2m})/(1−φ²) − 2mφ^{2m}]/N at lag m = τ/Δt.
    fn standard_errors(phi: f64, n: f64, m: f64) -> (f64, f64, f64) {
        let se_mean = ((1.0 + phi) / ((1.0 - phi) * n)).sqrt();
        let se_var = (2.0 * (1.0 + phi * phi) / ((1.0 - phi * phi) * n)).sqrt();
        let p2m = phi.powf(2.0 * m);
        let se_r =
            (((1.0 + phi * phi) * (1.0 - p2m) / (1.0 - phi * phi) - 2.0 * m * p2m) / n).sqrt();
        (se_mean, se_var, se_r)
    }

    /// Issue 12, item 1: mean 0, variance σ², correlation e^{−1} at lag τ, and the same
    /// at T = 1 ms and T = 10 ms (no drift of the statistics with the step). Each record
    /// spans 20 000 τ; the bounds are 5 standard errors of each estimator (computed, not
    /// guessed), printed with the measured values.
    #[test]
    fn statistics_hold_and_do_not_drift_with_the_step() {
        let (sd, tau): (f64, f64) = (0.2, 0.5);
        for (dt, seed) in [(0.001, 11), (0.01, 12)] {
            let lag = (tau / dt).round() as usize;
            let n = (20_000.0 * tau / dt) as usize;
            let xs = run(sd, tau, dt, n, seed);
            let (mean, var, r) = stats(&xs, lag);
            let phi = (-dt / tau).exp();
            let (se_m, se_v, se_r) = standard_errors(phi, n as f64, lag as f64);
            eprintln!(
                "T = {dt}: mean/σ = {:.4} (bound {:.4}), var/σ² = {:.4} (bound 1 ± {:.4}), \
                 r(τ) = {r:.4} (e^-1 = {:.4} ± {:.4})",
                mean / sd,
                5.0 * se_m,
                var / (sd * sd),
                5.0 * se_v,
                (-1.0f64).exp(),
                5.0 * se_r
            );
            assert!((mean / sd).abs() < 5.0 * se_m, "mean {mean}");
            assert!((var / (sd * sd) - 1.0).abs() < 5.0 * se_v, "var {var}");
            assert!((r - (-1.0f64).exp()).abs() < 5.0 * se_r, "r {r}");
        }
    }

    #[test]
    fn zero_start_grows_to_the_stationary_variance_over_arbitrary_steps() {
        // 20 000 independent replicas from b = 0, advanced over irregular steps to
        // t = τ: var = σ²(1 − e^{−2}). Standard error of the variance ratio √(2/n) = 1 %;
        // bound 5 %.
        let (sd, tau) = (1.0, 2.0);
        let n = 20_000;
        let steps = [0.3, 0.05, 0.45, 0.2, 0.6, 0.4]; // sums to 2.0 = τ
        let mut sum2 = 0.0;
        for i in 0..n {
            let mut gm = GaussMarkov::new(sd, tau, 0.1, Start::Zero, Rng::stream(i, 1)).unwrap();
            assert_eq!(gm.value(), 0.0);
            for dt in steps {
                gm.advance(dt);
            }
            sum2 += gm.value() * gm.value();
        }
        let var = sum2 / n as f64;
        let expected = 1.0 - (-2.0f64).exp();
        eprintln!("var at τ from 0: {var:.4} (expected {expected:.4} ± 5 %)");
        assert!((var / expected - 1.0).abs() < 0.05, "{var} vs {expected}");
    }

    #[test]
    fn the_update_is_the_exact_discretisation() {
        // φ = e^{−Δt/τ} and gain² = σ²(1 − φ²): the stationary variance is preserved
        // exactly (φ²σ² + gain² = σ²) for every step, Δt ≪ τ included.
        for (sd, tau, dt) in [
            (0.2, 0.5, 0.001),
            (0.2, 0.5, 0.01),
            (3.0, 600.0, 1e-4),
            (1.0, 1.0, 5.0),
        ] {
            let gm = GaussMarkov::new(sd, tau, dt, Start::Zero, Rng::stream(1, 1)).unwrap();
            assert_eq!(gm.phi(), (-dt / tau).exp());
            let total = gm.phi() * gm.phi() * sd * sd + gm.gain * gm.gain;
            assert!((total / (sd * sd) - 1.0).abs() < 1e-14, "{total}");
        }
    }

    #[test]
    fn fixed_and_arbitrary_steps_agree_and_are_seeded() {
        let make =
            || GaussMarkov::new(0.3, 5.0, 0.01, Start::Stationary, Rng::stream(4, 1)).unwrap();
        let (mut a, mut b) = (make(), make());
        assert_eq!(a.value(), b.value());
        for _ in 0..1000 {
            assert_eq!(a.step().to_bits(), b.advance(0.01).to_bits());
        }
        let mut c = GaussMarkov::new(0.3, 5.0, 0.01, Start::Stationary, Rng::stream(5, 1)).unwrap();
        assert_ne!(make().value(), c.value());
        assert!(c.step().is_finite());
    }

    #[test]
    fn zero_sd_is_identically_zero_and_bad_parameters_are_refused() {
        let mut gm =
            GaussMarkov::new(0.0, 0.0, 0.001, Start::Stationary, Rng::stream(1, 1)).unwrap();
        for _ in 0..10 {
            assert_eq!(gm.step(), 0.0);
            assert_eq!(gm.advance(0.5), 0.0);
        }
        let r = |sd, tau, dt| GaussMarkov::new(sd, tau, dt, Start::Zero, Rng::stream(1, 1)).err();
        assert_eq!(r(-1.0, 1.0, 0.1), Some(Invalid::Sd(-1.0)));
        assert!(matches!(r(f64::NAN, 1.0, 0.1), Some(Invalid::Sd(_))));
        assert_eq!(r(1.0, 0.0, 0.1), Some(Invalid::Tau(0.0)));
        assert_eq!(
            r(1.0, f64::INFINITY, 0.1),
            Some(Invalid::Tau(f64::INFINITY))
        );
        assert_eq!(r(1.0, 1.0, 0.0), Some(Invalid::Step(0.0)));
        // τ ≪ Δt is white noise of sd σ, exactly: φ = 0.
        let mut white = GaussMarkov::new(2.0, 1e-9, 1.0, Start::Zero, Rng::stream(1, 1)).unwrap();
        assert_eq!(white.phi(), 0.0);
        assert!(white.step().is_finite());
        // A non-positive arbitrary step leaves the value unchanged.
        let v = white.value();
        assert_eq!(white.advance(0.0), v);
        assert_eq!(white.advance(f64::NAN), v);
    }
}
