//! `libm::sincos(x)` is bit for bit `(libm::sin(x), libm::cos(x))`: the property that lets
//! the frame take sin v_e and cos v_e (Eq. 4, Eq. 9) from one `sin_cos` without changing
//! a result (issue 31). With the `std` feature `f64::sin_cos` is `(sin, cos)` by
//! definition; this checks the `libm` crate the core uses without it.
//!
//! The arguments: every range the functions branch on (|x| below 2⁻²⁷√2 and 2⁻²⁶, where
//! sin returns x and cos 1; up to π/4 with no reduction; the medium reduction up to
//! 2²⁰·π/2; the large Payne–Hanek reduction beyond), dense runs of neighbouring floats
//! around each threshold and multiple of π/4, signed zeros, subnormals, infinities and
//! NaN, and 2·10⁶ random bit patterns.

fn same(x: f64) {
    let (s, c) = libm::sincos(x);
    let (s1, c1) = (libm::sin(x), libm::cos(x));
    let eq = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
    assert!(eq(s, s1), "sin({x:e}): sincos {s:e}, sin {s1:e}");
    assert!(eq(c, c1), "cos({x:e}): sincos {c:e}, cos {c1:e}");
}

/// The `n` floats on each side of `x` (by bit pattern), x included, with both signs.
fn around(x: f64, n: u64) {
    let b = x.abs().to_bits();
    for i in b.saturating_sub(n)..=b.saturating_add(n) {
        let y = f64::from_bits(i);
        same(y);
        same(-y);
    }
}

#[test]
fn sincos_is_sin_and_cos_bit_for_bit() {
    for x in [
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
    ] {
        same(x);
        same(-x);
    }
    // The thresholds of the small-argument shortcuts and of the reductions.
    let thresholds = [
        2f64.powi(-27) * std::f64::consts::SQRT_2,
        2f64.powi(-26),
        2f64.powi(-27),
        std::f64::consts::FRAC_PI_4,
        std::f64::consts::FRAC_PI_4 * 0.9,
        3.0 * std::f64::consts::FRAC_PI_4,
        5.0 * std::f64::consts::FRAC_PI_4,
        7.0 * std::f64::consts::FRAC_PI_4,
        9.0 * std::f64::consts::FRAC_PI_4,
        2f64.powi(20) * std::f64::consts::FRAC_PI_2,
        2f64.powi(28),
    ];
    for t in thresholds {
        around(t, 20_000);
    }
    // Multiples of π/4 up to 10⁴: where the reduced argument is smallest.
    for k in 1..40_000 {
        around(k as f64 * std::f64::consts::FRAC_PI_4, 3);
    }
    // Uniform over the angles the loop meets (|x| ≤ 8 rad), then over every bit pattern.
    let mut r = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        r
    };
    for _ in 0..1_000_000 {
        let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
        same(16.0 * u - 8.0);
    }
    for _ in 0..1_000_000 {
        same(f64::from_bits(next()));
    }
}
