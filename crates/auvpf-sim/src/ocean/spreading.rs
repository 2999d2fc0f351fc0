//! Directional spreading of a short-crested sea (SPEC §14, `ocean.waves.spreading`).
//!
//! The components travel in directions β = β₀ + χ about the mean heading β₀, with χ
//! distributed as Fossen's spreading function (Fossen 2021, *Handbook of Marine Craft
//! Hydrodynamics and Motion Control*, 2nd ed., §10.2.1):
//!
//!   D(χ) = c_s cos^{2s} χ,  |χ| ≤ π/2,  ∫D = 1
//!
//! (s = 1 is the ITTC's (2/π) cos²χ; larger s concentrates the energy about β₀, and
//! s → ∞ is a long-crested sea). Its moments have closed forms used by the tests:
//! E(cos²χ) = (2s + 1)/(2s + 2), E(χ) = E(sin χ) = 0.
//!
//! **Drawing: stratified, like the frequencies.** The N components' directions are a
//! Latin hypercube over the law: the unit interval of cumulative probability is cut into
//! N strata, a seeded random permutation gives each component its own stratum (so the
//! directions are independent of the frequency bins), and within it the direction is
//! drawn uniformly in cumulative probability and mapped through the quantile function.
//! The realised directional distribution then has exactly one direction per 1/N of
//! probability for every seed. The quantile function inverts a table of the cumulative
//! law (16 384 cells, Simpson's rule per cell) by a cubic Hermite interpolant on the cell
//! with the exact density as its slope, refined by Newton's method: error ≈ h⁴·|D‴|/384 < 1e-11.

use crate::elementary;
use crate::rng::Rng;
use std::f64::consts::FRAC_PI_2;

/// The largest spreading exponent accepted (a half-width of ≈ 1/√(2s) = 1.3°).
pub const MAX_SPREADING: f64 = 1000.0;

/// Cells of the cumulative table.
const CELLS: usize = 16_384;

/// The cos^{2s} spreading law over χ ∈ [−π/2, π/2], tabulated for its quantiles.
#[derive(Debug, Clone)]
pub struct SpreadingLaw {
    s: f64,
    /// Normalised cumulative probability at the cell edges χ_i = −π/2 + i·h.
    cdf: Vec<f64>,
    /// 1 / ∫ cos^{2s}.
    norm: f64,
}

impl SpreadingLaw {
    /// The law of exponent `s` > 0 (validated by the caller: 0 < s ≤ [`MAX_SPREADING`]).
    pub fn new(s: f64) -> Self {
        let h = std::f64::consts::PI / CELLS as f64;
        let raw = |chi: f64| elementary::powf(elementary::cos(chi).max(0.0), 2.0 * s);
        let mut cdf = Vec::with_capacity(CELLS + 1);
        let mut total = 0.0;
        cdf.push(0.0);
        for i in 0..CELLS {
            let x0 = -FRAC_PI_2 + i as f64 * h;
            total += h / 6.0 * (raw(x0) + 4.0 * raw(x0 + 0.5 * h) + raw(x0 + h));
            cdf.push(total);
        }
        for v in &mut cdf {
            *v /= total;
        }
        Self {
            s,
            cdf,
            norm: 1.0 / total,
        }
    }

    /// The normalised density D(χ), 1/rad (0 outside |χ| ≤ π/2).
    pub fn density(&self, chi: f64) -> f64 {
        if chi.abs() > FRAC_PI_2 {
            return 0.0;
        }
        self.norm * elementary::powf(elementary::cos(chi).max(0.0), 2.0 * self.s)
    }

    /// The direction χ, rad, below which a fraction `q` ∈ [0, 1] of the law lies.
    pub fn quantile(&self, q: f64) -> f64 {
        let q = q.clamp(0.0, 1.0);
        let h = std::f64::consts::PI / CELLS as f64;
        // The cell with cdf[i] <= q < cdf[i + 1].
        let i = self.cdf.partition_point(|&c| c <= q).clamp(1, CELLS) - 1;
        let (x0, f0, f1) = (-FRAC_PI_2 + i as f64 * h, self.cdf[i], self.cdf[i + 1]);
        let (d0, d1) = (h * self.density(x0), h * self.density(x0 + h));
        let span = f1 - f0;
        let mut t = if span > 0.0 { (q - f0) / span } else { 0.5 };
        for _ in 0..6 {
            let (t2, t3) = (t * t, t * t * t);
            let value = (2.0 * t3 - 3.0 * t2 + 1.0) * f0
                + (t3 - 2.0 * t2 + t) * d0
                + (-2.0 * t3 + 3.0 * t2) * f1
                + (t3 - t2) * d1
                - q;
            let slope = (6.0 * t2 - 6.0 * t) * f0
                + (3.0 * t2 - 4.0 * t + 1.0) * d0
                + (-6.0 * t2 + 6.0 * t) * f1
                + (3.0 * t2 - 2.0 * t) * d1;
            if slope <= 0.0 {
                break;
            }
            t = (t - value / slope).clamp(0.0, 1.0);
        }
        x0 + t * h
    }

    /// `n` directions about `heading` (rad), stratified over the law (see the module
    /// doc), drawn from `rng`: n draws for the permutation, then n for the positions.
    pub fn directions(&self, heading: f64, n: usize, rng: &mut Rng) -> Vec<f64> {
        let mut strata: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = ((rng.uniform() * (i + 1) as f64) as usize).min(i);
            strata.swap(i, j);
        }
        strata
            .iter()
            .map(|&j| heading + self.quantile((j as f64 + rng.uniform()) / n as f64))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quantile function inverts the law: F(quantile(q)) = q to 1e-12 (F by an
    /// independent adaptive Simpson quadrature of the normalised density), for a broad,
    /// the ITTC and a narrow law.
    #[test]
    fn the_quantile_inverts_the_cumulative_law() {
        fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
            let h = (b - a) / n as f64;
            (0..n)
                .map(|i| {
                    let x = a + i as f64 * h;
                    h / 6.0 * (f(x) + 4.0 * f(x + 0.5 * h) + f(x + h))
                })
                .sum()
        }
        for s in [0.5, 1.0, 12.0, 400.0] {
            let law = SpreadingLaw::new(s);
            let total = simpson(&|x| law.density(x), -FRAC_PI_2, FRAC_PI_2, 20_000);
            assert!((total - 1.0).abs() < 1e-12, "s {s}: ∫D = {total}");
            for q in [1e-6, 0.01, 0.2, 0.5, 0.77, 0.999] {
                let chi = law.quantile(q);
                let f = simpson(&|x| law.density(x), -FRAC_PI_2, chi, 20_000);
                assert!((f - q).abs() < 1e-11, "s {s} q {q}: F = {f}");
            }
            if s <= 1.0 {
                assert_eq!(law.quantile(0.0), -FRAC_PI_2);
            }
        }
        // s = 1: D = (2/π) cos²χ.
        let law = SpreadingLaw::new(1.0);
        assert!(
            (law.density(0.3) - 2.0 / std::f64::consts::PI * 0.3f64.cos().powi(2)).abs() < 1e-12
        );
    }

    /// The drawn directions follow the cos^{2s} law: their mean, mean sine and mean cos²
    /// against E(χ) = 0, E(sin χ) = 0, E(cos² χ) = (2s + 1)/(2s + 2), within 5 standard
    /// errors of the stratified estimator (its variance Σ_j Var within stratum j / N²,
    /// computed from the law by quadrature over each stratum), for s = 1, 4 and 30 and
    /// N = 500. Also: every stratum holds exactly one direction.
    #[test]
    fn drawn_directions_have_the_moments_of_the_law() {
        let n = 500;
        for (s, seed) in [(1.0, 1u64), (4.0, 2), (30.0, 3)] {
            let law = SpreadingLaw::new(s);
            let mut rng = Rng::stream(seed, 99);
            let chi = law.directions(0.0, n, &mut rng);
            let mut hit = vec![0; n];
            for c in &chi {
                let q = {
                    // the stratum of c, by bisection on the quantile function
                    let (mut lo, mut hi) = (0.0f64, 1.0f64);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if law.quantile(mid) < *c {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    lo
                };
                hit[((q * n as f64) as usize).min(n - 1)] += 1;
            }
            assert!(hit.iter().all(|&h| h == 1), "strata not one each");
            type Moment = fn(f64) -> f64;
            let moments: [(&str, Moment, f64); 3] = [
                ("chi", |c| c, 0.0),
                ("sin", f64::sin, 0.0),
                (
                    "cos2",
                    |c| c.cos().powi(2),
                    (2.0 * s + 1.0) / (2.0 * s + 2.0),
                ),
            ];
            for (name, g, expect) in moments {
                let mean = chi.iter().map(|&c| g(c)).sum::<f64>() / n as f64;
                let mut var = 0.0;
                for j in 0..n {
                    let m = 64;
                    let vals: Vec<f64> = (0..m)
                        .map(|i| {
                            g(law.quantile((j as f64 + (i as f64 + 0.5) / m as f64) / n as f64))
                        })
                        .collect();
                    let mu = vals.iter().sum::<f64>() / m as f64;
                    var += vals.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / m as f64;
                }
                let se = var.sqrt() / n as f64;
                eprintln!(
                    "s {s} {name}: mean {mean:.6} vs {expect:.6}, 5 se = {:.2e}",
                    5.0 * se
                );
                assert!((mean - expect).abs() < 5.0 * se + 1e-12, "s {s} {name}");
            }
        }
    }
}
