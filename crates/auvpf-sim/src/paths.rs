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
use auvpf_core::path3::{
    fit_waypoints3, segments_needed, Helix, InVerticalPlane, Lawnmower, Line3d, Path3, PathPoint3,
    Segment3, Waypoint3Error, WaypointPath3, WaypointShape3,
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
        $(#[$cmeta3:meta])*
        in 3-D => $any3:ident {
            $( $(#[doc = $vdoc3:literal])* $name3:literal => $variant3:ident($spec3:ty) ),* $(,)?
        }
    ) => {
        $(#[$cmeta])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "kind")]
        pub enum $config {
            $( $(#[doc = $vdoc])* #[serde(rename = $name)] $variant($spec), )*
            $( $(#[doc = $vdoc3])* #[serde(rename = $name3)] $variant3($spec3), )*
        }

        $(#[$cmeta3])*
        #[derive(Debug, Clone)]
        pub enum $any3 {
            $( $(#[doc = $vdoc3])* $variant3(<$spec3 as PathSpec3>::Path), )*
            /// A vertical-plane path (heading +x, y ≡ 0) followed in 3-D.
            InVerticalPlane(InVerticalPlane<$any>),
        }

        impl Path3 for $any3 {
            #[inline(always)]
            fn point(&self, omega: f64) -> PathPoint3 {
                match self {
                    $( $any3::$variant3(p) => p.point(omega), )*
                    $any3::InVerticalPlane(p) => p.point(omega),
                }
            }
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
                vec![
                    $( $config::$variant(<$spec>::default()), )*
                    $( $config::$variant3(<$spec3>::default()), )*
                ]
            }

            /// The `kind` key's value.
            pub fn kind(&self) -> &'static str {
                match self {
                    $( $config::$variant(_) => $name, )*
                    $( $config::$variant3(_) => $name3, )*
                }
            }

            /// Whether the kind is a 3-D path (SPEC §17), which only a 3-D vehicle follows.
            pub fn is_3d(&self) -> bool {
                match self {
                    $( $config::$variant(_) => false, )*
                    $( $config::$variant3(_) => true, )*
                }
            }

            /// Checks the parameters and builds the vertical-plane path; a 3-D kind is
            /// refused naming `path.kind`.
            pub fn build(&self) -> Result<$any, ScenarioError> {
                Ok(match self {
                    $( $config::$variant(p) => $any::$variant(p.build()?), )*
                    $( $config::$variant3(_) => return Err(ScenarioError::invalid(
                        "path.kind",
                        format!(
                            "`{}` is a 3-D path (SPEC §17): it needs vehicle.preset = \"remus100-6dof\"",
                            $name3
                        ),
                    )), )*
                })
            }

            /// Checks the parameters and builds the path in 3-D: a 3-D kind as it is, a
            /// vertical-plane one in the plane y = 0 heading +x.
            pub fn build3d(&self) -> Result<$any3, ScenarioError> {
                Ok(match self {
                    $( $config::$variant(p) => $any3::InVerticalPlane(InVerticalPlane($any::$variant(p.build()?))), )*
                    $( $config::$variant3(p) => $any3::$variant3(p.build()?), )*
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
    /// Any registered 3-D path, built (SPEC §17).
    in 3-D => AnyPath3 {
        /// A helix: `centre`, `radius`, `climb_per_turn`, `turn`, `phase`.
        "helix" => Helix(Helix),
        /// A straight line: `start`, `azimuth`, `elevation`.
        "line3d" => Line3d(Line3d),
        /// Through 3-D waypoints: `points`, `smooth`, `turn_radius`.
        "waypoints3d" => Waypoints3d(Waypoints3dConfig),
        /// A survey: `start`, `heading`, `leg_length`, `spacing`, `legs`, `depth`, `turn`.
        "lawnmower" => Lawnmower(Lawnmower),
    }
}

/// A 3-D path kind's parameters and how they become a path; the error names the key.
pub trait PathSpec3 {
    /// The path the parameters describe.
    type Path: Path3;
    /// Checks the parameters and builds the path.
    fn build(&self) -> Result<Self::Path, ScenarioError>;
}

impl PathSpec3 for Helix {
    type Path = Helix;
    fn build(&self) -> Result<Helix, ScenarioError> {
        self.validate()?;
        Ok(*self)
    }
}

impl PathSpec3 for Line3d {
    type Path = Line3d;
    fn build(&self) -> Result<Line3d, ScenarioError> {
        Ok(*self)
    }
}

impl PathSpec3 for Lawnmower {
    type Path = Lawnmower;
    fn build(&self) -> Result<Lawnmower, ScenarioError> {
        self.validate()?;
        Ok(*self)
    }
}

/// `kind = "waypoints3d"`: `points = [[x, y, z], …]` m; `smooth = true` fits a natural
/// cubic spline, `false` joins straight legs with arcs of `turn_radius` m (0: corners).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Waypoints3dConfig {
    pub points: Vec<[f64; 3]>,
    pub smooth: bool,
    pub turn_radius: f64,
}

impl Default for Waypoints3dConfig {
    /// MSS `SIMremus100.m`'s waypoints, the first at 5 m depth (SPEC §17), as a spline.
    fn default() -> Self {
        let x = [0.0, -20.0, -100.0, 0.0, 200.0, 200.0, 400.0];
        let y = [0.0, 200.0, 600.0, 950.0, 1300.0, 1800.0, 2200.0];
        let z = [5.0, 10.0, 100.0, 100.0, 50.0, 50.0, 50.0];
        Self {
            points: (0..7).map(|i| [x[i], y[i], z[i]]).collect(),
            smooth: true,
            turn_radius: 20.0,
        }
    }
}

impl PathSpec3 for Waypoints3dConfig {
    type Path = WaypointPath3<Vec<Segment3>>;

    /// Fits the waypoint path, naming `path.points` (or `path.turn_radius`) on error.
    fn build(&self) -> Result<Self::Path, ScenarioError> {
        let refuse = |e: Waypoint3Error| {
            let key = match e {
                Waypoint3Error::TurnRadius(_) | Waypoint3Error::LegTooShort(..) => {
                    "path.turn_radius"
                }
                _ => "path.points",
            };
            ScenarioError::invalid(key, e.to_string())
        };
        if self.points.len() > MAX_WAYPOINTS {
            return Err(ScenarioError::invalid(
                "path.points",
                format!(
                    "{} waypoints; at most {MAX_WAYPOINTS} are accepted",
                    self.points.len()
                ),
            ));
        }
        let shape = if self.smooth {
            WaypointShape3::Spline
        } else {
            WaypointShape3::Legs {
                turn_radius: self.turn_radius,
            }
        };
        let n = self.points.len();
        let mut segs = vec![Segment3::default(); segments_needed(n, &shape).max(1)];
        let mut work = vec![0.0; 3 * n];
        let used = fit_waypoints3(&self.points, shape, &mut segs, &mut work).map_err(refuse)?;
        segs.truncate(used);
        WaypointPath3::new(segs).map_err(refuse)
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
        assert_eq!(
            names,
            [
                "tanh",
                "step",
                "sine",
                "line",
                "waypoints",
                "helix",
                "line3d",
                "waypoints3d",
                "lawnmower"
            ]
        );
        assert_eq!(PathConfig::default(), PathConfig::Tanh(TanhPath::default()));
        for kind in PathConfig::kinds() {
            let text = toml::to_string(&kind).unwrap();
            assert!(
                text.starts_with(&format!("kind = \"{}\"", kind.kind())),
                "{text}"
            );
            assert!(kind.build3d().is_ok(), "{} builds by default", kind.kind());
            assert_eq!(kind.build().is_ok(), !kind.is_3d(), "{}", kind.kind());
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
