//! The path registry: every path kind `path.kind` can name, each listed once in
//! `paths!` with its name and its spec type (its keys are the spec's fields, its
//! checks its [`PathSpec::build`]). From the list come [`PathConfig`] (the `[path]`
//! table, tagged by `kind`), [`AnyPath`] (enum dispatch over the built paths) and the
//! name list with did-you-mean.

use crate::error::ScenarioError;
use auvpf_core::path::{
    fit_waypoints, CubicSegment, LinePath, Path, PathPoint, SinePath, SplinePath, StepPath,
    TanhPath,
};
use serde::{Deserialize, Serialize};

/// A path kind's parameters and how they become a path; the error names the key.
pub trait PathSpec {
    /// The path the parameters describe.
    type Path: Path;
    /// Checks the parameters and builds the path.
    fn build(&self) -> Result<Self::Path, ScenarioError>;
}

macro_rules! paths {
    (
        $(#[$cmeta:meta])*
        pub enum $config:ident => $any:ident {
            $( $(#[doc = $vdoc:literal])* $name:literal => $variant:ident($spec:ty) ),* $(,)?
        }
    ) => {
        $(#[$cmeta])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "kind")]
        pub enum $config {
            $( $(#[doc = $vdoc])* #[serde(rename = $name)] $variant($spec), )*
        }

        /// Any registered path, built (enum dispatch: no allocation or virtual call per step).
        #[derive(Debug, Clone)]
        pub enum $any {
            $( $(#[doc = $vdoc])* $variant(<$spec as PathSpec>::Path), )*
        }

        impl Path for $any {
            #[inline(always)]
            fn point(&self, omega: f64) -> PathPoint {
                match self {
                    $( $any::$variant(p) => p.point(omega), )*
                }
            }
        }

        impl $config {
            /// Every kind with its default parameters; the first is the scenario default.
            pub fn kinds() -> Vec<$config> {
                vec![$( $config::$variant(<$spec>::default()) ),*]
            }

            /// The `kind` key's value.
            pub fn kind(&self) -> &'static str {
                match self {
                    $( $config::$variant(_) => $name, )*
                }
            }

            /// Checks the parameters and builds the path.
            pub fn build(&self) -> Result<$any, ScenarioError> {
                Ok(match self {
                    $( $config::$variant(p) => $any::$variant(p.build()?), )*
                })
            }
        }
    };
}

paths! {
    /// `[path]`, tagged by `kind`; each kind's keys are its spec's fields.
    pub enum PathConfig => AnyPath {
        /// Eq. (36): `z0`, `amplitude`, `center`, `width`.
        "tanh" => Tanh(TanhPath),
        /// Eq. (33): `z_before`, `z_after`, `omega_step`.
        "step" => Step(StepPath),
        /// §5.3: `z0`, `amplitude`, `wavenumber`.
        "sine" => Sine(SinePath),
        /// A straight line: `x0`, `z0`, `gamma`.
        "line" => Line(LinePath),
        /// Through waypoints: `points`, `smooth`.
        "waypoints" => Waypoints(WaypointsConfig),
    }
}

impl Default for PathConfig {
    fn default() -> Self {
        Self::kinds().swap_remove(0)
    }
}

/// A path of the core that is its own spec (every number finite is checked for the
/// whole scenario before it is built).
macro_rules! plain_paths {
    ($($t:ty),*) => {$(
        impl PathSpec for $t {
            type Path = $t;
            fn build(&self) -> Result<$t, ScenarioError> {
                Ok(*self)
            }
        }
    )*};
}

plain_paths!(StepPath, SinePath, LinePath);

impl PathSpec for TanhPath {
    type Path = TanhPath;
    fn build(&self) -> Result<TanhPath, ScenarioError> {
        self.validate()?;
        Ok(*self)
    }
}

/// The most waypoints a path may have.
pub const MAX_WAYPOINTS: usize = 100_000;

/// `kind = "waypoints"`: `points = [[x, z], …]` m; `smooth = true` fits a natural
/// cubic spline (curvature-continuous), `false` joins straight legs. Kept here, not in
/// the core, because it owns a growable list (the core never allocates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct WaypointsConfig {
    pub points: Vec<[f64; 2]>,
    pub smooth: bool,
}

impl Default for WaypointsConfig {
    fn default() -> Self {
        Self {
            points: vec![[0.0, 10.0], [50.0, 12.0], [100.0, 9.0], [150.0, 10.0]],
            smooth: true,
        }
    }
}

impl PathSpec for WaypointsConfig {
    type Path = SplinePath<Vec<CubicSegment>>;

    /// Fits the waypoint path, naming `path.points` on error.
    fn build(&self) -> Result<Self::Path, ScenarioError> {
        let refuse = |reason: String| ScenarioError::invalid("path.points", reason);
        if self.points.len() > MAX_WAYPOINTS {
            return Err(refuse(format!(
                "{} waypoints; at most {MAX_WAYPOINTS} are accepted",
                self.points.len()
            )));
        }
        let pts: Vec<(f64, f64)> = self.points.iter().map(|p| (p[0], p[1])).collect();
        let mut segs = vec![CubicSegment::default(); pts.len().saturating_sub(1).max(1)];
        let mut work = vec![0.0; 3 * pts.len()];
        let n = fit_waypoints(&pts, self.smooth, &mut segs, &mut work)
            .map_err(|e| refuse(e.to_string()))?;
        segs.truncate(n);
        SplinePath::new(segs).map_err(|e| refuse(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_defaults_come_from_the_one_list() {
        let names: Vec<_> = PathConfig::kinds().iter().map(PathConfig::kind).collect();
        assert_eq!(names, ["tanh", "step", "sine", "line", "waypoints"]);
        assert_eq!(PathConfig::default(), PathConfig::Tanh(TanhPath::default()));
        for kind in PathConfig::kinds() {
            let text = toml::to_string(&kind).unwrap();
            assert!(
                text.starts_with(&format!("kind = \"{}\"", kind.kind())),
                "{text}"
            );
            assert!(kind.build().is_ok(), "{} builds by default", kind.kind());
        }
    }

    #[test]
    fn waypoint_count_is_bounded() {
        let points: Vec<[f64; 2]> = (0..=MAX_WAYPOINTS).map(|i| [i as f64, 10.0]).collect();
        let e = WaypointsConfig {
            points,
            smooth: false,
        }
        .build()
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("`path.points`") && e.contains("at most 100000"),
            "{e}"
        );
    }
}
