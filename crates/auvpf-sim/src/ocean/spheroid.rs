//! Froude–Krylov loads of a linear deep-water wave on a fully submerged prolate
//! spheroid, in closed form (SPEC §11, "as MSS `spheroidRAO`", done exactly).
//!
//! ## Derivation
//! Earth axes x forward, y starboard, z down, origin at the mean free surface. One
//! component of amplitude a, frequency ω, wavenumber k = ω²/g (deep water), travelling
//! at heading β relative to +x (β = 0 following, π head seas), has the incident
//! dynamic pressure
//!
//!   p = ρ g a e^{−kz} cos(ωt − k(x cosβ + y sinβ) + ε) = Re[ P e^{iK·(r − r_c)} ],
//!   K = k(−cosβ, −sinβ, i),  P = ρ g a e^{i(ωt + ε)} e^{iK·r_c},
//!
//! (P is the complex pressure at the body centre r_c = (x, 0, z); |P| = ρ g a e^{−kz}).
//! K is complex with K·K = k²(cos²β + sin²β − 1) = 0 because p is harmonic.
//! The Froude–Krylov force and moment about the centre are the incident pressure
//! integrated over the hull, by Gauss's theorem volume integrals:
//!
//!   F = −∮ p n dS = −∫_V ∇p dV = Re[−iK P I₀],   M = −∫_V (r − r_c) × ∇p dV = Re[−iP I₁ × K],
//!
//! with I₀ = ∫_V e^{iK·(r−r_c)} dV and I₁ = ∫_V (r − r_c) e^{iK·(r−r_c)} dV = −i∇_K I₀.
//! For the spheroid of semi-axes a_s = L/2 (axis e_ξ) and b_s = D/2, map r − r_c = A u
//! onto the unit ball: I₀ = V·G(s), V = (4/3)π a_s b_s², G(s) = 3(sin s − s cos s)/s³ =
//! 3 j₁(s)/s, s² = (AK)·(AK) = (a_s² − b_s²)K_ξ² + b_s² K·K. (For real K this is the
//! Fourier transform of a ball; G(√(q·q)) is entire in q, so the identity holds for
//! complex K by analytic continuation.) On K·K = 0 this leaves
//!
//!   s = c K_ξ,  c = √(a_s² − b_s²) (the focal half-distance),  K_ξ = K·e_ξ,
//!
//! so the cross-section does not filter a harmonic field (the mean-value property) and
//! only the length does. Differentiating, I₁ = −iV(G′(s)/s)(c²K_ξ e_ξ + b_s²K), hence
//!
//!   F = Re[−iK V G(s) P],   M = Re[−V c G′(s) P (e_ξ × K)],   G′(s) = −3 j₂(s)/s.
//!
//! With the body axis e_ξ = (cosθ, 0, −sinθ) (θ nose-up), K_ξ = −k(cosβ cosθ + i sinθ)
//! and (e_ξ × K)_y = k(sinθ cosβ − i cosθ). At θ = 0 (s = −c k cosβ, real):
//!
//!   F_x = −V k cosβ G(s)·Im P,  F_z = V k G(s)·Re P,  M_y = −V c k G′(s)·Im P.
//!
//! **Checks.** Long waves (s → 0, G → 1): F_z = ρV·g k a e^{−kz}cos(·) = ρV × the
//! fluid's vertical acceleration (under a crest, downward), and M_y → −ρ g a e^{−kz}
//! V(c²/5)k² cosβ sin(·): strip theory's V a_s²/5 minus the b_s² the horizontal force
//! contributes. A sphere (c = 0) feels no moment, beam seas (cosβ = 0) neither surge
//! force nor moment. A test integrates −∇p over the volume numerically and matches the
//! closed form to 1e-9 for θ ≠ 0, short and long waves.
//!
//! **Assumptions.** Linear (first-order) incident wave, deep water, body fully
//! submerged (z > D/2), Froude–Krylov only: no diffraction or radiation. For a slender
//! hull in long waves the diffraction part is about the added mass times the fluid
//! acceleration, i.e. of the order of the Froude–Krylov load in heave and pitch and
//! ≈ 2 % of it in surge (Lamb's k₁ ≈ 0.02, k₂ ≈ 0.95 for L/D = 9.2), so the total
//! excitation is larger than modelled. MSS `spheroidRAO.m` uses ρ g π b² e^{−kz} (the
//! pressure times the cross-section) for heave: a net force that a submerged body in a
//! uniform pressure does not feel; in long waves it exceeds the integrated pressure
//! gradient ρ g V k e^{−kz} by 3/(4 k a_s) (4.3× for the paper's hull at T_p = 8 s).

use crate::elementary;
use crate::error::ScenarioError;
use serde::{Deserialize, Serialize};

/// `[vehicle.geometry]`: the hull as a prolate spheroid for the wave loads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HullGeometry {
    /// Overall length L, m (`vehicle.geometry.length`); the major axis.
    pub length: f64,
    /// Diameter D ≤ L, m (`vehicle.geometry.diameter`); the minor axes.
    pub diameter: f64,
}

impl Default for HullGeometry {
    fn default() -> Self {
        Self::paper()
    }
}

impl HullGeometry {
    /// The paper's vehicle (SPEC §2): L = 5.56 m; D = 0.604 m, the diameter of the
    /// spheroid of that length that displaces its mass, V = m/ρ = 1089.8/1025 m³
    /// (neutrally buoyant: B = 10690.9 N = m g). Lamb's added masses of that spheroid
    /// (k-factors as in Imlay 1961, MSS `imlay61.m`), 25.7 kg in surge and 1040.7 kg in
    /// heave, match Table 2's m11 − m = 26.2 kg and m22 − m = 1043.2 kg, so Table 2
    /// describes this spheroid.
    pub const fn paper() -> Self {
        Self {
            length: 5.56,
            diameter: 0.604,
        }
    }

    /// REMUS 100 (MSS `remus100.m`: L_auv = 1.6 m, D_auv = 0.19 m); its spheroid displaces
    /// 0.0302 m³, within 1.3 % of B/(ρg) = 308/(1025·9.81).
    pub const fn remus100() -> Self {
        Self {
            length: 1.6,
            diameter: 0.19,
        }
    }

    /// Checks 0 < D ≤ L, both finite; errors name `vehicle.geometry.*`.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for (key, v) in [
            ("vehicle.geometry.length", self.length),
            ("vehicle.geometry.diameter", self.diameter),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ScenarioError::invalid(
                    key,
                    format!("must be a finite number > 0 (got {v})"),
                ));
            }
        }
        if self.diameter > self.length {
            return Err(ScenarioError::invalid(
                "vehicle.geometry.diameter",
                format!(
                    "{} exceeds the length {}: the hull is modelled as a prolate spheroid",
                    self.diameter, self.length
                ),
            ));
        }
        Ok(())
    }

    /// Semi-axes (a_s, b_s) = (L/2, D/2), m.
    pub fn semi_axes(&self) -> (f64, f64) {
        (0.5 * self.length, 0.5 * self.diameter)
    }

    /// Displaced volume V = (4/3)π a_s b_s², m³.
    pub fn volume(&self) -> f64 {
        let (a, b) = self.semi_axes();
        4.0 / 3.0 * std::f64::consts::PI * a * b * b
    }

    /// Focal half-distance c = √(a_s² − b_s²), m.
    pub fn focal(&self) -> f64 {
        let (a, b) = self.semi_axes();
        ((a - b) * (a + b)).max(0.0).sqrt()
    }
}

/// Lamb's added masses of a prolate spheroid in unbounded fluid (Lamb, *Hydrodynamics*,
/// 6th ed., §373; the k-factors of Imlay 1961 and MSS `imlay61.m`), body axes: surge
/// A₁₁ = k₁ρV, heave (and sway) A₃₃ = k₂ρV, pitch (and yaw) A₅₅ = k′ρV(a_s² + b_s²)/5,
/// kg, kg, kg·m². A fore–aft symmetric hull has no heave–pitch coupling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AddedMass {
    /// A₁₁ = −X_u̇, kg.
    pub surge: f64,
    /// A₃₃ = −Z_ẇ, kg.
    pub heave: f64,
    /// A₅₅ = −M_q̇, kg·m².
    pub pitch: f64,
}

impl HullGeometry {
    /// Lamb's k-factors (k₁, k₂, k′) of this spheroid: with the eccentricity
    /// e = √(1 − b_s²/a_s²), S = (atanh e − e)/e³ (its series Σ e^{2n}/(2n+3) below
    /// e = 0.1), α₀ = 2(1 − e²)S, β₀ = 1 − (1 − e²)S (so α₀ + 2β₀ = 2), k₁ = α₀/(2 − α₀),
    /// k₂ = β₀/(2 − β₀), k′ = e⁴(β₀ − α₀)/((2 − e²)[2e² − (2 − e²)(β₀ − α₀)]).
    /// A sphere gives (½, ½, 0), an infinitely slender body (0, 1, 1).
    pub fn lamb_factors(&self) -> (f64, f64, f64) {
        let (a, b) = self.semi_axes();
        let e2 = ((a - b) * (a + b) / (a * a)).max(0.0);
        let e = e2.sqrt();
        if e == 0.0 {
            return (0.5, 0.5, 0.0);
        }
        let s = if e < 0.1 {
            (0..12)
                .rev()
                .fold(0.0, |acc, n| acc * e2 + 1.0 / f64::from(2 * n + 3))
        } else {
            (e.atanh() - e) / (e2 * e)
        };
        let alpha0 = 2.0 * (1.0 - e2) * s;
        let beta0 = 1.0 - (1.0 - e2) * s;
        let d = beta0 - alpha0;
        let k_rot = e2 * e2 * d / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * d));
        (alpha0 / (2.0 - alpha0), beta0 / (2.0 - beta0), k_rot)
    }

    /// Lamb's added masses of this spheroid in water of density ρ = 1025 kg/m³.
    pub fn added_mass(&self) -> AddedMass {
        let (k1, k2, k_rot) = self.lamb_factors();
        let (a, b) = self.semi_axes();
        let rho_v = super::seawater::SEA_WATER_DENSITY * self.volume();
        AddedMass {
            surge: k1 * rho_v,
            heave: k2 * rho_v,
            pitch: k_rot * rho_v * (a * a + b * b) / 5.0,
        }
    }
}

/// A complex number, for the closed forms at θ ≠ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct C(f64, f64);

impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn scale(self, k: f64) -> C {
        C(self.0 * k, self.1 * k)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs(self) -> f64 {
        elementary::hypot(self.0, self.1)
    }
    fn sin(self) -> C {
        C(
            elementary::sin(self.0) * elementary::cosh(self.1),
            elementary::cos(self.0) * elementary::sinh(self.1),
        )
    }
    fn cos(self) -> C {
        C(
            elementary::cos(self.0) * elementary::cosh(self.1),
            -elementary::sin(self.0) * elementary::sinh(self.1),
        )
    }
}

/// Below this |s| the shape factors are summed from their series (the closed forms
/// cancel: G′'s numerator is ≈ s⁵/15).
const SERIES_BELOW: f64 = 0.5;

/// (G(s), G′(s)) for complex s: G = 3(sin s − s cos s)/s³, G′ = −3[(3 − s²)sin s −
/// 3s cos s]/s⁴; series G = Σ_{m≥1} (−1)^{m+1} 6m s^{2m−2}/(2m+1)! below |s| = 0.5
/// (8 terms, relative error < 1e-15).
fn shape_factors_c(s: C) -> (C, C) {
    if s.abs() < SERIES_BELOW {
        // G = Σ c_m s^{2m−2}, G′ = Σ_{m≥2} c_m (2m−2) s^{2m−3}, c_m = (−1)^{m+1} 6m/(2m+1)!.
        let s2 = s.mul(s);
        let (mut g, mut dg) = (C(1.0, 0.0), C(0.0, 0.0));
        let mut odd = s; // s^{2m−3} for m = 2
        let mut fact = 6.0; // (2m+1)! for m = 1
        for m in 2..=9u32 {
            let mf = f64::from(m);
            fact *= (2.0 * mf) * (2.0 * mf + 1.0);
            let c = if m % 2 == 1 {
                6.0 * mf / fact
            } else {
                -6.0 * mf / fact
            };
            g = g.add(odd.mul(s).scale(c));
            dg = dg.add(odd.scale(c * (2.0 * mf - 2.0)));
            odd = odd.mul(s2);
        }
        return (g, dg);
    }
    let (sn, cs) = (s.sin(), s.cos());
    let s2 = s.mul(s);
    let s3 = s2.mul(s);
    let g = sn.add(s.mul(cs).scale(-1.0)).scale(3.0).div(s3);
    let num = C(3.0 - s2.0, -s2.1).mul(sn).add(s.mul(cs).scale(-3.0));
    let dg = num.scale(-3.0).div(s3.mul(s));
    (g, dg)
}

/// (G(s), G′(s)) for real s (the θ = 0 loads): G = 3(sin s − s cos s)/s³ = 3 j₁(s)/s,
/// G′ = −3 j₂(s)/s, from their series below |s| = 0.5.
pub fn shape_factors(s: f64) -> (f64, f64) {
    let (g, dg) = shape_factors_c(C(s, 0.0));
    (g.0, dg.0)
}

/// The Froude–Krylov loads (F_x N, F_z N, M_y N·m; earth axes x forward, z down, M_y
/// nose-up positive about the centre) of one wave component of wavenumber `k` (1/m) and
/// heading `beta` (rad) on `hull` pitched by `theta` (rad), for the complex incident
/// pressure at the centre `p` = (Re P, Im P), Pa (see the module doc). Exact for any θ;
/// the fast wave field uses its θ = 0 form.
pub fn froude_krylov(
    hull: &HullGeometry,
    k: f64,
    beta: f64,
    theta: f64,
    p: (f64, f64),
) -> (f64, f64, f64) {
    let (v, c) = (hull.volume(), hull.focal());
    let (sb, cb) = elementary::sin_cos(beta);
    let (st, ct) = elementary::sin_cos(theta);
    let s = C(-c * k * cb * ct, -c * k * st);
    let (g, dg) = shape_factors_c(s);
    let p = C(p.0, p.1);
    let vgp = g.mul(p).scale(v);
    // F = Re[−iK·VGP], K = k(−cosβ, −sinβ, i): −iK_x = i k cosβ, −iK_z = k.
    let fx = C(0.0, k * cb).mul(vgp).0;
    let fz = vgp.scale(k).0;
    let _ = sb; // the sway force Re[i k sinβ VGP] is outside the vertical plane
                // M_y = Re[−V c G′ P (e_ξ × K)_y], (e_ξ × K)_y = k(sinθ cosβ − i cosθ).
    let cross = C(k * st * cb, -k * ct);
    let my = dg.mul(p).mul(cross).scale(-v * c).0;
    (fx, fz, my)
}

/// The Froude–Krylov loads of one wave component on the **level** hull in six degrees of
/// freedom (the 6-DOF plant's, SPEC §14 extended): the hull's axis along +x of the
/// frame, the component travelling toward `beta` (rad, from +x toward +y) with
/// wavenumber `k` (1/m) and complex incident pressure `p` = (Re P, Im P) at the centre,
/// Pa. Returns (X, Y, Z N; K, M, N N·m about the centre), axes x along the hull, y
/// starboard, z down. From the module doc's F = Re[−iK V G(s) P] and
/// M = Re[−V c G′(s) P (e_ξ × K)] with e_ξ = e_x, s = −c k cosβ real, e_x × K =
/// (0, −ik, −k sinβ):
///
///   X = −V k cosβ G·Im P,  Y = −V k sinβ G·Im P,  Z = V k G·Re P,
///   K = 0,  M = −V c k G′·Im P,  N = V c k sinβ G′·Re P.
///
/// **Roll is exactly zero** for any body of revolution: the pressure acts along normals
/// that meet its axis. **Sway and yaw** are heave and pitch turned about the axis: in
/// long waves Y → ρV a_y (the water's lateral acceleration) and N → ρV(c²/5)∂a_y/∂x
/// (the bow pushed to starboard where the water there accelerates to starboard faster),
/// checked with the other four by volume quadrature in the tests. At β = 0 or π, X, Z
/// and M are [`froude_krylov`]'s at θ = 0.
pub fn froude_krylov_level(hull: &HullGeometry, k: f64, beta: f64, p: (f64, f64)) -> [f64; 6] {
    froude_krylov_level_at(hull, k, elementary::sin_cos(beta), p)
}

/// [`froude_krylov_level`] given (sin β, cos β) instead of β.
#[inline]
pub fn froude_krylov_level_at(
    hull: &HullGeometry,
    k: f64,
    (sb, cb): (f64, f64),
    p: (f64, f64),
) -> [f64; 6] {
    let (v, c) = (hull.volume(), hull.focal());
    let (g, dg) = shape_factors(-c * k * cb);
    let (vkg, vckdg) = (v * k * g, v * c * k * dg);
    [
        -vkg * cb * p.1,
        -vkg * sb * p.1,
        vkg * p.0,
        0.0,
        -vckdg * p.1,
        vckdg * sb * p.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss–Legendre nodes and weights on [−1, 1] (Golub–Welsch by Newton on P_n).
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 0.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for j in 2..=n {
                        let jf = j as f64;
                        let p2 = ((2.0 * jf - 1.0) * x * p1 - (jf - 1.0) * p0) / jf;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// −∫∇p dV and −∫(r − r_c) × ∇p dV by brute-force quadrature over the pitched
    /// spheroid (Gauss–Legendre in radius and polar cosine, trapezoid in azimuth on the
    /// unit ball), for p = Re[P e^{iK·(r − r_c)}]: independent of the closed form.
    fn quadrature(hull: &HullGeometry, k: f64, beta: f64, theta: f64, p: (f64, f64)) -> [f64; 6] {
        let (a, b) = hull.semi_axes();
        let (sb, cb) = beta.sin_cos();
        let (st, ct) = theta.sin_cos();
        let (ex, ey, ez) = ([ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct]);
        let kv = [C(-k * cb, 0.0), C(-k * sb, 0.0), C(0.0, k)];
        let p = C(p.0, p.1);
        let (gr, gt, nphi) = (gauss_legendre(24), gauss_legendre(32), 64);
        let mut out = [0.0; 6];
        for &(xr, wr) in &gr {
            let r = 0.5 * (xr + 1.0);
            for &(ctp, wt) in &gt {
                let stp = (1.0 - ctp * ctp).sqrt();
                for j in 0..nphi {
                    let phi = 2.0 * std::f64::consts::PI * j as f64 / nphi as f64;
                    let u = [r * stp * phi.cos(), r * stp * phi.sin(), r * ctp];
                    let d: [f64; 3] = std::array::from_fn(|i| {
                        a * u[0] * ex[i] + b * u[1] * ey[i] + b * u[2] * ez[i]
                    });
                    // e^{iK·d}
                    let arg = kv[0]
                        .scale(d[0])
                        .add(kv[1].scale(d[1]))
                        .add(kv[2].scale(d[2]));
                    let e = C((-arg.1).exp() * arg.0.cos(), (-arg.1).exp() * arg.0.sin());
                    let w = wr
                        * 0.5
                        * wt
                        * (2.0 * std::f64::consts::PI / nphi as f64)
                        * r
                        * r
                        * a
                        * b
                        * b;
                    // −∇p = Re[−iK P e]
                    let pe = p.mul(e);
                    let g: [f64; 3] = std::array::from_fn(|i| C(0.0, -1.0).mul(kv[i]).mul(pe).0);
                    // F += −∇p, M += d × (−∇p)
                    let m = [
                        d[1] * g[2] - d[2] * g[1],
                        d[2] * g[0] - d[0] * g[2],
                        d[0] * g[1] - d[1] * g[0],
                    ];
                    for i in 0..3 {
                        out[i] += w * g[i];
                        out[3 + i] += w * m[i];
                    }
                }
            }
        }
        out
    }

    /// The derivation, checked: closed form vs brute-force volume integration of the
    /// pressure gradient for long, medium and short waves (c k = 0.1 … 8), three
    /// headings and pitches 0, 0.3, −0.6 rad; agreement to 1e-9 of the load scale.
    #[test]
    fn closed_form_matches_volume_quadrature() {
        let hull = HullGeometry::paper();
        let c = hull.focal();
        let p = (3000.0, -1200.0);
        for ck in [0.1, 1.0, 3.0, 8.0] {
            let k = ck / c;
            for beta in [0.0, 1.0, std::f64::consts::PI] {
                for theta in [0.0, 0.3, -0.6] {
                    let exact = froude_krylov(&hull, k, beta, theta, p);
                    let q = quadrature(&hull, k, beta, theta, p);
                    let quad = (q[0], q[2], q[4]);
                    let scale = hull.volume() * k * 3231.0 * (1.0 + c);
                    let errs = [exact.0 - quad.0, exact.1 - quad.1, exact.2 - quad.2];
                    for e in errs {
                        assert!(
                            e.abs() < 1e-9 * scale,
                            "ck {ck} β {beta} θ {theta}: {exact:?} vs {quad:?}"
                        );
                    }
                }
            }
        }
    }

    /// The six-degree-of-freedom loads on the level hull, checked the same way: all six
    /// components against the brute-force volume integration for long, medium and short
    /// waves and headings from following through oblique and beam to head seas (the
    /// oblique ones give sway force and yaw moment), to 1e-9 of the load scale; roll is
    /// zero; and at β = 0 and π the surge, heave and pitch are [`froude_krylov`]'s.
    #[test]
    fn level_six_dof_loads_match_volume_quadrature() {
        let hull = HullGeometry::remus100();
        let c = hull.focal();
        let p = (3000.0, -1200.0);
        for ck in [0.1, 1.0, 3.0, 8.0] {
            let k = ck / c;
            let scale = hull.volume() * k * 3231.0 * (1.0 + c);
            for beta in [
                0.0,
                0.7,
                std::f64::consts::FRAC_PI_2,
                2.4,
                std::f64::consts::PI,
                -1.1,
            ] {
                let exact = froude_krylov_level(&hull, k, beta, p);
                let quad = quadrature(&hull, k, beta, 0.0, p);
                for i in 0..6 {
                    assert!(
                        (exact[i] - quad[i]).abs() < 1e-9 * scale,
                        "ck {ck} β {beta} load {i}: {exact:?} vs {quad:?}"
                    );
                }
                assert_eq!(exact[3], 0.0);
                if beta.sin().abs() > 0.5 {
                    assert!(exact[1].abs() > 1e-3 * scale, "sway is felt at β {beta}");
                }
            }
            for beta in [0.0, std::f64::consts::PI] {
                let (x, z, m) = froude_krylov(&hull, k, beta, 0.0, p);
                let six = froude_krylov_level(&hull, k, beta, p);
                for (a, b) in [(x, six[0]), (z, six[2]), (m, six[4])] {
                    assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
                }
            }
        }
        // Long waves: Y → ρV a_y and N → ρV (c²/5) ∂a_y/∂x, signs included. One
        // component of amplitude 1 m toward β = 0.6 at the surface, P = ρg(cos ε, sin ε):
        // a_y = ω² sinβ sin ε·… per the kinematics module (a_h = aω² sin φ, φ = −ε here).
        let (rho, g) = (
            super::super::seawater::SEA_WATER_DENSITY,
            super::super::seawater::GRAVITY,
        );
        let (k, beta, eps) = (1e-4, 0.6f64, 0.9f64);
        let omega2 = g * k;
        let p = (rho * g * eps.cos(), rho * g * eps.sin());
        let six = froude_krylov_level(&hull, k, beta, p);
        let a_y = omega2 * beta.sin() * (-eps).sin();
        let da_y_dx = k * beta.cos() * beta.sin() * omega2 * (-eps).cos();
        let v = hull.volume();
        assert!((six[1] / (rho * v * a_y) - 1.0).abs() < 1e-6, "{six:?}");
        assert!(
            (six[5] / (rho * v * c * c / 5.0 * da_y_dx) - 1.0).abs() < 1e-6,
            "{six:?}"
        );
    }

    #[test]
    fn shape_factor_series_and_closed_form_agree_where_they_meet() {
        for s in [0.499_999, 0.5, 0.500_001, -0.5] {
            let below = shape_factors_c(C(s * 0.999_999, 0.0));
            let at = shape_factors(s);
            assert!((below.0 .0 - at.0).abs() < 1e-6 && (below.1 .0 - at.1).abs() < 1e-6);
        }
        // Limits: G(0) = 1, G′(0) = 0, G ≈ 1 − s²/10, G′ ≈ −s/5.
        assert_eq!(shape_factors(0.0), (1.0, 0.0));
        let s: f64 = 1e-3;
        let (g, dg) = shape_factors(s);
        assert!((g - (1.0 - s * s / 10.0 + s.powi(4) / 280.0)).abs() < 1e-16);
        assert!((dg - (-s / 5.0 + s.powi(3) / 70.0)).abs() < 1e-18);
        // G′ is the derivative of G (central difference), on both sides of 0.5.
        for s in [0.2, 0.7, 3.0, 12.0] {
            let h = 1e-5;
            let d = (shape_factors(s + h).0 - shape_factors(s - h).0) / (2.0 * h);
            assert!((d - shape_factors(s).1).abs() < 1e-9, "s {s}");
        }
        // 3 j₁(s)/s vanishes at the first zero of j₁, s ≈ 4.4934.
        assert!(shape_factors(4.493_409_457_909_064).0.abs() < 1e-15);
    }

    #[test]
    fn physical_limits() {
        let hull = HullGeometry::paper();
        let (rho, g) = (
            super::super::seawater::SEA_WATER_DENSITY,
            super::super::seawater::GRAVITY,
        );
        // Long head-sea wave under a crest (P real, positive): downward force ρVgk|P|/ρg,
        // no surge force (Im P = 0).
        let k = 1e-4;
        let amp = rho * g * 1.0;
        let (fx, fz, _) = froude_krylov(&hull, k, std::f64::consts::PI, 0.0, (amp, 0.0));
        assert!(
            (fz / (rho * hull.volume() * g * k) - 1.0).abs() < 1e-6,
            "{fz}"
        );
        assert_eq!(fx, 0.0);
        // Quarter period later (P = −i|P|): surge force −V k cosβ·(−|P|) = V k cosβ |P|.
        let (fx, _, my) = froude_krylov(&hull, k, 0.0, 0.0, (0.0, -amp));
        assert!((fx / (hull.volume() * k * amp) - 1.0).abs() < 1e-6);
        // Moment: V(c²/5)k² cosβ |P| to leading order.
        let c2 = hull.focal().powi(2);
        assert!(
            (my / (hull.volume() * c2 / 5.0 * k * k * amp) - 1.0).abs() < 1e-6,
            "{my}"
        );
        // Beam seas: no surge force, no moment at θ = 0; a sphere: no moment ever.
        let (fx, _, my) = froude_krylov(&hull, 0.5, std::f64::consts::FRAC_PI_2, 0.0, (amp, amp));
        assert!(fx.abs() < 1e-9 * amp && my.abs() < 1e-9 * amp, "{fx} {my}");
        let sphere = HullGeometry {
            length: 1.0,
            diameter: 1.0,
        };
        let (_, _, my) = froude_krylov(&sphere, 2.0, 0.3, 0.4, (amp, -amp));
        assert_eq!(my, 0.0);
        // Short waves cancel along the hull: at c k cosβ = 4.4934 the vertical force vanishes.
        let k0 = 4.493_409_457_909_064 / hull.focal();
        let (_, fz, _) = froude_krylov(&hull, k0, 0.0, 0.0, (amp, 0.0));
        assert!(fz.abs() < 1e-12 * hull.volume() * k0 * amp);
    }

    /// Lamb's k-factors: α₀ and β₀ against their defining integrals (Lamb §114,
    /// α₀ = a b² ∫₀^∞ dλ/((a² + λ)^{3/2}(b² + λ)), β₀ = a b² ∫₀^∞ dλ/((a² + λ)^{1/2}(b² + λ)²),
    /// by quadrature after λ = t²/(1 − t)²), and k₁, k₂, k′ against his table (§373,
    /// a/b = 2.99, 3.99, 6.01, 9.97, printed to three decimals; our values are within
    /// 2.5e-3 of it); the sphere's (½, ½, 0) exactly; and the paper hull's added masses
    /// against the figures of the docs (25.7 kg, 1040.7 kg for 1089.8 kg displaced:
    /// Table 2's m11 − m, m22 − m to 2 %).
    #[test]
    fn lamb_factors_match_his_table() {
        for (ratio, k1, k2, kr) in [
            (2.99, 0.122, 0.803, 0.465),
            (3.99, 0.082, 0.860, 0.608),
            (6.01, 0.045, 0.918, 0.764),
            (9.97, 0.021, 0.960, 0.883),
        ] {
            let h = HullGeometry {
                length: 2.0 * ratio,
                diameter: 2.0,
            };
            let (a, b) = h.semi_axes();
            // λ = t²/(1 − t)² maps [0, 1) onto [0, ∞); dλ = 2t/(1 − t)³ dt; midpoint rule.
            let (n, mut alpha0, mut beta0) = (200_000, 0.0, 0.0);
            for i in 0..n {
                let t = (i as f64 + 0.5) / n as f64;
                let lambda = (t / (1.0 - t)).powi(2);
                let dl = 2.0 * t / (1.0 - t).powi(3) / n as f64;
                alpha0 += a * b * b * dl / ((a * a + lambda).powf(1.5) * (b * b + lambda));
                beta0 += a * b * b * dl / ((a * a + lambda).sqrt() * (b * b + lambda).powi(2));
            }
            let (c1, c2, c3) = h.lamb_factors();
            assert!(
                (c1 - alpha0 / (2.0 - alpha0)).abs() < 1e-6
                    && (c2 - beta0 / (2.0 - beta0)).abs() < 1e-6,
                "a/b {ratio}: ({c1}, {c2}) vs α₀ {alpha0}, β₀ {beta0}"
            );
            assert!(
                (c1 - k1).abs() < 2.5e-3 && (c2 - k2).abs() < 2.5e-3 && (c3 - kr).abs() < 2.5e-3,
                "a/b {ratio}: ({c1}, {c2}, {c3})"
            );
        }
        let sphere = HullGeometry {
            length: 1.0,
            diameter: 1.0,
        };
        assert_eq!(sphere.lamb_factors(), (0.5, 0.5, 0.0));
        // The series and the closed form meet at e = 0.1 (a/b = 1.00504).
        let near = |e: f64| HullGeometry {
            length: 2.0,
            diameter: 2.0 * (1.0 - e * e).sqrt(),
        };
        let (below, above) = (
            near(0.1 - 1e-9).lamb_factors(),
            near(0.1 + 1e-9).lamb_factors(),
        );
        assert!((below.0 - above.0).abs() < 1e-8 && (below.1 - above.1).abs() < 1e-8);
        assert!((below.2 - above.2).abs() < 1e-7, "{below:?} {above:?}");
        // The docs' figures are k₁, k₂ × the vehicle's 1089.8 kg (ρV is 0.1 % less).
        let hull = HullGeometry::paper();
        let (m, rho_v) = (hull.added_mass(), 1025.0 * hull.volume());
        let (surge, heave) = (m.surge / rho_v * 1089.8, m.heave / rho_v * 1089.8);
        assert!(
            (surge - 25.7).abs() < 0.1 && (heave - 1040.7).abs() < 0.1,
            "{surge} {heave}"
        );
    }

    #[test]
    fn geometry_presets_and_validation() {
        let p = HullGeometry::paper();
        let m = 1089.8;
        assert!((p.volume() * super::super::seawater::SEA_WATER_DENSITY / m - 1.0).abs() < 2e-3);
        let r = HullGeometry::remus100();
        assert!((r.volume() / (308.0 / (1025.0 * 9.81)) - 1.0).abs() < 0.013);
        p.validate().unwrap();
        r.validate().unwrap();
        let key = |g: HullGeometry| match g.validate().unwrap_err() {
            ScenarioError::Invalid { key, .. } => key,
            e => panic!("{e:?}"),
        };
        assert_eq!(
            key(HullGeometry { length: 0.0, ..p }),
            "vehicle.geometry.length"
        );
        assert_eq!(
            key(HullGeometry {
                length: f64::NAN,
                ..p
            }),
            "vehicle.geometry.length"
        );
        assert_eq!(
            key(HullGeometry {
                diameter: -1.0,
                ..p
            }),
            "vehicle.geometry.diameter"
        );
        assert_eq!(
            key(HullGeometry { diameter: 6.0, ..p }),
            "vehicle.geometry.diameter"
        );
        let t: HullGeometry = toml::from_str("length = 1.6").unwrap();
        assert_eq!(t.diameter, 0.604);
    }
}
