//! Paths in 3-D (SPEC §17): p_F(ω) = (x_F, y_F, z_F) with first and second ω-derivatives,
//! and the path angles and rates every 3-D law needs, derived from them.
//!
//! - azimuth π_h = atan2(y_F′, x_F′), elevation π_v = atan2(−z_F′, √(x_F′² + y_F′²))
//!   (positive when the path climbs, z down: §3's v_F on a path heading +x);
//! - dω/ds = 1/|p_F′|, and the rates of the path angles along the path,
//!   dπ_h/ds = (x′y″ − y′x″)/(x′² + y′²)·dω/ds,
//!   dπ_v/ds = (z′h′ − h z″)/|p′|²·dω/ds with h = √(x′² + y′²), h′ = (x′x″ + y′y″)/h.
//!
//! Built in: [`Helix`], [`Line3d`], waypoints ([`fit_waypoints3`] into a [`WaypointPath3`]:
//! straight legs joined by circular arcs of a turn radius, or a natural cubic spline),
//! [`Lawnmower`] (a survey), and [`InVerticalPlane`], any vertical-plane [`Path`] at y = 0.

use crate::elementary::{atan2, cos, sin, sin_cos, sqrt};
use crate::error::{finite, positive, ParamError};
use crate::key::{checks, key};
use crate::path::Path;
use core::f64::consts::PI;

/// A path point and its ω-derivatives (z down): m, m/unit ω, m/unit ω².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathPoint3 {
    /// p_F(ω) = (x_F, y_F, z_F), m.
    pub p: [f64; 3],
    /// p_F′ = dp_F/dω.
    pub d: [f64; 3],
    /// p_F″ = d²p_F/dω².
    pub dd: [f64; 3],
}

/// A path in 3-D parameterised by ω. Implement this to bring your own path.
pub trait Path3 {
    /// The point at ω and its first and second derivatives.
    fn point(&self, omega: f64) -> PathPoint3;

    /// Angles, dω/ds and the angles' rates along the path at ω.
    #[inline(always)]
    fn geometry(&self, omega: f64) -> PathGeometry3 {
        PathGeometry3::from_point(&self.point(omega))
    }
}

impl<P: Path3 + ?Sized> Path3 for &P {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint3 {
        (**self).point(omega)
    }
}

/// The geometry of the virtual target at ω.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathGeometry3 {
    /// p_F, m.
    pub p_f: [f64; 3],
    /// Azimuth π_h = atan2(y_F′, x_F′), rad.
    pub pi_h: f64,
    /// Elevation π_v = atan2(−z_F′, √(x_F′² + y_F′²)), rad.
    pub pi_v: f64,
    /// dω/ds = 1/|p_F′|, (unit ω)/m.
    pub domega_ds: f64,
    /// dπ_h/ds, rad/m (the horizontal turn rate of the tangent per metre of path).
    pub dpi_h_ds: f64,
    /// dπ_v/ds, rad/m (on a vertical-plane path, §3's curvature c_c).
    pub dpi_v_ds: f64,
}

impl PathGeometry3 {
    /// Derives the geometry from a point and its derivatives. A degenerate tangent gives
    /// dω/ds = 0 and zero rates; a vertical tangent (x′ = y′ = 0) zero azimuth rate.
    #[inline]
    pub fn from_point(pt: &PathPoint3) -> Self {
        let [dx, dy, dz] = pt.d;
        let [ddx, ddy, ddz] = pt.dd;
        let h2 = dx * dx + dy * dy;
        let h = sqrt(h2);
        let n2 = h2 + dz * dz;
        let (domega_ds, dpi_h_ds, dpi_v_ds) = if n2 > 0.0 {
            let domega_ds = 1.0 / sqrt(n2);
            let (dpi_h, h_dot) = if h2 > 0.0 {
                ((dx * ddy - dy * ddx) / h2, (dx * ddx + dy * ddy) / h)
            } else {
                (0.0, 0.0)
            };
            let dpi_v = (dz * h_dot - h * ddz) / n2;
            (domega_ds, dpi_h * domega_ds, dpi_v * domega_ds)
        } else {
            (0.0, 0.0, 0.0)
        };
        Self {
            p_f: pt.p,
            pi_h: atan2(dy, dx),
            pi_v: atan2(-dz, h),
            domega_ds,
            dpi_h_ds,
            dpi_v_ds,
        }
    }
}

/// A vertical-plane [`Path`] as a 3-D path at y = 0 (heading +x for the paper's paths).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InVerticalPlane<P>(pub P);

impl<P: Path> Path3 for InVerticalPlane<P> {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint3 {
        let p = self.0.point(omega);
        PathPoint3 {
            p: [p.x, 0.0, p.z],
            d: [p.dx, 0.0, p.dz],
            dd: [p.ddx, 0.0, p.ddz],
        }
    }
}

/// Which way a path turns, seen from above (z down): to starboard is clockwise, the
/// azimuth growing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum Turn {
    /// Clockwise seen from above: π_h grows.
    #[default]
    Starboard,
    /// Anticlockwise seen from above: π_h falls.
    Port,
}

impl Turn {
    /// +1 to starboard, −1 to port.
    #[inline]
    pub const fn sign(self) -> f64 {
        match self {
            Turn::Starboard => 1.0,
            Turn::Port => -1.0,
        }
    }
}

/// A helix about a vertical axis: centre (x_c, y_c), radius R, climbing `climb_per_turn`
/// per full turn (negative descends), turning to `turn`. ω is arc length from the start
/// point, which lies at azimuth `phase` seen from the centre and depth `centre[2]`:
/// p_F = (x_c + R cos λ, y_c + R sin λ, z_c − c ω/(2π ℓ)), λ = `phase` + σ ω/ℓ,
/// ℓ = √(R² + (c/2π)²) (the path length per radian), σ = ±1 for starboard/port.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Helix {
    /// (x_c, y_c, z at the start), m.
    pub centre: [f64; 3],
    /// Radius R, m (> 0).
    pub radius: f64,
    /// Climb per turn c, m (negative: the path descends).
    pub climb_per_turn: f64,
    /// Turning direction.
    pub turn: Turn,
    /// Azimuth of the start point seen from the centre, rad.
    pub phase: f64,
}

impl Helix {
    /// SPEC §17's `remus-helix`: radius 30 m, 5 m descent per turn, to starboard, from
    /// (0, 0, 10) heading +x (the centre at (0, 30)).
    pub const fn remus() -> Self {
        Self {
            centre: [0.0, 30.0, 10.0],
            radius: 30.0,
            climb_per_turn: -5.0,
            turn: Turn::Starboard,
            phase: -PI / 2.0,
        }
    }

    /// Checks the radius (`path.radius`) and that every value is finite.
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("path", self => {
            positive(radius),
            finite(climb_per_turn),
            finite(phase),
        });
        for c in self.centre {
            finite(key!("path", self.centre), c)?;
        }
        Ok(())
    }

    /// Path length per radian of turn ℓ, m.
    #[inline]
    pub fn length_per_radian(&self) -> f64 {
        let k = self.climb_per_turn / (2.0 * PI);
        sqrt(self.radius * self.radius + k * k)
    }
}

impl Default for Helix {
    fn default() -> Self {
        Self::remus()
    }
}

impl Path3 for Helix {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint3 {
        let ell = self.length_per_radian();
        let sigma = self.turn.sign();
        let (s, c) = sin_cos(self.phase + sigma * omega / ell);
        let (r, k) = (self.radius, self.climb_per_turn / (2.0 * PI));
        let [xc, yc, zc] = self.centre;
        PathPoint3 {
            p: [xc + r * c, yc + r * s, zc - k * omega / ell],
            d: [-sigma * r * s / ell, sigma * r * c / ell, -k / ell],
            dd: [-r * c / (ell * ell), -r * s / (ell * ell), 0.0],
        }
    }
}

/// A straight line from `start` with azimuth and elevation (positive climbs); ω is arc
/// length: p_F = start + ω (cos e cos a, cos e sin a, −sin e).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Line3d {
    /// Start point, m.
    pub start: [f64; 3],
    /// Azimuth π_h, rad (0 = +x, π/2 = +y).
    pub azimuth: f64,
    /// Elevation π_v, rad (positive climbs).
    pub elevation: f64,
}

impl Path3 for Line3d {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint3 {
        let (sa, ca) = sin_cos(self.azimuth);
        let (se, ce) = sin_cos(self.elevation);
        let d = [ce * ca, ce * sa, -se];
        PathPoint3 {
            p: core::array::from_fn(|i| self.start[i] + omega * d[i]),
            d,
            dd: [0.0; 3],
        }
    }
}

/// A survey pattern: `legs` parallel legs of `leg_length`, `spacing` apart, joined by
/// semicircles of radius `spacing`/2 beyond the legs' ends, at constant depth. The first
/// leg starts at `start` with azimuth `heading`; the legs step to `turn` of it. ω is arc
/// length; the path is C¹ (the curvature jumps where a turn starts and ends).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Lawnmower {
    /// Start of the first leg (x, y), m.
    pub start: [f64; 2],
    /// Azimuth of the first leg, rad.
    pub heading: f64,
    /// Leg length L, m (> 0).
    pub leg_length: f64,
    /// Distance between legs s, m (> 0); the turns have radius s/2.
    pub spacing: f64,
    /// Number of legs N (≥ 1).
    pub legs: u32,
    /// Depth, m.
    pub depth: f64,
    /// The side the legs step to.
    pub turn: Turn,
}

impl Lawnmower {
    /// SPEC §17's `remus-lawnmower`: 6 legs of 150 m, 20 m apart, at 10 m depth, heading
    /// +x from the origin, stepping to starboard.
    pub const fn remus() -> Self {
        Self {
            start: [0.0, 0.0],
            heading: 0.0,
            leg_length: 150.0,
            spacing: 20.0,
            legs: 6,
            depth: 10.0,
            turn: Turn::Starboard,
        }
    }

    /// Checks lengths > 0, at least one leg and finite values; errors name `path.*`.
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("path", self => {
            positive(leg_length),
            positive(spacing),
        });
        positive(key!("path", self.legs), f64::from(self.legs))?;
        checks!("path", self => { finite(heading), finite(depth) });
        finite(key!("path", self.start), self.start[0])?;
        finite(key!("path", self.start), self.start[1])
    }

    /// Total length, m: N L + (N − 1) π s/2.
    pub fn length(&self) -> f64 {
        let n = f64::from(self.legs.max(1));
        n * self.leg_length + (n - 1.0) * PI * self.spacing / 2.0
    }
}

impl Default for Lawnmower {
    fn default() -> Self {
        Self::remus()
    }
}

impl Path3 for Lawnmower {
    fn point(&self, omega: f64) -> PathPoint3 {
        let (l, s) = (self.leg_length, self.spacing);
        let half = s / 2.0;
        let legs = self.legs.max(1);
        let period = l + PI * half;
        let (su, cu) = sin_cos(self.heading);
        let along = [cu, su];
        let sigma = self.turn.sign();
        let across = [-sigma * su, sigma * cu]; // the side the legs step to
                                                // Leg i runs from A_i along ±`along`; leg i's turn joins B_i to A_{i+1}.
        let leg_start = |i: u32| {
            let back = if i.is_multiple_of(2) { 0.0 } else { l };
            let k = f64::from(i) * s;
            [
                self.start[0] + k * across[0] + back * along[0],
                self.start[1] + k * across[1] + back * along[1],
            ]
        };
        let direction = |i: u32| {
            let g = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
            [g * along[0], g * along[1]]
        };
        let straight = |i: u32, tau: f64| {
            let (a, d) = (leg_start(i), direction(i));
            PathPoint3 {
                p: [a[0] + tau * d[0], a[1] + tau * d[1], self.depth],
                d: [d[0], d[1], 0.0],
                dd: [0.0; 3],
            }
        };
        if omega < 0.0 {
            return straight(0, omega);
        }
        // ω ≥ 0 here, so the (saturating) conversion is the floor.
        let i = (omega / period) as u32;
        if i >= legs - 1 {
            // The last leg, and beyond it its tangent.
            return straight(legs - 1, omega - f64::from(legs - 1) * period);
        }
        let tau = omega - f64::from(i) * period;
        if tau <= l {
            return straight(i, tau);
        }
        // The turn: c + (s/2)(−n cos φ + d sin φ), φ = (τ − L)/(s/2) ∈ [0, π].
        let (a, d) = (leg_start(i), direction(i));
        let b = [a[0] + l * d[0], a[1] + l * d[1]];
        let centre = [b[0] + half * across[0], b[1] + half * across[1]];
        let (sp, cp) = sin_cos((tau - l) / half);
        let radial: [f64; 2] = core::array::from_fn(|k| -across[k] * cp + d[k] * sp);
        let tangent: [f64; 2] = core::array::from_fn(|k| across[k] * sp + d[k] * cp);
        PathPoint3 {
            p: [
                centre[0] + half * radial[0],
                centre[1] + half * radial[1],
                self.depth,
            ],
            d: [tangent[0], tangent[1], 0.0],
            dd: [-radial[0] / half, -radial[1] / half, 0.0],
        }
    }
}

/// The shape of one piece of a [`WaypointPath3`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape3 {
    /// A cubic in τ = ω − ω0 per coordinate: `c[0] + c[1]τ + c[2]τ² + c[3]τ³` (a straight
    /// leg has `c[2] = c[3] = 0`).
    Cubic([[f64; 4]; 3]),
    /// A circular arc c + R(e1 cos(τ/R) + e2 sin(τ/R)), e1, e2 orthonormal (τ arc length).
    Arc {
        /// Centre, m.
        centre: [f64; 3],
        /// Unit vector from the centre to the arc's start.
        e1: [f64; 3],
        /// Unit tangent at the arc's start.
        e2: [f64; 3],
        /// Radius R, m.
        radius: f64,
    },
}

/// One piece of a [`WaypointPath3`], for ω ∈ [ω0, ω0 + length].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment3 {
    /// ω at the start, m.
    pub omega0: f64,
    /// Parameter length, m.
    pub length: f64,
    /// Its shape.
    pub shape: Shape3,
}

impl Default for Segment3 {
    fn default() -> Self {
        Self {
            omega0: 0.0,
            length: 0.0,
            shape: Shape3::Cubic([[0.0; 4]; 3]),
        }
    }
}

impl Segment3 {
    #[inline]
    fn eval(&self, tau: f64) -> PathPoint3 {
        match &self.shape {
            Shape3::Cubic(c) => {
                let poly = |c: &[f64; 4]| {
                    (
                        c[0] + tau * (c[1] + tau * (c[2] + tau * c[3])),
                        c[1] + tau * (2.0 * c[2] + 3.0 * tau * c[3]),
                        2.0 * c[2] + 6.0 * tau * c[3],
                    )
                };
                let [x, y, z] = [poly(&c[0]), poly(&c[1]), poly(&c[2])];
                PathPoint3 {
                    p: [x.0, y.0, z.0],
                    d: [x.1, y.1, z.1],
                    dd: [x.2, y.2, z.2],
                }
            }
            Shape3::Arc {
                centre,
                e1,
                e2,
                radius,
            } => {
                let (s, c) = sin_cos(tau / radius);
                PathPoint3 {
                    p: core::array::from_fn(|i| centre[i] + radius * (e1[i] * c + e2[i] * s)),
                    d: core::array::from_fn(|i| -e1[i] * s + e2[i] * c),
                    dd: core::array::from_fn(|i| -(e1[i] * c + e2[i] * s) / radius),
                }
            }
        }
    }
}

/// How [`fit_waypoints3`] joins the waypoints.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum WaypointShape3 {
    /// Straight legs joined by circular arcs of this radius (m; 0 gives sharp corners),
    /// tangent to both legs; ω is arc length.
    Legs {
        /// Turn radius, m (≥ 0).
        turn_radius: f64,
    },
    /// A natural cubic spline through every waypoint (C², zero curvature at both ends),
    /// parameterised by chord length.
    Spline,
}

/// Why waypoints cannot make a 3-D path.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Waypoint3Error {
    /// Fewer than two waypoints.
    #[error("need at least 2 waypoints, got {0}")]
    TooFew(usize),
    /// Two consecutive waypoints coincide.
    #[error("waypoints {0} and {1} coincide")]
    Coincident(usize, usize),
    /// A coordinate is NaN or infinite.
    #[error("waypoint {0} is not finite")]
    NotFinite(usize),
    /// The turn radius is negative or not finite.
    #[error("the turn radius {0} m must be finite and >= 0")]
    TurnRadius(f64),
    /// The arcs at both ends of a leg need more than the leg's length.
    #[error("the turn radius is too large for the leg from waypoint {0} to {1}: the arcs at its ends would overlap")]
    LegTooShort(usize, usize),
    /// The path doubles back on itself at a waypoint (no arc can join the legs).
    #[error("the path doubles back at waypoint {0}: no turn can join its legs")]
    Reversal(usize),
    /// The output or work buffer is too small.
    #[error("buffer too small: need {needed}")]
    Buffer {
        /// Elements needed.
        needed: usize,
    },
}

/// The number of segments [`fit_waypoints3`] may write for `n` waypoints: 2n − 3 for
/// legs with turns (n − 1 legs, n − 2 arcs), n − 1 for a spline.
pub const fn segments_needed(n: usize, shape: &WaypointShape3) -> usize {
    match shape {
        WaypointShape3::Legs { .. } if n >= 2 => 2 * n - 3,
        _ => n.saturating_sub(1),
    }
}

/// A path through waypoints, its segments held in any storage (`[Segment3; N]`,
/// `&[Segment3]`, `Vec<Segment3>`), so it needs no allocator. Before the first and after
/// the last segment it continues along its end tangent.
#[derive(Debug, Clone, PartialEq)]
pub struct WaypointPath3<S> {
    segments: S,
}

impl<S: AsRef<[Segment3]>> WaypointPath3<S> {
    /// Wraps fitted segments (see [`fit_waypoints3`]); refuses an empty set.
    pub fn new(segments: S) -> Result<Self, Waypoint3Error> {
        if segments.as_ref().is_empty() {
            return Err(Waypoint3Error::TooFew(0));
        }
        Ok(Self { segments })
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment3] {
        self.segments.as_ref()
    }

    /// Total parameter length, m.
    pub fn length(&self) -> f64 {
        let s = self.segments.as_ref();
        s[s.len() - 1].omega0 + s[s.len() - 1].length
    }
}

impl<S: AsRef<[Segment3]>> Path3 for WaypointPath3<S> {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint3 {
        let segs = self.segments.as_ref();
        let (first, last) = (&segs[0], &segs[segs.len() - 1]);
        let along_tangent = |p: PathPoint3, dt: f64| PathPoint3 {
            p: core::array::from_fn(|i| p.p[i] + p.d[i] * dt),
            d: p.d,
            dd: [0.0; 3],
        };
        if omega < first.omega0 {
            return along_tangent(first.eval(0.0), omega - first.omega0);
        }
        let end = last.omega0 + last.length;
        if omega > end {
            return along_tangent(last.eval(last.length), omega - end);
        }
        let i = segs
            .partition_point(|s| s.omega0 <= omega)
            .saturating_sub(1);
        segs[i].eval(omega - segs[i].omega0)
    }
}

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    core::array::from_fn(|i| a[i] - b[i])
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: &[f64; 3]) -> f64 {
    sqrt(dot(a, a))
}

/// A straight segment from `a` along the unit vector `u` for `length`.
fn line(omega0: f64, a: &[f64; 3], u: &[f64; 3], length: f64) -> Segment3 {
    Segment3 {
        omega0,
        length,
        shape: Shape3::Cubic(core::array::from_fn(|i| [a[i], u[i], 0.0, 0.0])),
    }
}

/// Fits segments through `points` (x, y, z); returns how many it wrote into `out`, which
/// needs [`segments_needed`] elements. `work` needs `3·points.len()` elements for a spline
/// (none for legs).
pub fn fit_waypoints3(
    points: &[[f64; 3]],
    shape: WaypointShape3,
    out: &mut [Segment3],
    work: &mut [f64],
) -> Result<usize, Waypoint3Error> {
    let n = points.len();
    if n < 2 {
        return Err(Waypoint3Error::TooFew(n));
    }
    if let Some(i) = points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(Waypoint3Error::NotFinite(i));
    }
    for i in 0..n - 1 {
        if norm(&sub(&points[i + 1], &points[i])) <= 0.0 {
            return Err(Waypoint3Error::Coincident(i, i + 1));
        }
    }
    let needed = segments_needed(n, &shape);
    if out.len() < needed {
        return Err(Waypoint3Error::Buffer { needed });
    }
    match shape {
        WaypointShape3::Legs { turn_radius } => fit_legs(points, turn_radius, out),
        WaypointShape3::Spline => {
            if work.len() < 3 * n {
                return Err(Waypoint3Error::Buffer { needed: 3 * n });
            }
            Ok(fit_spline(points, out, work))
        }
    }
}

fn fit_legs(
    points: &[[f64; 3]],
    radius: f64,
    out: &mut [Segment3],
) -> Result<usize, Waypoint3Error> {
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(Waypoint3Error::TurnRadius(radius));
    }
    let n = points.len();
    let unit = |i: usize| {
        let d = sub(&points[i + 1], &points[i]);
        let l = norm(&d);
        (core::array::from_fn::<f64, 3, _>(|k| d[k] / l), l)
    };
    // The tangent distance d_i = R tan(α_i/2) of the arc at each interior waypoint.
    let setback = |i: usize| -> Result<f64, Waypoint3Error> {
        if i == 0 || i == n - 1 || radius == 0.0 {
            return Ok(0.0);
        }
        let (a, b) = (unit(i - 1).0, unit(i).0);
        let c = dot(&a, &b).clamp(-1.0, 1.0);
        if c <= -1.0 + 1e-12 {
            return Err(Waypoint3Error::Reversal(i));
        }
        let alpha = crate::elementary::acos(c);
        Ok(radius * crate::elementary::tan(alpha / 2.0))
    };
    let mut count = 0;
    let mut omega = 0.0;
    let mut d_in = 0.0;
    for i in 0..n - 1 {
        let (u, l) = unit(i);
        let d_out = setback(i + 1)?;
        // Two quarter arcs may meet exactly (a U-turn over a leg of 2R): allow rounding.
        if d_in + d_out > l * (1.0 + 1e-12) {
            return Err(Waypoint3Error::LegTooShort(i, i + 1));
        }
        let straight = (l - d_in - d_out).max(0.0);
        let a: [f64; 3] = core::array::from_fn(|k| points[i][k] + d_in * u[k]);
        out[count] = line(omega, &a, &u, straight);
        count += 1;
        omega += straight;
        if d_out > 0.0 {
            let b = unit(i + 1).0;
            let c = dot(&u, &b);
            let normal = sub(&b, &core::array::from_fn(|k| c * u[k]));
            let nn = norm(&normal);
            let normal: [f64; 3] = core::array::from_fn(|k| normal[k] / nn);
            let t1: [f64; 3] = core::array::from_fn(|k| points[i + 1][k] - d_out * u[k]);
            let alpha = crate::elementary::acos(c.clamp(-1.0, 1.0));
            out[count] = Segment3 {
                omega0: omega,
                length: radius * alpha,
                shape: Shape3::Arc {
                    centre: core::array::from_fn(|k| t1[k] + radius * normal[k]),
                    e1: core::array::from_fn(|k| -normal[k]),
                    e2: u,
                    radius,
                },
            };
            count += 1;
            omega += radius * alpha;
        }
        d_in = d_out;
    }
    Ok(count)
}

fn fit_spline(points: &[[f64; 3]], out: &mut [Segment3], work: &mut [f64]) -> usize {
    let n = points.len();
    let mut omega = 0.0;
    for i in 0..n - 1 {
        let l = norm(&sub(&points[i + 1], &points[i]));
        let u: [f64; 3] = core::array::from_fn(|k| (points[i + 1][k] - points[i][k]) / l);
        out[i] = line(omega, &points[i], &u, l);
        omega += l;
    }
    if n > 2 {
        let (m, rest) = work.split_at_mut(n);
        let (cp, dp) = rest.split_at_mut(n);
        for coord in 0..3 {
            let y = |i: usize| points[i][coord];
            crate::path::natural_second_derivatives(n, |i| out[i].length, y, m, cp, dp);
            for i in 0..n - 1 {
                let h = out[i].length;
                let (yi, yj) = (y(i), y(i + 1));
                let c = [
                    yi,
                    (yj - yi) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0,
                    m[i] / 2.0,
                    (m[i + 1] - m[i]) / (6.0 * h),
                ];
                if let Shape3::Cubic(ref mut cc) = out[i].shape {
                    cc[coord] = c;
                }
            }
        }
    }
    n - 1
}

/// The unit tangent (cos π_v cos π_h, cos π_v sin π_h, −sin π_v) of the geometry `g`.
#[inline]
pub fn tangent(g: &PathGeometry3) -> [f64; 3] {
    let (ch, sh, cv, sv) = (cos(g.pi_h), sin(g.pi_h), cos(g.pi_v), sin(g.pi_v));
    [cv * ch, cv * sh, -sv]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::{LinePath, SinePath, TanhPath};

    /// Every derivative against a central difference of the one below it.
    pub(crate) fn check_derivatives<P: Path3>(p: &P, omegas: &[f64]) {
        let h = 1e-5;
        for &w in omegas {
            let (a, b, c) = (p.point(w - h), p.point(w), p.point(w + h));
            for i in 0..3 {
                let fd = (c.p[i] - a.p[i]) / (2.0 * h);
                assert!(
                    (fd - b.d[i]).abs() < 1e-6,
                    "p′[{i}] at {w}: {fd} vs {}",
                    b.d[i]
                );
                let fdd = (c.d[i] - a.d[i]) / (2.0 * h);
                assert!(
                    (fdd - b.dd[i]).abs() < 1e-6,
                    "p″[{i}] at {w}: {fdd} vs {}",
                    b.dd[i]
                );
            }
        }
    }

    /// The angle rates against central differences of the angles, per metre of path.
    fn check_angle_rates<P: Path3>(p: &P, omegas: &[f64]) {
        let h = 1e-5;
        for &w in omegas {
            let g = p.geometry(w);
            let (a, b) = (p.geometry(w - h), p.geometry(w + h));
            let wrap = crate::math::wrap_angle;
            let fd_h = wrap(b.pi_h - a.pi_h) / (2.0 * h) * g.domega_ds;
            let fd_v = (b.pi_v - a.pi_v) / (2.0 * h) * g.domega_ds;
            assert!(
                (fd_h - g.dpi_h_ds).abs() < 1e-6,
                "dπ_h/ds at {w}: {fd_h} vs {}",
                g.dpi_h_ds
            );
            assert!(
                (fd_v - g.dpi_v_ds).abs() < 1e-6,
                "dπ_v/ds at {w}: {fd_v} vs {}",
                g.dpi_v_ds
            );
        }
    }

    fn mss_waypoints() -> [[f64; 3]; 7] {
        let x = [0.0, -20.0, -100.0, 0.0, 200.0, 200.0, 400.0];
        let y = [0.0, 200.0, 600.0, 950.0, 1300.0, 1800.0, 2200.0];
        let z = [5.0, 10.0, 100.0, 100.0, 50.0, 50.0, 50.0];
        core::array::from_fn(|i| [x[i], y[i], z[i]])
    }

    #[test]
    fn helix_is_what_it_says() {
        let h = Helix::remus();
        h.validate().unwrap();
        let ws = [0.0, 1.0, 47.0, 150.0, 400.0];
        check_derivatives(&h, &ws);
        check_angle_rates(&h, &ws);
        let g0 = h.geometry(0.0);
        assert!(g0
            .p_f
            .iter()
            .zip([0.0, 0.0, 10.0])
            .all(|(a, b)| (a - b).abs() < 1e-12));
        assert!(g0.pi_h.abs() < 1e-15, "starts heading +x");
        // 5 m down per turn of 2π·30 m: π_v = −atan(5/(2π 30)); arc length per turn 2πℓ.
        let turn = 2.0 * PI * h.length_per_radian();
        assert!((g0.pi_v + libm::atan(5.0 / (2.0 * PI * 30.0))).abs() < 1e-15);
        let g1 = h.geometry(turn);
        assert!(
            (g1.p_f[2] - 15.0).abs() < 1e-12 && g1.p_f[0].abs() < 1e-9 && g1.p_f[1].abs() < 1e-9
        );
        // Unit speed, and the azimuth turns to starboard at cos π_v / R per metre.
        assert!((g0.domega_ds - 1.0).abs() < 1e-15);
        assert!(
            (g0.dpi_h_ds - g0.pi_v.cos() / 30.0).abs() < 1e-15,
            "{}",
            g0.dpi_h_ds
        );
        assert_eq!(g0.dpi_v_ds, 0.0);
        let port = Helix {
            turn: Turn::Port,
            phase: PI / 2.0,
            centre: [0.0, -30.0, 10.0],
            ..h
        };
        assert!(port.geometry(1.0).dpi_h_ds < 0.0 && port.geometry(0.0).pi_h.abs() < 1e-15);
        check_derivatives(&port, &ws);
    }

    #[test]
    fn line3d_and_vertical_plane_paths() {
        let l = Line3d {
            start: [1.0, 2.0, 3.0],
            azimuth: 0.7,
            elevation: 0.2,
        };
        let g = l.geometry(5.0);
        assert!((g.pi_h - 0.7).abs() < 1e-15 && (g.pi_v - 0.2).abs() < 1e-15);
        assert_eq!((g.dpi_h_ds, g.dpi_v_ds), (0.0, 0.0));
        // A vertical-plane path heading +x has π_h = 0 and π_v = §3's v_F bit for bit,
        // and dπ_v/ds = §3's curvature c_c.
        for w in [0.0, 20.0, 40.0, 75.0, 111.0] {
            let pairs = [
                (
                    TanhPath::paper().geometry(w),
                    InVerticalPlane(TanhPath::paper()).geometry(w),
                ),
                (
                    SinePath::paper().geometry(w),
                    InVerticalPlane(SinePath::paper()).geometry(w),
                ),
                (
                    LinePath {
                        x0: 0.0,
                        z0: 5.0,
                        gamma: -0.3,
                    }
                    .geometry(w),
                    InVerticalPlane(LinePath {
                        x0: 0.0,
                        z0: 5.0,
                        gamma: -0.3,
                    })
                    .geometry(w),
                ),
            ];
            for (a, b) in pairs {
                assert_eq!(b.pi_h, 0.0);
                assert_eq!(b.pi_v.to_bits(), a.v_f.to_bits(), "π_v vs v_F at {w}");
                assert_eq!(b.domega_ds.to_bits(), a.domega_ds.to_bits());
                assert!(
                    (b.dpi_v_ds - a.c_c).abs() < 1e-15,
                    "{} vs {}",
                    b.dpi_v_ds,
                    a.c_c
                );
            }
        }
    }

    #[test]
    fn lawnmower_legs_turns_and_continuity() {
        let m = Lawnmower::remus();
        m.validate().unwrap();
        let period = 150.0 + PI * 10.0;
        // The first leg along +x, the second back along −x 20 m to starboard.
        let a = m.geometry(75.0);
        assert!((a.p_f[0] - 75.0).abs() < 1e-12 && a.p_f[1].abs() < 1e-12 && a.p_f[2] == 10.0);
        let b = m.geometry(period + 50.0);
        assert!((b.p_f[0] - 100.0).abs() < 1e-9 && (b.p_f[1] - 20.0).abs() < 1e-9);
        assert!((b.pi_h.abs() - PI).abs() < 1e-12);
        // Half-way round the first turn: 10 m beyond the leg's end, heading +y.
        let c = m.geometry(150.0 + PI * 5.0);
        assert!((c.p_f[0] - 160.0).abs() < 1e-9 && (c.p_f[1] - 10.0).abs() < 1e-9);
        assert!((c.pi_h - PI / 2.0).abs() < 1e-9);
        assert!(
            (c.dpi_h_ds - 0.1).abs() < 1e-12,
            "turns to starboard at 1/(s/2)"
        );
        // The second turn goes to port.
        assert!((m.geometry(2.0 * period - PI * 5.0).dpi_h_ds + 0.1).abs() < 1e-12);
        // Continuous in position and tangent at every joint.
        for k in 0..5 {
            for w in [f64::from(k) * period + 150.0, f64::from(k + 1) * period] {
                let (p, q) = (m.point(w - 1e-9), m.point(w + 1e-9));
                for i in 0..3 {
                    assert!(
                        (p.p[i] - q.p[i]).abs() < 1e-7 && (p.d[i] - q.d[i]).abs() < 1e-7,
                        "joint at {w}"
                    );
                }
            }
        }
        let end = m.geometry(m.length());
        assert!(
            (end.p_f[0] - 0.0).abs() < 1e-9 && (end.p_f[1] - 100.0).abs() < 1e-9,
            "{:?}",
            end.p_f
        );
        let ws = [10.0, 151.0, 165.0, 190.0, 400.0, 700.0, 1200.0];
        check_derivatives(&m, &ws);
        check_angle_rates(&m, &ws);
        assert_eq!(m.geometry(-5.0).p_f, [-5.0, 0.0, 10.0]);
    }

    #[test]
    fn waypoint_legs_have_tangent_arcs_of_the_turn_radius() {
        let pts = mss_waypoints();
        let shape = WaypointShape3::Legs { turn_radius: 20.0 };
        let mut segs = [Segment3::default(); 11];
        let n = fit_waypoints3(&pts, shape, &mut segs, &mut []).unwrap();
        assert_eq!(n, 11);
        let path = WaypointPath3::new(&segs[..n]).unwrap();
        // C¹ at every joint, unit speed, arcs of curvature 1/20.
        for s in &segs[1..n] {
            let (p, q) = (path.point(s.omega0 - 1e-9), path.point(s.omega0 + 1e-9));
            for i in 0..3 {
                assert!((p.p[i] - q.p[i]).abs() < 1e-6 && (p.d[i] - q.d[i]).abs() < 1e-6);
            }
        }
        for s in &segs[..n] {
            let mid = path.point(s.omega0 + s.length / 2.0);
            assert!((norm(&mid.d) - 1.0).abs() < 1e-12);
            if let Shape3::Arc { radius, .. } = s.shape {
                assert!((norm(&mid.dd) - 1.0 / radius).abs() < 1e-12);
            } else {
                assert_eq!(norm(&mid.dd), 0.0);
            }
        }
        // The legs lie on the lines through the waypoints; the path starts and ends there.
        assert_eq!(path.point(0.0).p, pts[0]);
        let end = path.point(path.length()).p;
        assert!(norm(&sub(&end, &pts[6])) < 1e-9, "{end:?}");
        let ws: [f64; 6] = core::array::from_fn(|i| 37.0 + 531.0 * i as f64);
        check_derivatives(&path, &ws);
        // Sharp corners: plain legs.
        let mut sharp = [Segment3::default(); 11];
        let m = fit_waypoints3(
            &pts,
            WaypointShape3::Legs { turn_radius: 0.0 },
            &mut sharp,
            &mut [],
        )
        .unwrap();
        assert_eq!(m, 6);
    }

    #[test]
    fn waypoint_spline_interpolates_with_continuous_curvature() {
        let pts = mss_waypoints();
        let mut segs = [Segment3::default(); 6];
        let mut work = [0.0; 21];
        let n = fit_waypoints3(&pts, WaypointShape3::Spline, &mut segs, &mut work).unwrap();
        let path = WaypointPath3::new(&segs[..n]).unwrap();
        for (i, s) in segs.iter().enumerate() {
            assert!(norm(&sub(&path.point(s.omega0).p, &pts[i])) < 1e-9);
        }
        for s in &segs[1..] {
            let (a, b) = (path.point(s.omega0 - 1e-9), path.point(s.omega0 + 1e-9));
            for i in 0..3 {
                assert!((a.dd[i] - b.dd[i]).abs() < 1e-6);
            }
        }
        assert!(
            path.point(0.0).dd.iter().all(|v| v.abs() < 1e-12),
            "natural end"
        );
        let ws: [f64; 6] = core::array::from_fn(|i| 37.0 + 531.0 * i as f64);
        check_derivatives(&path, &ws);
        check_angle_rates(&path, &ws);
    }

    #[test]
    fn bad_waypoints_are_refused() {
        let mut segs = [Segment3::default(); 3];
        let legs = |r| WaypointShape3::Legs { turn_radius: r };
        let p = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [10.0, 10.0, 0.0]];
        assert_eq!(
            fit_waypoints3(&p, legs(11.0), &mut segs, &mut []),
            Err(Waypoint3Error::LegTooShort(0, 1))
        );
        assert_eq!(
            fit_waypoints3(&p, legs(-1.0), &mut segs, &mut []),
            Err(Waypoint3Error::TurnRadius(-1.0))
        );
        let back = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        assert_eq!(
            fit_waypoints3(&back, legs(1.0), &mut segs, &mut []),
            Err(Waypoint3Error::Reversal(1))
        );
        let same = [[0.0; 3], [0.0; 3]];
        assert_eq!(
            fit_waypoints3(&same, legs(1.0), &mut segs, &mut []),
            Err(Waypoint3Error::Coincident(0, 1))
        );
        assert_eq!(
            fit_waypoints3(&p, legs(1.0), &mut segs[..2], &mut []),
            Err(Waypoint3Error::Buffer { needed: 3 })
        );
        assert_eq!(
            fit_waypoints3(&p, WaypointShape3::Spline, &mut segs, &mut [0.0; 3]),
            Err(Waypoint3Error::Buffer { needed: 9 })
        );
        let nan = [[0.0; 3], [f64::NAN, 0.0, 0.0]];
        assert_eq!(
            fit_waypoints3(&nan, legs(1.0), &mut segs, &mut []),
            Err(Waypoint3Error::NotFinite(1))
        );
        assert_eq!(
            Helix {
                radius: 0.0,
                ..Helix::remus()
            }
            .validate()
            .unwrap_err()
            .key,
            "path.radius"
        );
        assert_eq!(
            Lawnmower {
                legs: 0,
                ..Lawnmower::remus()
            }
            .validate()
            .unwrap_err()
            .key,
            "path.legs"
        );
    }
}
