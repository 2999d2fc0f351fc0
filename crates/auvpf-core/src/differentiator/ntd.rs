use crate::error::{positive, ParamError, Violation};
use crate::KeyedValue;

/// √(f64::MAX): the largest d whose square is finite.
const SQRT_MAX: f64 = 1.3407807929942596e154;
use crate::math::sign;

/// fsg(x, d) = (sign(x + d) − sign(x − d))/2: 1 inside (−d, d), 0 outside.
#[inline]
fn fsg(x: f64, d: f64) -> f64 {
    (sign(x + d) - sign(x - d)) / 2.0
}

/// Han's time-optimal synthesis function fhan(x1, x2, r, h) (SPEC §4), branch-free form.
///
/// `x1` is the tracking error, `x2` its rate, `r` the acceleration bound and `h` the
/// filter factor. Returns an acceleration in [−r, r].
#[inline]
pub fn fhan(x1: f64, x2: f64, r: f64, h: f64) -> f64 {
    let d = r * h * h;
    let a0 = h * x2;
    let y = x1 + a0;
    let a1 = crate::elementary::sqrt(d * (d + 8.0 * y.abs()));
    let a2 = a0 + sign(y) * (a1 - d) / 2.0;
    let a = (a0 + y - a2) * fsg(y, d) + a2;
    -r * (a / d - sign(a)) * fsg(a, d) - r * sign(a)
}

/// Eq. (15): discrete nonlinear tracking differentiator.
///
/// q_c tracks the input q_d as fast as the acceleration bound r allows, and q̇_c is its
/// derivative: fh = fhan(q_c − q_d, q̇_c, r, h); q_c ← q_c + T q̇_c; q̇_c ← q̇_c + T fh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ntd {
    /// Acceleration bound r, (unit of input)/s².
    r: f64,
    /// Filter factor h, s.
    h: f64,
    /// Sample period T, s.
    sample_time: f64,
    /// Tracked signal q_c.
    q_c: f64,
    /// Its derivative q̇_c.
    q_c_dot: f64,
}

impl Ntd {
    /// Refuses r ≤ 0, h ≤ 0, T ≤ 0, and (issue 20, item 4) what makes the NTD unusable
    /// at T:
    /// - h ≤ T/2: near its target fhan is the linear law −x1/h² − 2x2/h, a double
    ///   pole at −1/h, which forward Euler at T keeps stable only for T/h < 2 (beyond,
    ///   the NTD chatters at ±r instead of settling);
    /// - d = r·h² outside [2.2e-308, 1.3e154]: fhan divides by d and squares it, so a d
    ///   that underflows (h = 1e-300) or whose square overflows (r = 1e300) makes q̇_c
    ///   non-finite from the first sample.
    ///
    /// `r` and `h` carry their keys (`controller.ntd.*` in 2-D, `controller.horizontal.ntd.*`
    /// for the 3-D heading NTD), which every refusal names.
    pub fn new(r: KeyedValue, h: KeyedValue, sample_time: f64) -> Result<Self, ParamError> {
        let (r_key, h_key) = (r.key, h.key);
        let (r, h) = (r.value, h.value);
        positive(r_key, r)?;
        positive(h_key, h)?;
        positive("sample_time", sample_time)?;
        if h <= sample_time / 2.0 {
            return Err(ParamError::new(
                h_key,
                h,
                Violation::Other(
                    "must exceed sample_time/2: fhan's linear zone (a double pole at -1/h) \
                     is unstable under forward Euler when h <= T/2",
                ),
            ));
        }
        let d = r * h * h;
        if !(f64::MIN_POSITIVE..=SQRT_MAX).contains(&d) {
            // Name the one further (in decades of r·h²) from Tables 3–4's r = 100, h = 0.01.
            let decades =
                |x: f64, usual: f64, power: f64| power * libm::fabs(libm::log10(x / usual));
            let (key, value) = if decades(h, 0.01, 2.0) > decades(r, 100.0, 1.0) {
                (h_key, h)
            } else {
                (r_key, r)
            };
            return Err(ParamError::new(
                key,
                value,
                Violation::Other(
                    "makes r·h² leave [2.2e-308, 1.3e154]: fhan divides by r·h² and squares it",
                ),
            ));
        }
        Ok(Self {
            r,
            h,
            sample_time,
            q_c: 0.0,
            q_c_dot: 0.0,
        })
    }

    /// q_c ← input, q̇_c ← 0 (SPEC §5 step 3).
    #[inline]
    pub fn initialise(&mut self, input: f64) {
        self.q_c = input;
        self.q_c_dot = 0.0;
    }

    /// Current q_c.
    #[inline]
    pub fn value(&self) -> f64 {
        self.q_c
    }

    /// Sets q_c and q̇_c back to values [`Ntd::value`] and [`Ntd::rate`] gave (a refused
    /// sample put back).
    #[inline]
    pub fn set(&mut self, q_c: f64, q_c_dot: f64) {
        (self.q_c, self.q_c_dot) = (q_c, q_c_dot);
    }

    /// Current q̇_c.
    #[inline]
    pub fn rate(&self) -> f64 {
        self.q_c_dot
    }

    /// One sample of Eq. (15) towards `input`.
    #[inline]
    pub fn advance(&mut self, input: f64) {
        let fh = fhan(self.q_c - input, self.q_c_dot, self.r, self.h);
        self.q_c += self.sample_time * self.q_c_dot;
        self.q_c_dot += self.sample_time * fh;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Han's older piecewise formula (Han 2009, with d = r h, d0 = h d).
    fn fhan_piecewise(x1: f64, x2: f64, r: f64, h: f64) -> f64 {
        let d = r * h;
        let d0 = h * d;
        let y = x1 + h * x2;
        let a0 = libm::sqrt(d * d + 8.0 * r * y.abs());
        let a = if y.abs() > d0 {
            x2 + (a0 - d) / 2.0 * sign(y)
        } else {
            x2 + y / h
        };
        if a.abs() > d {
            -r * sign(a)
        } else {
            -r * a / d
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        #[test]
        fn matches_piecewise_formula(x1 in -50.0f64..50.0, x2 in -50.0f64..50.0,
                                     r in 0.1f64..1000.0, h in 1e-3f64..0.5) {
            let a = fhan(x1, x2, r, h);
            let b = fhan_piecewise(x1, x2, r, h);
            prop_assert!((a - b).abs() <= 1e-9 * r, "{} vs {}", a, b);
            prop_assert!(a.abs() <= r * (1.0 + 1e-12));
        }

        #[test]
        fn odd_symmetric(x1 in -50.0f64..50.0, x2 in -50.0f64..50.0) {
            prop_assert!((fhan(x1, x2, 100.0, 0.01) + fhan(-x1, -x2, 100.0, 0.01)).abs() < 1e-9);
        }
    }

    #[test]
    fn tracks_a_step_with_bounded_rate() {
        let (t_s, r) = (1e-3, 100.0);
        let mut ntd = Ntd::new(KeyedValue::new("r", r), KeyedValue::new("h", 0.01), t_s).unwrap();
        ntd.initialise(0.0);
        let mut max_rate = 0.0f64;
        let mut settled_at = None;
        for k in 0..2000 {
            ntd.advance(1.0);
            max_rate = max_rate.max(ntd.rate().abs());
            if settled_at.is_none() && (ntd.value() - 1.0).abs() < 1e-3 {
                settled_at = Some(k);
            }
        }
        // Time-optimal bang-bang with |accel| ≤ r: a unit step needs ≥ 2/√r = 0.2 s and
        // peaks at √r = 10 /s; h adds a short smoothing tail.
        let k = settled_at.expect("NTD never reached the step");
        assert!((200..=320).contains(&k), "settled after {k} samples");
        assert!(max_rate <= libm::sqrt(r) * 1.05, "{max_rate}");
        assert!((ntd.value() - 1.0).abs() < 1e-6 && ntd.rate().abs() < 1e-6);
    }

    #[test]
    fn tracks_a_sinusoid_with_bounded_lag() {
        let (t_s, r) = (1e-3, 100.0);
        let mut ntd = Ntd::new(KeyedValue::new("r", r), KeyedValue::new("h", 0.01), t_s).unwrap();
        let f = |t: f64| 0.2 * libm::sin(2.0 * t);
        ntd.initialise(f(0.0));
        let (mut worst, mut worst_rate) = (0.0f64, 0.0f64);
        for k in 0..10_000 {
            let t = k as f64 * t_s;
            ntd.advance(f(t));
            let t1 = t + t_s;
            if t1 > 2.0 {
                worst = worst.max((ntd.value() - f(t1)).abs());
                worst_rate = worst_rate.max((ntd.rate() - 0.4 * libm::cos(2.0 * t1)).abs());
            }
        }
        // Lag of a few samples of a 0.4 /s slope, rate within a few % of the true one.
        assert!(worst < 0.01, "tracking error {worst}");
        assert!(worst_rate < 0.03, "rate error {worst_rate}");
    }
}
