//! Wave spectra in (Hs, Tp) (SPEC §11): Pierson–Moskowitz and JONSWAP with γ = 3.3.
//!
//! With ω_p = 2π/T_p (rad/s) and H_s (m):
//! - **Pierson–Moskowitz** (the ITTC/Bretschneider two-parameter form, MSS
//!   `waveSpectrum.m` type 7 with γ = 1; DNV-RP-C205 §3.5.5):
//!   S_PM(ω) = (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴), m²·s. Its integral is exactly
//!   H_s²/16 (substitute y = (ω_p/ω)⁴: S_PM dω = (H_s²/16)(5/4)e^{−5y/4} dy).
//! - **JONSWAP**: S_J(ω) = A_γ S_PM(ω) γ^{r(ω)}, r = exp(−(ω − ω_p)²/(2σ²ω_p²)),
//!   σ = 0.07 for ω ≤ ω_p, 0.09 above, γ = 3.3. A_γ normalises ∫S_J dω to H_s²/16. DNV
//!   and MSS use the approximation A_γ ≈ 1 − 0.287 ln γ (= 0.6573 at γ = 3.3); we
//!   compute A_γ by quadrature instead ([`jonswap_normalisation`], 0.65576 at γ = 3.3),
//!   so that H_s is exactly the significant wave height of the spectrum (the DNV factor
//!   makes ∫S 0.24 % too large at γ = 3.3, H_s 0.12 % high).
//!
//! [`WaveSpectrum::frequency_at`] inverts the normalised cumulative spectrum
//! F(ω) = ∫₀^ω S/m₀, for the equal-energy discretisation of [`super::waves`].

use crate::elementary;
use crate::named::{self, Named};

/// The JONSWAP peak-enhancement factor γ of SPEC §11.
pub const JONSWAP_GAMMA: f64 = 3.3;

/// Which spectrum (`ocean.waves.spectrum`): `jonswap` or `pm`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpectrumKind {
    /// JONSWAP, γ = 3.3 (fetch-limited wind sea).
    #[default]
    Jonswap,
    /// Pierson–Moskowitz (fully developed sea).
    Pm,
}

impl Named for SpectrumKind {
    const WHAT: &'static str = "wave spectrum";
    const ALL: &'static [Self] = &[SpectrumKind::Jonswap, SpectrumKind::Pm];

    fn name(&self) -> &'static str {
        match self {
            SpectrumKind::Jonswap => "jonswap",
            SpectrumKind::Pm => "pm",
        }
    }
}

named::serde_by_name!(SpectrumKind);

impl SpectrumKind {
    /// The peak-enhancement factor γ (1 for Pierson–Moskowitz).
    pub fn gamma(self) -> f64 {
        match self {
            SpectrumKind::Jonswap => JONSWAP_GAMMA,
            SpectrumKind::Pm => 1.0,
        }
    }
}

/// Gauss–Legendre 4-point nodes and weights on [−1, 1].
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// The table of the cumulative spectrum covers y = (ω_p/ω)⁴ ∈ [0, Y_MAX] (ω ≥ 0.47 ω_p);
/// below 0.5 ω_p the JONSWAP enhancement γ^r − 1 is under 1e-11, and the rest is the
/// Pierson–Moskowitz tail, integrated in closed form.
const Y_MAX: f64 = 20.0;
/// Cells of the table (width 0.01 in y; the narrowest feature, the peak, is ≈ 0.28 wide).
const CELLS: usize = 2000;

/// The spectrum's un-normalised density in y = (ω_p/ω)⁴: (5/4)e^{−5y/4}·γ^{r(ω(y))}, whose
/// integral over y ∈ [0, ∞) is 1/A_γ (1 for γ = 1).
#[inline]
fn density_in_y(y: f64, gamma: f64) -> f64 {
    let base = 1.25 * elementary::exp(-1.25 * y);
    if gamma == 1.0 {
        return base;
    }
    // ω/ω_p = y^{-1/4}; σ = 0.07 below the peak (y ≥ 1), 0.09 above.
    let w = elementary::powf(y, -0.25);
    let sigma = if y >= 1.0 { 0.07 } else { 0.09 };
    let r = elementary::exp(-(w - 1.0) * (w - 1.0) / (2.0 * sigma * sigma));
    base * elementary::powf(gamma, r)
}

/// ∫_a^b of [`density_in_y`] by 4-point Gauss–Legendre.
fn integral(a: f64, b: f64, gamma: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    GL4.iter()
        .map(|(x, w)| w * density_in_y(mid + half * x, gamma))
        .sum::<f64>()
        * half
}

/// The cumulative table G_i = ∫_0^{y_i} (y_i = i·Y_MAX/CELLS) and the total including the
/// closed-form tail e^{−5·Y_MAX/4}.
fn cumulative(gamma: f64) -> (Vec<f64>, f64) {
    let h = Y_MAX / CELLS as f64;
    let mut g = Vec::with_capacity(CELLS + 1);
    g.push(0.0);
    let mut acc = 0.0;
    for i in 0..CELLS {
        acc += integral(i as f64 * h, (i + 1) as f64 * h, gamma);
        g.push(acc);
    }
    (g, acc + elementary::exp(-1.25 * Y_MAX))
}

/// A_γ: the factor that makes ∫ A_γ S_PM γ^r dω = H_s²/16 (1 for γ = 1), by quadrature
/// (2000 Gauss–Legendre cells over the peak region; relative error below 1e-13).
pub fn jonswap_normalisation(gamma: f64) -> f64 {
    if gamma == 1.0 {
        return 1.0;
    }
    1.0 / cumulative(gamma).1
}

/// A spectrum with its parameters, ready to be evaluated and inverted.
#[derive(Debug, Clone)]
pub struct WaveSpectrum {
    kind: SpectrumKind,
    /// H_s, m.
    hs: f64,
    /// ω_p = 2π/T_p, rad/s.
    wp: f64,
    gamma: f64,
    /// A_γ.
    norm: f64,
    /// Cumulative table in y (see [`cumulative`]) and its total.
    table: (Vec<f64>, f64),
}

impl WaveSpectrum {
    /// The spectrum `kind` with significant wave height `hs` ≥ 0 m and peak period
    /// `tp` > 0 s (validated by [`super::WaveParams::validate`]).
    pub fn new(kind: SpectrumKind, hs: f64, tp: f64) -> Self {
        let gamma = kind.gamma();
        let table = cumulative(gamma);
        Self {
            kind,
            hs,
            wp: 2.0 * std::f64::consts::PI / tp,
            gamma,
            norm: 1.0 / table.1,
            table,
        }
    }

    /// The kind.
    pub fn kind(&self) -> SpectrumKind {
        self.kind
    }

    /// Peak frequency ω_p = 2π/T_p, rad/s.
    pub fn peak_frequency(&self) -> f64 {
        self.wp
    }

    /// A_γ (1 for Pierson–Moskowitz).
    pub fn normalisation(&self) -> f64 {
        self.norm
    }

    /// The zeroth moment m₀ = ∫S dω = H_s²/16, m².
    pub fn m0(&self) -> f64 {
        self.hs * self.hs / 16.0
    }

    /// The one-sided spectral density S(ω) at `omega` rad/s, m²·s (0 for ω ≤ 0).
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 || !omega.is_finite() {
            return 0.0;
        }
        let x = self.wp / omega;
        let x4 = x * x * x * x;
        let pm = (5.0 / 16.0) * self.hs * self.hs * x4 / omega * elementary::exp(-1.25 * x4);
        if self.gamma == 1.0 {
            return pm;
        }
        let sigma = if omega <= self.wp { 0.07 } else { 0.09 };
        let d = (omega - self.wp) / (sigma * self.wp);
        self.norm * pm * elementary::powf(self.gamma, elementary::exp(-0.5 * d * d))
    }

    /// The frequency ω (rad/s) below which the fraction `q` ∈ (0, 1) of the energy lies:
    /// the inverse of F(ω) = ∫₀^ω S dω / m₀ (q ≤ 0 gives 0, q ≥ 1 gives +∞).
    pub fn frequency_at(&self, q: f64) -> f64 {
        if q.is_nan() || q <= 0.0 {
            return 0.0;
        }
        if q >= 1.0 {
            return f64::INFINITY;
        }
        self.wp * elementary::powf(self.y_at(q), -0.25)
    }

    /// y = (ω_p/ω)⁴ of the quantile q: G(y) = (1 − q)·total, G increasing in y.
    fn y_at(&self, q: f64) -> f64 {
        let (g, total) = (&self.table.0, self.table.1);
        // The energy below ω (beyond y), q·total, is kept apart from total − … so the
        // low-frequency tail does not cancel.
        let below = q * total;
        if below <= total - g[CELLS] {
            // The closed-form Pierson–Moskowitz tail beyond Y_MAX: total − G(y) = e^{−5y/4}.
            return -0.8 * elementary::ln(below.max(f64::MIN_POSITIVE));
        }
        let target = total - below;
        // The cell [y_i, y_{i+1}] with G_i ≤ target < G_{i+1}.
        let i = g
            .partition_point(|&v| v <= target)
            .saturating_sub(1)
            .min(CELLS - 1);
        let h = Y_MAX / CELLS as f64;
        let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
        let rest = target - g[i];
        // Newton on ∫_a^y f = rest, safeguarded by bisection within [a, b].
        let (mut lo, mut hi) = (a, b);
        let mut y = a + h * (rest / (g[i + 1] - g[i])).clamp(0.0, 1.0);
        for _ in 0..30 {
            let err = integral(a, y, self.gamma) - rest;
            if err > 0.0 {
                hi = y;
            } else {
                lo = y;
            }
            let next = y - err / density_in_y(y, self.gamma);
            let next = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if (next - y).abs() <= 1e-15 * (1.0 + y) {
                return next;
            }
            y = next;
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫S dω over (0, ∞) by composite Simpson in ω on a fine grid to 20 ω_p (the tail
    /// beyond, ∝ ω⁻⁴, is added in closed form): independent of the y-table.
    fn integral_in_omega(s: &WaveSpectrum) -> f64 {
        let (wp, n) = (s.peak_frequency(), 400_000);
        let (a, b) = (0.05 * wp, 20.0 * wp);
        let h = (b - a) / n as f64;
        let mut sum = s.density(a) + s.density(b);
        for i in 1..n {
            sum += s.density(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        // Beyond 20 ω_p: S ≈ (5/16)Hs² ω_p⁴ ω⁻⁵ (A_γ·γ^r → A_γ·1), integral A·(5/64)Hs² ω_p⁴/b⁴.
        let tail = s.normalisation() * (5.0 / 64.0) * s.m0() * 16.0 * wp.powi(4) / b.powi(4);
        sum * h / 3.0 + tail
    }

    /// Issue 12, item 3: ∫S dω = H_s²/16 for both spectra, checked by an independent
    /// quadrature in ω (Simpson, 400 000 cells) to 1e-6 relative.
    #[test]
    fn spectra_integrate_to_hs_squared_over_16() {
        for kind in [SpectrumKind::Pm, SpectrumKind::Jonswap] {
            for (hs, tp) in [(1.0, 8.0), (3.5, 12.0), (0.5, 4.0)] {
                let s = WaveSpectrum::new(kind, hs, tp);
                let m0 = integral_in_omega(&s);
                let rel = m0 / (hs * hs / 16.0) - 1.0;
                assert!(rel.abs() < 1e-6, "{kind:?} hs {hs} tp {tp}: {rel:e}");
            }
        }
    }

    #[test]
    fn normalisation_is_near_the_dnv_factor_and_peaks_where_it_should() {
        let a = jonswap_normalisation(JONSWAP_GAMMA);
        let dnv = 1.0 - 0.287 * JONSWAP_GAMMA.ln();
        eprintln!("A_gamma(3.3) = {a:.6}, DNV 1 - 0.287 ln 3.3 = {dnv:.6}");
        // Independent value (Simpson in y, 400 000 cells): 0.6557598.
        assert!((a - 0.655_759_8).abs() < 1e-6, "{a}");
        assert!((dnv / a - 1.0 - 0.002_416).abs() < 1e-5, "{a} vs {dnv}");
        assert_eq!(jonswap_normalisation(1.0), 1.0);
        // PM: S(ω_p) = (5/16)Hs² ω_p⁻¹ e^{−5/4}; JONSWAP's peak is A_γ·γ times that.
        let (pm, j) = (
            WaveSpectrum::new(SpectrumKind::Pm, 2.0, 10.0),
            WaveSpectrum::new(SpectrumKind::Jonswap, 2.0, 10.0),
        );
        let wp = pm.peak_frequency();
        let peak = (5.0 / 16.0) * 4.0 / wp * (-1.25f64).exp();
        assert!((pm.density(wp) / peak - 1.0).abs() < 1e-14);
        assert!((j.density(wp) / (peak * a * JONSWAP_GAMMA) - 1.0).abs() < 1e-13);
        // The maximum of S_PM is at ω_p exactly: dS/dω = 0 there.
        let d = (pm.density(wp * (1.0 + 1e-5)) - pm.density(wp * (1.0 - 1e-5))) / pm.density(wp);
        assert!(d.abs() < 1e-8, "{d}");
        assert_eq!(pm.density(0.0), 0.0);
        assert_eq!(pm.density(-1.0), 0.0);
        assert_eq!(
            WaveSpectrum::new(SpectrumKind::Pm, 0.0, 8.0).density(wp),
            0.0
        );
    }

    #[test]
    fn quantiles_invert_the_cumulative_spectrum() {
        // PM in closed form: F(ω) = exp(−(5/4)(ω_p/ω)⁴) ⇒ ω(q) = ω_p (−(4/5) ln q)^{−1/4}.
        let pm = WaveSpectrum::new(SpectrumKind::Pm, 1.0, 8.0);
        let wp = pm.peak_frequency();
        for q in [1e-12, 1e-6, 0.01, 0.3, 0.5, 0.9, 0.999, 1.0 - 1e-9] {
            let exact = wp * (-0.8 * f64::ln(q)).powf(-0.25);
            let got = pm.frequency_at(q);
            assert!((got / exact - 1.0).abs() < 1e-11, "q {q}: {got} vs {exact}");
        }
        // JONSWAP: F(ω(q)) = q, with F by the independent ω-quadrature.
        let j = WaveSpectrum::new(SpectrumKind::Jonswap, 1.0, 8.0);
        for q in [0.05, 0.25, 0.5, 0.75, 0.95] {
            let w = j.frequency_at(q);
            let n = 200_000;
            let h = w / n as f64;
            let f: f64 =
                (1..n).map(|i| j.density(i as f64 * h)).sum::<f64>() * h + 0.5 * j.density(w) * h;
            let got = f / j.m0();
            assert!((got - q).abs() < 1e-6, "q {q}: F = {got}");
        }
        assert_eq!(j.frequency_at(0.0), 0.0);
        assert_eq!(j.frequency_at(1.0), f64::INFINITY);
        assert_eq!(j.frequency_at(f64::NAN), 0.0);
        // Monotone.
        let mut last = 0.0;
        for i in 1..1000 {
            let w = j.frequency_at(i as f64 / 1000.0);
            assert!(w > last);
            last = w;
        }
    }

    #[test]
    fn names_parse_with_suggestions() {
        assert_eq!(named::parse::<SpectrumKind>("pm"), Ok(SpectrumKind::Pm));
        let e = named::parse::<SpectrumKind>("jonswop").unwrap_err();
        assert!(e.contains("did you mean `jonswap`"), "{e}");
    }
}
