//! The controller registry: `[controller]`'s parameter groups and every control law, each
//! declared once. Adding a controller is its law file in `auvpf_core::controller` plus
//! one line in `controllers!`'s list below; a new parameter group (a new
//! `[controller.xyz]` table) is one more line in the table's list.
//!
//! A group marked `(flatten)` has its keys directly in `[controller]` (`u_d`, `forces`).
//! From these two lists the macro makes: [`ControllerConfig`] (the `[controller]` table:
//! `kind`, then every group, in this order, which is the order of a resolved
//! `scenario.toml`), [`ControllerKind`] (the names, with did-you-mean, from each law's
//! `NAME`), [`AnyController`] (enum dispatch: no virtual call per step) and
//! [`ControllerKind::build`], which builds a kind from its own groups only, so a kind's
//! parameters are validated when that kind is built, never another's.

use super::groups::{GroupsOf, Has, KeyPattern};
use crate::named::{self, Named};
use auvpf_core::controller::{
    BacksteppingLaw, CommonParams, Controller, EsoBacksteppingLaw, EsoNtdLaw, EsoParams,
    FuzzySmcLaw, Gains, Law, Measurement, NtdParams, OpenLoopLaw, PathFollower, PidDepthLaw,
    PidGains, Rejected, ScheduleRow, Schedules, Signals, SmcParams, Telemetry,
};
use auvpf_core::controller3d::{
    CommonParams3d, Controller3d, EsoNtd3dLaw, EsoNtd3dParams, FrameSignals, HeadingSmcGains,
    HorizontalParams, Law3d, Measurement3d, PathFollower3d, PidDepthHeadingLaw,
    PidDepthHeadingParams,
};
use auvpf_core::frenet3::PathFrame;
use auvpf_core::guidance::GuidanceParams;
use auvpf_core::param::{Key, Keyed};
use auvpf_core::path::Path;
use auvpf_core::path3::Path3;
use auvpf_core::signal::Signal;
use auvpf_core::state::Command;
use auvpf_core::state3d::Command3d;
use auvpf_core::ParamError;
use serde::{Deserialize, Serialize};

macro_rules! controllers {
    (
        $(#[$cmeta:meta])*
        pub struct $config:ident {
            $( $(#[doc = $fdoc:literal])* $(($($serde:tt)*))? $field:ident : $fty:ty ),* $(,)?
        }
        $(#[$kmeta:meta])*
        pub enum $kind:ident {
            $( $(#[doc = $vdoc:literal])* $variant:ident $([3-D: $law3:ty])? $(=> $law:ty)? ),* $(,)?
        }
    ) => {
        $(#[$cmeta])*
        #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
        pub struct $config {
            /// Which controller runs.
            pub kind: $kind,
            $( $(#[doc = $fdoc])* $(#[serde($($serde)*)])? pub $field: $fty, )*
        }

        $(
            impl Has<$fty> for $config {
                const KEY: &'static str = controllers!(@key $field [$($($serde)*)?]);
                fn group(&self) -> &$fty {
                    &self.$field
                }
            }
        )*

        $(#[$kmeta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $kind {
            $( $(#[doc = $vdoc])* $variant, )*
        }

        impl Default for $kind {
            /// The first registered kind.
            fn default() -> Self {
                <Self as Named>::ALL[0]
            }
        }

        impl Named for $kind {
            const WHAT: &'static str = "controller";
            const ALL: &'static [Self] = &[$($kind::$variant),*];

            fn name(&self) -> &'static str {
                match self {
                    $( $kind::$variant => controllers!(@name [$($law)?] [$($law3)?]), )*
                }
            }
        }

        /// Any registered controller over the path `P` (enum dispatch).
        #[derive(Debug, Clone)]
        #[allow(clippy::large_enum_variant)]
        pub enum AnyController<P> {
            $( $( #[doc = concat!("[`", stringify!($kind), "::", stringify!($variant), "`] (`", stringify!($law), "`).")] $variant(PathFollower<$law, P>), )? )*
        }

        impl $config {
            /// The declared [`Key`] (unit, tunability) of `key`, relative to
            /// `[controller]` (`eso.omega1`, `k1`), from its group's [`Keyed`] table;
            /// `None` for `kind` and for a key no group has.
            pub fn key(key: &str) -> Option<Key> {
                $(
                    if let Some(k) = group_key::<$fty>(controllers!(@key $field [$($($serde)*)?]), key) {
                        return Some(k);
                    }
                )*
                None
            }

            /// Every declared key below `[controller]`, relative to it, with its
            /// declaration, in the order of the groups and of their fields.
            pub fn keys() -> Vec<(String, Key)> {
                let mut keys = Vec::new();
                $(
                    let group = controllers!(@key $field [$($($serde)*)?]);
                    keys.extend(<$fty as Keyed>::KEYS.iter().map(|k| {
                        (crate::keys::join(group, k.name), *k)
                    }));
                )*
                keys
            }
        }

        /// The groups whose [`Keyed`] table does not name exactly their serde fields,
        /// in order (for the test that every key is declared once).
        #[cfg(test)]
        fn undeclared_keys() -> Vec<String> {
            let mut wrong = Vec::new();
            $(
                let fields = super::groups::field_names::<$fty>();
                // A nested table is declared by its dotted keys: compare its first segment.
                let mut declared: Vec<&str> = <$fty as Keyed>::KEYS
                    .iter()
                    .map(|k| k.name.split('.').next().unwrap_or(k.name))
                    .collect();
                declared.dedup();
                if fields != declared.as_slice() {
                    wrong.push(format!("{}: fields {fields:?}, declared {declared:?}", stringify!($field)));
                }
            )*
            wrong
        }

        impl<P: Path> AnyController<P> {
            /// Gives the running controller the parameters `common` and this kind's own
            /// groups of `config` from its next sample on, its state carried over
            /// ([`PathFollower::retune`], which refuses a new sample time or guidance
            /// kind); a refused value, named by its key, changes nothing. Allocates
            /// nothing.
            pub fn retune(
                &mut self,
                common: CommonParams,
                config: &$config,
            ) -> Result<(), ParamError> {
                match self {
                    $( $( AnyController::$variant(c) => {
                        let groups = <<$law as Law>::Groups as GroupsOf<$config>>::from_table(config);
                        c.retune(<$law as Law>::params(common, groups))
                    } )? )*
                }
            }
        }

        macro_rules! each {
            ($self_:expr, $c:ident => $e:expr) => {
                match $self_ {
                    $( $( AnyController::$variant($c) => { controllers!(@discard $law); $e } )? )*
                }
            };
        }

        /// Any registered 3-D controller over the 3-D path `P` (enum dispatch).
        #[derive(Debug, Clone)]
        #[allow(clippy::large_enum_variant)]
        pub enum AnyController3d<P> {
            $( $( #[doc = concat!("[`", stringify!($kind), "::", stringify!($variant), "`] in 3-D (`", stringify!($law3), "`).")] $variant(PathFollower3d<$law3, P>), )? )*
        }

        impl<P: Path3> AnyController3d<P> {
            /// Gives the running 3-D controller the parameters `common` and this kind's
            /// own groups of `config` from its next sample on, its state carried over
            /// ([`PathFollower3d::retune`]); a refused value, named by its key, changes
            /// nothing. Allocates nothing.
            pub fn retune(
                &mut self,
                common: CommonParams3d,
                config: &$config,
            ) -> Result<(), ParamError> {
                match self {
                    $( $( AnyController3d::$variant(c) => {
                        let groups = <<$law3 as Registered3d>::Groups as GroupsOf<$config>>::from_table(config);
                        c.retune(<$law3 as Registered3d>::params(common, groups))
                    } )? )*
                }
            }
        }

        macro_rules! each3d {
            ($self_:expr, $c:ident => $e:expr) => {
                match $self_ {
                    $( $( AnyController3d::$variant($c) => { controllers!(@discard $law3); $e } )? )*
                }
            };
        }

        impl $kind {
            /// The controller of this kind over `path` from ω = `omega0`, with the shared
            /// parameters `common` and this kind's own groups of `config`; the core
            /// validates them, naming each key.
            pub fn build<P: Path>(
                self,
                common: CommonParams,
                config: &$config,
                path: P,
                omega0: f64,
            ) -> Result<AnyController<P>, ParamError> {
                #[allow(unreachable_patterns)]
                Ok(match self {
                    $( $( $kind::$variant => {
                        let groups = <<$law as Law>::Groups as GroupsOf<$config>>::from_table(config);
                        AnyController::$variant(PathFollower::new(
                            <$law as Law>::params(common, groups),
                            path,
                            omega0,
                        )?)
                    } )? )*
                    _ => return Err(not_in(self)),
                })
            }

            /// The 3-D controller of this kind over the 3-D `path` from ω = `omega0`
            /// (SPEC §17), with the shared parameters `common` and this kind's own
            /// groups of `config`; a kind with no 3-D law is refused naming
            /// `controller.kind`.
            pub fn build3d<P: Path3>(
                self,
                common: CommonParams3d,
                config: &$config,
                path: P,
                omega0: f64,
            ) -> Result<AnyController3d<P>, ParamError> {
                #[allow(unreachable_patterns)]
                Ok(match self {
                    $( $( $kind::$variant => {
                        let groups = <<$law3 as Registered3d>::Groups as GroupsOf<$config>>::from_table(config);
                        AnyController3d::$variant(PathFollower3d::new(
                            <$law3 as Registered3d>::params(common, groups),
                            path,
                            omega0,
                        )?)
                    } )? )*
                    _ => return Err(not_in(self)),
                })
            }

            /// Whether the kind has a vertical-plane law (SPEC §4–§13).
            pub fn in_vertical_plane(self) -> bool {
                match self {
                    $( $kind::$variant => controllers!(@has [$($law)?]), )*
                }
            }

            /// Whether the kind has a 3-D law (SPEC §17).
            pub fn in_3d(self) -> bool {
                match self {
                    $( $kind::$variant => controllers!(@has [$($law3)?]), )*
                }
            }

            /// What this kind's laws read of `[controller]` (its vertical-plane and its
            /// 3-D law together).
            pub fn reads(self) -> Reads {
                match self {
                    $( $kind::$variant => {
                        let mut keys = Vec::new();
                        $( keys.extend(Reads::of::<$law, $config>().0); )?
                        $( keys.extend(Reads::of3d::<$law3, $config>().0); )?
                        keys.dedup();
                        Reads(keys)
                    } )*
                }
            }

            /// Whether the law is a path-following controller (not the open-loop driver).
            pub fn closed_loop(self) -> bool {
                match self {
                    $( $kind::$variant => controllers!(@closed [$($law)?]), )*
                }
            }

            /// The law's number in the paper (Controller 1, 2, 3), if it is one of them.
            pub fn paper_number(self) -> Option<u8> {
                match self {
                    $( $kind::$variant => controllers!(@paper [$($law)?]), )*
                }
            }
        }
    };
    (@discard $t:ty) => {};
    (@name [$law:ty] [$($law3:ty)?]) => { <$law as Law>::NAME };
    (@name [] [$law3:ty]) => { <$law3 as Law3d>::NAME };
    (@has [$law:ty]) => { true };
    (@has []) => { false };
    (@closed [$law:ty]) => { <$law as Law>::CLOSED_LOOP };
    (@closed []) => { true };
    (@paper [$law:ty]) => { <$law as Law>::PAPER_NUMBER };
    (@paper []) => { None };
    (@key $field:ident [flatten]) => { "" };
    (@key $field:ident [$($serde:tt)*]) => { stringify!($field) };
}

controllers! {
    /// `[controller]`: the kind and every registered law's parameter groups (each kind
    /// reads its own; the others stay in the file so that `compare` and `--set
    /// controller.kind=…` can run any kind on the same scenario).
    pub struct ControllerConfig {
        /// u_d, Δ and k1 … k4, flattened into `[controller]`.
        (flatten) gains: Gains,
        /// ESO bandwidths (Controller 1).
        eso: EsoParams,
        /// NTD parameters (Controller 1).
        ntd: NtdParams,
        /// Fuzzy sliding-mode parameters (Controller 3).
        smc: SmcParams,
        /// The guidance law every path-following controller uses (LOS by default).
        guidance: GuidanceParams,
        /// `pid-depth` gains (also `pid-depth-heading`'s depth loop).
        pid: PidGains,
        /// The horizontal plane's gains of the 3-D controllers (SPEC §17): present on a
        /// 3-D vehicle only, each defaulting to its vertical-plane counterpart.
        (default, skip_serializing_if = "Option::is_none") horizontal: Option<HorizontalParams>,
        /// `pid-depth-heading`'s heading autopilot (SPEC §17; a 3-D vehicle only).
        (default, skip_serializing_if = "Option::is_none") heading: Option<HeadingSmcGains>,
        /// The open-loop driver's schedules `controller.forces = [[t, F_u, F_q], …]` (s, N,
        /// N·m) and, on a vehicle with actuators, `controller.actuators = [[t, n, delta],
        /// …]` (s, rad/s, rad).
        (flatten) schedules: Schedules<Vec<ScheduleRow>>,
    }

    /// Which controller runs (`controller.kind`).
    pub enum ControllerKind {
        /// Controller 1: the paper's ESO + NTD + back-stepping (in 3-D: both planes,
        /// SPEC §17).
        EsoNtdBackstepping [3-D: EsoNtd3dLaw] => EsoNtdLaw,
        /// Controller 2 (reconstruction): plain back-stepping.
        Backstepping => BacksteppingLaw,
        /// Controller 3 (reconstruction): fuzzy sliding mode.
        FuzzySmc => FuzzySmcLaw,
        /// The successive-loop depth autopilot of MSS's REMUS 100 example (SPEC §13).
        PidDepth => PidDepthLaw,
        /// Controller 1 without the NTD (q̇_d by backward difference): the ablation.
        EsoBackstepping => EsoBacksteppingLaw,
        /// A schedule of forces or actuator commands (SPEC §10).
        OpenLoop => OpenLoopLaw<Vec<ScheduleRow>>,
        /// §13's depth loop plus PythonVehicleSimulator's heading autopilot (3-D only,
        /// SPEC §17).
        PidDepthHeading [3-D: PidDepthHeadingLaw],
    }
}

named::serde_by_name!(ControllerKind);

/// The refusal of a kind that has no law where it is asked to run.
fn not_in(kind: ControllerKind) -> ParamError {
    ParamError::new(
        "controller.kind",
        f64::NAN,
        auvpf_core::Violation::Other(kind.missing_law()),
    )
}

impl ControllerKind {
    /// Why this kind cannot run where it lacks a law: on the 3-D vehicle if it has no
    /// 3-D law, on a vertical-plane vehicle if it has only one.
    pub fn missing_law(self) -> &'static str {
        if self.in_3d() {
            "this controller is 3-D only (SPEC §17): it needs vehicle.preset = \"remus100-6dof\""
        } else {
            "this controller is vertical-plane only: it has no 3-D law for vehicle.preset = \"remus100-6dof\" (use eso-ntd-backstepping or pid-depth-heading)"
        }
    }
}

/// A 3-D law as the registry knows it: the parameter groups it reads of `[controller]`
/// besides the shared ones (as a vertical-plane law's [`Law::Groups`]), and how its
/// parameters are made of them.
pub trait Registered3d: Law3d {
    /// The groups, as a tuple of their types.
    type Groups;
    /// Which of the shared vertical-plane gains its commands depend on.
    const GAINS: Gains<bool>;
    /// The law's parameters from the shared ones and its groups.
    fn params(common: CommonParams3d, groups: Self::Groups) -> Self::Params;
}

impl Registered3d for EsoNtd3dLaw {
    type Groups = (EsoParams, NtdParams);
    const GAINS: Gains<bool> = Gains::ALL;
    fn params(common: CommonParams3d, (eso, ntd): (EsoParams, NtdParams)) -> EsoNtd3dParams {
        EsoNtd3dParams { common, eso, ntd }
    }
}

impl Registered3d for PidDepthHeadingLaw {
    type Groups = (PidGains, Option<HeadingSmcGains>);
    /// The depth loop and surge PI are `pid-depth`'s: the same gains.
    const GAINS: Gains<bool> = <PidDepthLaw as Law>::GAINS;
    fn params(
        common: CommonParams3d,
        (pid, heading): (PidGains, Option<HeadingSmcGains>),
    ) -> PidDepthHeadingParams {
        PidDepthHeadingParams {
            common,
            pid,
            heading: heading.unwrap_or_default(),
        }
    }
}

impl<P: Path3> Controller3d for AnyController3d<P> {
    #[inline]
    fn step(&mut self, m: &Measurement3d) -> Command3d {
        each3d!(self, c => c.step(m))
    }

    fn frame_signals(&self) -> &FrameSignals {
        each3d!(self, c => c.frame_signals())
    }

    #[inline]
    fn path_frame(&self) -> Option<&PathFrame> {
        each3d!(self, c => c.path_frame())
    }

    fn keep_path_frame(&mut self, keep: bool) {
        each3d!(self, c => c.keep_path_frame(keep))
    }

    fn visit_signals(&self, f: &mut dyn FnMut(&'static Signal, f64)) {
        each3d!(self, c => c.visit_signals(f))
    }

    fn signal_list(&self) -> [&'static [Signal]; 2] {
        each3d!(self, c => c.signal_list())
    }

    fn guidance_states(&self) -> Option<[(&'static str, f64); 2]> {
        each3d!(self, c => c.guidance_states())
    }

    fn hold(&mut self, hold: Option<(f64, f64)>) {
        each3d!(self, c => c.hold(hold))
    }

    fn reset(&mut self, omega0: f64) {
        each3d!(self, c => c.reset(omega0))
    }

    fn name(&self) -> &'static str {
        each3d!(self, c => c.name())
    }
}

impl<P: Path> Controller for AnyController<P> {
    #[inline]
    fn step(&mut self, m: &Measurement) -> Result<Command, Rejected> {
        each!(self, c => c.step(m))
    }

    fn telemetry(&self) -> &Telemetry {
        each!(self, c => c.telemetry())
    }

    fn signals(&self) -> Signals {
        each!(self, c => c.signals())
    }

    #[inline]
    fn write_signals(&self, out: &mut [f64]) -> usize {
        each!(self, c => c.write_signals(out))
    }

    fn reset(&mut self, omega0: f64) {
        each!(self, c => c.reset(omega0))
    }

    fn name(&self) -> &'static str {
        each!(self, c => c.name())
    }

    fn hold_depth(&mut self, depth: Option<f64>) {
        each!(self, c => c.hold_depth(depth))
    }
}

/// The key `name` of group `T` held under `group` (`""` when flattened), if `key`
/// (relative to `[controller]`) is one of its keys.
fn group_key<T: Keyed>(group: &str, key: &str) -> Option<Key> {
    let name = match group {
        "" => key,
        g => key.strip_prefix(g)?.strip_prefix('.')?,
    };
    T::key(name)
}

/// The keys of `[controller]` a law reads (relative to `[controller]`): `kind`, the
/// gains its commands depend on, `guidance.*` if it is guided, and its own groups.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reads(Vec<KeyPattern>);

impl Reads {
    /// `kind` and the shared gains marked read in `gains`.
    fn kind_and(gains: Gains<bool>) -> Vec<KeyPattern> {
        let mut keys = vec![KeyPattern::Key("kind".into())];
        if let Ok(toml::Value::Table(gains)) = toml::Value::try_from(gains) {
            keys.extend(
                gains
                    .into_iter()
                    .filter(|(_, read)| read.as_bool() == Some(true))
                    .map(|(k, _)| KeyPattern::Key(k)),
            );
        }
        keys
    }

    fn of3d<L: Registered3d, C>() -> Self
    where
        L::Groups: GroupsOf<C>,
        C: Has<GuidanceParams> + Has<Option<HorizontalParams>>,
    {
        let mut keys = Self::kind_and(L::GAINS);
        // Both 3-D laws steer with LOS in the horizontal plane (Δ_h and the guidance law).
        keys.push(KeyPattern::Table(<C as Has<GuidanceParams>>::KEY.into()));
        keys.push(KeyPattern::Table(
            <C as Has<Option<HorizontalParams>>>::KEY.into(),
        ));
        keys.extend(<L::Groups as GroupsOf<C>>::keys());
        Self(keys)
    }

    fn of<L: Law, C>() -> Self
    where
        L::Groups: GroupsOf<C>,
        C: Has<GuidanceParams>,
    {
        let mut keys = Self::kind_and(L::GAINS);
        if L::GUIDED {
            keys.push(KeyPattern::Table(<C as Has<GuidanceParams>>::KEY.into()));
        }
        keys.extend(<L::Groups as GroupsOf<C>>::keys());
        Self(keys)
    }

    /// Whether the law reads `key` (relative to `[controller]`: `eso.omega1`, `k1`).
    pub fn contains(&self, key: &str) -> bool {
        self.0.iter().any(|p| p.matches(key))
    }
}

impl std::fmt::Display for KeyPattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            KeyPattern::Key(k) => write!(f, "controller.{k}"),
            KeyPattern::Table(t) => write!(f, "controller.{t}.*"),
        }
    }
}

/// Why `key` (dotted from the file's root) changes nothing when it lies under
/// `[controller]` and none of `kinds` reads it (issue 30, item 3); None when some kind
/// reads it or the key is outside `[controller]` (not the controller's to judge).
pub fn unread_reason(key: &str, kinds: &[ControllerKind]) -> Option<String> {
    let rest = key.trim().strip_prefix("controller.")?;
    if kinds.iter().any(|k| k.reads().contains(rest)) {
        return None;
    }
    let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
    let reads = match kinds {
        [one] => format!(
            " (it reads {})",
            one.reads()
                .0
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
        _ => String::new(),
    };
    Some(format!(
        "not read by {}{reads}, so it changes nothing",
        names.join(", ")
    ))
}

/// The warning for `option KEY` (`--set`, `--vary`, `--param`) when [`unread_reason`]
/// finds the key unread.
pub fn unread_key(option: &str, key: &str, kinds: &[ControllerKind]) -> Option<String> {
    unread_reason(key, kinds).map(|r| format!("{option} {}: {r}", key.trim()))
}

/// [`unread_key`] for every `KEY=…` argument of `option`, in order.
pub fn unread_keys(option: &str, args: &[String], kinds: &[ControllerKind]) -> Vec<String> {
    args.iter()
        .filter_map(|a| {
            unread_key(
                option,
                a.split_once('=').map_or(a.as_str(), |(k, _)| k),
                kinds,
            )
        })
        .collect()
}

impl ControllerKind {
    /// All kinds: the paper's three in its numbering, then pid-depth and open-loop.
    pub const ALL: &'static [ControllerKind] = <Self as Named>::ALL;

    /// The paper's three controllers, in its numbering.
    pub fn paper() -> Vec<ControllerKind> {
        let mut kinds: Vec<_> = Self::ALL
            .iter()
            .copied()
            .filter(|k| k.paper_number().is_some())
            .collect();
        kinds.sort_by_key(|k| k.paper_number());
        kinds
    }

    /// Every vertical-plane path-following controller (not the open-loop driver).
    pub fn all_closed_loop() -> Vec<ControllerKind> {
        Self::ALL
            .iter()
            .copied()
            .filter(|k| k.closed_loop() && k.in_vertical_plane())
            .collect()
    }

    /// Every kind with a 3-D law (SPEC §17).
    pub fn all_3d() -> Vec<ControllerKind> {
        Self::ALL.iter().copied().filter(|k| k.in_3d()).collect()
    }

    /// Machine name as used in files and on the command line.
    pub fn name(self) -> &'static str {
        Named::name(&self)
    }

    /// Parses a list of machine names (as given to `--controllers`), refusing unknown
    /// and repeated ones; the error is the reason, for the caller to attribute.
    pub fn parse_list(names: &[String]) -> Result<Vec<Self>, String> {
        let mut kinds = Vec::with_capacity(names.len());
        for name in names {
            let k = named::parse::<Self>(name.trim())?;
            if kinds.contains(&k) {
                return Err(format!("`{}` is listed twice", k.name()));
            }
            kinds.push(k);
        }
        Ok(kinds)
    }

    /// Parses a machine name; the error names `controller.kind`.
    pub fn parse(s: &str) -> Result<Self, crate::ScenarioError> {
        named::parse::<Self>(s).map_err(|reason| crate::ScenarioError::Invalid {
            key: "controller.kind".into(),
            reason,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_declared_once_with_a_unit() {
        assert_eq!(undeclared_keys(), Vec::<String>::new());
        // Every leaf of a resolved [controller] (each group at its defaults) is declared,
        // a number with a unit, and the declarations are found by their dotted key.
        let c = toml::Value::try_from(ControllerConfig {
            schedules: Schedules {
                forces: vec![],
                actuators: Some(vec![]),
            },
            ..Default::default()
        })
        .unwrap();
        let mut leaves = Vec::new();
        fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<(String, toml::Value)>) {
            match v {
                toml::Value::Table(t) => {
                    for (k, v) in t {
                        walk(&crate::keys::join(prefix, k), v, out);
                    }
                }
                v => out.push((prefix.to_string(), v.clone())),
            }
        }
        walk("", &c, &mut leaves);
        let declared = ControllerConfig::keys();
        assert!(leaves.len() > 30, "{}", leaves.len());
        for (key, value) in &leaves {
            if key == "kind" {
                assert_eq!(ControllerConfig::key(key), None);
                continue;
            }
            let k = ControllerConfig::key(key).unwrap_or_else(|| panic!("{key} undeclared"));
            assert_eq!(
                declared.iter().filter(|(n, _)| n == key).count(),
                1,
                "{key}"
            );
            match value {
                toml::Value::Float(_) | toml::Value::Integer(_) | toml::Value::Boolean(_) => {
                    assert!(!k.unit.is_empty(), "{key} has no unit")
                }
                _ => {}
            }
        }
        // Every declaration is a leaf, but for the 3-D groups' (absent from a vertical-plane
        // [controller]; their tables are checked against their fields above).
        let three_d = |n: &str| n.starts_with("horizontal.") || n.starts_with("heading.");
        let vertical = declared.iter().filter(|(n, _)| !three_d(n)).count();
        assert_eq!(vertical, leaves.len() - 1);
        assert_eq!(declared.len() - vertical, 8 + 10, "horizontal.*, heading.*");
        let omega1 = ControllerConfig::key("eso.omega1").unwrap();
        assert_eq!((omega1.unit, omega1.tunable), ("rad/s", true));
        assert_eq!(ControllerConfig::key("k_1"), None);
        assert_eq!(ControllerConfig::key("eso.k1"), None);
        assert!(!ControllerConfig::key("guidance.z_int0").unwrap().tunable);
        assert!(
            !ControllerConfig::key("pid.reference_filter")
                .unwrap()
                .tunable
        );
    }

    #[test]
    fn each_kind_reads_its_own_groups_and_gains() {
        let c1 = ControllerKind::EsoNtdBackstepping.reads();
        for key in ["kind", "k1", "k4", "eso.omega1", "ntd.r", "guidance.kind"] {
            assert!(c1.contains(key), "Controller 1 must read {key}");
        }
        assert!(!c1.contains("smc.eta_u") && !c1.contains("pid.k_pz") && !c1.contains("forces"));
        let pid = ControllerKind::PidDepth.reads();
        assert!(pid.contains("pid.k_pz") && pid.contains("u_d"));
        for key in ["k1", "k3", "k4", "delta", "eso.omega1", "guidance.kind"] {
            assert!(!pid.contains(key), "pid-depth does not read {key}");
        }
        let open = ControllerKind::OpenLoop.reads();
        assert!(open.contains("forces") && open.contains("actuators") && !open.contains("u_d"));
        assert!(ControllerKind::FuzzySmc.reads().contains("smc.lambda"));
    }

    #[test]
    fn a_key_no_selected_law_reads_is_named_with_what_the_law_reads() {
        let pid = [ControllerKind::PidDepth];
        let w = unread_key("--param", "controller.k1", &pid).unwrap();
        assert!(w.starts_with("--param controller.k1: not read by pid-depth (it reads "));
        assert!(w.contains("controller.pid.*") && w.contains("controller.u_d"));
        assert!(w.ends_with("so it changes nothing"), "{w}");
        assert_eq!(unread_key("--set", "controller.pid.k_pz", &pid), None);
        // Outside [controller] the controller has no say; `controller.kind` is always read.
        assert_eq!(unread_key("--set", "plant.scale.m11", &pid), None);
        assert_eq!(unread_key("--set", "controller.kind", &pid), None);
        let args = [
            "controller.k1=2".to_string(),
            "controller.pid.k_pz = 1".into(),
        ];
        assert_eq!(
            unread_keys("--set", &args, &pid),
            [unread_key("--set", "controller.k1", &pid).unwrap()]
        );
        // Any one of several kinds reading the key is enough.
        let both = [ControllerKind::PidDepth, ControllerKind::EsoNtdBackstepping];
        assert_eq!(unread_key("--vary", "controller.k1", &both), None);
        let w = unread_key(
            "--vary",
            "controller.eso.omega1",
            &[pid[0], ControllerKind::FuzzySmc],
        );
        assert_eq!(
            w.as_deref(),
            Some("--vary controller.eso.omega1: not read by pid-depth, fuzzy-smc, so it changes nothing")
        );
    }

    #[test]
    fn the_paper_kinds_are_numbered_by_their_laws() {
        assert_eq!(
            ControllerKind::paper(),
            [
                ControllerKind::EsoNtdBackstepping,
                ControllerKind::Backstepping,
                ControllerKind::FuzzySmc
            ]
        );
        assert!(!ControllerKind::all_closed_loop().contains(&ControllerKind::OpenLoop));
    }
}
