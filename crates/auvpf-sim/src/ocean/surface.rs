//! The free surface (SPEC §14, `ocean.surface`): z = 0 is the mean sea surface, and a hull
//! that breaks it either stops the run (`"stop"`, the default: status `"surfaced"`) or
//! floats (`"float"`: its buoyancy falls with the emerged volume).
//!
//! ## Geometry: the spheroid cut by the plane z = 0, in closed form
//! Body coordinates (ξ forward, ζ down) of the hull's spheroid (semi-axes a_s = L/2 along
//! ξ, b_s = D/2) map onto the unit ball by ξ = a_s u₁, ζ = b_s u₃. A body point lies at
//! depth z = z_c − ξ sinθ + ζ cosθ (SPEC §2's kinematics) = z_c + R n̂·u with
//! R = √(a_s² sin²θ + b_s² cos²θ) and n̂ = (−a_s sinθ, 0, b_s cosθ)/R. So R is the height of
//! the hull's top above its centre, the hull breaks the surface when z_c < R (z_c < D/2
//! level, SPEC's criterion), and the emerged part is the cap n̂·u < −h of the unit ball,
//! h = z_c/R:
//!
//! - emerged fraction f(h) = (1 − h)²(2 + h)/4 for −1 ≤ h ≤ 1 (0 below the surface, 1
//!   wholly above it);
//! - the cap's centroid lies at s̄ = 3(1 + h)²/(4(2 + h)) along −n̂, i.e. in body
//!   coordinates (ξ_e, ζ_e) = s̄·(a_s² sinθ, −b_s² cosθ)/R.
//!
//! **Floating.** Removing the emerged part's buoyancy B·f is adding a downward earth force
//! B·f at its centroid: in body axes X = −B f sinθ, Z = B f cosθ and the moment
//! M = ζ_e X − ξ_e Z (nose-up positive). A buoyant vehicle therefore rises until the lost
//! buoyancy equals its reserve (REMUS 100: 9 N of 308 N, 2.9 % emerged) and floats there,
//! its pitch restored by the shift of its centre of buoyancy. The wave loads, the
//! hydrodynamics and the orbital motion stay those of the submerged hull at depth
//! max(z, 0) (a first-order model near the surface), and the surface is the mean one.

use crate::named::{self, Named};

/// `ocean.surface`: what happens when the hull breaks the mean sea surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SurfaceMode {
    /// The run stops with status `"surfaced"`, its time and state (the default).
    #[default]
    Stop,
    /// The hull's buoyancy falls with its emerged volume: a buoyant vehicle floats.
    Float,
    /// No free surface: the sea extends above z = 0 (Parts I–II's idealisation).
    None,
}

impl Named for SurfaceMode {
    const WHAT: &'static str = "surface mode";
    const ALL: &'static [Self] = &[SurfaceMode::Stop, SurfaceMode::Float, SurfaceMode::None];

    fn name(&self) -> &'static str {
        match self {
            SurfaceMode::Stop => "stop",
            SurfaceMode::Float => "float",
            SurfaceMode::None => "none",
        }
    }
}

named::serde_by_name!(SurfaceMode);

/// The emerged part of a hull.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Emergence {
    /// Emerged fraction of the displaced volume, 0 … 1.
    pub fraction: f64,
    /// Its centroid in body coordinates (ξ forward, ζ down), m.
    pub centroid: (f64, f64),
}

impl Emergence {
    /// The lost buoyancy as body-axis loads (X N, Z N, M N·m, nose-up) on a hull whose
    /// full buoyancy is `buoyancy` N, pitched with (sin θ, cos θ).
    #[inline]
    pub fn lost_buoyancy(&self, buoyancy: f64, (sin, cos): (f64, f64)) -> (f64, f64, f64) {
        let f = buoyancy * self.fraction;
        let (x, z) = (-f * sin, f * cos);
        let (xi, zeta) = self.centroid;
        (x, z, zeta * x - xi * z)
    }
}

/// The height R of the top of the spheroid of semi-axes (`a`, `b`) m above its centre
/// when pitched with (sin θ, cos θ), m.
#[inline]
pub fn top_height((a, b): (f64, f64), (sin, cos): (f64, f64)) -> f64 {
    (a * a * sin * sin + b * b * cos * cos).sqrt()
}

/// Whether the hull of semi-axes (`a`, `b`) m centred at depth `z` m breaks the mean
/// surface: some of it lies above z = 0.
#[inline]
pub fn breaks_surface(semi_axes: (f64, f64), z: f64, sin_cos_theta: (f64, f64)) -> bool {
    z < top_height(semi_axes, sin_cos_theta)
}

/// The part of the hull of semi-axes (`a`, `b`) m centred at depth `z` m that lies above
/// z = 0 (see the module doc).
#[inline]
pub fn emergence((a, b): (f64, f64), z: f64, (sin, cos): (f64, f64)) -> Emergence {
    let r = top_height((a, b), (sin, cos));
    let h = z / r;
    if h >= 1.0 {
        return Emergence::default();
    }
    if h <= -1.0 {
        return Emergence {
            fraction: 1.0,
            centroid: (0.0, 0.0),
        };
    }
    let fraction = (1.0 - h) * (1.0 - h) * (2.0 + h) / 4.0;
    let bar = 3.0 * (1.0 + h) * (1.0 + h) / (4.0 * (2.0 + h));
    Emergence {
        fraction,
        centroid: (bar * a * a * sin / r, -bar * b * b * cos / r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The emerged fraction and centroid against an independent integration over the
    /// pitched spheroid: 20 000 slices of constant ζ (midpoint rule), each an ellipse in
    /// (ξ, η) cut by the surface at one ξ, integrated exactly across it (∫√(1 − x²) and
    /// ∫x√(1 − x²) from the cut), for several depths and pitches: fractions to 1e-6,
    /// centroids to 1 µm.
    #[test]
    fn emerged_volume_matches_brute_force() {
        let (a, b) = (0.8, 0.095);
        let n = 20_000;
        let area = |x: f64| 0.5 * (x * (1.0 - x * x).sqrt() + x.asin());
        let moment = |x: f64| -(1.0 - x * x).powf(1.5) / 3.0;
        for (z, theta) in [
            (0.05, 1e-3),
            (-0.05, 0.1),
            (0.2, 0.3),
            (-0.3, -0.5),
            (0.01, -1.2),
        ] {
            let (s, c) = f64::sin_cos(theta);
            let (mut whole, mut above, mut sx, mut sz) = (0.0, 0.0, 0.0, 0.0);
            for l in 0..n {
                let zeta = b * (2.0 * (l as f64 + 0.5) / n as f64 - 1.0);
                let half = (1.0 - (zeta / b).powi(2)).sqrt();
                whole += half * half * std::f64::consts::FRAC_PI_2;
                // Emerged where ξ s > z + ζ c: x = ξ/(a·half) beyond the cut.
                let cut = ((z + zeta * c) / (s * a * half)).clamp(-1.0, 1.0);
                let (w, m) = if s > 0.0 {
                    (area(1.0) - area(cut), moment(1.0) - moment(cut))
                } else {
                    (area(cut) - area(-1.0), moment(cut) - moment(-1.0))
                };
                above += half * half * w;
                sx += a * half.powi(3) * m;
                sz += zeta * half * half * w;
            }
            let e = emergence((a, b), z, (s, c));
            let f = above / whole;
            assert!(
                (e.fraction - f).abs() < 1e-6,
                "z {z} θ {theta}: {} vs {f}",
                e.fraction
            );
            if f > 0.01 {
                let (cx, cz) = (sx / above, sz / above);
                assert!(
                    (e.centroid.0 - cx).abs() < 1e-6 && (e.centroid.1 - cz).abs() < 1e-6,
                    "z {z} θ {theta}: {:?} vs ({cx}, {cz})",
                    e.centroid
                );
            }
        }
        // Level: half emerged at z = 0, none at z ≥ D/2, all at z ≤ −D/2.
        assert_eq!(emergence((a, b), 0.0, (0.0, 1.0)).fraction, 0.5);
        assert_eq!(emergence((a, b), b, (0.0, 1.0)).fraction, 0.0);
        assert_eq!(emergence((a, b), -b, (0.0, 1.0)).fraction, 1.0);
        assert!(breaks_surface((a, b), b - 1e-12, (0.0, 1.0)));
        assert!(!breaks_surface((a, b), b, (0.0, 1.0)));
    }

    /// The lost buoyancy of a nose-up hull with its bow above water pushes the bow down.
    #[test]
    fn lost_buoyancy_at_the_bow_pitches_the_nose_down() {
        let trig = 0.3f64.sin_cos();
        let e = emergence((0.8, 0.095), 0.1, trig);
        assert!(e.fraction > 0.0 && e.centroid.0 > 0.0);
        let (x, z, m) = e.lost_buoyancy(308.0, trig);
        assert!(z > 0.0 && x < 0.0 && m < 0.0, "{x} {z} {m}");
        // Its earth-frame force is B·f straight down.
        let (fx, fz) = (x * trig.1 + z * trig.0, -x * trig.0 + z * trig.1);
        assert!(fx.abs() < 1e-12 && (fz - 308.0 * e.fraction).abs() < 1e-12);
    }
}
