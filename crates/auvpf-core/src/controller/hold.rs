//! Depth hold: the level line a supervised controller follows while the supervisor is
//! degraded (SPEC §16: "degraded (hold last safe depth and heading, speed reduced)").
//!
//! From the sample it is asked for, the frame follows, instead of its path, the level line
//! through the virtual target's current x_F at the held depth:
//!
//! x_F(ω) = x_F(ω₀) + (ω − ω₀),  z_F(ω) = z_hold,  x_F′ = 1, z_F′ = x_F″ = z_F″ = 0,
//!
//! so the along-track state carries on and only the cross-track reference changes; released,
//! the frame follows its path again from the virtual target's ω at that sample. The same
//! controller (its observers, its guidance law, its gains) does the holding: no second
//! law to tune. Heading has no meaning in the vertical plane.

use crate::path::{Path, PathGeometry, PathPoint};

/// The held level line: depth `depth` m from x_F = `x0` m at ω = `omega0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthHold {
    /// The held depth z_hold, m.
    pub depth: f64,
    /// x_F where the hold began, m.
    pub x0: f64,
    /// The virtual target's ω where the hold began.
    pub omega0: f64,
}

impl Path for DepthHold {
    #[inline]
    fn point(&self, omega: f64) -> PathPoint {
        PathPoint {
            x: self.x0 + (omega - self.omega0),
            z: self.depth,
            dx: 1.0,
            dz: 0.0,
            ddx: 0.0,
            ddz: 0.0,
        }
    }
}

/// What a frame follows at one sample: its path, or the hold while one is set.
pub(super) struct Followed<'a, P> {
    pub(super) path: &'a P,
    pub(super) hold: Option<DepthHold>,
}

impl<P: Path> Path for Followed<'_, P> {
    #[inline(always)]
    fn point(&self, omega: f64) -> PathPoint {
        match &self.hold {
            None => self.path.point(omega),
            Some(h) => h.point(omega),
        }
    }

    #[inline(always)]
    fn geometry(&self, omega: f64) -> PathGeometry {
        match &self.hold {
            None => self.path.geometry(omega),
            Some(h) => h.geometry(omega),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hold_is_a_level_line_through_its_start() {
        let h = DepthHold {
            depth: 12.5,
            x0: 40.0,
            omega0: 38.0,
        };
        let p = h.point(41.0);
        assert_eq!(
            (p.x, p.z, p.dx, p.dz, p.ddx, p.ddz),
            (43.0, 12.5, 1.0, 0.0, 0.0, 0.0)
        );
        let g = h.geometry(41.0);
        assert_eq!((g.v_f, g.domega_ds, g.c_c), (0.0, 1.0, 0.0));
    }
}
