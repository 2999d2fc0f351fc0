//! The keys of a parameter group, each declared once beside the group's struct: its SI
//! unit and whether a running controller can take a new value (issue 26).
//!
//! A group (`EsoParams` for `[controller.eso]`, `Gains` flattened into `[controller]`)
//! implements [`Keyed`] with one [`Key`] per field, in the field order, named as the
//! field (its serde key). The simulator's registry reads these tables for every key of
//! `[controller]` (`auvpf_sim::controllers::ControllerConfig::key`) and the FMU writes
//! each parameter's `unit` and `variability` from them; a test there checks that each
//! table names exactly its struct's fields.
//!
//! **Tunable** keys may change in a running controller
//! ([`PathFollower::retune`](crate::controller::PathFollower::retune)): the new value is
//! used from the next sample, and every state variable of the law and of the guidance is
//! carried over as it is. **Fixed** keys are structural (they choose a law or a filter)
//! or initial values (read once, at the first sample): a controller is built with them.

/// One key of a parameter group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// The key relative to its group (`omega1` in `[controller.eso]`).
    pub name: &'static str,
    /// Its SI unit as FMI and the docs write it (`rad/s`, `N·m/rad`); `1` for a
    /// dimensionless number; for an array, its columns' units (`[s, N, N·m]`); empty for
    /// a text key (a kind's name).
    pub unit: &'static str,
    /// Whether a running controller can take a new value (see the module doc).
    pub tunable: bool,
}

impl Key {
    /// A key a running controller can change.
    pub const fn tunable(name: &'static str, unit: &'static str) -> Self {
        Self {
            name,
            unit,
            tunable: true,
        }
    }

    /// A key fixed once the controller is built.
    pub const fn fixed(name: &'static str, unit: &'static str) -> Self {
        Self {
            name,
            unit,
            tunable: false,
        }
    }
}

/// A parameter group whose keys are declared: one [`Key`] per field, in field order; a
/// field that is a table of its own is declared by its dotted keys (`eso.omega_r`).
pub trait Keyed {
    /// The group's keys.
    const KEYS: &'static [Key];

    /// The key called `name`, if the group has it.
    fn key(name: &str) -> Option<Key> {
        Self::KEYS.iter().copied().find(|k| k.name == name)
    }
}

/// Declares a group's [`Keyed`] table beside its struct, one `tunable` or `fixed` key per
/// field with its unit, each name spelled from the field itself (borrowed, so a renamed
/// field fails to compile; a nested table's keys by their path, `eso.omega_r`):
///
/// ```text
/// keyed_group!(EsoParams { tunable omega1: "rad/s", tunable omega2: "rad/s" });
/// keyed_group!(impl<S> Schedules<S> { fixed forces: "[s, N, N·m]" });
/// ```
macro_rules! keyed_group {
    (impl<$($g:ident),+> $ty:ty {
        $( $kind:ident $first:ident $(. $rest:ident)* : $unit:literal ),* $(,)?
    }) => {
        $crate::param::keyed_group!(@impl [$($g),+] $ty { $( $kind $first $(. $rest)* : $unit ),* });
    };
    ($ty:ty {
        $( $kind:ident $first:ident $(. $rest:ident)* : $unit:literal ),* $(,)?
    }) => {
        $crate::param::keyed_group!(@impl [] $ty { $( $kind $first $(. $rest)* : $unit ),* });
    };
    (@impl [$($g:ident),*] $ty:ty {
        $( $kind:ident $first:ident $(. $rest:ident)* : $unit:literal ),*
    }) => {
        impl<$($g),*> $crate::param::Keyed for $ty {
            const KEYS: &'static [$crate::param::Key] = &[
                $( $crate::param::Key::$kind(
                    $crate::key::key!(for $ty => $first $(. $rest)*),
                    $unit,
                ), )*
            ];
        }
    };
}
pub(crate) use keyed_group;

/// A table a scenario may leave out (the 3-D groups) has its table's keys.
impl<T: Keyed> Keyed for Option<T> {
    const KEYS: &'static [Key] = T::KEYS;
}
