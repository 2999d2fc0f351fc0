//! Lane-exact glibc `sin` and `cos` (the platform functions [`crate::elementary::sin`]
//! and `cos` call on Linux): the algorithm of glibc's `sysdeps/ieee754/dbl-64/s_sin.c`
//! (IBM's Accurate Mathematical Library: `do_sin`, `do_cos`, `reduce_sincos`,
//! `TAYLOR_SIN` and the table `__sincostab` of sin and cos at i/128) ported to
//! [`Lanes`], for the arguments of Case 2's noisy phases and Box–Muller angles.
//!
//! # Which glibc function this is
//! On x86_64 glibc picks its implementation at load time: on a CPU with FMA and AVX2 the
//! copy compiled with `-mfma -mavx2` (`__sin_fma`, `__cos_fma`), in which GCC fused every
//! product whose only uses are additions or subtractions into a fused multiply-add. This
//! port is that copy: each fused operation is a `mul_add` (one rounding), in the places
//! the disassembly of glibc 2.36's `__sin_fma` shows them (the reduction's five, the
//! polynomials', the three of each kernel's correction, Taylor's `P·a − da/2`). It runs
//! only where that is the function the scalar code gets ([`available`]: x86_64 with FMA
//! and AVX2, the platform's libm in use, and a self-check against the scalar calls on
//! 2 048 arguments of every branch at first use); anywhere else the lanes call the
//! scalar function lane by lane.
//!
//! # Branches and the rare paths
//! Every lane computes the reduction and both kernels (the Taylor and the table form of
//! `do_sin`, and `do_cos`), and keeps its own branch's result, so each lane's result is
//! the scalar function's. |x| ≥ 105 414 350 (glibc's `__branred`), infinities and NaN
//! send the whole vector to the scalar function.
//!
//! # The table
//! `sincostab.rs` is generated from the table's definition (sin and cos of i/128 and
//! their remainders, each rounded to nearest) by `scripts/gen-sincostab.py`. glibc's own
//! table was computed with slightly less precision: 18 of its 220 remainder words differ
//! from the correctly rounded ones by 1 to 32 units in their last place (at most 2⁻¹¹⁰
//! absolute, where the result's unit is ≥ 2⁻⁶⁰). A remainder enters the result through
//! three roundings of much coarser units, so such a difference can change a result only
//! when one of them falls within 2⁻¹¹⁰ of a tie; `tests` check 10⁷ arguments across every
//! branch and every table entry, bit for bit against glibc, with none different.

use super::sincostab::SINCOSTAB;
use super::transcendental::high_abs;

// Taylor coefficients of `TAYLOR_SIN` (usncs.h).
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5555);
const S2: f64 = f64::from_bits(0x3f81_1111_1111_0ece);
const S3: f64 = f64::from_bits(0xbf2a_01a0_19db_08b8);
const S4: f64 = f64::from_bits(0x3ec7_1de2_7b9a_7ed9);
const S5: f64 = f64::from_bits(0xbe5a_ddff_c2fc_df59);
/// 1.5·2⁴⁵: `BIG + |x|` rounds |x| to a multiple of 1/128, its low word the index.
const BIG: f64 = f64::from_bits(0x42c8_0000_0000_0000);
/// π/2 = HP0 + HP1.
const HP0: f64 = f64::from_bits(0x3ff9_21fb_5444_2d18);
const HP1: f64 = f64::from_bits(0x3c91_a626_3314_5c07);
/// π/2 in four parts for the reduction.
const MP1: f64 = f64::from_bits(0x3ff9_21fb_5800_0000);
const MP2: f64 = f64::from_bits(0xbe4d_de97_3c00_0000);
const PP3: f64 = f64::from_bits(0xbc8c_b3b3_9800_0000);
const PP4: f64 = f64::from_bits(0xbacd_747f_23e3_2ed7);
/// 2/π and 1.5·2⁵² (rounds to an integer).
const HPINV: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883);
const TOINT: f64 = f64::from_bits(0x4338_0000_0000_0000);
// The kernels' polynomials (s_sin.c).
const SN3: f64 = f64::from_bits(0xbfc5_5555_5555_5515);
const SN5: f64 = f64::from_bits(0x3f81_1110_e829_872f);
const CS2: f64 = f64::from_bits(0x3fe0_0000_0000_0000);
const CS4: f64 = f64::from_bits(0xbfa5_5555_5555_5535);
const CS6: f64 = f64::from_bits(0x3f56_c16b_edd9_e239);

/// |x| below which `do_sin` is the Taylor form.
const TAYLOR_BOUND: f64 = 0.126;

/// Four lanes in one AVX register, with the operations the port needs: each one IEEE
/// operation per lane (`fma`, `fnma` a single rounding, glibc's `vfmadd`, `vfnmadd`).
#[cfg(target_arch = "x86_64")]
mod v4 {
    use core::arch::x86_64::*;

    #[derive(Clone, Copy)]
    pub(super) struct V4(pub(super) __m256d);

    impl V4 {
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn splat(v: f64) -> Self {
            Self(_mm256_set1_pd(v))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn new(a: [f64; 4]) -> Self {
            Self(_mm256_setr_pd(a[0], a[1], a[2], a[3]))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn get(self) -> [f64; 4] {
            // SAFETY: __m256d and [f64; 4] are both 32 bytes of four f64, every bit
            // pattern valid for both.
            #[allow(unsafe_code)]
            unsafe {
                core::mem::transmute::<__m256d, [f64; 4]>(self.0)
            }
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn add(self, o: Self) -> Self {
            Self(_mm256_add_pd(self.0, o.0))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn sub(self, o: Self) -> Self {
            Self(_mm256_sub_pd(self.0, o.0))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn mul(self, o: Self) -> Self {
            Self(_mm256_mul_pd(self.0, o.0))
        }
        /// −x (the sign flipped, exact).
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn neg(self) -> Self {
            Self(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)))
        }
        /// |x|.
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn abs(self) -> Self {
            Self(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0))
        }
        /// |self| with the sign of `o` (copysign).
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn copysign(self, o: Self) -> Self {
            let m = _mm256_set1_pd(-0.0);
            Self(_mm256_or_pd(
                _mm256_andnot_pd(m, self.0),
                _mm256_and_pd(m, o.0),
            ))
        }
        /// self where `m` (a comparison's all-ones lanes), else `o`.
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn select(m: __m256d, a: Self, o: Self) -> Self {
            Self(_mm256_blendv_pd(o.0, a.0, m))
        }
        /// Lanes where self ≤ 0 (ordered).
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn le_zero(self) -> __m256d {
            _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, _mm256_setzero_pd())
        }
        /// Lanes where self < 0 (ordered).
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn lt_zero(self) -> __m256d {
            _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, _mm256_setzero_pd())
        }
        /// Lanes where self < o (ordered).
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn lt(self, o: Self) -> __m256d {
            _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0)
        }
    }

    /// a·b + c, one rounding.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn fma(a: V4, b: V4, c: V4) -> V4 {
        V4(_mm256_fmadd_pd(a.0, b.0, c.0))
    }

    /// c − a·b, one rounding.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn fnma(a: V4, b: V4, c: V4) -> V4 {
        V4(_mm256_fnmadd_pd(a.0, b.0, c.0))
    }
}

#[cfg(target_arch = "x86_64")]
use v4::{fma, fnma, V4};

/// The table's four values at the index of `u` = BIG + |x| (its low word).
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn lookup(u: V4) -> [V4; 4] {
    let u = u.get();
    let k: [usize; 4] = core::array::from_fn(|i| ((u[i].to_bits() as u32) as usize).min(109) * 4);
    core::array::from_fn(|j| {
        V4::new(core::array::from_fn(|i| {
            f64::from_bits(SINCOSTAB[k[i] + j])
        }))
    })
}

/// `do_sin(x, dx)`: sin(x + dx) for |x| ≲ 0.86 (the Taylor form below 0.126).
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn do_sin(x: V4, dx: V4) -> V4 {
    let s = V4::splat;
    // TAYLOR_SIN(x·x, x, dx).
    let xx = x.mul(x);
    let p = fma(
        fma(fma(fma(s(S5), xx, s(S4)), xx, s(S3)), xx, s(S2)),
        xx,
        s(S1),
    );
    let taylor = x.add(fma(xx, fma(p, x, s(0.5).mul(dx).neg()), dx));
    // The table form.
    let dx = V4::select(x.le_zero(), dx.neg(), dx);
    let ax = x.abs();
    let u = s(BIG).add(ax);
    let xr = ax.sub(u.sub(s(BIG)));
    let xx = xr.mul(xr);
    let st = xr.add(fma(xr.mul(xx), fma(xx, s(SN5), s(SN3)), dx));
    let c = fma(xr, dx, xx.mul(fma(xx, fma(xx, s(CS6), s(CS4)), s(CS2))));
    let [sn, ssn, cs, ccs] = lookup(u);
    let cor = fma(st, cs, fnma(c, sn, fma(st, ccs, ssn)));
    let table = sn.add(cor).copysign(x);
    V4::select(ax.lt(s(TAYLOR_BOUND)), taylor, table)
}

/// `do_cos(x, dx)`: cos(x + dx) for |x| ≲ 0.86.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn do_cos(x: V4, dx: V4) -> V4 {
    let s = V4::splat;
    let dx = V4::select(x.lt_zero(), dx.neg(), dx);
    let ax = x.abs();
    let u = s(BIG).add(ax);
    let xr = ax.sub(u.sub(s(BIG))).add(dx);
    let xx = xr.mul(xr);
    let st = fma(xr.mul(xx), fma(xx, s(SN5), s(SN3)), xr);
    let c = xx.mul(fma(xx, fma(xx, s(CS6), s(CS4)), s(CS2)));
    let [sn, ssn, cs, ccs] = lookup(u);
    let cor = fnma(sn, st, fnma(cs, c, fnma(st, ssn, ccs)));
    cs.add(cor)
}

/// `reduce_sincos(x)`: (a, da, t) with x = n·π/2 + a + da, |x| < 105 414 350, n the
/// low bits of t.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn reduce(x: V4) -> (V4, V4, V4) {
    let s = V4::splat;
    let t = fma(x, s(HPINV), s(TOINT));
    let xn = t.sub(s(TOINT));
    let y = fnma(xn, s(MP2), fnma(xn, s(MP1), x));
    let t2 = fnma(xn, s(PP3), y);
    let db = fnma(xn, s(PP3), y.sub(t2));
    let b = fnma(xn, s(PP4), t2);
    let db = db.add(fnma(xn, s(PP4), t2.sub(b)));
    (b, db, t)
}

/// glibc's `sin` and `cos` of each lane, both from one evaluation of each kernel: each
/// lane takes its own branch of each function (the kernels' arguments, which kernel
/// each result is, how its sign is set) by selects, without a branch. Every lane finite
/// with |x| < 105 414 350 ([`ported`]).
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn sin_cos4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    use core::arch::x86_64::*;
    let s = V4::splat;
    // A high-word bound H as |x| < H·2³² (the same comparison for |x| finite).
    let below = |v: V4, h: u64| v.lt(s(f64::from_bits(h << 32)));
    let xv = V4::new(x);
    let ax = xv.abs();
    let (ra, rda, t) = reduce(xv);
    let small = below(ax, 0x3feb_6000);
    let mid = below(ax, 0x4003_68fd);
    // The middle range: sin x = ±do_cos(π/2 − |x|), cos x = do_sin of the same, split.
    let y = s(HP0).sub(ax);
    let ys = y.add(s(HP1));
    let yds = y.sub(ys).add(s(HP1));
    let zero = s(0.0);
    let pick = |small_v: V4, mid_v: V4, red_v: V4| {
        V4::select(small, small_v, V4::select(mid, mid_v, red_v))
    };
    let ks = do_sin(pick(xv, ys, ra), pick(zero, yds, rda));
    let kc = do_cos(pick(xv, y, ra), pick(zero, s(HP1), rda));
    // The reduced range's quadrant n (t's low bits): sin is do_cos for n odd, negated for
    // n & 2; cos is sin's of n + 1.
    let n = _mm256_castpd_si256(t.0);
    let quadrant = |n: __m256i| {
        let one = _mm256_set1_epi64x(1);
        let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(n, one), one));
        let neg = _mm256_castsi256_pd(_mm256_slli_epi64::<62>(_mm256_and_si256(
            n,
            _mm256_set1_epi64x(2),
        )));
        V4(_mm256_xor_pd(V4::select(odd, kc, ks).0, neg))
    };
    let sin_red = quadrant(n);
    let cos_red = quadrant(_mm256_add_epi64(n, _mm256_set1_epi64x(1)));
    let sin = V4::select(
        below(ax, 0x3e50_0000),
        xv,
        pick(ks, kc.copysign(xv), sin_red),
    );
    let cos = V4::select(below(ax, 0x3e40_0000), s(1.0), pick(kc, ks, cos_red));
    (sin.get(), cos.get())
}

/// Whether every lane is on one of the ported paths (finite, |x| < 105 414 350).
#[inline(always)]
fn ported(x: &[f64]) -> bool {
    x.iter().all(|&v| high_abs(v) < 0x4199_21fb)
}

/// glibc's sin and cos of every `x[i]` into `sin[i]`, `cos[i]`, four at a time (AVX2
/// and FMA: [`available`] checks them; any vector with an argument off the ported paths,
/// and the last partial one, through the scalar functions).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn sin_cos_fma(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let mut xs = x.chunks_exact(4);
    let mut ss = sin.chunks_exact_mut(4);
    let mut cs = cos.chunks_exact_mut(4);
    for ((x, s), c) in (&mut xs).zip(&mut ss).zip(&mut cs) {
        let v = [x[0], x[1], x[2], x[3]];
        if ported(&v) {
            let (vs, vc) = sin_cos4(v);
            s.copy_from_slice(&vs);
            c.copy_from_slice(&vc);
        } else {
            for i in 0..4 {
                (s[i], c[i]) = separate(v[i]);
            }
        }
    }
    let rest = xs
        .remainder()
        .iter()
        .zip(ss.into_remainder())
        .zip(cs.into_remainder());
    for ((&x, s), c) in rest {
        (*s, *c) = separate(x);
    }
}

/// glibc's sin and cos of every `x[i]` into `sin[i]`, `cos[i]` (slices of one length):
/// the lane port where [`available`], else the scalar functions. Every result is the
/// scalar function's ([`crate::elementary::sin`], `cos`) bit for bit.
pub fn sin_cos(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    assert!(
        x.len() == sin.len() && x.len() == cos.len(),
        "one result per argument"
    );
    #[cfg(target_arch = "x86_64")]
    if available() {
        // SAFETY: `available` holds only on a CPU with AVX2 and FMA, which it checks
        // with `is_x86_feature_detected!`.
        #[allow(unsafe_code)]
        unsafe {
            sin_cos_fma(x, sin, cos)
        };
        return;
    }
    for ((&x, s), c) in x.iter().zip(sin).zip(cos) {
        (*s, *c) = separate(x);
    }
}

/// glibc's sin x and cos x as two separate calls (through `black_box`, so the compiler
/// cannot merge them into one `sincos` call).
fn separate(x: f64) -> (f64, f64) {
    type F = fn(f64) -> f64;
    let (s, c): (F, F) = (crate::elementary::sin, crate::elementary::cos);
    (std::hint::black_box(s)(x), std::hint::black_box(c)(x))
}

/// Arguments of every branch of glibc's sin and cos (their boundaries, the Taylor bound,
/// table points and midpoints, multiples of π/2, the ranges the closed loop uses).
fn self_check_arguments() -> Vec<f64> {
    let mut v = Vec::new();
    for h in [
        0x3e40_0000u64,
        0x3e50_0000,
        0x3feb_6000,
        0x4003_68fd,
        0x4199_21fb,
    ] {
        let b = h << 32;
        for bits in [b - 1, b, b + 1, b | 0xffff_ffff] {
            v.push(f64::from_bits(bits));
            v.push(-f64::from_bits(bits));
        }
    }
    for i in 0..110 {
        for d in [0.0, 0.3, 0.5, 0.7] {
            v.push((i as f64 + d) / 128.0);
        }
    }
    for m in 1..40 {
        v.push(m as f64 * core::f64::consts::FRAC_PI_2);
    }
    v.extend([
        0.0,
        -0.0,
        TAYLOR_BOUND,
        -TAYLOR_BOUND,
        1e-300,
        7.4,
        2.0 * core::f64::consts::PI,
    ]);
    let mut s = 0x2545_f491_4f6c_dd1du64;
    while v.len() < 2048 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        v.push(((s >> 11) as f64 / (1u64 << 53) as f64 - 0.25) * 10.0);
    }
    v
}

/// Whether the lanes may use [`sin`] and [`cos`] in place of the scalar functions: an
/// x86_64 CPU with FMA and AVX2 (glibc's `__sin_fma`), the platform's libm in use (not
/// `portable-math`), and, checked once, every argument of [`self_check_arguments`]
/// giving the scalar functions' bits (another glibc, or another libm, fails it).
pub fn available() -> bool {
    static OK: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *OK.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            std::arch::is_x86_feature_detected!("fma")
                && std::arch::is_x86_feature_detected!("avx2")
                && !crate::elementary::PORTABLE
                && {
                    let args = self_check_arguments();
                    let mut s = vec![0.0; args.len()];
                    let mut c = vec![0.0; args.len()];
                    // SAFETY: the CPU has AVX2 and FMA (checked just above).
                    #[allow(unsafe_code)]
                    unsafe {
                        sin_cos_fma(&args, &mut s, &mut c)
                    };
                    args.iter().zip(s.iter().zip(&c)).all(|(&x, (s, c))| {
                        let (es, ec) = separate(x);
                        s.to_bits() == es.to_bits() && c.to_bits() == ec.to_bits()
                    })
                }
        }
        #[cfg(not(target_arch = "x86_64"))]
        false
    })
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    /// The batch function on four arguments against glibc's separate sin and cos
    /// calls and its `sincos` (what `f64::sin_cos` becomes), bit for bit.
    fn check(x: [f64; 4]) {
        let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
        sin_cos(&x, &mut s, &mut c);
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for i in 0..4 {
            let (es, ec) = separate(x[i]);
            let (ps, pc) = crate::elementary::sin_cos(std::hint::black_box(x[i]));
            assert!(
                same(s[i], es),
                "sin {:e} ({:?}): {:e} vs {:e}",
                x[i],
                x,
                s[i],
                es
            );
            assert!(
                same(c[i], ec),
                "cos {:e} ({:?}): {:e} vs {:e}",
                x[i],
                x,
                c[i],
                ec
            );
            assert!(same(s[i], ps) && same(c[i], pc), "sincos {:e}", x[i]);
        }
    }

    /// Lengths that are not a multiple of four: the tail through the scalar functions.
    #[test]
    fn any_length_equals_glibc() {
        let x: Vec<f64> = (0..23).map(|i| i as f64 * 0.37 - 2.0).collect();
        for n in 0..x.len() {
            let (mut s, mut c) = (vec![0.0; n], vec![0.0; n]);
            sin_cos(&x[..n], &mut s, &mut c);
            for i in 0..n {
                let (es, ec) = separate(x[i]);
                assert_eq!(
                    (s[i].to_bits(), c[i].to_bits()),
                    (es.to_bits(), ec.to_bits())
                );
            }
        }
    }

    /// A deterministic stream of 64-bit words (SplitMix64).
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

    /// Whether this machine runs the glibc function ported: on x86_64 with FMA and AVX2
    /// and the platform libm it must (a failed self-check fails the test); anywhere else
    /// the tests check nothing and say so.
    fn ported_here() -> bool {
        #[cfg(target_arch = "x86_64")]
        let cpu = std::arch::is_x86_feature_detected!("fma")
            && std::arch::is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let cpu = false;
        if !cpu || crate::elementary::PORTABLE {
            eprintln!("SKIPPED: glibc sin/cos lane port (needs x86_64 FMA+AVX2 and glibc)");
            return false;
        }
        assert!(
            available(),
            "the self-check against glibc's sin and cos failed"
        );
        true
    }

    /// Every branch edge (each boundary's high word, neighbours, both signs), signed
    /// zeros, subnormals, the Taylor bound, table points ± half a step, multiples of π/2
    /// and their neighbours, huge values, infinities and NaN, in every lane position.
    #[test]
    fn edges_equal_glibc_bit_for_bit() {
        if !ported_here() {
            return;
        }
        let mut edges = self_check_arguments()[..600].to_vec();
        edges.extend([
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e22,
            105_414_349.0,
            105_414_351.0,
        ]);
        for m in 1..200 {
            let x = m as f64 * core::f64::consts::FRAC_PI_2;
            for b in [x.to_bits() - 2, x.to_bits() - 1, x.to_bits() + 1] {
                edges.push(f64::from_bits(b));
                edges.push(-f64::from_bits(b));
            }
        }
        for i in 0..111 {
            let x = (i as f64 + 0.5) / 128.0;
            for b in [x.to_bits() - 1, x.to_bits(), x.to_bits() + 1] {
                edges.push(f64::from_bits(b));
                edges.push(-f64::from_bits(b));
            }
        }
        for &e in &edges {
            check([e, 0.3, -1.2, 5.0]);
            check([2.0, e, e, -e]);
        }
        for w in edges.chunks_exact(4) {
            check([w[0], w[1], w[2], w[3]]);
        }
    }

    /// Ten million arguments: uniform in the ranges the closed loop uses (Box–Muller's
    /// [0, 2π), Case 2's phases within ±8), across the branches (±3, ±40, ±10⁶) and
    /// every table entry, and random bit patterns: every lane equals glibc bit for bit.
    #[test]
    fn ten_million_arguments_equal_glibc_bit_for_bit() {
        if !ported_here() {
            return;
        }
        let mut next = stream(2026);
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        for _ in 0..400_000 {
            check(core::array::from_fn(|_| {
                2.0 * core::f64::consts::PI * unit()
            }));
            check(core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 8.0));
            check(core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 0.9));
            check(core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 3.0));
            check(core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 40.0));
            check(core::array::from_fn(|_| (unit() * 2.0 - 1.0) * 1e6));
        }
        let mut bits = stream(9);
        for _ in 0..100_000 {
            check(core::array::from_fn(|_| f64::from_bits(bits())));
        }
    }
}
