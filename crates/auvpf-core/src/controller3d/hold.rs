//! Depth and heading hold: the level straight line a supervised 3-D controller follows
//! while the supervisor is degraded (SPEC §16: "degraded (hold last safe depth and
//! heading, speed reduced)"), the 3-D counterpart of [`crate::controller::hold::DepthHold`].
//!
//! From the sample it is asked for, the frame follows, instead of its path, the level
//! line through the virtual target's current (x_F, y_F) at the held depth z_hold (m),
//! along the held heading ψ_hold (rad):
//!
//! p_F(ω) = (x₀ + (ω − ω₀) cos ψ_hold, y₀ + (ω − ω₀) sin ψ_hold, z_hold),
//! p_F′ = (cos ψ_hold, sin ψ_hold, 0), p_F″ = 0,
//!
//! so π_h = ψ_hold, π_v = 0, dω/ds = 1 and both path-angle rates are 0 (SPEC §17's
//! geometry): the along-track state carries on, only the cross-track references change.
//! Released, the frame follows its path again from the virtual target's ω at that sample.
//! The same law (its observers, its guidance, its gains) does the holding.

use crate::elementary::sin_cos;
use crate::path3::{Path3, PathGeometry3, PathPoint3};

/// The held level line: depth `depth` m along heading `heading` rad from (`x0`, `y0`) m
/// at ω = `omega0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthHeadingHold {
    /// The held depth z_hold, m.
    pub depth: f64,
    /// The held heading ψ_hold, rad.
    pub heading: f64,
    /// x_F where the hold began, m.
    pub x0: f64,
    /// y_F where the hold began, m.
    pub y0: f64,
    /// The virtual target's ω where the hold began.
    pub omega0: f64,
}

impl DepthHeadingHold {
    /// The hold of depth `depth` m and heading `heading` rad beginning at the virtual
    /// target ω = `omega0` of `path`.
    pub fn begin<P: Path3>(path: &P, omega0: f64, depth: f64, heading: f64) -> Self {
        let p = path.point(omega0).p;
        Self {
            depth,
            heading,
            x0: p[0],
            y0: p[1],
            omega0,
        }
    }
}

impl Path3 for DepthHeadingHold {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint3 {
        let (s, c) = sin_cos(self.heading);
        let d = omega - self.omega0;
        PathPoint3 {
            p: [self.x0 + d * c, self.y0 + d * s, self.depth],
            d: [c, s, 0.0],
            dd: [0.0; 3],
        }
    }
}

/// What a 3-D frame follows at one sample: its path, or the hold while one is set.
pub(super) struct Followed3d<'a, P> {
    pub(super) path: &'a P,
    pub(super) hold: Option<DepthHeadingHold>,
}

impl<P: Path3> Path3 for Followed3d<'_, P> {
    #[inline(always)]
    fn point(&self, omega: f64) -> PathPoint3 {
        match &self.hold {
            None => self.path.point(omega),
            Some(h) => h.point(omega),
        }
    }

    #[inline(always)]
    fn geometry(&self, omega: f64) -> PathGeometry3 {
        match &self.hold {
            None => self.path.geometry(omega),
            Some(h) => h.geometry(omega),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path3::Helix;

    #[test]
    fn the_hold_is_a_level_line_along_the_heading_through_its_start() {
        let h = DepthHeadingHold {
            depth: 12.5,
            heading: core::f64::consts::FRAC_PI_6,
            x0: 40.0,
            y0: -3.0,
            omega0: 38.0,
        };
        let p = h.point(40.0);
        let (s, c) = (0.5, 3f64.sqrt() / 2.0);
        assert!((p.p[0] - (40.0 + 2.0 * c)).abs() < 1e-12);
        assert!((p.p[1] - (-3.0 + 2.0 * s)).abs() < 1e-12);
        assert_eq!(p.p[2], 12.5);
        let g = h.geometry(40.0);
        assert!((g.pi_h - core::f64::consts::FRAC_PI_6).abs() < 1e-12);
        assert_eq!((g.pi_v, g.dpi_h_ds, g.dpi_v_ds), (0.0, 0.0, 0.0));
        assert!((g.domega_ds - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_hold_begins_at_the_virtual_target_of_its_path() {
        let helix = Helix::remus();
        let h = DepthHeadingHold::begin(&helix, 7.0, 11.0, 0.3);
        let at = helix.point(7.0).p;
        assert_eq!((h.x0, h.y0, h.omega0), (at[0], at[1], 7.0));
        assert_eq!(h.point(7.0).p, [at[0], at[1], 11.0]);
    }
}
