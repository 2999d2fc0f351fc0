//! Telemetry declared once: a law lists its signals (column name, unit, meaning) in one
//! [`signals!`](crate::signals!) block, which makes the struct the law fills, the list
//! a recorder writes as its CSV header, and the visitor that gives name, unit and value
//! together. Recorder, C, Python and plots read that one declaration.
//!
//! ```
//! use auvpf_core::signals::{Signal, Signals};
//! auvpf_core::signals! {
//!     /// What a toy law reports.
//!     pub struct Toy {
//!         /// Desired rate.
//!         rate_d: "r_d" ["rad/s"],
//!         /// Applied torque.
//!         torque: "F_r" ["N·m"],
//!     }
//! }
//! let t = Toy { rate_d: 0.1, torque: -2.0 };
//! let mut seen = Vec::new();
//! t.visit(&mut |s: &'static Signal, v| seen.push((s.name, s.unit, v)));
//! assert_eq!(seen, [("r_d", "rad/s", 0.1), ("F_r", "N·m", -2.0)]);
//! assert_eq!(Toy::SIGNALS[1].doc, " Applied torque.");
//! ```

/// One signal: its column name, its unit and what it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signal {
    /// Column name (SPEC §8, §17), e.g. `"y_e"`.
    pub name: &'static str,
    /// SI unit, e.g. `"m"`, `"rad/s"`, `"N·m"`, `"1"` for none.
    pub unit: &'static str,
    /// What it is (the field's doc comment).
    pub doc: &'static str,
}

/// A set of signals with values.
pub trait Signals {
    /// The signals, in the order [`Signals::visit`] gives them.
    const SIGNALS: &'static [Signal];

    /// Calls `f` with every signal and its value, in the order of [`Signals::SIGNALS`].
    fn visit(&self, f: &mut dyn FnMut(&'static Signal, f64));
}

/// Declares a struct of `f64` signals and its [`Signals`] implementation:
/// `field: "column" ["unit"],` per signal, each with a `///` doc.
#[macro_export]
macro_rules! signals {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[doc = $doc:literal])+ $field:ident : $column:literal [$unit:literal] ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct $name {
            $( $(#[doc = $doc])+ pub $field: f64, )*
        }

        impl $crate::signals::Signals for $name {
            const SIGNALS: &'static [$crate::signals::Signal] = &[
                $( $crate::signals::Signal {
                    name: $column,
                    unit: $unit,
                    doc: concat!($($doc),+),
                }, )*
            ];

            #[inline]
            fn visit(&self, f: &mut dyn FnMut(&'static $crate::signals::Signal, f64)) {
                let values = [$(self.$field),*];
                for (s, v) in Self::SIGNALS.iter().zip(values) {
                    f(s, v);
                }
            }
        }
    };
}
