//! Guidance in 3-D (SPEC §17): the one place where every 3-D controller computes its
//! errors, course errors, virtual-target speed and line-of-sight angles, in both planes.
//!
//! At sample k, with ṗ = R(Θ)ν the ground velocity (ν measured over ground, a DVL in
//! bottom lock) and v_p = Fᵀṗ = U(cos v_e cos χ_e, cos v_e sin χ_e, −sin v_e) the same in
//! the path frame ([`crate::frenet3`]):
//! - the course errors are the angles of v_p: χ_e = atan2(v_py, v_px) (horizontal) and
//!   v_e = atan2(−v_pz, √(v_px² + v_py²)) (vertical);
//! - the virtual target moves at ṡ = v_px + k2 x_e (Eq. 9: U cos v_e + k2 x_e in the
//!   vertical plane), ω̇ = ṡ dω/ds, and the path angles at π̇ = (dπ/ds) ṡ;
//! - the error rates (ẋ_e, ẏ_e, ż_e) are the exact ones of [`crate::frenet3`];
//! - vertical guidance as §4/§12: v_LOS = atan(z_e/Δ) (or ILOS/ALOS) with its analytic
//!   rate from ż_e; horizontal guidance mirrored, χ_LOS = −atan(y_e/Δ_h) (or ILOS/ALOS,
//!   MSS `ILOSpsi.m`, `ALOS3D.m`: −atan((y_e + κ y_i)/Δ_h), −atan(y_e/Δ_h) − β̂), with
//!   χ̇_LOS from ẏ_e.
//!
//! NOTE (SPEC §17 writes χ = ψ + β with β = atan2(v, u), and §4 v = θ − α): those are the
//! course and flight-path angles of the ground velocity when φ = θ = 0 and the path is
//! level. We take the angles of the ground velocity in the path frame itself (Fossen's
//! crab angles relative to the path), which are equal to them in the vertical plane
//! (v_e = θ − α − v_F on a path heading +x) and remove the steady offset the
//! approximations leave in 3-D: the propeller torque rolls the REMUS to φ ≈ −5.7°, and
//! with w ≈ −0.085 m/s that alone moves the true course by w sin φ/u ≈ 5.7 mrad from
//! ψ + atan2(v, u), a steady y_e of ≈ Δ_h · 5.7e-3 under plain LOS. What the laws do not
//! model in the angles' rates (α̇, β̇, the roll's share, ψ̇ − r) is left to their ESOs.

use crate::controller::Gains;
use crate::elementary::{atan2, hypot};
use crate::error::{positive, ParamError};
use crate::euler::EulerTrig;
use crate::frenet3::{Errors3, PathFrame};
use crate::guidance::GuidanceKind;
use crate::guidance::{Guidance, GuidanceParams, VirtualTarget};
use crate::key::keyed;
use crate::math::wrap_angle;
use crate::path3::{Path3, PathGeometry3};
use crate::state3d::Measurement3d;
use crate::KeyedValue;

/// Everything the 3-D guidance knows at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Guidance3dState {
    /// Virtual-target geometry at ω_k.
    pub geometry: PathGeometry3,
    /// The path frame of `geometry` the errors are measured in, kept for measuring
    /// another state against the same target.
    pub frame: PathFrame,
    /// The 3-D errors.
    pub errors: Errors3,
    /// (ẋ_e, ẏ_e, ż_e), m/s.
    pub error_rates: [f64; 3],
    /// Ground velocity in path axes v_p, m/s.
    pub v_path: [f64; 3],
    /// Ground speed U = |v_p|, m/s.
    pub speed: f64,
    /// Virtual-target speed ṡ, m/s.
    pub s_dot: f64,
    /// π̇_h along the path, rad/s.
    pub pi_h_dot: f64,
    /// π̇_v along the path, rad/s (§4's c_c ṡ).
    pub pi_v_dot: f64,
    /// Vertical course error v_e, rad.
    pub v_e: f64,
    /// Horizontal course error χ_e, rad.
    pub chi_e: f64,
    /// Vertical LOS angle v_LOS, rad.
    pub v_los: f64,
    /// Its analytic rate, rad/s.
    pub v_los_dot: f64,
    /// ṽ_e = v_e − v_LOS wrapped, rad.
    pub v_e_tilde: f64,
    /// Horizontal LOS angle χ_LOS, rad.
    pub chi_los: f64,
    /// Its analytic rate, rad/s.
    pub chi_los_dot: f64,
    /// χ̃_e = χ_e − χ_LOS wrapped, rad.
    pub chi_e_tilde: f64,
    /// Rates of the two laws' states (vertical, horizontal): ILOS m/s, ALOS rad/s.
    pub state_rates: [f64; 2],
}

/// Both planes' line-of-sight laws and the virtual target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance3d {
    /// Vertical plane: Δ = `controller.delta`; it holds the virtual target.
    vertical: Guidance,
    /// Horizontal plane: Δ_h = `controller.horizontal.delta` (its target is unused).
    horizontal: Guidance,
    /// The law's kind in both planes (for the state names).
    params: GuidanceParams,
}

impl Guidance3d {
    /// The guidance with the vertical `gains` (Δ, k2), horizontal look-ahead `delta_h`
    /// (m, under its key `controller.horizontal.delta`) and law `p` in both planes, the
    /// target at ω = `omega0`.
    pub fn new(
        gains: &Gains,
        delta_h: KeyedValue,
        p: &GuidanceParams,
        omega0: f64,
    ) -> Result<Self, ParamError> {
        positive(delta_h.key, delta_h.value)?;
        let target = VirtualTarget::new(keyed!("controller", gains.k2), omega0)?;
        Ok(Self {
            vertical: Guidance::new(keyed!("controller", gains.delta), p, target)?,
            horizontal: Guidance::new(delta_h, p, target)?,
            params: *p,
        })
    }

    /// ω of the virtual target.
    pub fn omega(&self) -> f64 {
        self.vertical.target.omega
    }

    /// The laws' states with their column names (vertical `z_int`/`alpha_hat`,
    /// horizontal `y_int`/`beta_hat`), when the law has one.
    pub fn states(&self) -> Option<[(&'static str, f64); 2]> {
        let vertical = self.params.signals().first()?.name;
        let h = match self.params.kind {
            GuidanceKind::Ilos => "y_int",
            _ => "beta_hat",
        };
        Some([
            (vertical, self.vertical.state()),
            (h, self.horizontal.state()),
        ])
    }

    /// SPEC §5 step 2 in 3-D for measurement `m` with attitude trigonometry `trig`.
    /// Inlined always (once a step): as a call it returned its state, the path frame
    /// included, through memory.
    #[inline(always)]
    pub fn evaluate<P: Path3>(
        &self,
        path: &P,
        m: &Measurement3d,
        trig: &EulerTrig,
    ) -> Guidance3dState {
        let geometry = path.geometry(self.omega());
        let frame = PathFrame::new(&geometry);
        let errors = frame.errors([m.x, m.y, m.z]);
        let v_path = frame.to_path(trig.to_earth([m.u, m.v, m.w]));
        let horizontal = hypot(v_path[0], v_path[1]);
        let speed = hypot(horizontal, v_path[2]);
        let (v_e, chi_e) = if speed > 0.0 {
            let chi = if horizontal > 0.0 {
                atan2(v_path[1], v_path[0])
            } else {
                0.0
            };
            (atan2(-v_path[2], horizontal), chi)
        } else {
            (0.0, 0.0)
        };
        let s_dot = v_path[0] + self.vertical.target.k2 * errors.x_e;
        let (pi_h_dot, pi_v_dot) = frame.angle_rates(s_dot);
        let error_rates = frame.error_rates(&errors, &v_path, s_dot);
        let v = self.vertical.line_of_sight(errors.z_e, error_rates[2]);
        let h = self.horizontal.line_of_sight(errors.y_e, error_rates[1]);
        let (chi_los, chi_los_dot) = (-h.angle, -h.rate);
        Guidance3dState {
            geometry,
            frame,
            errors,
            error_rates,
            v_path,
            speed,
            s_dot,
            pi_h_dot,
            pi_v_dot,
            v_e,
            chi_e,
            v_los: v.angle,
            v_los_dot: v.rate,
            v_e_tilde: wrap_angle(v_e - v.angle),
            chi_los,
            chi_los_dot,
            chi_e_tilde: wrap_angle(chi_e - chi_los),
            state_rates: [v.state_rate, h.state_rate],
        }
    }

    /// SPEC §5 step 5: ω and both laws' states by forward Euler with this sample's rates.
    #[inline]
    pub fn advance(&mut self, g: &Guidance3dState, sample_time: f64) {
        self.vertical
            .target
            .advance(g.s_dot, g.geometry.domega_ds, sample_time);
        self.vertical.advance_law(g.state_rates[0], sample_time);
        self.horizontal.advance_law(g.state_rates[1], sample_time);
    }

    /// What [`Guidance3d::advance`] changes: the vertical plane's ω and law state, the
    /// horizontal plane's ([`Guidance::snapshot`]).
    pub fn snapshot(&self) -> [(f64, f64); 2] {
        [self.vertical.snapshot(), self.horizontal.snapshot()]
    }

    /// Puts back a [`Guidance3d::snapshot`] (a retuned controller keeps its state).
    pub fn restore(&mut self, snapshot: [(f64, f64); 2]) {
        self.vertical.restore(snapshot[0]);
        self.horizontal.restore(snapshot[1]);
    }

    /// Back to the initial states, the target at ω = `omega0`.
    pub fn reset(&mut self, omega0: f64) {
        self.vertical.reset(omega0);
        self.horizontal.reset(omega0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::GuidanceKind;
    use crate::path::TanhPath;
    use crate::path3::{Helix, InVerticalPlane};

    /// Δ_h under `controller.horizontal.delta`, m.
    fn delta_h(value: f64) -> KeyedValue {
        KeyedValue::new("controller.horizontal.delta", value)
    }

    fn guidance(kind: GuidanceKind) -> Guidance3d {
        let p = GuidanceParams {
            kind,
            ..GuidanceParams::DEFAULT
        };
        Guidance3d::new(&Gains::table4(), delta_h(4.0), &p, 0.0).unwrap()
    }

    #[test]
    fn in_the_vertical_plane_it_is_section_4() {
        // A vehicle below and behind the tanh path's target, pitched and heaving: v_e,
        // ṡ, ż_e and v_LOS as §4 computes them (to round-off: the angles are taken from
        // the ground velocity rather than as θ − α).
        let g = guidance(GuidanceKind::Los);
        let m = Measurement3d {
            x: 2.0,
            z: 11.0,
            theta: 0.1,
            u: 1.5,
            w: 0.2,
            q: 0.01,
            ..Measurement3d::default()
        };
        let s = g.evaluate(
            &InVerticalPlane(TanhPath::paper()),
            &m,
            &EulerTrig::new(0.0, 0.1, 0.0),
        );
        let two = crate::guidance::Guidance::new(
            KeyedValue::new("controller.delta", Gains::table4().delta),
            &GuidanceParams::DEFAULT,
            VirtualTarget::new(KeyedValue::new("controller.k2", Gains::table4().k2), 0.0).unwrap(),
        )
        .unwrap();
        let s2 = two.evaluate(&TanhPath::paper(), &m.vertical());
        let close = |a: f64, b: f64| (a - b).abs() < 1e-14 * (1.0 + b.abs());
        assert!(
            close(s.v_e, s2.errors.v_e),
            "{} vs {}",
            s.v_e,
            s2.errors.v_e
        );
        assert!(close(s.s_dot, s2.s_dot) && close(s.speed, s2.speed));
        assert!(close(s.error_rates[2], s2.z_e_dot) && close(s.v_los_dot, s2.v_los_dot));
        assert!(close(s.pi_v_dot, s2.geometry.c_c * s2.s_dot));
        assert_eq!((s.errors.z_e, s.v_los), (s2.errors.z_e, s2.v_los));
        assert_eq!(
            (s.errors.y_e, s.chi_e, s.chi_los, s.pi_h_dot),
            (0.0, 0.0, 0.0, 0.0)
        );
    }

    #[test]
    fn horizontal_guidance_is_the_mirror_of_the_vertical() {
        // 2 m to starboard of a helix at its start, heading along it: χ_LOS = −atan(2/4)
        // turns back to port; its rate follows ẏ_e with the opposite sign.
        let g = guidance(GuidanceKind::Los);
        let m = Measurement3d {
            y: 2.0,
            z: 10.0,
            u: 1.5,
            ..Measurement3d::default()
        };
        let s = g.evaluate(&Helix::remus(), &m, &EulerTrig::new(0.0, 0.0, 0.0));
        assert!((s.errors.y_e - 2.0).abs() < 1e-15, "{}", s.errors.y_e);
        assert!((s.chi_los + libm::atan(s.errors.y_e / 4.0)).abs() < 1e-15);
        let want = -4.0 * s.error_rates[1] / (16.0 + s.errors.y_e * s.errors.y_e);
        assert!((s.chi_los_dot - want).abs() < 1e-15);
        // The helix turns to starboard under a vehicle heading +x: ẏ_e < 0 (the path
        // curves towards it) and π̇_h > 0.
        assert!(s.pi_h_dot > 0.0);
        // ILOS and ALOS: the state names of both planes.
        assert_eq!(
            guidance(GuidanceKind::Ilos).states().unwrap().map(|s| s.0),
            ["z_int", "y_int"]
        );
        assert_eq!(
            guidance(GuidanceKind::Alos).states().unwrap().map(|s| s.0),
            ["alpha_hat", "beta_hat"]
        );
        assert!(g.states().is_none());
        let e = Guidance3d::new(
            &Gains::table4(),
            delta_h(0.0),
            &GuidanceParams::DEFAULT,
            0.0,
        )
        .unwrap_err();
        assert_eq!(e.key, "controller.horizontal.delta");
    }
}
