//! Parametric paths x_F(ω), z_F(ω) and their geometry (Eq. 33, 34, 36; Remark 9; SPEC §3).
//!
//! A [`Path`] only has to give the point and its first and second ω-derivatives;
//! [`PathGeometry`] derives the elevation angle, dω/ds and the curvature from them, so a
//! user-defined path needs nothing else.

use crate::error::{positive, ParamError};
use crate::key::checks;

/// A path point and its ω-derivatives (z down), m, m/unit ω, m/unit ω².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathPoint {
    /// x_F(ω), m.
    pub x: f64,
    /// z_F(ω), m (depth).
    pub z: f64,
    /// x_F′ = dx_F/dω.
    pub dx: f64,
    /// z_F′ = dz_F/dω.
    pub dz: f64,
    /// x_F″ = d²x_F/dω².
    pub ddx: f64,
    /// z_F″ = d²z_F/dω².
    pub ddz: f64,
}

/// A planar path parameterised by ω. Implement this to bring your own path.
pub trait Path {
    /// The point at ω and its first and second derivatives.
    fn point(&self, omega: f64) -> PathPoint;

    /// Geometry (elevation, dω/ds, curvature) at ω.
    #[inline(always)]
    fn geometry(&self, omega: f64) -> PathGeometry {
        PathGeometry::from_point(&self.point(omega))
    }
}

impl<P: Path + ?Sized> Path for &P {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint {
        (**self).point(omega)
    }
}

/// Geometry of the virtual target P at ω (Remark 9, Eq. 34).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathGeometry {
    /// x_F, m.
    pub x_f: f64,
    /// z_F, m.
    pub z_f: f64,
    /// Elevation angle v_F = −atan2(z_F′, x_F′), rad.
    pub v_f: f64,
    /// dω/ds = 1/√(x_F′² + z_F′²), (unit ω)/m (Eq. 34).
    pub domega_ds: f64,
    /// Curvature c_c = (dv_F/dω)(dω/ds), 1/m.
    pub c_c: f64,
}

impl PathGeometry {
    /// Derives the geometry from a point and its derivatives. A degenerate tangent
    /// (x_F′ = z_F′ = 0) gives dω/ds = 0 and c_c = 0 rather than a division by zero.
    #[inline]
    pub fn from_point(p: &PathPoint) -> Self {
        let n2 = p.dx * p.dx + p.dz * p.dz;
        let (domega_ds, c_c) = if n2 > 0.0 {
            let dvf_domega = -(p.dx * p.ddz - p.dz * p.ddx) / n2;
            let domega_ds = 1.0 / crate::elementary::sqrt(n2);
            (domega_ds, dvf_domega * domega_ds)
        } else {
            (0.0, 0.0)
        };
        Self {
            x_f: p.x,
            z_f: p.z,
            v_f: -crate::elementary::atan2(p.dz, p.dx),
            domega_ds,
            c_c,
        }
    }
}

/// Eq. (33): depth step, x_F = ω, z_F = `z_before` for ω ≤ `omega_step`, else `z_after`.
/// v_F = c_c = 0 everywhere: the jump only moves z_e (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct StepPath {
    /// Depth before the step, m.
    pub z_before: f64,
    /// Depth after the step, m.
    pub z_after: f64,
    /// Path parameter (= x) of the step, m.
    pub omega_step: f64,
}

impl StepPath {
    /// The paper's path: 50 m, then 45 m after x = 150 m.
    pub const fn paper() -> Self {
        Self {
            z_before: 50.0,
            z_after: 45.0,
            omega_step: 150.0,
        }
    }
}

impl Default for StepPath {
    fn default() -> Self {
        Self::paper()
    }
}

impl Path for StepPath {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint {
        let z = if omega <= self.omega_step {
            self.z_before
        } else {
            self.z_after
        };
        PathPoint {
            x: omega,
            z,
            dx: 1.0,
            ..PathPoint::default()
        }
    }
}

/// Eq. (36): x_F = ω, z_F = z0[1 + a·tanh((ω − c)/w)].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct TanhPath {
    /// Base depth z0, m.
    pub z0: f64,
    /// Relative amplitude a (dimensionless).
    pub amplitude: f64,
    /// Centre c, m.
    pub center: f64,
    /// Width w, m (> 0).
    pub width: f64,
}

impl TanhPath {
    /// The paper's path: z0 = 10 m, a = 0.25, c = 75 m, w = 15 m.
    pub const fn paper() -> Self {
        Self {
            z0: 10.0,
            amplitude: 0.25,
            center: 75.0,
            width: 15.0,
        }
    }

    /// Checks the width is positive (`path.width`).
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("path", self => {
            positive(width),
        });
        Ok(())
    }
}

impl Default for TanhPath {
    fn default() -> Self {
        Self::paper()
    }
}

impl Path for TanhPath {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint {
        let th = crate::elementary::tanh((omega - self.center) / self.width);
        let sech2 = 1.0 - th * th;
        let k = self.z0 * self.amplitude / self.width;
        PathPoint {
            x: omega,
            z: self.z0 * (1.0 + self.amplitude * th),
            dx: 1.0,
            dz: k * sech2,
            ddx: 0.0,
            ddz: -2.0 * k * sech2 * th / self.width,
        }
    }
}

/// §5.3: x_F = ω, z_F = z0 + A·sin(k·ω).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SinePath {
    /// Mean depth z0, m.
    pub z0: f64,
    /// Amplitude A, m.
    pub amplitude: f64,
    /// Wavenumber k, rad/m.
    pub wavenumber: f64,
}

impl SinePath {
    /// The paper's path: z0 = 10 m, A = 1 m, k = 0.1 rad/m.
    pub const fn paper() -> Self {
        Self {
            z0: 10.0,
            amplitude: 1.0,
            wavenumber: 0.1,
        }
    }
}

impl Default for SinePath {
    fn default() -> Self {
        Self::paper()
    }
}

impl Path for SinePath {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint {
        let (s, c) = crate::elementary::sin_cos(self.wavenumber * omega);
        let k = self.wavenumber;
        PathPoint {
            x: omega,
            z: self.z0 + self.amplitude * s,
            dx: 1.0,
            dz: self.amplitude * k * c,
            ddx: 0.0,
            ddz: -self.amplitude * k * k * s,
        }
    }
}

/// A straight line through (x0, z0) with elevation γ (positive = climbing, z decreasing);
/// ω is arc length, so x_F = x0 + ω cos γ, z_F = z0 − ω sin γ and v_F = γ.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct LinePath {
    /// Start x, m.
    pub x0: f64,
    /// Start depth, m.
    pub z0: f64,
    /// Elevation γ, rad.
    pub gamma: f64,
}

impl Default for LinePath {
    /// Level at 10 m depth from x = 0.
    fn default() -> Self {
        Self {
            x0: 0.0,
            z0: 10.0,
            gamma: 0.0,
        }
    }
}

impl Path for LinePath {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint {
        let (s, c) = crate::elementary::sin_cos(self.gamma);
        PathPoint {
            x: self.x0 + omega * c,
            z: self.z0 - omega * s,
            dx: c,
            dz: -s,
            ddx: 0.0,
            ddz: 0.0,
        }
    }
}

/// One cubic piece of a [`SplinePath`]: for τ = ω − `omega0` ∈ [0, `length`],
/// `x = x[0] + x[1]·τ + x[2]·τ² + x[3]·τ³` and likewise z.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CubicSegment {
    /// ω at the segment start (chord length from the first waypoint), m.
    pub omega0: f64,
    /// Segment parameter length, m.
    pub length: f64,
    /// Coefficients of x(τ).
    pub x: [f64; 4],
    /// Coefficients of z(τ).
    pub z: [f64; 4],
}

impl CubicSegment {
    #[inline]
    fn eval(&self, tau: f64) -> PathPoint {
        let poly = |c: &[f64; 4]| {
            (
                c[0] + tau * (c[1] + tau * (c[2] + tau * c[3])),
                c[1] + tau * (2.0 * c[2] + 3.0 * tau * c[3]),
                2.0 * c[2] + 6.0 * tau * c[3],
            )
        };
        let (x, dx, ddx) = poly(&self.x);
        let (z, dz, ddz) = poly(&self.z);
        PathPoint {
            x,
            z,
            dx,
            dz,
            ddx,
            ddz,
        }
    }
}

/// A path through waypoints, made of [`CubicSegment`]s held in any storage
/// (`[CubicSegment; N]`, `&[CubicSegment]`, `Vec<CubicSegment>`), so it needs no allocator.
///
/// ω is the chord length from the first waypoint. Before the first and after the last
/// waypoint the path continues along its end tangent.
#[derive(Debug, Clone, PartialEq)]
pub struct SplinePath<S> {
    segments: S,
}

/// Why waypoints cannot make a path.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum WaypointError {
    /// Fewer than two waypoints.
    #[error("need at least 2 waypoints, got {0}")]
    TooFew(usize),
    /// Two consecutive waypoints coincide.
    #[error("waypoints {0} and {1} coincide")]
    Coincident(usize, usize),
    /// A coordinate is NaN or infinite.
    #[error("waypoint {0} is not finite")]
    NotFinite(usize),
    /// The output or work buffer is too small.
    #[error("buffer too small: need {needed}")]
    Buffer {
        /// Elements needed.
        needed: usize,
    },
}

impl<S: AsRef<[CubicSegment]>> SplinePath<S> {
    /// Wraps fitted segments (see [`fit_waypoints`]); refuses an empty set.
    pub fn new(segments: S) -> Result<Self, WaypointError> {
        if segments.as_ref().is_empty() {
            return Err(WaypointError::TooFew(0));
        }
        Ok(Self { segments })
    }

    /// The segments.
    pub fn segments(&self) -> &[CubicSegment] {
        self.segments.as_ref()
    }

    /// Total chord length, m.
    pub fn length(&self) -> f64 {
        let last = self.segments.as_ref()[self.segments.as_ref().len() - 1];
        last.omega0 + last.length
    }
}

impl<S: AsRef<[CubicSegment]>> Path for SplinePath<S> {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint {
        let segs = self.segments.as_ref();
        let first = segs[0];
        let last = segs[segs.len() - 1];
        let along_tangent = |p: PathPoint, dt: f64| PathPoint {
            x: p.x + p.dx * dt,
            z: p.z + p.dz * dt,
            ddx: 0.0,
            ddz: 0.0,
            ..p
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

/// Fits segments through `points` (x, z), parameterised by chord length.
///
/// `smooth = true`: a natural cubic spline (C², so curvature-continuous; zero curvature
/// at both ends). `smooth = false`: straight legs (curvature 0, v_F jumps at corners).
/// `out` needs `points.len() − 1` elements and `work` `3·points.len()`; returns the
/// number of segments written.
pub fn fit_waypoints(
    points: &[(f64, f64)],
    smooth: bool,
    out: &mut [CubicSegment],
    work: &mut [f64],
) -> Result<usize, WaypointError> {
    let n = points.len();
    if n < 2 {
        return Err(WaypointError::TooFew(n));
    }
    if out.len() < n - 1 {
        return Err(WaypointError::Buffer { needed: n - 1 });
    }
    if smooth && work.len() < 3 * n {
        return Err(WaypointError::Buffer { needed: 3 * n });
    }
    let mut omega = 0.0;
    for i in 0..n - 1 {
        let (a, b) = (points[i], points[i + 1]);
        if !(a.0.is_finite() && a.1.is_finite()) {
            return Err(WaypointError::NotFinite(i));
        }
        if !(b.0.is_finite() && b.1.is_finite()) {
            return Err(WaypointError::NotFinite(i + 1));
        }
        let h = crate::elementary::hypot(b.0 - a.0, b.1 - a.1);
        if h <= 0.0 {
            return Err(WaypointError::Coincident(i, i + 1));
        }
        out[i] = CubicSegment {
            omega0: omega,
            length: h,
            x: [a.0, (b.0 - a.0) / h, 0.0, 0.0],
            z: [a.1, (b.1 - a.1) / h, 0.0, 0.0],
        };
        omega += h;
    }
    if smooth && n > 2 {
        let (m, rest) = work.split_at_mut(n);
        let (cp, dp) = rest.split_at_mut(n);
        for coord in 0..2 {
            let y = |i: usize| if coord == 0 { points[i].0 } else { points[i].1 };
            natural_second_derivatives(n, |i| out[i].length, y, m, cp, dp);
            for i in 0..n - 1 {
                let h = out[i].length;
                let (yi, yj) = (y(i), y(i + 1));
                let c = [
                    yi,
                    (yj - yi) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0,
                    m[i] / 2.0,
                    (m[i + 1] - m[i]) / (6.0 * h),
                ];
                if coord == 0 {
                    out[i].x = c;
                } else {
                    out[i].z = c;
                }
            }
        }
    }
    Ok(n - 1)
}

/// Thomas algorithm for the natural-spline second derivatives M (M_0 = M_n = 0) of
/// values `y(i)` at `n` knots, knot i to i + 1 a parameter length `h(i)` apart.
pub(crate) fn natural_second_derivatives(
    n: usize,
    h: impl Fn(usize) -> f64,
    y: impl Fn(usize) -> f64,
    m: &mut [f64],
    cp: &mut [f64],
    dp: &mut [f64],
) {
    m[0] = 0.0;
    m[n - 1] = 0.0;
    cp[0] = 0.0;
    dp[0] = 0.0;
    for i in 1..n - 1 {
        let (h0, h1) = (h(i - 1), h(i));
        let rhs = 6.0 * ((y(i + 1) - y(i)) / h1 - (y(i) - y(i - 1)) / h0);
        let diag = 2.0 * (h0 + h1) - h0 * cp[i - 1];
        cp[i] = h1 / diag;
        dp[i] = (rhs - h0 * dp[i - 1]) / diag;
    }
    for i in (1..n - 1).rev() {
        m[i] = dp[i] - cp[i] * m[i + 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives<P: Path>(p: &P, omegas: &[f64]) {
        let h = 1e-5;
        for &w in omegas {
            let (a, b, c) = (p.point(w - h), p.point(w), p.point(w + h));
            let fd = |f: fn(&PathPoint) -> f64| (f(&c) - f(&a)) / (2.0 * h);
            assert!((fd(|q| q.x) - b.dx).abs() < 1e-6, "dx at {w}");
            assert!((fd(|q| q.z) - b.dz).abs() < 1e-6, "dz at {w}");
            assert!((fd(|q| q.dx) - b.ddx).abs() < 1e-6, "ddx at {w}");
            assert!((fd(|q| q.dz) - b.ddz).abs() < 1e-6, "ddz at {w}");
        }
    }

    /// A circle of radius R, traversed so that the path turns nose-up (v_F grows).
    struct Circle(f64);
    impl Path for Circle {
        fn point(&self, w: f64) -> PathPoint {
            let r = self.0;
            let (s, c) = (libm::sin(w / r), libm::cos(w / r));
            PathPoint {
                x: r * s,
                z: r * c,
                dx: c,
                dz: -s,
                ddx: -s / r,
                ddz: -c / r,
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let ws = [-3.0, 0.0, 10.0, 60.0, 74.9, 75.0, 90.0, 149.0];
        check_derivatives(&TanhPath::paper(), &ws);
        check_derivatives(&SinePath::paper(), &ws);
        check_derivatives(
            &LinePath {
                x0: 1.0,
                z0: 2.0,
                gamma: 0.3,
            },
            &ws,
        );
        check_derivatives(&Circle(7.0), &ws);
    }

    #[test]
    fn circle_curvature_is_one_over_radius() {
        for r in [2.0, 7.0, 100.0] {
            for w in [0.0, 1.0, 5.0, 30.0] {
                let g = Circle(r).geometry(w);
                assert!((g.c_c - 1.0 / r).abs() < 1e-12, "R={r} ω={w}: {}", g.c_c);
                assert!((g.domega_ds - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn elevation_sign_convention() {
        // A climbing line (depth decreasing) has positive elevation equal to γ.
        let g = LinePath {
            x0: 0.0,
            z0: 10.0,
            gamma: 0.2,
        }
        .geometry(5.0);
        assert!((g.v_f - 0.2).abs() < 1e-15);
        // The tanh path dives (z increasing) around its centre: v_F < 0.
        let g = TanhPath::paper().geometry(75.0);
        assert!((g.v_f + libm::atan(10.0 * 0.25 / 15.0)).abs() < 1e-15);
        // Sine: at ω = 0 z′ = 0.1 > 0 (diving), curvature 0 (inflection).
        let g = SinePath::paper().geometry(0.0);
        assert!(g.v_f < 0.0 && g.c_c.abs() < 1e-15);
        // Deepest point (kω = π/2): z″ = −A k², the path turns from diving to climbing,
        // so v_F grows and c_c = +A k² = 0.01 1/m.
        let g = SinePath::paper().geometry(core::f64::consts::FRAC_PI_2 / 0.1);
        assert!((g.c_c - 0.01).abs() < 1e-12);
    }

    #[test]
    fn step_path_jumps_only_in_depth() {
        let p = StepPath::paper();
        assert_eq!(p.point(150.0).z, 50.0);
        assert_eq!(p.point(150.0 + 1e-9).z, 45.0);
        let g = p.geometry(200.0);
        assert_eq!((g.v_f, g.c_c, g.domega_ds), (0.0, 0.0, 1.0));
    }

    #[test]
    fn spline_interpolates_waypoints_with_continuous_curvature() {
        let pts = [
            (0.0, 10.0),
            (20.0, 12.0),
            (45.0, 9.0),
            (70.0, 11.0),
            (90.0, 10.0),
        ];
        let mut segs = [CubicSegment::default(); 4];
        let mut work = [0.0; 15];
        let n = fit_waypoints(&pts, true, &mut segs, &mut work).unwrap();
        let path = SplinePath::new(&segs[..n]).unwrap();
        for (i, s) in segs.iter().enumerate() {
            let p = path.point(s.omega0);
            assert!((p.x - pts[i].0).abs() < 1e-9 && (p.z - pts[i].1).abs() < 1e-9);
        }
        let end = path.point(path.length());
        assert!((end.x - 90.0).abs() < 1e-9 && (end.z - 10.0).abs() < 1e-9);
        // Curvature continuous across every interior knot; zero at the ends (natural).
        for s in &segs[1..] {
            let (a, b) = (
                path.geometry(s.omega0 - 1e-9),
                path.geometry(s.omega0 + 1e-9),
            );
            assert!((a.c_c - b.c_c).abs() < 1e-6);
        }
        assert!(path.geometry(0.0).c_c.abs() < 1e-12);
        check_derivatives(&path, &[3.0, 30.0, 60.0, 85.0]);
    }

    #[test]
    fn polyline_has_straight_legs_and_rejects_bad_points() {
        let pts = [(0.0, 0.0), (3.0, 4.0), (6.0, 4.0)];
        let mut segs = [CubicSegment::default(); 2];
        fit_waypoints(&pts, false, &mut segs, &mut []).unwrap();
        let path = SplinePath::new(&segs[..]).unwrap();
        let p = path.point(2.5);
        assert!((p.x - 1.5).abs() < 1e-12 && (p.z - 2.0).abs() < 1e-12);
        assert_eq!(path.geometry(2.5).c_c, 0.0);
        let bad = [(0.0, 0.0), (0.0, 0.0)];
        assert_eq!(
            fit_waypoints(&bad, false, &mut segs, &mut []),
            Err(WaypointError::Coincident(0, 1))
        );
        assert_eq!(
            fit_waypoints(&bad[..1], false, &mut segs, &mut []),
            Err(WaypointError::TooFew(1))
        );
    }
}
