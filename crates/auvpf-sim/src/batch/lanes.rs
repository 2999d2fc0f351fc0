//! `L` f64 values stepped together: the structure-of-arrays number of the batched runs
//! ([`super`]).
//!
//! Every operation is the scalar IEEE operation applied lane by lane, in a loop over a
//! `[f64; L]` the compiler turns into packed SSE2/AVX instructions: `+ − × ÷ √` and
//! `abs`, `max`, `min` are correctly rounded (or exact), so each lane's result is bit for
//! bit the scalar expression's written in the same order. Rust never contracts `a·b + c`
//! into a fused multiply-add, so no operation here changes the rounding. Functions with
//! branches (the signs of Han's fhan, saturation, wrapping) are `select`s of both sides,
//! or the scalar function lane by lane; the transcendentals (`sin`, `cos`, `tanh`, `atan`,
//! `atan2`) are the scalar `libm` functions lane by lane through [`Lanes::map`], the same
//! calls the scalar run makes.
//!
//! The operations are `#[inline]`, not `#[inline(always)]`: always-inlined, rustc pasted
//! each one's loop over the lanes into the batched step before LLVM had unrolled it, and
//! LLVM's loop passes then worked through hundreds of loops in one function, once per
//! lane width and instruction set. auvpf-sim's release build took 218 s, 173 s of it in
//! LLVM's passes over the batched step alone; with `#[inline]` each operation is
//! unrolled in its own small body first and inlined afterwards, and the build takes
//! 83 s, with the same bits and a faster sweep (README, Performance).

use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// `L` lanes of f64 (one per run of a batch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// Every lane `x`.
    #[inline]
    pub fn splat(x: f64) -> Self {
        Self([x; L])
    }

    /// Lane i from `f(i)`.
    #[inline]
    pub fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        let mut r = [0.0; L];
        for (i, v) in r.iter_mut().enumerate() {
            *v = f(i);
        }
        Self(r)
    }

    /// `f` of each lane (a scalar function, e.g. a transcendental, lane by lane).
    #[inline]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut r = self.0;
        for v in r.iter_mut() {
            *v = f(*v);
        }
        Self(r)
    }

    /// `f` of each pair of lanes.
    #[inline]
    pub fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = self.0;
        for (v, w) in r.iter_mut().zip(o.0) {
            *v = f(*v, w);
        }
        Self(r)
    }

    /// Two results of `f` per lane (sin and cos of one angle).
    #[inline]
    pub fn map2(self, f: impl Fn(f64) -> (f64, f64)) -> (Self, Self) {
        let mut a = [0.0; L];
        let mut b = [0.0; L];
        for i in 0..L {
            (a[i], b[i]) = f(self.0[i]);
        }
        (Self(a), Self(b))
    }

    /// |x| per lane.
    #[inline]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// √x per lane (IEEE, correctly rounded).
    #[inline]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    /// `f64::max` per lane.
    #[inline]
    pub fn max(self, o: Self) -> Self {
        self.zip(o, f64::max)
    }

    /// sign(x) with sign(0) = 0 (and sign(NaN) = 0), as `auvpf_core::math::sign`.
    #[inline]
    pub fn sign(self) -> Self {
        self.map(|x| {
            let p = if x > 0.0 { 1.0 } else { 0.0 };
            let n = if x < 0.0 { 1.0 } else { 0.0 };
            p - n
        })
    }

    /// Whether every lane is finite.
    #[inline]
    pub fn all_finite(self) -> bool {
        self.0.iter().all(|x| x.is_finite())
    }
}

macro_rules! binary {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for Lanes<L> {
            type Output = Self;
            #[inline]
            fn $f(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
        impl<const L: usize> $tr<f64> for Lanes<L> {
            type Output = Self;
            #[inline]
            fn $f(self, o: f64) -> Self {
                self.map(|a| a $op o)
            }
        }
        impl<const L: usize> $tr<Lanes<L>> for f64 {
            type Output = Lanes<L>;
            #[inline]
            fn $f(self, o: Lanes<L>) -> Lanes<L> {
                o.map(|b| self $op b)
            }
        }
    };
}

binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.map(|x| -x)
    }
}

impl<const L: usize> AddAssign for Lanes<L> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each operator is the scalar one lane by lane, on both sides of a scalar, bit for bit
    /// (including the signed zeros, subnormals and infinities of the edge cases).
    #[test]
    fn operators_are_the_scalar_ones_per_lane() {
        let xs = [1.5, -0.0, 3.0e-310, -7.25, f64::INFINITY, 1e300, 0.0, -2.0];
        let ys = [0.3, 0.0, -1.0, 1e-300, 2.0, 1e10, -0.0, f64::NAN];
        let (a, b) = (Lanes(xs), Lanes(ys));
        let same = |l: Lanes<8>, f: &dyn Fn(f64, f64) -> f64| {
            for i in 0..8 {
                let (got, want) = (l.0[i], f(xs[i], ys[i]));
                // A NaN's sign and payload are not specified (a constant-folded 0/0 and
                // the instruction's differ): NaN matches NaN.
                let same = got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan());
                assert!(same, "lane {i}: {got:e} vs {want:e}");
            }
        };
        same(a + b, &|x, y| x + y);
        same(a - b, &|x, y| x - y);
        same(a * b, &|x, y| x * y);
        same(a / b, &|x, y| x / y);
        same(-a, &|x, _| -x);
        same(a * 0.7, &|x, _| x * 0.7);
        same(0.7 - a, &|x, _| 0.7 - x);
        same(a.max(b), &|x, y| x.max(y));
        same(a.sqrt(), &|x, _| x.sqrt());
        same(a.sign(), &|x, _| auvpf_core::math::sign(x));
        same(b.sign(), &|_, y| auvpf_core::math::sign(y));
        assert!(!b.all_finite() && Lanes([1.0, 2.0]).all_finite());
    }
}
