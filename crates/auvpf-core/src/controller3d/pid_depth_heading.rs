//! `pid-depth-heading` (SPEC §17): the classical 3-D baseline AUV engineers know, a
//! successive-loop depth autopilot and a sliding-mode heading autopilot, each on its own
//! fin, steering along the path by line of sight.
//!
//! **Depth** (stern plane): §13's `pid-depth`, MSS `VESSELS/SIMremus100.m` @ `34d8c71`
//! (see [`crate::controller::PidDepth`]), tracking the virtual target's depth z_F(ω_k):
//! MSS's 50-s reference filter (optional), θ_d = K_pz[(z − z_d) + I_z/T_z], the pitch PID
//! δ_s = sat(K_pθ wrap(θ − θ_d) + K_dθ q + K_iθ I_θ), no anti-windup; and §13's surge PI.
//!
//! **Heading** (rudder): PythonVehicleSimulator `vehicles/remus100.py`
//! `depthHeadingAutopilot` @ `7e1db8e` (2025-01-15) with `lib/control.py` `integralSMC`
//! and `lib/guidance.py` `refModel3` @ `c717e07` (2025-05-13), Fossen 2021 Eq. 16.479;
//! transcribed in equations, with its published gains:
//! - heading command from LOS as MSS `SIMremus100.m` (ALOS mode, `GNC/ALOS3D.m`):
//!   ψ_ref = π_h + χ_LOS, i.e. π_h − atan(y_e/Δ_h) (− β̂ with ALOS);
//! - a 3rd-order reference model ψ_d, r_d, a_d: j = ω³ wrap(ψ_ref − ψ_d) − (2ζ+1)ω² r_d
//!   − (2ζ+1)ω a_d, forward Euler, |r_d| ≤ r_max (ω = 0.1 rad/s, ζ = 1, r_max = 5°/s);
//! - integral SMC on the Nomoto model T ṙ + r = K δ (K = 0.25 1/s, T = 1 s):
//!   e_ψ = wrap(ψ − ψ_d), e_r = r − r_d, σ = e_r + 2λe_ψ + λ² I_ψ,
//!   r_r = r_d − 2λ e_ψ − λ² I_ψ, ṙ_r = a_d − 2λ e_r − λ² e_ψ,
//!   δ = (T ṙ_r + r_r − K_d σ − K_σ sat(σ/φ_b))/K (sat: sign(σ) outside the boundary
//!   layer), λ = 0.1, φ_b = 0.1, K_d = 0.5, K_σ = 0.05; I_ψ += T e_ψ after the step;
//! - the rudder sign of SPEC §17: PythonVehicleSimulator's δ_r > 0 turns the nose to
//!   starboard, ours to port, so δ_r = −δ.
//!
//! NOTE: `refModel3` takes r − x_d as it is; a heading reference must wrap it, or the
//! model would run a full turn backwards each time π_h crosses ±π (every turn of a
//! helix): we use wrap(ψ_ref − ψ_d). With `reference_filter = false` the reference is
//! the LOS heading itself, ψ_d = ψ_ref, r_d = π̇_h + χ̇_LOS, a_d = 0.
//!
//! The fin angles are turned into the forces the frame's allocation expects
//! (F_q = M_uuδs max(u, 0.5)² δ_s, F_r = N_uuδr max(u, 0.5)² δ_r), which it maps straight
//! back: the published fin-angle gains act unchanged.

use super::common::CommonParams3d;
use super::frame::{Demand3d, Law3d, Nominal3d, PathFollower3d, Sample3d};
use crate::controller::PidGains;
use crate::error::{finite, non_negative, positive, ParamError};
use crate::key::checks;
use crate::math::{sign, wrap_angle};
use crate::path3::Path3;
use crate::state3d::Command3d;

crate::signals! {
    /// What `pid-depth-heading` reports about a sample, beyond the frame's signals.
    pub struct PidDepthHeadingSignals {
        /// Filtered depth reference z_d.
        z_d: "m",
        /// Desired pitch θ_d from the depth PI.
        theta_d: "rad",
        /// Heading command from LOS ψ_ref.
        psi_ref: "rad",
        /// Reference-model heading ψ_d.
        psi_d: "rad",
        /// Reference-model yaw rate r_d.
        r_d: "rad/s",
        /// Sliding surface σ.
        sigma: "rad/s",
    }
}

/// The heading autopilot's gains: the `controller.heading.*` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HeadingSmcGains {
    /// Whether the heading command goes through the 3rd-order reference model (true, as
    /// published) or is used as it is.
    pub reference_filter: bool,
    /// Reference-model natural frequency ω, rad/s.
    pub omega_ref: f64,
    /// Reference-model damping ratio ζ.
    pub zeta_ref: f64,
    /// Reference-model yaw-rate limit r_max, rad/s.
    pub r_max: f64,
    /// Sliding-surface bandwidth λ, 1/s.
    pub lambda: f64,
    /// Boundary-layer thickness φ_b, rad/s.
    pub phi_b: f64,
    /// Linear (PID-like) gain K_d on σ, dimensionless.
    pub k_d: f64,
    /// Switching gain K_σ, rad/s.
    pub k_sigma: f64,
    /// Nomoto gain K, 1/s (yaw rate per radian of rudder, in PythonVehicleSimulator's
    /// rudder sign).
    pub k_nomoto: f64,
    /// Nomoto time constant T, s.
    pub t_nomoto: f64,
}

impl HeadingSmcGains {
    /// PythonVehicleSimulator `remus100.py` @ `7e1db8e`: ω = 0.1 rad/s, ζ = 1,
    /// r_max = 5°/s, λ = 0.1, φ_b = 0.1, K_d = 0.5, K_σ = 0.05, K = 5/20, T = 1 s.
    pub const PVS_REMUS100: Self = Self {
        reference_filter: true,
        omega_ref: 0.1,
        zeta_ref: 1.0,
        r_max: 5.0 * core::f64::consts::PI / 180.0,
        lambda: 0.1,
        phi_b: 0.1,
        k_d: 0.5,
        k_sigma: 0.05,
        k_nomoto: 5.0 / 20.0,
        t_nomoto: 1.0,
    };

    /// Checks every gain; errors name the `controller.heading.*` key.
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("controller.heading", self => {
            non_negative(omega_ref),
            non_negative(zeta_ref),
            positive(r_max),
            finite(lambda),
            positive(phi_b),
            finite(k_d),
            finite(k_sigma),
            positive(k_nomoto),
            finite(t_nomoto),
        });
        Ok(())
    }
}

// The reference model's switch is fixed (as `pid.reference_filter`); the rest tunable.
crate::param::keyed_group!(HeadingSmcGains {
    fixed reference_filter: "1",
    tunable omega_ref: "rad/s",
    tunable zeta_ref: "1",
    tunable r_max: "rad/s",
    tunable lambda: "1/s",
    tunable phi_b: "rad/s",
    tunable k_d: "1",
    tunable k_sigma: "rad/s",
    tunable k_nomoto: "1/s",
    tunable t_nomoto: "s",
});

impl Default for HeadingSmcGains {
    fn default() -> Self {
        Self::PVS_REMUS100
    }
}

/// All parameters of `pid-depth-heading`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidDepthHeadingParams {
    /// Shared parameters (m11 for the surge PI, u_d, Δ_h, T, allocation).
    pub common: CommonParams3d,
    /// The depth autopilot and surge PI (§13, `controller.pid.*`).
    pub pid: PidGains,
    /// The heading autopilot (`controller.heading.*`).
    pub heading: HeadingSmcGains,
}

impl PidDepthHeadingParams {
    /// The REMUS 100 with the published gains.
    pub fn remus100() -> Self {
        Self {
            common: CommonParams3d::remus100(),
            pid: PidGains::MSS_REMUS100,
            heading: HeadingSmcGains::PVS_REMUS100,
        }
    }
}

/// The state of the two autopilots.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidDepthHeadingLaw {
    initialised: bool,
    /// Filtered depth reference z_d, m.
    z_d: f64,
    /// ∫(z − z_d) dt, m·s.
    i_z: f64,
    /// ∫wrap(θ − θ_d) dt, rad·s.
    i_theta: f64,
    /// ∫(u_d − u) dt, m.
    i_u: f64,
    /// Reference model ψ_d (rad), r_d (rad/s), a_d (rad/s²).
    psi_d: f64,
    r_d: f64,
    a_d: f64,
    /// ∫wrap(ψ − ψ_d) dt, rad·s.
    i_psi: f64,
    /// This sample's errors e_z, e_θ, e_u, e_ψ for the integrators, and the references
    /// z_ref, ψ_ref for the filters.
    errors: [f64; 4],
    z_ref: f64,
    psi_ref: f64,
}

/// `pid-depth-heading` over any 3-D path `P`.
pub type PidDepthHeading<P> = PathFollower3d<PidDepthHeadingLaw, P>;

impl Law3d for PidDepthHeadingLaw {
    type Params = PidDepthHeadingParams;
    type Signals = PidDepthHeadingSignals;
    const NAME: &'static str = "pid-depth-heading";

    fn common(params: &PidDepthHeadingParams) -> &CommonParams3d {
        &params.common
    }

    fn new(params: &PidDepthHeadingParams) -> Result<Self, ParamError> {
        params.pid.validate()?;
        params.heading.validate()?;
        Ok(Self::default())
    }

    #[inline]
    fn command<P: Path3>(
        &mut self,
        params: &PidDepthHeadingParams,
        _: &Nominal3d,
        s: &Sample3d,
        _: &P,
    ) -> Demand3d<PidDepthHeadingSignals> {
        let (c, p, h) = (&params.common, &params.pid, &params.heading);
        let (m, g) = (&s.m, &s.g);
        self.z_ref = g.geometry.p_f[2];
        self.psi_ref = wrap_angle(g.geometry.pi_h + g.chi_los);
        if !self.initialised {
            self.z_d = if p.reference_filter { m.z } else { self.z_ref };
            (self.psi_d, self.r_d, self.a_d) = (m.psi, 0.0, 0.0);
            self.initialised = true;
        }
        if !h.reference_filter {
            (self.psi_d, self.r_d, self.a_d) = (self.psi_ref, g.pi_h_dot + g.chi_los_dot, 0.0);
        }
        // Depth: outer PI → θ_d, inner PID → stern plane (SPEC's sign).
        let e_z = m.z - self.z_d;
        let theta_d = p.k_pz * (e_z + self.i_z / p.t_z);
        let e_theta = wrap_angle(m.theta - theta_d);
        let stern = (p.k_ptheta * e_theta + p.k_dtheta * m.q + p.k_itheta * self.i_theta)
            .clamp(-p.delta_max, p.delta_max);
        // Heading: integral SMC on the Nomoto model.
        let (lambda, t) = (h.lambda, h.t_nomoto);
        let e_psi = wrap_angle(m.psi - self.psi_d);
        let e_r = m.r - self.r_d;
        let r_r_dot = self.a_d - 2.0 * lambda * e_r - lambda * lambda * e_psi;
        let r_r = self.r_d - 2.0 * lambda * e_psi - lambda * lambda * self.i_psi;
        let sigma = e_r + 2.0 * lambda * e_psi + lambda * lambda * self.i_psi;
        let switch = if (sigma / h.phi_b).abs() > 1.0 {
            sign(sigma)
        } else {
            sigma / h.phi_b
        };
        let rudder_pvs = (t * r_r_dot + r_r - h.k_d * sigma - h.k_sigma * switch) / h.k_nomoto;
        let e_u = c.gains.u_d - m.u;
        self.errors = [e_z, e_theta, e_u, e_psi];
        Demand3d {
            f_u: c.vehicle.m11 * (p.k_pu * e_u + p.k_iu * self.i_u),
            f_q: c.allocation.stern.fin_effectiveness(m.u) * stern,
            f_r: c.allocation.rudder_effectiveness(m.u) * -rudder_pvs,
            fins: None,
            signals: PidDepthHeadingSignals {
                z_d: self.z_d,
                theta_d,
                psi_ref: self.psi_ref,
                psi_d: self.psi_d,
                r_d: self.r_d,
                sigma,
            },
        }
    }

    #[inline]
    fn advance(
        &mut self,
        params: &PidDepthHeadingParams,
        _: &Nominal3d,
        s: &Sample3d,
        d: &Demand3d<PidDepthHeadingSignals>,
        applied: &Command3d,
    ) {
        let (c, p, h) = (&params.common, &params.pid, &params.heading);
        let t_s = c.sample_time;
        let [e_z, e_theta, e_u, e_psi] = self.errors;
        self.i_z += t_s * e_z;
        self.i_theta += t_s * e_theta;
        self.i_psi += t_s * e_psi;
        // §13's conditional anti-windup of the surge PI.
        let clipped = (d.f_u - applied.f_u).abs() > 1e-9 * d.f_u.abs().max(1.0);
        if !(clipped && (e_u > 0.0) == (d.f_u > applied.f_u)) {
            self.i_u += t_s * e_u;
        }
        self.z_d = if p.reference_filter {
            let m = &s.m;
            let speed = crate::elementary::sqrt(m.u * m.u + m.w * m.w);
            let omega = if speed < 1.0 {
                p.omega_ref / 2.0
            } else {
                p.omega_ref
            };
            let a = crate::elementary::exp(-omega * t_s);
            a * self.z_d + (1.0 - a) * self.z_ref
        } else {
            self.z_ref
        };
        if h.reference_filter {
            let (w, z) = (h.omega_ref, h.zeta_ref);
            let jerk = w * w * w * wrap_angle(self.psi_ref - self.psi_d)
                - (2.0 * z + 1.0) * w * w * self.r_d
                - (2.0 * z + 1.0) * w * self.a_d;
            self.psi_d = wrap_angle(self.psi_d + t_s * self.r_d);
            self.r_d = (self.r_d + t_s * self.a_d).clamp(-h.r_max, h.r_max);
            self.a_d += t_s * jerk;
        }
    }

    fn carry_state(&mut self, running: &Self) {
        // Every field is state (the gains are read from the parameters at each sample).
        *self = *running;
    }

    fn reset(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller3d::{Controller3d, Measurement3d};
    use crate::path3::Helix;

    #[test]
    fn first_steps_by_hand() {
        // On the helix's start, 1 m to starboard, heading 0.1 rad to port of the path, yaw
        // rate 0.01: ψ_d starts at ψ, r_d = a_d = 0, so e_ψ = 0, σ = e_r = 0.01.
        let p = PidDepthHeadingParams::remus100();
        let mut c = PidDepthHeading::new(p, Helix::remus(), 0.0).unwrap();
        let m = Measurement3d {
            y: 1.0,
            z: 10.0,
            psi: -0.1,
            u: 1.5,
            r: 0.01,
            ..Measurement3d::default()
        };
        let cmd = c.step(&m);
        let l = *c.law_signals();
        assert_eq!((l.psi_d, l.r_d, l.sigma), (-0.1, 0.0, 0.01));
        // ψ_ref = π_h − atan(y_e/Δ_h) = −atan(1/3.2) (π_h = 0 at the start).
        assert!((l.psi_ref + libm::atan(1.0 / 3.2)).abs() < 1e-15);
        // δ = (T ṙ_r + r_r − K_d σ − K_σ σ/φ_b)/K with ṙ_r = −2λ·0.01, r_r = 0.
        let delta_pvs = (1.0 * (-0.2 * 0.01) + 0.0 - 0.5 * 0.01 - 0.05 * 0.1) / 0.25;
        assert!(
            (cmd.fins.delta_r + delta_pvs).abs() < 1e-15,
            "{} vs {}",
            cmd.fins.delta_r,
            -delta_pvs
        );
        // It turns to port (r falls) in PythonVehicleSimulator's sign: δ < 0, ours > 0.
        assert!(cmd.fins.delta_r > 0.0);
        // Depth: z_d starts at z, so θ_d = 0 and the stern plane is 0; the surge PI asks
        // for nothing at u = u_d.
        assert_eq!((cmd.fins.delta_s, cmd.f_u), (0.0, 0.0));
        // The reference model is a triple integrator: after one step only a_d has moved,
        // so the second sample still has ψ_d = ψ(0) and r_d = 0.
        c.step(&m);
        assert_eq!((c.law_signals().psi_d, c.law_signals().r_d), (-0.1, 0.0));
        c.step(&m);
        assert!(c.law_signals().r_d < 0.0, "r_d = {}", c.law_signals().r_d);
    }

    #[test]
    fn the_reference_model_wraps_and_bad_keys_are_refused() {
        // A heading command just across ±π from ψ_d: the model turns the short way.
        let p = PidDepthHeadingParams::remus100();
        let mut law = PidDepthHeadingLaw::new(&p).unwrap();
        (law.psi_d, law.psi_ref, law.initialised) = (3.1, -3.1, true);
        let g = crate::guidance3d::Guidance3dState::default();
        let s = Sample3d {
            m: Measurement3d::default(),
            trig: crate::euler::EulerTrig::new(0.0, 0.0, 0.0),
            g,
        };
        let model = Nominal3d {
            vertical: p.common.vehicle.dynamics(),
            horizontal: p.common.horizontal_model.dynamics(p.common.vehicle.m11),
        };
        let d = law.command(&p, &model, &s, &Helix::remus());
        law.psi_ref = -3.1;
        law.advance(&p, &model, &s, &d, &Command3d::default());
        assert!(law.a_d > 0.0, "turned the long way: a_d = {}", law.a_d);
        let mut bad = p;
        bad.heading.phi_b = 0.0;
        assert_eq!(
            PidDepthHeading::new(bad, Helix::remus(), 0.0)
                .unwrap_err()
                .key,
            "controller.heading.phi_b"
        );
        let mut bad = p;
        bad.pid.t_z = 0.0;
        assert_eq!(
            PidDepthHeading::new(bad, Helix::remus(), 0.0)
                .unwrap_err()
                .key,
            "controller.pid.t_z"
        );
    }
}
