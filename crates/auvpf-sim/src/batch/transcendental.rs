//! Lane-exact sin/cos, atan and atan2: the `libm` crate's algorithms (musl's, from
//! FreeBSD's msun: `sincos`, `k_sin`, `k_cos`, `atan`, `atan2`) ported to [`Lanes`], each
//! lane doing the same IEEE operations in the same order as the scalar function, so each
//! lane's result is the scalar result bit for bit (`tests` below check this over millions
//! of arguments and every branch boundary).
//!
//! A branch on the argument becomes both sides computed and a per-lane select. sin/cos
//! beyond |x| ≈ π/4 reduce each lane's argument by `libm`'s `rem_pio2` (its hand-reduced
//! cases and its medium path's first round) and evaluate `k_sin`/`k_cos` of the reduced
//! pair in lanes. Arguments on the rare paths (sin/cos at |x| ≥ 2²⁰·π/2 or where
//! `rem_pio2` needs a second round, within a few ulps of a multiple of π/2;
//! non-finite values; atan2's axes and extreme ratios) send the whole vector to the scalar
//! function lane by lane. When the laws' functions are not `libm`'s
//! (`auvpf_core::math::ELEMENTARY_IS_LIBM` false: the core's `std` feature), every call
//! is the scalar function lane by lane.

use super::lanes::Lanes;
use auvpf_core::math::ELEMENTARY_IS_LIBM;

/// The high word of x without its sign (the word fdlibm's and glibc's branches compare).
#[inline(always)]
pub(super) fn high_abs(x: f64) -> u32 {
    ((x.to_bits() >> 32) as u32) & 0x7fff_ffff
}

/// `libm`'s k_sin coefficients S1…S6 and k_cos C1…C6, as bit patterns (exact).
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6);
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5);
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d);
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb);
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c);
const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c);
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177);
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590);
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad);
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4);
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4);

/// `rem_pio2`'s constants: 2/π, 1.5/ε, the first 33 bits of π/2 and the rest.
const INV_PIO2: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883);
const TO_INT: f64 = 1.5 / f64::EPSILON;
const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331);

/// `libm`'s `rem_pio2` for |x| < 2²⁰·π/2 (finite) when one round of its reduction
/// suffices: (n, y0, y1) with x = n·π/2 + y0 + y1; None where `libm` does a second round
/// (x within a few ulps of a multiple of π/2, rare), which the caller leaves to `libm`.
#[inline(always)]
fn rem_pio2(x: f64) -> Option<(i32, f64, f64)> {
    let ix = high_abs(x);
    let neg = x.is_sign_negative();
    // The hand-reduced cases |x| ~<= 9π/4 (libm's k·PIO2_1, k·PIO2_1T), one round.
    let by = |k: f64| {
        if neg {
            let z = x + k * PIO2_1;
            let y0 = z + k * PIO2_1T;
            Some((-(k as i32), y0, (z - y0) + k * PIO2_1T))
        } else {
            let z = x - k * PIO2_1;
            let y0 = z - k * PIO2_1T;
            Some((k as i32, y0, (z - y0) - k * PIO2_1T))
        }
    };
    let medium = || {
        let f_n = x * INV_PIO2 + TO_INT - TO_INT;
        let r = x - f_n * PIO2_1;
        let w = f_n * PIO2_1T;
        let y0 = r - w;
        let ey = ((y0.to_bits() >> 52) & 0x7ff) as i32;
        ((ix >> 20) as i32 - ey <= 16).then_some((f_n as i32, y0, (r - y0) - w))
    };
    if ix <= 0x400f_6a7a {
        if (ix & 0xfffff) == 0x921fb {
            return medium();
        }
        return by(if ix <= 0x4002_d97c { 1.0 } else { 2.0 });
    }
    if ix <= 0x401c_463b {
        if ix <= 0x4015_fdbc {
            if ix == 0x4012_d97c {
                return medium();
            }
            return by(3.0);
        }
        if ix == 0x4019_21fb {
            return medium();
        }
        return by(4.0);
    }
    medium()
}

/// (sin x, cos x) per lane, bit for bit `auvpf_core::math::sin_cos` (`libm::sincos`).
#[inline(always)]
pub fn sin_cos<const L: usize>(x: Lanes<L>) -> (Lanes<L>, Lanes<L>) {
    if !ELEMENTARY_IS_LIBM {
        return x.map2(auvpf_core::math::sin_cos);
    }
    // |x| ~< π/4 in every lane: no argument reduction.
    if !x.0.iter().all(|&v| high_abs(v) <= 0x3fe9_21fb) {
        return sin_cos_reduced(x);
    }
    sin_cos_small(x)
}

/// [`sin_cos`] where every lane is within |x| ~< π/4 (no argument reduction).
#[inline(always)]
fn sin_cos_small<const L: usize>(x: Lanes<L>) -> (Lanes<L>, Lanes<L>) {
    // k_sin(x, 0, 0) and k_cos(x, 0).
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    let s = x + v * (S1 + z * r);
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let wc = 1.0 - hz;
    let c = wc + (((1.0 - wc) - hz) + (z * rc - x * 0.0));
    // |x| < 2⁻²⁷·√2: (x, 1).
    let mut sin = s;
    let mut cos = c;
    for i in 0..L {
        if high_abs(x.0[i]) < 0x3e46_a09e {
            sin.0[i] = x.0[i];
            cos.0[i] = 1.0;
        }
    }
    (sin, cos)
}

/// [`sin_cos`] with `libm`'s argument reduction ([`rem_pio2`]) per lane and `k_sin`,
/// `k_cos` of the reduced (y0, y1) in lanes, then `sincos`'s quadrant; lanes within π/4
/// take the unreduced kernels. Any lane off those paths (|x| ≥ 2²⁰·π/2, non-finite, a
/// second round of reduction) sends the vector to `libm` lane by lane.
#[inline(always)]
fn sin_cos_reduced<const L: usize>(x: Lanes<L>) -> (Lanes<L>, Lanes<L>) {
    let mut n = [0i32; L];
    let mut y0 = Lanes::<L>::splat(0.0);
    let mut y1 = Lanes::<L>::splat(0.0);
    let mut small = [false; L];
    for i in 0..L {
        let ix = high_abs(x.0[i]);
        if ix <= 0x3fe9_21fb {
            small[i] = true;
        } else if ix < 0x4139_21fb {
            match rem_pio2(x.0[i]) {
                Some(r) => (n[i], y0.0[i], y1.0[i]) = r,
                None => return x.map2(auvpf_core::math::sin_cos),
            }
        } else {
            return x.map2(auvpf_core::math::sin_cos);
        }
    }
    // k_sin(y0, y1, 1) and k_cos(y0, y1).
    let z = y0 * y0;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * y0;
    let s = y0 - ((z * (0.5 * y1 - v * r) - y1) - v * S1);
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let wc = 1.0 - hz;
    let c = wc + (((1.0 - wc) - hz) + (z * rc - y0 * y1));
    // The unreduced lanes (|x| ~< π/4): the small path of [`sin_cos`].
    let xs = Lanes::<L>::from_fn(|i| if small[i] { x.0[i] } else { 0.0 });
    let (ss, cs) = sin_cos_small(xs);
    let sin = Lanes::from_fn(|i| match (small[i], n[i] & 3) {
        (true, _) => ss.0[i],
        (_, 0) => s.0[i],
        (_, 1) => c.0[i],
        (_, 2) => -s.0[i],
        _ => -c.0[i],
    });
    let cos = Lanes::from_fn(|i| match (small[i], n[i] & 3) {
        (true, _) => cs.0[i],
        (_, 0) => c.0[i],
        (_, 1) => -s.0[i],
        (_, 2) => -c.0[i],
        _ => s.0[i],
    });
    (sin, cos)
}

const ATANHI: [f64; 4] = [
    f64::from_bits(0x3fdd_ac67_0561_bb4f),
    f64::from_bits(0x3fe9_21fb_5444_2d18),
    f64::from_bits(0x3fef_730b_d281_f69b),
    f64::from_bits(0x3ff9_21fb_5444_2d18),
];
const ATANLO: [f64; 4] = [
    f64::from_bits(0x3c7a_2b7f_222f_65e2),
    f64::from_bits(0x3c81_a626_3314_5c07),
    f64::from_bits(0x3c70_0788_7af0_cbbd),
    f64::from_bits(0x3c91_a626_3314_5c07),
];
const AT: [f64; 11] = [
    f64::from_bits(0x3fd5_5555_5555_550d),
    f64::from_bits(0xbfc9_9999_9998_ebc4),
    f64::from_bits(0x3fc2_4924_9200_83ff),
    f64::from_bits(0xbfbc_71c6_fe23_1671),
    f64::from_bits(0x3fb7_45cd_c54c_206e),
    f64::from_bits(0xbfb3_b0f2_af74_9a6d),
    f64::from_bits(0x3fb1_0d66_a0d0_3d51),
    f64::from_bits(0xbfad_de2d_52de_fd9a),
    f64::from_bits(0x3fa9_7b4b_2476_0deb),
    f64::from_bits(0xbfa2_b444_2c6a_6c2f),
    f64::from_bits(0x3f90_ad3a_e322_da11),
];

/// atan x per lane, bit for bit `auvpf_core::math::atan` (`libm::atan`).
#[inline(always)]
pub fn atan<const L: usize>(x: Lanes<L>) -> Lanes<L> {
    // 2⁻²⁷ ≤ |x| < 2⁶⁶ (or tiny, where atan x = x) in every lane; not NaN.
    if !(ELEMENTARY_IS_LIBM && x.0.iter().all(|&v| high_abs(v) < 0x4410_0000)) {
        return x.map(auvpf_core::math::atan);
    }
    // The reduction of each branch, as scalar code per lane (a division either way).
    let mut id = [0usize; L];
    let mut r = x;
    let mut direct = [false; L];
    for i in 0..L {
        let ix = high_abs(x.0[i]);
        let a = x.0[i].abs();
        if ix < 0x3fdc_0000 {
            direct[i] = true;
        } else if ix < 0x3fe6_0000 {
            r.0[i] = (2. * a - 1.) / (2. + a);
            id[i] = 0;
        } else if ix < 0x3ff3_0000 {
            r.0[i] = (a - 1.) / (a + 1.);
            id[i] = 1;
        } else if ix < 0x4003_8000 {
            r.0[i] = (a - 1.5) / (1. + 1.5 * a);
            id[i] = 2;
        } else {
            r.0[i] = -1. / a;
            id[i] = 3;
        }
    }
    let z = r * r;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let poly = r * (s1 + s2);
    let near = r - poly;
    let hi = Lanes::from_fn(|i| ATANHI[id[i]]);
    let lo = Lanes::from_fn(|i| ATANLO[id[i]]);
    let far = hi - (poly - lo - r);
    Lanes::from_fn(|i| {
        if high_abs(x.0[i]) < 0x3e40_0000 {
            x.0[i]
        } else if direct[i] {
            near.0[i]
        } else if x.0[i].is_sign_negative() {
            -far.0[i]
        } else {
            far.0[i]
        }
    })
}

const PI: f64 = f64::from_bits(0x4009_21fb_5444_2d18);
const PI_LO: f64 = f64::from_bits(0x3ca1_a626_3314_5c07);

/// The attack angle α = atan2(w, u) per lane, 0 at rest: bit for bit
/// `auvpf_core::model::attack_angle` (`libm::atan2`).
#[inline(always)]
pub fn attack_angle<const L: usize>(u: Lanes<L>, w: Lanes<L>) -> Lanes<L> {
    // atan2(y = w, x = u) on its general path in every lane: both finite and nonzero,
    // x ≠ 1, |y/x| within 2^±64.
    let general = |y: f64, x: f64| {
        let (iy, ix) = (high_abs(y), high_abs(x));
        x.is_finite()
            && y.is_finite()
            && y != 0.0
            && x != 0.0
            && x != 1.0
            && ix.wrapping_add(64 << 20) >= iy
            && iy.wrapping_add(64 << 20) >= ix
    };
    if !(ELEMENTARY_IS_LIBM && (0..L).all(|i| general(w.0[i], u.0[i]))) {
        return u.zip(w, auvpf_core::model::attack_angle);
    }
    let z = atan((w / u).abs());
    Lanes::from_fn(|i| {
        let m = (w.0[i].is_sign_negative() as u32) | ((u.0[i].is_sign_negative() as u32) << 1);
        let z = z.0[i];
        match m {
            0 => z,
            1 => -z,
            2 => PI - (z - PI_LO),
            _ => (z - PI_LO) - PI,
        }
    })
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;
    use auvpf_core::math;
    use auvpf_core::model::attack_angle as scalar_alpha;

    /// Bits of a lane result against the scalar function, for one vector of arguments.
    fn check1(x: [f64; 4]) {
        let (s, c) = sin_cos(Lanes(x));
        let a = atan(Lanes(x));
        for i in 0..4 {
            let (es, ec) = math::sin_cos(x[i]);
            assert_eq!(s.0[i].to_bits(), es.to_bits(), "sin {:e}", x[i]);
            assert_eq!(c.0[i].to_bits(), ec.to_bits(), "cos {:e}", x[i]);
            assert_eq!(
                a.0[i].to_bits(),
                math::atan(x[i]).to_bits(),
                "atan {:e}",
                x[i]
            );
        }
    }

    fn check2(u: [f64; 4], w: [f64; 4]) {
        let a = attack_angle(Lanes(u), Lanes(w));
        for i in 0..4 {
            let e = scalar_alpha(u[i], w[i]);
            assert_eq!(
                a.0[i].to_bits(),
                e.to_bits(),
                "atan2({:e}, {:e})",
                w[i],
                u[i]
            );
        }
    }

    /// A deterministic stream of f64 bit patterns (SplitMix64).
    fn stream(seed: u64) -> impl FnMut() -> u64 {
        let mut s = seed;
        move || {
            s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
    }

    /// The branch boundaries of sincos and atan (each high word's first value, the
    /// last value below it, and their neighbours), signed zeros, subnormals, huge values,
    /// infinities and NaN, in every lane position and mixed with ordinary arguments.
    #[test]
    fn edges_equal_libm_bit_for_bit() {
        let highs: [u32; 18] = [
            0x3fe9_21fb,
            0x3e46_a09e,
            0x3fdc_0000,
            0x3fe6_0000,
            0x3ff3_0000,
            0x4003_8000,
            0x4410_0000,
            0x3e40_0000,
            0x0010_0000,
            // rem_pio2's hand-reduced ranges and their special high words.
            0x400f_6a7a,
            0x4002_d97c,
            0x401c_463b,
            0x4015_fdbc,
            0x4012_d97c,
            0x4019_21fb,
            0x3ff9_21fb,
            0x4009_21fb,
            0x4139_21fb,
        ];
        let mut edges = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            1e-310,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1.0,
            -1.0,
            0.5,
            1.5,
            core::f64::consts::FRAC_PI_4,
            1e22,
            1e300,
        ];
        for h in highs {
            let b = u64::from(h) << 32;
            for bits in [b, b.wrapping_sub(1), b + 1, b | 0xffff_ffff, b + (1 << 32)] {
                for sign in [0, 1u64 << 63] {
                    edges.push(f64::from_bits(bits | sign));
                }
            }
        }
        // Multiples of π/2 and their neighbours (a second round of reduction in libm),
        // alone, with each other and with ordinary arguments.
        let mut near = Vec::new();
        for m in 1..300 {
            let b = (m as f64 * core::f64::consts::FRAC_PI_2).to_bits();
            for bits in [b - 2, b - 1, b, b + 1, b + 2] {
                near.push(f64::from_bits(bits));
                near.push(-f64::from_bits(bits));
            }
        }
        for w in near.windows(4) {
            check1([w[0], w[1], w[2], w[3]]);
            check1([w[0], 31.0, 2.0, -17.5]);
        }
        for (i, &e) in edges.iter().enumerate() {
            for &o in &edges {
                check1([e, o, 0.3, -0.1]);
                check1([0.2, 0.1, -0.05, e]);
                check2([1.7, e, 1.2, 0.9], [0.01, o, e, -0.3]);
                check2([e, 1.1, -2.0, 1.0], [o, e, 0.2, 0.4]);
            }
            // All four lanes on the same edge: the vector path, when it applies.
            check1([e, -e, e, e]);
            check2([1.5, 1.5, -1.5, -1.5], [e, -e, e, -e]);
            let _ = i;
        }
    }

    /// Four million arguments in each of the ranges the closed loop uses (sin/cos within
    /// ±π/4, where the lanes compute; atan across every branch; atan2 of forward speeds
    /// with any heave) and one million random bit patterns: every lane equals the scalar
    /// function bit for bit.
    #[test]
    fn millions_of_arguments_equal_libm_bit_for_bit() {
        let mut next = stream(31);
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        for _ in 0..1_000_000 {
            let x: [f64; 4] = core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 0.8);
            check1(x);
            let x: [f64; 4] = core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 6.0);
            check1(x);
            // The sine path's k·ω (reduced in lanes), and across the reduction's ranges.
            let x: [f64; 4] = core::array::from_fn(|_| unit() * 40.0);
            check1(x);
            let x: [f64; 4] = core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 1.6e6);
            check1(x);
            let u: [f64; 4] = core::array::from_fn(|_| 0.05 + 3.0 * unit());
            let w: [f64; 4] = core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 2.0);
            check2(u, w);
            let u: [f64; 4] = core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 3.0);
            check2(u, w);
        }
        let mut bits = stream(7);
        for _ in 0..250_000 {
            let x: [f64; 4] = core::array::from_fn(|_| f64::from_bits(bits()));
            check1(x);
            let y: [f64; 4] = core::array::from_fn(|_| f64::from_bits(bits()));
            check2(x, y);
        }
    }
}
