//! Named signals: what a controller, a guidance law or an estimator reports each sample.
//!
//! A set of signals is declared once with [`signals!`](crate::signals!): one struct of `f64` fields whose
//! declaration gives each signal its name (the trajectory column, the Python telemetry
//! key, the C signal name), its unit and its description, in one order. Everything that
//! shows signals — the recorder's CSV header and rows, Python's `telemetry`, the C
//! signal accessors, the figures — reads that declaration ([`Signals::SIGNALS`] and
//! [`Signals::write`]), so a name and its value can never fall out of step.
//!
//! ```
//! use auvpf_core::signal::Signals;
//! auvpf_core::signals! {
//!     /// A toy law's signals.
//!     pub struct Toy {
//!         /// Desired rate, rad/s.
//!         rate: "rad/s",
//!         /// Surge force, N.
//!         f_u as "F_u": "N",
//!     }
//! }
//! let t = Toy { rate: 0.5, f_u: 10.0 };
//! assert_eq!(Toy::SIGNALS[1].name, "F_u");
//! assert_eq!(Toy::SIGNALS[1].unit, "N");
//! let mut out = [0.0; 2];
//! assert_eq!(t.write(&mut out), 2);
//! assert_eq!(out, [0.5, 10.0]);
//! ```

/// One signal: its name, unit and meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signal {
    /// Machine name: the trajectory column (`d_u_hat`, `F_u_cmd`).
    pub name: &'static str,
    /// SI unit (`m/s²`, `rad`, `N·m`; `1` for dimensionless).
    pub unit: &'static str,
    /// One line on what it is (the field's doc comment).
    pub description: &'static str,
}

/// The most signals one declared set may have for [`Signals::get`] and
/// [`Signals::visit`].
pub const MAX_SIGNALS: usize = 64;

/// A fixed set of named `f64` signals, declared with [`signals!`](crate::signals!).
pub trait Signals: Copy + Default + PartialEq + core::fmt::Debug {
    /// Every signal, in the order of [`Signals::write`].
    const SIGNALS: &'static [Signal];

    /// Writes the values in the order of [`Signals::SIGNALS`] into the start of `out`
    /// and returns how many were written (`SIGNALS.len()`). `out` must be at least that
    /// long.
    fn write(&self, out: &mut [f64]) -> usize;

    /// The value of the signal called `name`, if this set has one.
    fn get(&self, name: &str) -> Option<f64> {
        let i = Self::SIGNALS.iter().position(|s| s.name == name)?;
        let mut out = [0.0; MAX_SIGNALS];
        (Self::SIGNALS.len() <= MAX_SIGNALS).then(|| self.write(&mut out))?;
        out.get(i).copied()
    }

    /// The sum of the values: finite only if every value is (see [`all_finite`]), at one
    /// add per value. The [`signals!`](crate::signals!) macro sums the fields themselves; this default
    /// goes through [`Signals::visit`].
    #[inline]
    fn sum(&self) -> f64 {
        let mut sum = 0.0;
        self.visit(&mut |_, v| sum += v);
        sum
    }

    /// Whether every value is finite: [`Signals::sum`], and value by value only when
    /// the sum is not finite.
    #[inline]
    fn all_finite(&self) -> bool {
        self.sum().is_finite() || self.first_non_finite().is_none()
    }

    /// The first signal whose value is NaN or ±∞, with that value (a refused sample's
    /// reason: the cold path, after [`Signals::all_finite`] said no).
    fn first_non_finite(&self) -> Option<(&'static Signal, f64)> {
        let mut first = None;
        self.visit(&mut |s, v| {
            if first.is_none() && !v.is_finite() {
                first = Some((s, v));
            }
        });
        first
    }

    /// Calls `f` with every signal and its value, in the order of [`Signals::SIGNALS`]
    /// (sets of at most [`MAX_SIGNALS`]).
    #[inline]
    fn visit(&self, f: &mut dyn FnMut(&'static Signal, f64)) {
        let mut out = [0.0; MAX_SIGNALS];
        if Self::SIGNALS.len() <= MAX_SIGNALS {
            let n = self.write(&mut out);
            for (s, v) in Self::SIGNALS.iter().zip(&out[..n]) {
                f(s, *v);
            }
        }
    }
}

/// The empty set: a law that reports nothing beyond the frame's signals.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoSignals;

impl Signals for NoSignals {
    const SIGNALS: &'static [Signal] = &[];

    #[inline(always)]
    fn write(&self, _: &mut [f64]) -> usize {
        0
    }

    #[inline(always)]
    fn sum(&self) -> f64 {
        0.0
    }
}

/// Whether every value is finite, at one floating-point add per value on the way of a
/// step that is (every usable sample): the sum of finite values is finite or overflows,
/// and a NaN or ±∞ anywhere makes it NaN or ±∞, so a finite sum proves every value
/// finite. Only a non-finite sum (a value not finite, or finite ones whose sum
/// overflows) looks at each value. The adds run in order (no vector shuffles; the sum's
/// one branch is predicted, so the step does not wait on the chain).
#[inline(always)]
pub fn all_finite<const N: usize>(values: &[f64; N]) -> bool {
    values.iter().fold(0.0, |sum, v| sum + v).is_finite() || each_finite(values)
}

/// [`all_finite`]'s cold half: value by value.
#[cold]
#[inline(never)]
fn each_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// Declares a [`Signals`] struct: each field is an `f64` named as the signal (or `field
/// as "Name"` when the signal's name is not a Rust field name), with its unit after the
/// colon and its doc comment as its description.
#[macro_export]
macro_rules! signals {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $( $(#[doc = $doc:literal])* $field:ident $(as $column:literal)? : $unit:literal ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        $vis struct $name {
            $( $(#[doc = $doc])* pub $field: f64, )*
        }

        impl $crate::signal::Signals for $name {
            const SIGNALS: &'static [$crate::signal::Signal] = &[
                $( $crate::signal::Signal {
                    name: $crate::signals!(@name $field $($column)?),
                    unit: $unit,
                    description: $crate::signals!(@doc $($doc)*),
                }, )*
            ];

            #[inline(always)]
            fn write(&self, out: &mut [f64]) -> usize {
                let values = [$( self.$field ),*];
                out[..values.len()].copy_from_slice(&values);
                values.len()
            }

            #[inline(always)]
            fn sum(&self) -> f64 {
                0.0 $( + self.$field )*
            }
        }

        impl $name {
            /// The signals from `values` in the order [`Signals::write`] gives them
            /// (a frame read off a bus, a row read back); None unless there is exactly one
            /// value per signal.
            ///
            /// [`Signals::write`]: $crate::signal::Signals::write
            #[allow(dead_code)]
            pub fn from_signal_values(values: &[f64]) -> Option<Self> {
                let &[$( $field ),*] = values else {
                    return None;
                };
                Some(Self { $( $field ),* })
            }
        }
    };
    (@name $field:ident $column:literal) => { $column };
    (@name $field:ident) => { stringify!($field) };
    (@doc $first:literal $($rest:literal)*) => { $first };
    (@doc) => { "" };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::signals! {
        /// Test signals.
        struct Two {
            /// The first, m.
            a: "m",
            /// The second, N.
            b as "B_x": "N",
        }
    }

    #[test]
    fn values_read_back_in_the_order_they_were_written() {
        let two = Two { a: 1.5, b: -2.0 };
        let mut out = [0.0; 3];
        let n = two.write(&mut out);
        assert_eq!(Two::from_signal_values(&out[..n]), Some(two));
        assert_eq!(Two::from_signal_values(&out), None);
        assert_eq!(Two::from_signal_values(&out[..1]), None);
    }

    #[test]
    fn one_declaration_gives_names_units_and_values_in_one_order() {
        let names: [&str; 2] = [Two::SIGNALS[0].name, Two::SIGNALS[1].name];
        assert_eq!(names, ["a", "B_x"]);
        assert_eq!(Two::SIGNALS[0].unit, "m");
        assert_eq!(Two::SIGNALS[1].description.trim(), "The second, N.");
        let mut out = [9.0; 3];
        assert_eq!(Two { a: 1.0, b: 2.0 }.write(&mut out), 2);
        assert_eq!(out, [1.0, 2.0, 9.0]);
        assert_eq!(Two { a: 1.0, b: 2.0 }.get("B_x"), Some(2.0));
        assert_eq!(Two::default().get("c"), None);
        assert_eq!(NoSignals.write(&mut out), 0);
    }

    #[test]
    fn the_first_non_finite_signal_is_named() {
        assert!(Two { a: 1.0, b: -2.0 }.all_finite());
        assert_eq!(Two { a: 1.0, b: -2.5 }.sum(), -1.5);
        // Finite values whose sum overflows are finite.
        assert!(Two {
            a: f64::MAX,
            b: f64::MAX
        }
        .all_finite());
        assert!(NoSignals.all_finite());
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let t = Two { a: 1.0, b: bad };
            assert!(!t.all_finite());
            let (s, v) = t.first_non_finite().unwrap();
            assert_eq!(s.name, "B_x");
            assert_eq!(v.to_bits(), bad.to_bits());
        }
        let both = Two {
            a: f64::NAN,
            b: f64::INFINITY,
        };
        assert_eq!(both.first_non_finite().unwrap().0.name, "a");
        // The largest and smallest finite values are finite.
        assert!(all_finite(&[
            f64::MAX,
            -f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -0.0
        ]));
        // Finite values whose sum overflows are finite (the cold path decides).
        assert!(all_finite(&[f64::MAX, f64::MAX, 1.0, f64::MAX, f64::MAX]));
        assert!(!all_finite(&[f64::INFINITY, f64::NEG_INFINITY]));
        assert!(!all_finite(&[1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN]));
        assert!(all_finite::<0>(&[]));
    }

    proptest::proptest! {
        /// The sum's verdict is the value-by-value one, over arbitrary bit patterns (NaN
        /// payloads, ±∞, subnormals, values whose sum overflows), in every lane.
        #[test]
        fn the_sum_test_is_the_value_by_value_test(
            bits in proptest::array::uniform7(proptest::prelude::any::<u64>()),
            huge in proptest::array::uniform7(proptest::prelude::any::<bool>()),
        ) {
            let v: [f64; 7] = core::array::from_fn(|i| {
                if huge[i] { f64::MAX } else { f64::from_bits(bits[i]) }
            });
            proptest::prop_assert_eq!(all_finite(&v), v.iter().all(|x| x.is_finite()));
        }
    }
}
