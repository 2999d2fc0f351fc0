//! Dotted parameter keys spelled from the field access itself (issue 21, item 1: no key
//! string is typed by hand).
//!
//! A parameter's key is its scenario table's dotted name followed by the serde name of its
//! field (`controller.smc.phi_u`, SPEC §12); a [`ParamError`](crate::ParamError) carries it
//! as `&'static str`. Typing the whole key beside the field (`"controller.smc.phi_u"`,
//! `self.phi_u`) lets a renamed field leave a stale key behind. Here the key is built at
//! compile time from the table's name (the one literal per group) and the field path, and
//! the macro also borrows that field, so a renamed or removed field fails to compile:
//!
//! - `key!("controller.smc", self.phi_u)` is `"controller.smc.phi_u"` (the last field is
//!   spelled, the receiver is not);
//! - `key!("controller.horizontal", h => ntd.r)` is `"controller.horizontal.ntd.r"`: `h` is
//!   the value deserialised from the table `controller.horizontal`, and every field after
//!   `=>` is spelled. This is how a group reused under another table (3-D
//!   `controller.horizontal.*` over the vertical keys) names its keys without retyping them;
//! - `key!(text "must lie within ±", "controller.guidance", p => bound)` is the message
//!   `"must lie within ±controller.guidance.bound"`, for a violation that names another key;
//! - `key!(self.sample_time)` is the top-level key `"sample_time"`;
//! - `key!("navigation.noise", for ChannelSd => x)` is `"navigation.noise.x"` in a
//!   constant, where no value is at hand (the field of the type is still checked), and
//!   `key!(for EsoParams => omega1)` the bare `"omega1"` of a group's
//!   [`Keyed`](crate::param::Keyed) table (`crate::param::keyed_group!` writes those);
//! - `checks!("controller.smc", self => { positive(phi_u), finite(lambda) })` runs each
//!   check on `(key, value)` in order and returns the first refusal with `?`; extra
//!   arguments follow the field (`sampled_gain(k1, t)`). It must stand in a function that
//!   returns `Result<_, ParamError>`;
//! - a field whose serde name differs (`#[serde(rename = "B")] pub b`) is spelled with
//!   `as`: `key!("vehicle", self.b as B)`, `checks!("vehicle", self => { finite(b as B) })`;
//!   the field is still borrowed, and the sim test below catches a rename that disagrees.
//!
//! ```text
//! fn validate(&self) -> Result<(), ParamError> {
//!     checks!("controller.smc", self => { non_negative(eta_u), positive(phi_u) });
//!     Ok(())
//! }
//! ```
//!
//! Keys are static strings (`concat!` + `stringify!`), so checks allocate nothing and
//! the core stays `no_std`. The sim test `crates/auvpf-sim/tests/param_keys.rs` sets
//! every float key of built-in scenarios (under every controller and guidance kind) to
//! values the checks refuse and asserts each refusal names a key of the scenario, and each
//! core group's keys are refused under themselves.

/// The dotted key of a parameter field: `key!("table", base.field)` or
/// `key!("table", base => field.sub)`. See the [module docs](self).
macro_rules! key {
    // A field's name relative to its group, in a constant (a group's `Keyed` table):
    // `key!(for EsoParams => omega1)` is `"omega1"`, `key!(for HorizontalParams =>
    // eso.omega_r)` is `"eso.omega_r"`; the field of the type is checked.
    (for $ty:ty => $first:ident $(. $rest:ident)*) => {{
        let _ = |p: &$ty| {
            let _ = &p.$first$(.$rest)*;
        };
        concat!(stringify!($first) $(, ".", stringify!($rest))*)
    }};
    // In a constant, where no value is at hand: `key!("navigation.noise", for ChannelSd => x)`
    // names field `x` of the type (a rename fails to compile) under that table.
    ($table:literal, for $ty:ty => $($field:ident).+ $(as $name:ident)?) => {{
        let _ = |p: &$ty| {
            let _ = &p$(.$field)+;
        };
        $crate::key::key!(@spell $table, $($field).+ $(as $name)?)
    }};
    (@spell $table:literal, $field:ident as $name:ident) => {
        concat!($table, ".", stringify!($name))
    };
    (@spell $table:literal, $($field:ident).+) => {
        concat!($table $(, ".", stringify!($field))+)
    };
    // A message naming the key: `key!(text "must lie within ±", "table", base => field)`.
    (text $text:literal, $table:literal, $base:expr => $($field:ident).+) => {{
        let _ = &($base)$(.$field)+;
        concat!($text, $table $(, ".", stringify!($field))+)
    }};
    // A field serde renames (`#[serde(rename = "B")] pub b`): `key!("vehicle", self.b as B)`.
    ($table:literal, $base:ident . $field:ident as $name:ident) => {
        $crate::key::key!($table, $base => $field as $name)
    };
    ($table:literal, $base:expr => $field:ident as $name:ident) => {{
        let _ = &($base).$field;
        concat!($table, ".", stringify!($name))
    }};
    // A top-level key (no table): `key!(self.sample_time)` is `"sample_time"`.
    ($base:ident . $field:ident) => {{
        let _ = &$base.$field;
        stringify!($field)
    }};
    ($table:literal, $base:ident . $field:ident) => {
        $crate::key::key!($table, $base => $field)
    };
    ($table:literal, $a:ident . $b:ident . $field:ident) => {
        $crate::key::key!($table, $a.$b => $field)
    };
    ($table:literal, $base:expr => $($field:ident).+) => {{
        // Borrow the field: a renamed field (and so a renamed serde key) fails here.
        let _ = &($base)$(.$field)+;
        concat!($table $(, ".", stringify!($field))+)
    }};
}
pub(crate) use key;

/// Runs checks `check(key, value, extra…)` over fields of one table in order, returning
/// the first refusal with `?`. See the [module docs](self).
macro_rules! checks {
    ($table:literal, $base:expr => {
        $($check:ident ( $($field:ident).+ $(as $name:ident)? $(, $extra:expr)* )),* $(,)?
    }) => {
        $(
            $check(
                $crate::key::key!($table, $base => $($field).+ $(as $name)?),
                ($base)$(.$field)+
                $(, $extra)*
            )?;
        )*
    };
}
pub(crate) use checks;

/// A parameter value with its dotted key, for components reused under several tables
/// (the NTD, the LOS look-ahead, the virtual target): the caller, which knows the table,
/// spells the key with `keyed!` and the component reports it unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyedValue {
    /// Dotted configuration key, e.g. `"controller.ntd.r"`.
    pub key: &'static str,
    /// The value, in the parameter's own unit.
    pub value: f64,
}

impl KeyedValue {
    /// `value` under `key`.
    pub const fn new(key: &'static str, value: f64) -> Self {
        Self { key, value }
    }
}

/// `keyed!("table", base.field)` is `KeyedValue { key: key!("table", base.field), value:
/// base.field }`; `keyed!("table", base => field.sub)` likewise; a trailing `, value`
/// reports a resolved value under that field's key (a 3-D override falling back to the
/// vertical value).
macro_rules! keyed {
    ($table:literal, $base:ident . $field:ident $(, $value:expr)?) => {
        $crate::key::keyed!($table, $base => $field $(, $value)?)
    };
    ($table:literal, $a:ident . $b:ident . $field:ident $(, $value:expr)?) => {
        $crate::key::keyed!($table, $a.$b => $field $(, $value)?)
    };
    ($table:literal, $base:expr => $($field:ident).+) => {
        $crate::key::KeyedValue {
            key: $crate::key::key!($table, $base => $($field).+),
            value: ($base)$(.$field)+,
        }
    };
    ($table:literal, $base:expr => $($field:ident).+, $value:expr) => {
        $crate::key::KeyedValue {
            key: $crate::key::key!($table, $base => $($field).+),
            value: $value,
        }
    };
}
pub(crate) use keyed;

#[cfg(test)]
mod tests {
    use crate::error::{finite, positive, sampled_gain};
    use crate::{ParamError, Violation};

    struct Inner {
        r: f64,
    }
    struct Table {
        phi_u: f64,
        k1: f64,
        ntd: Inner,
    }

    fn validate(t: &Table) -> Result<(), ParamError> {
        checks!("controller.smc", t => {
            positive(phi_u),
            sampled_gain(k1, 0.01),
            finite(ntd.r),
        });
        Ok(())
    }

    #[test]
    fn keys_spell_the_table_and_the_field_path() {
        let t = Table {
            phi_u: 1.0,
            k1: 1.0,
            ntd: Inner { r: 2.0 },
        };
        assert_eq!(key!("controller.smc", t.phi_u), "controller.smc.phi_u");
        assert_eq!(key!("controller.smc", t.ntd.r), "controller.smc.r");
        assert_eq!(
            key!("controller.horizontal", t => ntd.r),
            "controller.horizontal.ntd.r"
        );
        assert_eq!(key!("controller", &t => k1), "controller.k1");
        assert_eq!(key!("vehicle", t.phi_u as B), "vehicle.B");
        assert_eq!(key!(t.k1), "k1");
        const K: [&str; 2] = [
            key!("c", for Table => ntd.r),
            key!("c", for Table => k1 as K1),
        ];
        assert_eq!(K, ["c.ntd.r", "c.K1"]);
    }

    #[test]
    fn checks_run_in_order_and_name_the_first_refused_field() {
        let mut t = Table {
            phi_u: 1.0,
            k1: 1.0,
            ntd: Inner { r: 2.0 },
        };
        assert_eq!(validate(&t), Ok(()));
        t.ntd.r = f64::NAN;
        t.k1 = 300.0;
        let e = validate(&t).unwrap_err();
        assert_eq!(e.key, "controller.smc.k1");
        assert!(matches!(e.violation, Violation::SampledLoopDiverges { .. }));
        t.k1 = 1.0;
        assert_eq!(validate(&t).unwrap_err().key, "controller.smc.ntd.r");
        t.phi_u = 0.0;
        let e = validate(&t).unwrap_err();
        assert_eq!((e.key, e.value), ("controller.smc.phi_u", 0.0));
    }
}
