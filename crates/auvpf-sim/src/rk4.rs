//! Classic fourth-order Runge–Kutta, the plant's integrator (SPEC §5).

/// One classic RK4 step of ẏ = f(t, y) over `h`.
pub fn step<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let k1 = f(t, y);
    step_split(|t| t, |t, y| f(*t, y), t, y, &k1, h)
}

/// [`step`] for ẏ = f(g(t), y), with the first stage k1 already known: `at` = g turns a
/// stage time into what `f` needs of it (e.g. a disturbance's time profile), and is
/// evaluated once per stage time, t + h/2 serving both k2 and k3.
#[inline]
pub fn step_split<const N: usize, G>(
    at: impl Fn(f64) -> G,
    f: impl Fn(&G, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
) -> [f64; N] {
    step_split_sized(at, f, t, y, k1, &StepSize::new(h))
}

/// RK4's step h (s) with the fractions of it that every step takes, h/2 and h/6, worked
/// out once: a plant that steps with the same h all run keeps one, so that its steps do
/// not divide by 6 (nor T by the sub-steps) every sample (issue 31). The same divisions,
/// so [`step_split_sized`] gives [`step_split`]'s bits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSize {
    /// h, s.
    pub h: f64,
    /// h/2, s.
    half: f64,
    /// h/6, s.
    sixth: f64,
}

impl StepSize {
    /// The fractions of a step of `h` s.
    pub fn new(h: f64) -> Self {
        Self {
            h,
            half: h / 2.0,
            sixth: h / 6.0,
        }
    }
}

/// [`step_split`] over a step whose fractions were worked out before (see [`StepSize`]).
/// Inlined always, so that [`step_split`], which calls it, inlines as the one body it
/// was before (with plain `#[inline]` the at-sea and 6-DOF steps, which call
/// `step_split`, executed 6–7 more instructions a sample).
#[inline(always)]
pub fn step_split_sized<const N: usize, G>(
    at: impl Fn(f64) -> G,
    f: impl Fn(&G, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    size: &StepSize,
) -> [f64; N] {
    let StepSize { h, half, sixth } = *size;
    let axpy = |a: &[f64; N], k: &[f64; N], c: f64| -> [f64; N] {
        core::array::from_fn(|i| a[i] + c * k[i])
    };
    let mid = at(t + half);
    let k2 = f(&mid, &axpy(y, k1, half));
    let k3 = f(&mid, &axpy(y, &k2, half));
    let k4 = f(&at(t + h), &axpy(y, &k3, h));
    core::array::from_fn(|i| y[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_fourth_order() {
        // ẏ = −y: local error ~h⁵, global error ~h⁴.
        let solve = |h: f64| {
            let n = (1.0 / h).round() as usize;
            let mut y = [1.0];
            for k in 0..n {
                y = step(|_, y: &[f64; 1]| [-y[0]], k as f64 * h, &y, h);
            }
            (y[0] - (-1.0f64).exp()).abs()
        };
        let (e1, e2) = (solve(0.1), solve(0.05));
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.15, "observed order {order}");
    }

    #[test]
    fn a_sized_step_is_the_plain_step_bit_for_bit() {
        // A stiff-ish nonlinear system, steps whose fractions round (0.05/6, 0.1/3/6):
        // the sizes worked out once must give exactly the bits of the step that divides.
        let f = |t: &f64, y: &[f64; 3]| [y[1], -y[0] * y[2].sin() + t.cos(), -0.3 * y[2] * y[1]];
        for h in [0.05, 0.1 / 3.0, 1e-3, 0.7, 1.0 / 7.0] {
            let (mut a, mut b) = ([1.0, -0.5, 0.25], [1.0, -0.5, 0.25]);
            for k in 0..200 {
                let t = f64::from(k) * h;
                let (ka, kb) = (f(&t, &a), f(&t, &b));
                a = step_split(|t| t, f, t, &a, &ka, h);
                b = step_split_sized(|t| t, f, t, &b, &kb, &StepSize::new(h));
                assert_eq!(
                    a.map(f64::to_bits),
                    b.map(f64::to_bits),
                    "h = {h}, step {k}"
                );
            }
            assert!(a.iter().all(|v| v.is_finite()));
        }
    }
}
